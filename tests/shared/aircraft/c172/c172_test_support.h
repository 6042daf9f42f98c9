// Fixtures the C172 tests share: the model built once per test binary, a flat range
// with one runway, ground starts and straight-flight trims on it. Test-only; single
// thread.
#pragma once

#include <gtest/gtest.h>

#include "shared/aircraft/c172/c172_flight_control.h"
#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_step.h"
#include "shared/aircraft/c172/c172_trim.h"
#include "shared/environment/environment.h"
#include "shared/environment/terrain.h"
#include "shared/math/units.h"

namespace sortie::aircraft::testing {

inline const C172Model& Model() {
  static const C172Model model = *MakeEmbeddedC172Model({});
  return model;
}

// Flat ground at sea level with runway "36": 30 m wide, 2,000 m long, from the origin
// northwards (grass elsewhere).
inline const environment::Terrain& Airfield() {
  static const environment::Terrain terrain = *environment::Terrain::Flat(
      0.0, {environment::Runway{"36", 0.0, 0.0, 0.0, 0.0, 2000.0, 30.0}});
  return terrain;
}

inline environment::Environment StillAir() { return {&Airfield(), math::Vec3::Zero()}; }

// At rest on runway 36, `north_m` from its threshold, heading north, engine idling, brakes on.
inline C172Trim GroundStart(double north_m = 50.0) {
  C172TrimRequest request;
  request.kind = C172TrimKind::kGroundStart;
  request.north_m = north_m;
  const auto trim = TrimC172(Model(), request, Airfield());
  EXPECT_TRUE(trim.has_value()) << trim.error().message;
  return *trim;
}

// Straight and level (or climbing at gamma) at `airspeed_kt` true, heading north.
inline C172Trim StraightTrim(double airspeed_kt, double altitude_m, std::uint32_t flap_detent = 0,
                             double gamma_rad = 0.0) {
  C172TrimRequest request;
  request.airspeed_mps = airspeed_kt * units::kMetresPerSecondPerKnot;
  request.altitude_m = altitude_m;
  request.flap_detent = flap_detent;
  request.flight_path_angle_rad = gamma_rad;
  const auto trim = TrimC172(Model(), request, Airfield());
  EXPECT_TRUE(trim.has_value()) << trim.error().message;
  return *trim;
}

}  // namespace sortie::aircraft::testing
