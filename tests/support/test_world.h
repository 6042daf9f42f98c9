// Worlds for tests: flat terrain, the spawn plan of every registered type at the usual
// spawn condition (planned once per test binary: trims take milliseconds), and a World
// config over a given terrain. Header-only; one test thread at a time.
#pragma once

#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <utility>

#include "server/range/spawn.h"
#include "server/range/world.h"
#include "shared/environment/terrain.h"
#include "tests/support/test_assets.h"

namespace sortie::testing {

// Flat ground at `elevation_m` (no runways), one per elevation, kept for the binary.
inline const environment::Terrain& FlatTerrain(double elevation_m = 0.0) {
  static std::map<double, std::unique_ptr<const environment::Terrain>> terrains;
  auto& slot = terrains[elevation_m];
  if (!slot) {
    auto t = environment::Terrain::Flat(elevation_m);
    if (!t) {
      std::cerr << "flat terrain: " << t.error().message << "\n";
      std::abort();
    }
    slot = std::make_unique<const environment::Terrain>(std::move(*t));
  }
  return *slot;
}

// The spawn plan at `airspeed_mps`, `altitude_m` over flat ground at sea level, kept per
// condition.
inline const range::SpawnPlan& TestSpawn(double airspeed_mps = 160.0, double altitude_m = 3000.0) {
  static std::map<std::pair<double, double>, std::unique_ptr<const range::SpawnPlan>> plans;
  auto& slot = plans[{airspeed_mps, altitude_m}];
  if (!slot) {
    range::SpawnRequest request;
    request.airspeed_mps = airspeed_mps;
    request.altitude_m = altitude_m;
    slot = std::make_unique<const range::SpawnPlan>(range::PlanSpawn(TestAssets().Vehicles(), request, FlatTerrain()));
  }
  return *slot;
}

inline range::WorldConfig TestWorldConfig(const environment::Terrain& terrain = FlatTerrain()) {
  range::WorldConfig config;
  config.terrain = &terrain;
  return config;
}

}  // namespace sortie::testing
