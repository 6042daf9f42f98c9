// Speed of the F-16 step: one RK4 step at 1 ms, and a batch of N aircraft stepped in
// turn (the shape of the server's tick), in calm air and in wind; and a fixed reference
// workload to read them against. Run on demand (see docs/PERFORMANCE.md):
//   build/release/bin/sortie_bench --benchmark_filter='F16|Reference'
//
// The machine is noisy (tens of percent between processes), so a change in tick time
// is judged by the ratio tick / reference measured in the same process, with the
// benchmarks interleaved (--benchmark_enable_random_interleaving, repetitions).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/aircraft/f16/f16_step.h"
#include "shared/aircraft/f16/f16_trim.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace {

using namespace sortie;

const aircraft::F16Model& Model() {
  static const aircraft::F16Model model = *aircraft::MakeEmbeddedF16Model({});
  return model;
}

aircraft::F16Trim Trim() {
  aircraft::F16TrimRequest request;
  request.airspeed_mps = units::FeetToMetres(502.0);
  request.altitude_m = units::FeetToMetres(10000.0);
  return *aircraft::TrimF16(Model(), request);
}

void BM_F16Step(benchmark::State& bench) {
  const aircraft::F16Trim trim = Trim();
  aircraft::F16State state = trim.state;
  aircraft::F16Controls controls = trim.controls;
  controls.aileron_rad = units::DegToRad(2.0);  // a rolling aircraft, not a trivial one
  for (auto _ : bench) {
    auto stepped = aircraft::StepF16(Model(), controls, dynamics::kStepSeconds, state);
    benchmark::DoNotOptimize(stepped);
    benchmark::DoNotOptimize(state);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_F16Step);

// N aircraft with different states (each offset in speed, attitude and controls),
// stepped one after the other, as the simulation thread does every tick.
void BM_F16StepBatch(benchmark::State& bench) {
  const auto n = static_cast<size_t>(bench.range(0));
  const aircraft::F16Trim trim = Trim();
  std::vector<aircraft::F16State> states(n, trim.state);
  std::vector<aircraft::F16Controls> controls(n, trim.controls);
  for (size_t i = 0; i < n; ++i) {
    states[i].body.velocity_body_mps *= 1.0 + 0.001 * static_cast<double>(i % 50);
    states[i].body.omega_body_radps.x() = 0.01 * static_cast<double>(i % 7);
    controls[i].aileron_rad = units::DegToRad(0.1 * static_cast<double>(i % 11));
  }
  for (auto _ : bench) {
    for (size_t i = 0; i < n; ++i) {
      auto stepped = aircraft::StepF16(Model(), controls[i], dynamics::kStepSeconds, states[i]);
      benchmark::DoNotOptimize(stepped);
    }
    benchmark::ClobberMemory();
  }
  bench.SetItemsProcessed(bench.iterations() * static_cast<int64_t>(n));
  bench.counters["ns_per_aircraft"] = benchmark::Counter(
      static_cast<double>(bench.iterations() * static_cast<int64_t>(n)),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_F16StepBatch)->Arg(1)->Arg(32)->Arg(512);

// One full closed-loop F-16 tick per aircraft: stick shaping, rate loop (reference
// model, PI, dynamic inversion), allocation, anti-windup, the airframe's RK4 step and
// the actuators, for N aircraft flying different manoeuvres, stepped in turn.
void BM_F16TickBatch(benchmark::State& bench) {
  const auto n = static_cast<size_t>(bench.range(0));
  const aircraft::F16Trim trim = Trim();
  std::vector<aircraft::F16State> states(n, trim.state);
  std::vector<aircraft::F16Demand> demands(n);
  for (size_t i = 0; i < n; ++i) {
    aircraft::InitialiseF16FlightControl(Model(), trim.controls, states[i]);
    // Half-stick rolls and gentle pulls of various sizes, so every stage does real work.
    const control::StickInput stick{0.5 * std::sin(0.7 * static_cast<double>(i)), 0.2 * std::cos(1.3 * static_cast<double>(i)),
                                    0.0, trim.controls.throttle};
    demands[i] = *aircraft::F16DemandFromStick(Model(), stick);
  }
  for (auto _ : bench) {
    for (size_t i = 0; i < n; ++i) {
      auto ticked = aircraft::TickF16(Model(), demands[i], states[i]);
      benchmark::DoNotOptimize(ticked);
    }
    benchmark::ClobberMemory();
    // Keep every aircraft in the air and in the tables: after about 3 s of rolling and
    // pulling, start it again from the trim. The check costs a compare per tick; the
    // reset, once in 3000 ticks, is noise (pausing the timer would cost far more).
    if (states[0].body.position_ned_m.x() > 500.0) {
      for (size_t i = 0; i < n; ++i) {
        states[i] = trim.state;
        aircraft::InitialiseF16FlightControl(Model(), trim.controls, states[i]);
      }
    }
  }
  bench.SetItemsProcessed(bench.iterations() * static_cast<int64_t>(n));
  bench.counters["ns_per_aircraft"] = benchmark::Counter(static_cast<double>(bench.iterations() * static_cast<int64_t>(n)),
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_F16TickBatch)->Arg(1)->Arg(32)->Arg(512);

// The same closed-loop tick in a steady 15 m/s horizontal wind (TickF16 with an
// environment): the air-relative velocity at the tick's start and at each RK4 stage on
// top of the calm-air work. The air-relative flight is the calm one, and the restarts
// come at the same ticks (when the air-relative track passes 500 m), so the two
// benchmarks fly the same manoeuvres and differ only by the wind's arithmetic.
void BM_F16TickBatchInWind(benchmark::State& bench) {
  const auto n = static_cast<size_t>(bench.range(0));
  const aircraft::F16Trim trim = Trim();
  environment::Environment env;
  env.wind_ned_mps = math::Vec3(-9.0, 12.0, 0.0);
  aircraft::F16State start = trim.state;
  start.body.velocity_body_mps += dynamics::NedFromBody(start.body).transpose() * env.wind_ned_mps;
  std::vector<aircraft::F16State> states(n, start);
  std::vector<aircraft::F16Demand> demands(n);
  for (size_t i = 0; i < n; ++i) {
    aircraft::InitialiseF16FlightControl(Model(), trim.controls, states[i]);
    const control::StickInput stick{0.5 * std::sin(0.7 * static_cast<double>(i)), 0.2 * std::cos(1.3 * static_cast<double>(i)),
                                    0.0, trim.controls.throttle};
    demands[i] = *aircraft::F16DemandFromStick(Model(), stick);
  }
  std::int64_t ticks = 0;  // since the last restart
  for (auto _ : bench) {
    for (size_t i = 0; i < n; ++i) {
      auto ticked = aircraft::TickF16(Model(), demands[i], env, states[i]);
      benchmark::DoNotOptimize(ticked);
    }
    benchmark::ClobberMemory();
    ++ticks;
    const double air_track_north_m =
        states[0].body.position_ned_m.x() - env.wind_ned_mps.x() * dynamics::kStepSeconds * static_cast<double>(ticks);
    if (air_track_north_m > 500.0) {
      ticks = 0;
      for (size_t i = 0; i < n; ++i) {
        states[i] = start;
        aircraft::InitialiseF16FlightControl(Model(), trim.controls, states[i]);
      }
    }
  }
  bench.SetItemsProcessed(bench.iterations() * static_cast<int64_t>(n));
  bench.counters["ns_per_aircraft"] = benchmark::Counter(static_cast<double>(bench.iterations() * static_cast<int64_t>(n)),
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_F16TickBatchInWind)->Arg(1)->Arg(32)->Arg(512);

// --- The reference workload. A fixed, deterministic kernel of the tick's kind (RK4 over
// a small nonlinear system: square roots, atan2, sin and cos, a bilinear look-up in a
// 12 x 7 table) that uses nothing of Sortie's, so no change to the model can change it.
// Every iteration starts the same 512 bodies from the same states, so the work per
// iteration is identical for ever. DO NOT EDIT: every recorded ratio is against it.
namespace reference {

constexpr int kRows = 12, kCols = 7;
constexpr int kBodies = 512;
using Table = std::array<double, kRows * kCols>;
using Body = std::array<double, 6>;

Table MakeTable() {
  Table t{};
  for (int i = 0; i < kRows; ++i)
    for (int j = 0; j < kCols; ++j) t[i * kCols + j] = 0.01 * (i - 4) * (1.0 + 0.1 * j) - 0.002 * j * j;
  return t;
}

double Lookup(const Table& t, double row, double col) {
  const double r = std::fmin(std::fmax(row, 0.0), kRows - 1.001);
  const double c = std::fmin(std::fmax(col, 0.0), kCols - 1.001);
  const int i = static_cast<int>(r), j = static_cast<int>(c);
  const double fr = r - i, fc = c - j;
  const double a = t[i * kCols + j] + fc * (t[i * kCols + j + 1] - t[i * kCols + j]);
  const double b = t[(i + 1) * kCols + j] + fc * (t[(i + 1) * kCols + j + 1] - t[(i + 1) * kCols + j]);
  return a + fr * (b - a);
}

Body Rate(const Table& t, const Body& x) {
  const double v = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) + 1.0;
  const double alpha = std::atan2(x[2], x[0] + 3.0);
  const double beta = x[1] / v;
  const double c = Lookup(t, 10.0 * alpha + 5.0, 3.0 + 5.0 * beta);
  const double s3 = std::sin(x[3]), c3 = std::cos(x[3]);
  return {-0.2 * x[0] + c * v * s3 + 0.1 * x[4],  -0.3 * x[1] + c * c3 - 0.05 * x[5] * x[0],
          -0.1 * x[2] - c * v * c3 + 0.02 * x[4], x[4],
          -1.5 * s3 - 0.4 * x[4] + c * x[5],      -0.5 * x[5] + 0.3 * beta};
}

Body Step(const Table& t, const Body& x, double h) {
  const auto add = [](const Body& a, const Body& b, double s) {
    Body r;
    for (int k = 0; k < 6; ++k) r[k] = a[k] + s * b[k];
    return r;
  };
  const Body k1 = Rate(t, x);
  const Body k2 = Rate(t, add(x, k1, 0.5 * h));
  const Body k3 = Rate(t, add(x, k2, 0.5 * h));
  const Body k4 = Rate(t, add(x, k3, h));
  Body next;
  for (int k = 0; k < 6; ++k) next[k] = x[k] + h / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
  return next;
}

}  // namespace reference

void BM_ReferenceKernel(benchmark::State& bench) {
  const reference::Table table = reference::MakeTable();
  std::vector<reference::Body> start(reference::kBodies), bodies(reference::kBodies);
  for (int i = 0; i < reference::kBodies; ++i)
    start[i] = {0.5 * std::sin(0.3 * i), 0.2 * std::cos(0.7 * i), 0.4 * std::sin(1.1 * i), 0.8 * std::cos(0.5 * i),
                0.1 * std::sin(0.9 * i), 0.3 * std::cos(1.7 * i)};
  for (auto _ : bench) {
    bodies = start;
    benchmark::ClobberMemory();
    for (int step = 0; step < 4; ++step)
      for (reference::Body& b : bodies) b = reference::Step(table, b, 0.01);
    benchmark::DoNotOptimize(bodies.data());
    benchmark::ClobberMemory();
  }
  bench.SetItemsProcessed(bench.iterations() * reference::kBodies);
  bench.counters["ns_per_body"] = benchmark::Counter(static_cast<double>(bench.iterations() * reference::kBodies),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ReferenceKernel);

}  // namespace

BENCHMARK_MAIN();
