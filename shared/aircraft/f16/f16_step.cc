#include "shared/aircraft/f16/f16_step.h"

#include <algorithm>
#include <cmath>

#include "shared/aircraft/f16/detail/f16_step_internal.h"
#include "shared/aircraft/f16/f16_engine.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::aircraft {

using detail::BodyFromNed;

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

namespace {

// Exactly zero in every component (either sign): the calm-air path applies.
bool IsCalm(const math::Vec3& wind_ned) {
  return wind_ned.x() == 0.0 && wind_ned.y() == 0.0 && wind_ned.z() == 0.0;
}

// All stages at one point. In calm air (wind_ned null) the air is at rest and
// v_air = v_body, with the very arithmetic of the calm model, so calm results stay
// bit-identical; in a wind v_air = v_body - R_body_from_ned wind_ned. One function for
// both (a branch, not a template): a single body keeps the compiler inlining the stages
// into it as it always did, which two instances of it did not.
//
// climb_m raises the altitude the atmosphere and engine see above the state's: the wind
// step's stages, whose positions are air-relative (see Step), pass the height the air has
// carried them within the step. Zero (exactly) leaves the arithmetic untouched.
F16Evaluation Evaluate(const F16Model& model, const F16AirframeState& x, const F16PreparedControls& u,
                       const math::Vec3* wind_ned, double climb_m) {
  F16Evaluation e;
  const double rad_to_deg = model.deg_per_rad_air_angles;

  // 1. Kinematics and air data.
  const math::Mat3 r_ned_from_body = dynamics::NedFromBody(x.body);
  if (wind_ned != nullptr) {
    e.velocity_air_body_mps = x.body.velocity_body_mps - BodyFromNed(r_ned_from_body, *wind_ned);
  } else {
    e.velocity_air_body_mps = x.body.velocity_body_mps;
  }
  e.air = dynamics::AirAnglesOf(e.velocity_air_body_mps);
  e.altitude_m = -x.body.position_ned_m.z();
  if (climb_m != 0.0) e.altitude_m += climb_m;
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

  // 6. Rigid body: the inertial velocity, whatever the air does.
  e.rate.body = dynamics::RigidBodyDerivative(model.mass, x.body, r_ned_from_body, e.force_body_n,
                                              e.moment_body_nm, model.gravity_mps2);
  return e;
}

}  // namespace

math::Vec3 F16AirRelativeVelocity(const dynamics::RigidBodyState& body, const math::Vec3& wind_ned) {
  return body.velocity_body_mps - BodyFromNed(dynamics::NedFromBody(body), wind_ned);
}

F16Evaluation EvaluateF16(const F16Model& model, const F16State& x, const F16Controls& u) {
  return EvaluateF16(model, F16AirframeState{x.body, x.power_percent}, PrepareF16Controls(model, u));
}

F16Evaluation EvaluateF16(const F16Model& model, const F16AirframeState& x, const F16PreparedControls& u) {
  return Evaluate(model, x, u, nullptr, 0.0);
}

F16Evaluation EvaluateF16(const F16Model& model, const F16AirframeState& x, const F16PreparedControls& u,
                          const math::Vec3& wind_ned) {
  return Evaluate(model, x, u, IsCalm(wind_ned) ? nullptr : &wind_ned, 0.0);
}

F16Evaluation EvaluateF16(const F16Model& model, const F16State& x, const F16Controls& u,
                          const environment::Environment& env) {
  return EvaluateF16(model, F16AirframeState{x.body, x.power_percent}, PrepareF16Controls(model, u),
                     env.wind_ned_mps);
}

F16Rate F16Derivative(const F16Model& model, const F16AirframeState& state,
                      const F16PreparedControls& controls, std::uint64_t& envelope_flags) {
  const F16Evaluation e = Evaluate(model, state, controls, nullptr, 0.0);
  envelope_flags |= e.envelope_flags;
  return e.rate;
}

