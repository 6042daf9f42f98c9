#include "shared/aircraft/f16/f16_textbook.h"

#include <cmath>

#include "shared/aircraft/f16/f16_step.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::aircraft {

using units::FeetToMetres;
using units::MetresToFeet;

F16State StateFromTextbook(const TextbookVector& x) {
  F16State s;
  const double vt = FeetToMetres(x[0]), alpha = x[1], beta = x[2];
  s.body.velocity_body_mps = vt * math::Vec3(std::cos(alpha) * std::cos(beta), std::sin(beta),
                                             std::sin(alpha) * std::cos(beta));
  s.body.q_ned_from_body = math::QuatFromEuler({x[3], x[4], x[5]});
  s.body.omega_body_radps = math::Vec3(x[6], x[7], x[8]);
  s.body.position_ned_m = math::Vec3(FeetToMetres(x[9]), FeetToMetres(x[10]), -FeetToMetres(x[11]));
  s.power_percent = x[12];
  return s;
}

TextbookVector TextbookFromState(const F16State& s) {
  const dynamics::AirAngles air = dynamics::AirAnglesOf(s.body.velocity_body_mps);
  const math::EulerZyx e = math::EulerFromQuat(s.body.q_ned_from_body);
  const math::Vec3& w = s.body.omega_body_radps;
  const math::Vec3& p = s.body.position_ned_m;
  return {MetresToFeet(air.airspeed_mps), air.alpha_rad, air.beta_rad, e.roll_rad, e.pitch_rad,
          e.yaw_rad, w.x(), w.y(), w.z(), MetresToFeet(p.x()), MetresToFeet(p.y()),
          -MetresToFeet(p.z()), s.power_percent};
}

F16Controls ControlsFromTextbook(const TextbookControls& u) {
  return {u.throttle, units::DegToRad(u.elevator_deg), units::DegToRad(u.aileron_deg),
          units::DegToRad(u.rudder_deg)};
}

TextbookControls TextbookFromControls(const F16Controls& u) {
  return {u.throttle, units::RadToDeg(u.elevator_rad), units::RadToDeg(u.aileron_rad),
          units::RadToDeg(u.rudder_rad)};
}

TextbookVector TextbookDerivatives(const F16Model& model, const F16State& s, const F16Controls& u) {
  const F16Evaluation e = EvaluateF16(model, s, u);
  const dynamics::AirAngleRates air_rates =
      dynamics::AirAngleRatesOf(s.body.velocity_body_mps, e.rate.body.velocity_body_mps2);
  const math::Vec3 euler_dot =
      math::EulerRatesFromBodyRates(math::EulerFromQuat(s.body.q_ned_from_body), s.body.omega_body_radps);
  const math::Vec3& w_dot = e.rate.body.omega_body_radps2;
  const math::Vec3& pos_dot = e.rate.body.position_ned_mps;
  return {MetresToFeet(air_rates.airspeed_mps2), air_rates.alpha_radps, air_rates.beta_radps,
          euler_dot.x(), euler_dot.y(), euler_dot.z(),
          w_dot.x(), w_dot.y(), w_dot.z(), MetresToFeet(pos_dot.x()), MetresToFeet(pos_dot.y()),
          -MetresToFeet(pos_dot.z()), e.rate.power_percent_per_s};
}

}  // namespace sortie::aircraft
