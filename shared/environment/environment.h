// What one vehicle's tick sees of the world around it: the ground and the air's
// velocity where the vehicle is. The World fills one per vehicle per tick (the wind
// model and the vehicle's own turbulence state give the air; see wind.h) and passes it
// by const reference into the vehicle's Tick; it is constant through the tick's RK4
// stages. Plain value; the terrain it points to outlives it.
#pragma once

#include "shared/environment/terrain.h"
#include "shared/math/types.h"

namespace sortie::environment {

struct Environment {
  const Terrain* terrain = nullptr;              // never null in a tick
  math::Vec3 wind_ned_mps = math::Vec3::Zero();  // velocity of the air (steady + gusts), NED
};

}  // namespace sortie::environment
