#include "shared/dynamics/flight_path.h"

#include <algorithm>
#include <cmath>

#include "shared/math/rotation.h"

namespace sortie::dynamics {

AirAngleRates AirAngleRatesOf(const math::Vec3& v, const math::Vec3& v_dot) {
  AirAngleRates r;
  const double vt = v.norm();
  const double uw2 = v.x() * v.x() + v.z() * v.z();
  r.airspeed_mps2 = v.dot(v_dot) / vt;
  r.alpha_radps = (v.x() * v_dot.z() - v.z() * v_dot.x()) / uw2;
  // cos(beta) = sqrt(u^2 + w^2) / V.
  r.beta_radps = (vt * v_dot.y() - v.y() * r.airspeed_mps2) * (std::sqrt(uw2) / vt) / uw2;
  return r;
}

FlightPath FlightPathOf(const RigidBodyState& x) {
  FlightPath f;
  f.air = AirAnglesOf(x.velocity_body_mps);
  // R_ned_from_wind = R_ned_from_body R_body_from_wind = Rz(chi) Ry(gamma) Rx(mu).
  const math::Mat3 r_ned_from_wind =
      NedFromBody(x) * math::BodyFromWind(f.air.alpha_rad, f.air.beta_rad);
  const math::EulerZyx wind = math::EulerFromRotation(r_ned_from_wind);
  f.heading_rad = wind.yaw_rad;
  f.flight_path_angle_rad = wind.pitch_rad;
  f.velocity_roll_rad = wind.roll_rad;
  return f;
}

}  // namespace sortie::dynamics
