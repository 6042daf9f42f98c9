// Speed of the server's weapons phase (server/range/weapons.h): one tick of every round
// in flight flown, swept and tested against every target it could reach. The issue's
// goal: 20,000 rounds against 100 targets of 1,000-5,000 triangles in <= 0.25 ms.
// Run on demand (see docs/PERFORMANCE.md):
//   build/release/bin/sortie_weapons_bench
//
// The scene: targets at random in a 4 km circle (ground vehicles on the ground,
// banners and drones 300-1500 m up), rounds streaming at them: each round is on its way
// to a random target, somewhere along the last 2 km of its flight, aimed to pass within
// 0-10 m of it (so the broad phase finds candidates and the narrow phase has real work;
// about a third of the rounds near a target strike it). Every round that retires is
// replaced between ticks, so every tick flies the full count.
//
// Over terrain (BM_WeaponsPhaseOverTerrain): the same scene built over the synthetic DEM
// of the terrain tests (tests/data/terrain/: a valley floor at 200 m, a hill to 800 m, a
// slope rising south to 1,200 m, the sea to the east), resampled at 25 m over a 7 km
// radius: ground targets stand on it, the others fly 300-1,500 m above it, and rounds
// that miss a ground target, or meet a hill on their way, impact on the terrain. Run
// beside the flat scene in the same process (interleaved repetitions compare the two):
//   build/release/bin/sortie_weapons_bench --benchmark_repetitions=8
//     --benchmark_enable_random_interleaving=true --benchmark_filter='/20000/100'
//   (one command line)
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <GeographicLib/UTMUPS.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "server/range/range_assets.h"
#include "server/range/target.h"
#include "server/range/weapons.h"
#include "shared/environment/dem/dem_loader.h"

namespace {

using namespace sortie;
using math::Vec3;

// Flat ground at sea level (the benchmark's rounds meet it).
const environment::Terrain& SeaLevel() {
  static const environment::Terrain terrain = *environment::Terrain::Flat(0.0);
  return terrain;
}

// The synthetic DEM about its centre (UTM 11N 640000, 4000000; the origin at 200 m).
const environment::Terrain& SyntheticDem() {
  static const environment::Terrain terrain = [] {
    double lat = 0.0, lon = 0.0;
    GeographicLib::UTMUPS::Reverse(11, true, 640000.0, 4000000.0, lat, lon);
    environment::DemOptions options;
    options.grid_spacing_m = 25.0;
    options.radius_m = 7000.0;
    auto t = environment::LoadDemTerrain(std::filesystem::path(SORTIE_TERRAIN_DATA_DIR) / "synthetic-utm11.tif",
                                         *geodesy::RangeOrigin::Make({lat, lon, 200.0}), options, {}, "synthetic");
    if (!t) {
      std::fprintf(stderr, "cannot load the synthetic DEM: %s\n", t.error().message.c_str());
      std::exit(1);
    }
    return std::move(*t);
  }();
  return terrain;
}

const range::RangeAssets& Assets() {
  static const std::unique_ptr<const range::RangeAssets> assets = std::move(*range::RangeAssets::Load());
  return *assets;
}

struct Scene {
  std::vector<range::Hittable> targets;
  std::vector<Vec3> round_positions, round_velocities;
};

// Targets stand on (or fly above) `terrain`.
Scene MakeScene(int target_count, int round_count, std::uint64_t seed, const environment::Terrain& terrain) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const char* meshes[] = {"truck", "tank", "container", "banner", "drone"};
  Scene scene;
  for (int i = 0; i < target_count; ++i) {
    const range::LibraryMesh& mesh = **Assets().FindMesh(meshes[i % 5]);
    const double r = 4000.0 * std::sqrt(unit(rng)), bearing = 2.0 * std::numbers::pi * unit(rng);
    range::Hittable h;
    h.entity = static_cast<std::uint32_t>(i + 1000);
    h.model = mesh.model;
    const double north = r * std::cos(bearing), east = r * std::sin(bearing);
    const double altitude = terrain.HeightAt(north, east) + (mesh.on_ground ? 0.0 : 300.0 + 1200.0 * unit(rng));
    range::TargetPose pose;
    pose.position_ned_m = Vec3(north, east, -altitude);
    pose.heading_rad = 2.0 * std::numbers::pi * unit(rng);
    // Ground targets tilt with the slope they stand on, as the World places them.
    if (mesh.on_ground) range::SettleOnTerrain(pose, terrain);
    h.position0 = h.position1 = pose.position_ned_m;
    h.rotation0 = h.rotation1 = range::TargetRotation(pose);
    scene.targets.push_back(h);
  }
  for (int i = 0; i < round_count; ++i) {
    const range::Hittable& t = scene.targets[static_cast<std::size_t>(i) % scene.targets.size()];
    // Coming in 5-20 degrees down from a random bearing, 50-2000 m out.
    const double bearing = 2.0 * std::numbers::pi * unit(rng), dive = (5.0 + 15.0 * unit(rng)) * std::numbers::pi / 180.0;
    const Vec3 toward(std::cos(dive) * std::cos(bearing), std::cos(dive) * std::sin(bearing), std::sin(dive));
    const Vec3 aim = t.position1 + Vec3(0, 0, -1.2) + 10.0 * (unit(rng) - 0.5) * Vec3(toward.y(), -toward.x(), 0) +
                     3.0 * (unit(rng) - 0.5) * Vec3::UnitZ();
    const double distance = 50.0 + 1950.0 * unit(rng);
    scene.round_positions.push_back(aim - distance * toward);
    scene.round_velocities.push_back((700.0 + 400.0 * unit(rng)) * toward);
  }
  return scene;
}

