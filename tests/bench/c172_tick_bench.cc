// Speed of the C172 tick: one closed-loop 1 ms tick (controls stage, terrain sampling,
// RK4 with gear, engine, propeller and aerodynamics) per aircraft, for N aircraft
// stepped in turn as the simulation thread does, on the ground (gear in contact,
// the terrain sampled under every wheel) and in flight (gear skipped). Run on demand
// (see docs/PERFORMANCE.md):
//   build/release/bin/sortie_c172_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "shared/aircraft/c172/c172_flight_control.h"
#include "shared/aircraft/c172/c172_step.h"
#include "shared/aircraft/c172/c172_trim.h"
#include "shared/environment/environment.h"
#include "shared/math/units.h"

namespace {

using namespace sortie;
using aircraft::C172Demand;
using aircraft::C172State;

const aircraft::C172Model& Model() {
  static const aircraft::C172Model model = *aircraft::MakeEmbeddedC172Model({});
  return model;
}

// A flat field with two crossing runways, so the surface test has work to do.
const environment::Terrain& Field() {
  static const environment::Terrain terrain = *environment::Terrain::Flat(
      0.0, {environment::Runway{"36", 0.0, 0.0, 0.0, 0.0, 2000.0, 45.0},
            environment::Runway{"09", 800.0, -600.0, 0.0, units::DegToRad(90.0), 1500.0, 30.0}});
  return terrain;
}

void Report(benchmark::State& bench, size_t n) {
  bench.SetItemsProcessed(bench.iterations() * static_cast<int64_t>(n));
  bench.counters["ns_per_aircraft"] =
      benchmark::Counter(static_cast<double>(bench.iterations() * static_cast<int64_t>(n)),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// N aircraft taxiing and turning on the runways and the grass beside them: every tick
// samples the terrain under the three wheels and runs the gear in all four RK4 stages.
void BM_C172TickOnGround(benchmark::State& bench) {
  const auto n = static_cast<size_t>(bench.range(0));
  std::vector<C172State> starts(n), states(n);
  std::vector<C172Demand> demands(n);
  for (size_t i = 0; i < n; ++i) {
    aircraft::C172TrimRequest request;
    request.kind = aircraft::C172TrimKind::kGroundStart;
    request.north_m = 50.0 + 3.0 * static_cast<double>(i % 400);
    request.east_m = -30.0 + 15.0 * static_cast<double>(i / 400 % 5);
    request.heading_rad = 0.3 * std::sin(static_cast<double>(i));
    starts[i] = states[i] = aircraft::TrimC172(Model(), request, Field())->state;
    demands[i].stick.throttle = 0.45 + 0.1 * std::sin(0.7 * static_cast<double>(i));
    demands[i].stick.yaw = 0.3 * std::cos(1.3 * static_cast<double>(i));
  }
  const environment::Environment env{&Field(), math::Vec3(3.0, -2.0, 0.0)};
  for (auto _ : bench) {
    for (size_t i = 0; i < n; ++i) {
      auto ticked = aircraft::TickC172(Model(), demands[i], env, states[i]);
      benchmark::DoNotOptimize(ticked);
    }
    benchmark::ClobberMemory();
    // Back to the start before anyone rolls far (a compare per tick; a reset every few
    // thousand ticks is noise).
    if (std::fabs(states[0].body.position_ned_m.x() - starts[0].body.position_ned_m.x()) > 60.0)
      states = starts;
  }
  Report(bench, n);
}
BENCHMARK(BM_C172TickOnGround)->Arg(1)->Arg(512);

// N aircraft in flight (gentle rolls and pulls from a 100 kt trim): no terrain but one
// height query under each, no gear.
void BM_C172TickInFlight(benchmark::State& bench) {
  const auto n = static_cast<size_t>(bench.range(0));
  aircraft::C172TrimRequest request;
  request.airspeed_mps = 100.0 * units::kMetresPerSecondPerKnot;
  request.altitude_m = 1000.0;
  const aircraft::C172Trim trim = *aircraft::TrimC172(Model(), request, Field());
  std::vector<C172State> states(n, trim.state);
  std::vector<C172Demand> demands(n, trim.demand);
  for (size_t i = 0; i < n; ++i) {
    states[i].body.position_ned_m.y() = 50.0 * static_cast<double>(i);
    demands[i].stick.roll = 0.3 * std::sin(0.7 * static_cast<double>(i));
    demands[i].stick.pitch = 0.1 * std::cos(1.3 * static_cast<double>(i));
  }
  const environment::Environment env{&Field(), math::Vec3(3.0, -2.0, 0.0)};
  for (auto _ : bench) {
    for (size_t i = 0; i < n; ++i) {
      auto ticked = aircraft::TickC172(Model(), demands[i], env, states[i]);
      benchmark::DoNotOptimize(ticked);
    }
    benchmark::ClobberMemory();
    if (states[0].body.position_ned_m.x() > 150.0) {
      for (size_t i = 0; i < n; ++i) {
        states[i] = trim.state;
        states[i].body.position_ned_m.y() = 50.0 * static_cast<double>(i);
      }
    }
  }
  Report(bench, n);
}
BENCHMARK(BM_C172TickInFlight)->Arg(1)->Arg(512);

}  // namespace

BENCHMARK_MAIN();
