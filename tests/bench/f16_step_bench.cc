// Speed of the F-16 step: one RK4 step at 1 ms, and a batch of N aircraft stepped in
// turn (the shape of the server's tick). Run on demand (see docs/PERFORMANCE.md):
//   build/release/bin/sortie_bench --benchmark_filter=F16
#include <cmath>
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

}  // namespace

BENCHMARK_MAIN();