void RunWeaponsPhase(benchmark::State& bench, const environment::Terrain& terrain) {
  const int rounds = static_cast<int>(bench.range(0)), target_count = static_cast<int>(bench.range(1));
  // No targets (0): the same rounds with nothing to hit, the cost of flight and the
  // ground alone.
  const Scene scene = MakeScene(std::max(target_count, 100), rounds, 20261212, terrain);
  const std::vector<range::Hittable> none;
  const std::vector<range::Hittable>& targets = target_count == 0 ? none : scene.targets;
  range::WeaponsPhase phase(Assets().RoundBallistics(), Assets().RoundGun(), 1e-3);
  std::uint32_t next_id = 1;
  std::size_t refill = 0;
  const auto fill = [&] {
    while (phase.RoundsInFlight() < static_cast<std::size_t>(rounds)) {
      const std::size_t k = refill++ % scene.round_positions.size();
      phase.AddRound(next_id++, 1, scene.round_positions[k], scene.round_velocities[k], 1.0);
    }
  };
  fill();
  range::WeaponsStepResult result;
  std::uint64_t hits = 0, impacts = 0, ticks = 0;
  for (auto _ : bench) {
    phase.Step(targets, terrain, result);
    hits += result.hits.size();
    impacts += result.impacts.size();
    ++ticks;
    bench.PauseTiming();
    fill();
    bench.ResumeTiming();
  }
  bench.counters["hits_per_tick"] = benchmark::Counter(static_cast<double>(hits) / static_cast<double>(ticks));
  bench.counters["ground_per_tick"] = benchmark::Counter(static_cast<double>(impacts) / static_cast<double>(ticks));
  bench.counters["ns_per_round"] =
      benchmark::Counter(static_cast<double>(rounds), benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}
void BM_WeaponsPhase(benchmark::State& bench) { RunWeaponsPhase(bench, SeaLevel()); }
void BM_WeaponsPhaseOverTerrain(benchmark::State& bench) { RunWeaponsPhase(bench, SyntheticDem()); }

// The goal's case first, then how the cost grows with rounds and with targets.
BENCHMARK(BM_WeaponsPhase)
    ->Args({20000, 100})
    ->Args({1000, 100})
    ->Args({5000, 100})
    ->Args({50000, 100})
    ->Args({20000, 10})
    ->Args({20000, 400})
    ->Args({20000, 1000})
    ->Args({20000, 0})
    ->Unit(benchmark::kMicrosecond);
// Over the DEM: the goal's case, the cost of flight and the ground alone, and more
// targets.
BENCHMARK(BM_WeaponsPhaseOverTerrain)
    ->Args({20000, 100})
    ->Args({5000, 100})
    ->Args({50000, 100})
    ->Args({20000, 400})
    ->Args({20000, 0})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
