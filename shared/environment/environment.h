// What one vehicle's tick sees of the world around it: the ground and the air's
// velocity where the vehicle is. The World fills one per vehicle per tick (the wind
// model and the vehicle's own turbulence state give the air; see wind.h) and passes it
// by const reference into the vehicle's Tick; it is constant through the tick's RK4
// stages. Plain value; the terrain it points to outlives it.
#pragma once

#include <expected>

#include "shared/common/fault.h"
#include "shared/environment/terrain.h"
#include "shared/math/types.h"

namespace sortie::environment {

struct Environment {
  const Terrain* terrain = nullptr;              // never null in a tick
  math::Vec3 wind_ned_mps = math::Vec3::Zero();  // velocity of the air (steady + gusts), NED
};

// The environment a tick may run in, for every type: a terrain, and a finite wind below
// 100 m/s (about 195 kt: not weather but a fault).
inline std::expected<void, Fault> ValidateEnvironment(const Environment& env) {
  constexpr double kMaxWindMps = 100.0;
  if (env.terrain == nullptr) return std::unexpected(Fault{"environment.terrain", "is null"});
  if (!env.wind_ned_mps.allFinite()) return std::unexpected(Fault{"environment.wind_ned_mps", "is not finite"});
  if (env.wind_ned_mps.norm() > kMaxWindMps)
    return std::unexpected(Fault{"environment.wind_ned_mps", "is beyond 100 m/s", env.wind_ned_mps.norm()});
  return {};
}

}  // namespace sortie::environment
