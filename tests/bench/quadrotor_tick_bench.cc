// Speed of the quadrotor tick: one closed-loop 1 ms tick (stick shaping, the attitude
// or rate loop, the allocation, RK4 with the four rotors, their motors and drag) per
// vehicle, for N vehicles stepped in turn as the simulation thread does: in flight in
// both modes (one height query each, skids skipped) and on the ground (the terrain
// sampled under the four skids, contacts in all four RK4 stages). Run on demand (see
// docs/PERFORMANCE.md):
//   build/release/bin/sortie_quadrotor_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "shared/aircraft/quadrotor/quadrotor_flight_control.h"
#include "shared/aircraft/quadrotor/quadrotor_step.h"
#include "shared/environment/environment.h"

namespace {

using namespace sortie;
using aircraft::QuadrotorDemand;
using aircraft::QuadrotorState;

const aircraft::QuadrotorModel& Model() {
  static const aircraft::QuadrotorModel model = *aircraft::MakeEmbeddedQuadrotorModel();
  return model;
}

const environment::Terrain& Field() {
  static const environment::Terrain terrain = *environment::Terrain::Flat(
      0.0, {environment::Runway{"36", 0.0, 0.0, 0.0, 0.0, 2000.0, 45.0}});
  return terrain;
}

void Report(benchmark::State& bench, size_t n) {
  bench.SetItemsProcessed(bench.iterations() * static_cast<int64_t>(n));
  bench.counters["ns_per_vehicle"] =
      benchmark::Counter(static_cast<double>(bench.iterations() * static_cast<int64_t>(n)),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// N vehicles manoeuvring gently about a hover at 300 m; range(1) 0 acro, 1 angle mode.
void BM_QuadrotorTickInFlight(benchmark::State& bench) {
  const auto n = static_cast<size_t>(bench.range(0));
  aircraft::QuadrotorTrimRequest request;
  request.altitude_m = 300.0;
  const aircraft::QuadrotorTrim trim = *aircraft::TrimQuadrotor(Model(), request, Field());
  std::vector<QuadrotorState> starts(n, trim.state);
  std::vector<QuadrotorDemand> demands(n);
  for (size_t i = 0; i < n; ++i) {
    starts[i].body.position_ned_m.y() = 20.0 * static_cast<double>(i);
    demands[i].stick.throttle = trim.throttle;
    demands[i].stick.roll = 0.1 * std::sin(0.7 * static_cast<double>(i));
    demands[i].stick.pitch = 0.1 * std::cos(1.3 * static_cast<double>(i));
    demands[i].mode =
        bench.range(1) == 0 ? control::ControlMode::kNormal : control::ControlMode::kAssisted;
  }
  std::vector<QuadrotorState> states = starts;
  const environment::Environment env{&Field(), math::Vec3(3.0, -2.0, 0.0)};
  int ticks = 0;
  for (auto _ : bench) {
    for (size_t i = 0; i < n; ++i) {
      auto ticked = aircraft::TickQuadrotor(Model(), demands[i], env, states[i]);
      benchmark::DoNotOptimize(ticked);
    }
    benchmark::ClobberMemory();
    // Back to the start every 2 s of flight, before anyone tumbles far.
    if (++ticks == 2000) {
      states = starts;
      ticks = 0;
    }
  }
  Report(bench, n);
}
BENCHMARK(BM_QuadrotorTickInFlight)->Args({1, 0})->Args({512, 0})->Args({1, 1})->Args({512, 1});

// N vehicles on their skids on the runway, motors idling below lift-off.
void BM_QuadrotorTickOnGround(benchmark::State& bench) {
  const auto n = static_cast<size_t>(bench.range(0));
  std::vector<QuadrotorState> states(n);
  std::vector<QuadrotorDemand> demands(n);
  for (size_t i = 0; i < n; ++i) {
    aircraft::QuadrotorTrimRequest request;
    request.on_ground = true;
    request.north_m = 50.0 + 3.0 * static_cast<double>(i % 400);
    request.east_m = -20.0 + 10.0 * static_cast<double>(i / 400 % 5);
    states[i] = aircraft::TrimQuadrotor(Model(), request, Field())->state;
    demands[i].stick.throttle = 0.3 * Model().hover_throttle;
  }
  const environment::Environment env{&Field(), math::Vec3(3.0, -2.0, 0.0)};
  for (auto _ : bench) {
    for (size_t i = 0; i < n; ++i) {
      auto ticked = aircraft::TickQuadrotor(Model(), demands[i], env, states[i]);
      benchmark::DoNotOptimize(ticked);
    }
    benchmark::ClobberMemory();
  }
  Report(bench, n);
}
BENCHMARK(BM_QuadrotorTickOnGround)->Arg(1)->Arg(512);

}  // namespace

BENCHMARK_MAIN();
