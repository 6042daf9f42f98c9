// The flight-path (wind-axis) description of a rigid-body state, as the F-16 paper
// formulates its equations: airspeed V, angle of attack alpha, sideslip beta, heading
// chi, flight-path angle gamma and velocity roll mu. Sortie integrates body velocity and
// a quaternion instead; these functions recover the paper's variables exactly. Pure;
// any thread may call them. They describe whatever velocity they are given: a vehicle
// passes its air-relative state (ground velocity minus the wind at it) for V, alpha, beta
// and mu, and its ground velocity for the track.
#pragma once

#include <algorithm>
#include <cmath>

#include "shared/dynamics/rigid_body.h"

namespace sortie::dynamics {

// Below this airspeed alpha and beta are taken as zero: the air-relative direction is
// undefined for a body at rest.
inline constexpr double kMinimumAirspeedMps = 1e-6;

struct AirAngles {
  double airspeed_mps = 0.0;  // V = |v_body|
  double alpha_rad = 0.0;     // atan2(w, u)
  double beta_rad = 0.0;      // asin(v / V)
};

struct FlightPath {
  AirAngles air;
  double heading_rad = 0.0;            // chi: azimuth of the velocity, from north, (-pi, pi]
  double flight_path_angle_rad = 0.0;  // gamma: climb angle of the velocity
  double velocity_roll_rad = 0.0;      // mu: bank of the wind axes about the velocity
};

// Inline: it runs four times per aircraft per step and once more in the flight control.
inline AirAngles AirAnglesOf(const math::Vec3& v) {
  AirAngles a;
  a.airspeed_mps = v.norm();
  if (a.airspeed_mps < kMinimumAirspeedMps) return a;
  a.alpha_rad = std::atan2(v.z(), v.x());
  a.beta_rad = std::asin(std::clamp(v.y() / a.airspeed_mps, -1.0, 1.0));
  return a;
}

// Rates of V, alpha and beta for body velocity v and body acceleration v_dot (the
// wind-axis force equations in body form). Pre: u^2 + w^2 > 0.
struct AirAngleRates {
  double airspeed_mps2 = 0.0;
  double alpha_radps = 0.0;
  double beta_radps = 0.0;
};
AirAngleRates AirAngleRatesOf(const math::Vec3& velocity_body_mps,
                              const math::Vec3& acceleration_body_mps2);

FlightPath FlightPathOf(const RigidBodyState& x);

}  // namespace sortie::dynamics
