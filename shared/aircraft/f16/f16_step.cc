#include "shared/aircraft/f16/f16_step.h"

#include <algorithm>
#include <cmath>

#include "shared/aircraft/f16/f16_engine.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::aircraft {

F16Rate operator+(const F16Rate& a, const F16Rate& b) {
  return {a.body + b.body, a.power_percent_per_s + b.power_percent_per_s};
}

F16Rate operator*(double s, const F16Rate& a) {
  return {s * a.body, s * a.power_percent_per_s};
}

F16AirframeState Advanced(const F16AirframeState& x, const F16Rate& rate, double h) {
  return {dynamics::Advanced(x.body, rate.body, h), x.power_percent + h * rate.power_percent_per_s};
}

F16PreparedControls PrepareF16Controls(const F16Model& model, const F16Controls& u) {
  F16PreparedControls p;
  p.throttle = u.throttle;
  p.power_command_percent = F16PowerCommandPercent(model.data.engine, u.throttle);
  // Surfaces enter the tables in degrees.
  p.surfaces = F16PrepareSurfaces(model, units::RadToDeg(u.elevator_rad), units::RadToDeg(u.aileron_rad),
                                  units::RadToDeg(u.rudder_rad));
  return p;
}

F16Evaluation EvaluateF16(const F16Model& model, const F16State& x, const F16Controls& u) {
  return EvaluateF16(model, F16AirframeState{x.body, x.power_percent}, PrepareF16Controls(model, u));
}

F16Evaluation EvaluateF16(const F16Model& model, const F16AirframeState& x, const F16PreparedControls& u) {
  F16Evaluation e;
  const double rad_to_deg = model.deg_per_rad_air_angles;

  // 1. Kinematics and air data (no wind: air-relative = ground-relative velocity).
  const math::Mat3 r_ned_from_body = dynamics::NedFromBody(x.body);
  e.air = dynamics::AirAnglesOf(x.body.velocity_body_mps);
  e.altitude_m = -x.body.position_ned_m.z();
  const double alpha_deg = e.air.alpha_rad * rad_to_deg;
  const double beta_deg = e.air.beta_rad * rad_to_deg;
  e.envelope_flags = F16EnvelopeFlags(alpha_deg, beta_deg);

  // 2. Atmosphere.
  e.air_data = atmosphere::Tp1538AirData(model.data.atmosphere, e.air.airspeed_mps, e.altitude_m);

  // 3. Aerodynamics.
  const math::Vec3& w = x.body.omega_body_radps;
  F16AeroInput aero;
  aero.alpha_deg = alpha_deg;
  aero.beta_deg = beta_deg;
  aero.p_radps = w.x();
  aero.q_radps = w.y();
  aero.r_radps = w.z();
  aero.airspeed_mps = std::max(e.air.airspeed_mps, kF16DampingMinAirspeedMps);
  e.coefficients = F16AeroCoefficients(model, aero, u.surfaces);

  // 4. Propulsion: the engine model works in ft and lbf, like its tables.
  const F16EngineData& engine = model.data.engine;
  e.power_command_percent = u.power_command_percent;
  e.rate.power_percent_per_s =
      F16PowerRatePercentPerS(engine, x.power_percent, e.power_command_percent);
  e.thrust_n = F16ThrustLbf(engine, x.power_percent, units::MetresToFeet(e.altitude_m), e.air_data.mach) *
               units::kNewtonsPerPoundForce;

  // 5. Forces and moments about the c.g.
  const double qs = e.air_data.dynamic_pressure_pa * model.wing_area_m2;
  const F16Coefficients& c = e.coefficients;
  e.force_body_n = math::Vec3(qs * c.cx + e.thrust_n, qs * c.cy, qs * c.cz);
  e.moment_body_nm = math::Vec3(qs * model.span_m * c.cl, qs * model.chord_m * c.cm,
                                qs * model.span_m * c.cn);
  e.specific_force_body_mps2 = model.mass.inverse_mass_per_kg * e.force_body_n;
  // One division instead of three: this runs four times per step.
  const double per_g = 1.0 / model.gravity_mps2;
  e.load_factor_g = per_g * math::Vec3(e.specific_force_body_mps2.x(), e.specific_force_body_mps2.y(),
                                       -e.specific_force_body_mps2.z());

  // 6. Rigid body.
  e.rate.body = dynamics::RigidBodyDerivative(model.mass, x.body, r_ned_from_body, e.force_body_n,
                                              e.moment_body_nm, model.gravity_mps2);
  return e;
}