F16Rate F16Derivative(const F16Model& model, const F16AirframeState& state,
                      const F16PreparedControls& controls, const math::Vec3& wind_ned,
                      std::uint64_t& envelope_flags) {
  const F16Evaluation e = EvaluateF16(model, state, controls, wind_ned);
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
  // One test for the common case (it runs twice per tick): a sum is finite if every term
  // is. A non-finite sum (a non-finite field, or finite ones overflowing) goes on to the
  // field-by-field test, which decides and names the field.
  const double sum = b.position_ned_m.sum() + b.velocity_body_mps.sum() + b.q_ned_from_body.coeffs().sum() +
                     b.omega_body_radps.sum() + s.power_percent;
  if (std::isfinite(sum)) return {};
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

std::expected<void, Fault> ValidateF16Environment(const environment::Environment& env) {
  if (!AllFinite(env.wind_ned_mps)) return std::unexpected(Fault{"environment.wind_ned_mps", "is not finite"});
  return {};
}

namespace {

// One step; wind_ned null in calm air.
//
// In a wind the step integrates the motion relative to the air, which a uniform wind,
// constant through the step, leaves exactly the calm-air motion (a Galilean change of
// frame): the body velocity becomes v_air = v_body - R_body_from_ned wind at the start,
// RK4 runs the calm-air stages with each stage's position moved by wind * (its time in
// the step), so the atmosphere sees the stage's altitude in the ground frame, and the
// end state gets its inertial velocity (v_air + R_body_from_ned wind, at the new
// attitude) and position (+ wind * dt) back. Every stage thus sees exactly the
// air-relative velocity v_stage - R_body_from_ned(stage) wind of the inertial velocity
// it stands for, and the stages run the calm-air arithmetic: the air-relative velocity
// costs two rotations per step, not one per stage on the stages' critical path.
// Pre: the state passed ValidateF16State. velocity_air_body: the state's air-relative
// body velocity in wind, or null to compute it here.
std::expected<void, Fault> Step(const F16Model& model, const F16Controls& controls, double dt_s,
                                const math::Vec3* wind_ned, const math::Vec3* velocity_air_body, F16State& state) {
  if (auto ok = ValidateF16Controls(model, controls); !ok) return ok;

  // Validation admits a quaternion within 1e-6 of unit length (e.g. one set from outside);
  // the stages need it unit to rounding.
  F16AirframeState start{state.body, state.power_percent};
  dynamics::NormaliseAttitude(start.body);
  const F16PreparedControls prepared = PrepareF16Controls(model, controls);
  std::uint64_t flags = 0;
  F16AirframeState end;
  if (wind_ned == nullptr) {
    end = dynamics::Rk4Step(start, dt_s, [&](const F16AirframeState& x) {
      const F16Evaluation e = Evaluate(model, x, prepared, nullptr, 0.0);
      flags |= e.envelope_flags;
      return e.rate;
    });
  } else {
    const math::Vec3& wind = *wind_ned;
    start.body.velocity_body_mps = velocity_air_body != nullptr
                                       ? *velocity_air_body
                                       : math::Vec3(start.body.velocity_body_mps -
                                                    BodyFromNed(dynamics::NedFromBody(start.body), wind));
    // Rk4Step evaluates its stages at 0, h/2, h/2 and h into the step, in that order.
    const double stage_time_s[4] = {0.0, 0.5 * dt_s, 0.5 * dt_s, dt_s};
    int stage = 0;
    end = dynamics::Rk4Step(start, dt_s, [&](const F16AirframeState& x) {
      // Only the altitude of a stage's position enters the evaluation.
      const F16Evaluation e = Evaluate(model, x, prepared, nullptr, -wind.z() * stage_time_s[stage++ & 3]);
      flags |= e.envelope_flags;
      return e.rate;
    });
    end.body.position_ned_m += dt_s * wind;
  }
  F16State next = state;
  next.body = end.body;
  next.power_percent = end.power_percent;
  dynamics::NormaliseAttitude(next.body);
  if (wind_ned != nullptr) next.body.velocity_body_mps += BodyFromNed(dynamics::NedFromBody(next.body), *wind_ned);
  next.envelope_flags = flags;
  if (auto finite = CheckFinite(next); !finite) return finite;
  state = next;
  return {};
}

}  // namespace

std::expected<void, Fault> StepF16(const F16Model& model, const F16Controls& controls, double dt_s,
                                   F16State& state) {
  // Controls first, then the state, as the faults have always been reported.
  if (auto ok = ValidateF16Controls(model, controls); !ok) return ok;
  if (auto ok = ValidateF16State(state); !ok) return ok;
  return Step(model, controls, dt_s, nullptr, nullptr, state);
}

std::expected<void, Fault> StepF16(const F16Model& model, const F16Controls& controls, double dt_s,
                                   const environment::Environment& env, F16State& state) {
  if (auto ok = ValidateF16Controls(model, controls); !ok) return ok;
  if (auto ok = ValidateF16State(state); !ok) return ok;
  if (auto ok = ValidateF16Environment(env); !ok) return ok;
  return Step(model, controls, dt_s, IsCalm(env.wind_ned_mps) ? nullptr : &env.wind_ned_mps, nullptr, state);
}

std::expected<void, Fault> detail::StepF16WithCheckedState(const F16Model& model, const F16Controls& controls,
                                                           double dt_s, const math::Vec3* wind_ned,
                                                           const math::Vec3& velocity_air_body_mps, F16State& state) {
  return Step(model, controls, dt_s, wind_ned, &velocity_air_body_mps, state);
}

}  // namespace sortie::aircraft
