// Where a session's aircraft appear: for every registered vehicle type, the trim its
// aircraft start in and the line of slots they take. Types with landing gear start on
// the range's first runway when it has one (at rest, lined up, brakes on); the others
// start straight and level, abreast east of the origin. Planned once per session, off
// the simulation thread (trims take milliseconds); a plain value after that.
#pragma once

#include <cstdint>

#include "shared/environment/terrain.h"
#include "shared/environment/wind.h"
#include "shared/math/types.h"
#include "shared/vehicle/registry.h"

namespace sortie::range {

// Slot k is at first + k * step (slots beyond `slots` start again at 0).
struct SpawnLayout {
  math::Vec3 first_ned_m = math::Vec3::Zero();
  math::Vec3 step_ned_m = math::Vec3::Zero();
  std::uint32_t slots = 1;
};

template <class V>
struct TypeSpawn {
  vehicle::TrimResultOf<V> trim = std::unexpected(Error{"not planned"});
  SpawnLayout layout;
  bool on_runway = false;
};

using SpawnPlan = vehicle::PerVehicle<TypeSpawn>;

struct SpawnRequest {
  double airspeed_mps = 160.0;   // in the air; a type that cannot fly it uses its cruise speed
  double altitude_m = 3000.0;    // above mean sea level
  bool in_air = false;           // true: even types with landing gear start in the air
  double spacing_m = 500.0;      // between aircraft abreast
};

// Distance from a runway's threshold to the first ground slot, and between slots.
inline constexpr double kRunwaySlotStartM = 30.0;
inline constexpr double kRunwaySlotSpacingM = 60.0;

// The plan for every registered type, trimmed in the session's steady wind. A type that
// cannot spawn (no trim at either airspeed, the spawn point under the terrain) carries
// the error, which a join with that type then reports.
SpawnPlan PlanSpawn(const vehicle::VehicleModels& models, const SpawnRequest& request,
                    const environment::Terrain& terrain,
                    const environment::WindModel& wind = environment::WindModel::Calm());

}  // namespace sortie::range