F16Rate F16Derivative(const F16Model& model, const F16AirframeState& state,
                      const F16PreparedControls& controls, std::uint64_t& envelope_flags) {
  const F16Evaluation e = EvaluateF16(model, state, controls);
  envelope_flags |= e.envelope_flags;
  return e.rate;
}

namespace {

bool AllFinite(const math::Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

// Finite-ness of every integrated field, naming the first that fails.
std::expected<void, Fault> CheckFinite(const F16State& s) {
  const dynamics::RigidBodyState& b = s.body;
  if (!AllFinite(b.position_ned_m)) return std::unexpected(Fault{"state.position_ned_m", "is not finite"});
  if (!AllFinite(b.velocity_body_mps))
    return std::unexpected(Fault{"state.velocity_body_mps", "is not finite"});
  if (!b.q_ned_from_body.coeffs().allFinite())
    return std::unexpected(Fault{"state.q_ned_from_body", "is not finite"});
  if (!AllFinite(b.omega_body_radps))
    return std::unexpected(Fault{"state.omega_body_radps", "is not finite"});
  if (!std::isfinite(s.power_percent))
    return std::unexpected(Fault{"state.power_percent", "is not finite", s.power_percent});
  return {};
}

}  // namespace

std::expected<void, Fault> ValidateF16Controls(const F16Model& model, const F16Controls& u) {
  const auto check = [](std::string_view field, double value, double lo,
                        double hi) -> std::expected<void, Fault> {
    if (!std::isfinite(value)) return std::unexpected(Fault{field, "is not finite", value});
    if (value < lo || value > hi) return std::unexpected(Fault{field, "is outside its limits", value});
    return {};
  };
  const F16Limits& l = model.data.limits;
  if (auto r = check("controls.throttle", u.throttle, l.throttle_min, l.throttle_max); !r) return r;
  if (auto r = check("controls.elevator_rad", u.elevator_rad, -model.elevator_max_rad, model.elevator_max_rad); !r)
    return r;
  if (auto r = check("controls.aileron_rad", u.aileron_rad, -model.aileron_max_rad, model.aileron_max_rad); !r)
    return r;
  return check("controls.rudder_rad", u.rudder_rad, -model.rudder_max_rad, model.rudder_max_rad);
}

std::expected<void, Fault> ValidateF16State(const F16State& s) {
  if (auto finite = CheckFinite(s); !finite) return finite;
  const double norm = s.body.q_ned_from_body.norm();
  if (std::fabs(norm - 1.0) > 1e-6)
    return std::unexpected(Fault{"state.q_ned_from_body", "is not unit length", norm});
  if (s.power_percent < 0.0 || s.power_percent > 100.0)
    return std::unexpected(Fault{"state.power_percent", "is outside 0..100", s.power_percent});
  return {};
}

std::expected<void, Fault> StepF16(const F16Model& model, const F16Controls& controls, double dt_s,
                                   F16State& state) {
  if (auto ok = ValidateF16Controls(model, controls); !ok) return ok;
  if (auto ok = ValidateF16State(state); !ok) return ok;

  // Validation admits a quaternion within 1e-6 of unit length (e.g. one set from outside);
  // the stages need it unit to rounding.
  F16AirframeState start{state.body, state.power_percent};
  dynamics::NormaliseAttitude(start.body);
  const F16PreparedControls prepared = PrepareF16Controls(model, controls);
  std::uint64_t flags = 0;
  const F16AirframeState end = dynamics::Rk4Step(start, dt_s, [&](const F16AirframeState& x) {
    return F16Derivative(model, x, prepared, flags);
  });
  F16State next = state;
  next.body = end.body;
  next.power_percent = end.power_percent;
  dynamics::NormaliseAttitude(next.body);
  next.envelope_flags = flags;
  if (auto finite = CheckFinite(next); !finite) return finite;
  state = next;
  return {};
}

}  // namespace sortie::aircraft
