#include "shared/aircraft/c172/c172_step.h"

#include <algorithm>
#include <cmath>

#include "shared/atmosphere/us_standard_1976.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

bool AllFinite(const math::Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// A propeller faster than this is not an overspeeding engine but a numerical fault.
constexpr double kMaxPropellerSpeedFactor = 2.5;

std::expected<void, Fault> CheckFinite(const C172State& s) {
  const dynamics::RigidBodyState& b = s.body;
  if (!AllFinite(b.position_ned_m))
    return std::unexpected(Fault{"state.position_ned_m", "is not finite"});
  if (!AllFinite(b.velocity_body_mps))
    return std::unexpected(Fault{"state.velocity_body_mps", "is not finite"});
  if (!b.q_ned_from_body.coeffs().allFinite())
    return std::unexpected(Fault{"state.q_ned_from_body", "is not finite"});
  if (!AllFinite(b.omega_body_radps))
    return std::unexpected(Fault{"state.omega_body_radps", "is not finite"});
  if (!std::isfinite(s.propeller_speed_radps))
    return std::unexpected(
        Fault{"state.propeller_speed_radps", "is not finite", s.propeller_speed_radps});
  if (!std::isfinite(s.alpha_lag_rad))
    return std::unexpected(Fault{"state.alpha_lag_rad", "is not finite", s.alpha_lag_rad});
  if (!std::isfinite(s.flap_rad))
    return std::unexpected(Fault{"state.flap_rad", "is not finite", s.flap_rad});
  if (!std::isfinite(s.pitch_trim))
    return std::unexpected(Fault{"state.pitch_trim", "is not finite", s.pitch_trim});
  if (!AllFinite(s.rate_reference_radps))
    return std::unexpected(Fault{"state.rate_reference_radps", "is not finite"});
  if (!AllFinite(s.rate_error_integral_rad))
    return std::unexpected(Fault{"state.rate_error_integral_rad", "is not finite"});
  return {};
}

// The compression of each wheel at a state on the sampled ground (no forces).
math::Vec3 Compressions(const C172Model& model, const dynamics::RigidBodyState& body,
                        const math::Mat3& r, const C172Ground& ground) {
  math::Vec3 c = math::Vec3::Zero();
  if (!ground.near) return c;
  for (int i = 0; i < kWheelCount; ++i) {
    const math::Vec3 at = body.position_ned_m + r * model.wheel_body_m[i];
    c[i] = std::max(0.0, -(at - ground.wheels[i].point_ned_m).dot(ground.wheels[i].normal_ned));
  }
  return c;
}

}  // namespace

C172Rate operator+(const C172Rate& a, const C172Rate& b) {
  return {a.body + b.body, a.propeller_acceleration_radps2 + b.propeller_acceleration_radps2,
          a.alpha_lag_rate_radps + b.alpha_lag_rate_radps};
}

C172Rate operator*(double s, const C172Rate& a) {
  return {s * a.body, s * a.propeller_acceleration_radps2, s * a.alpha_lag_rate_radps};
}

C172AirframeState Advanced(const C172AirframeState& x, const C172Rate& rate, double h) {
  return {dynamics::Advanced(x.body, rate.body, h),
          x.propeller_speed_radps + h * rate.propeller_acceleration_radps2,
          x.alpha_lag_rad + h * rate.alpha_lag_rate_radps};
}

C172StepInputs PrepareC172Step(const C172Model& model, const C172Controls& u,
                               const C172State& state, const C172Ground& ground,
                               const math::Vec3& wind_ned_mps) {
  C172StepInputs in;
  in.throttle = u.throttle;
  in.surfaces =
      C172PrepareSurfaces(model, u.elevator_rad, u.aileron_rad, u.rudder_rad, state.flap_rad);
  in.wheels = MakeC172WheelControls(u.brake_left, u.brake_right, u.nose_steer_rad);
  in.stall_branch = state.stall_branch;
  in.wind_ned_mps = wind_ned_mps;
  in.atmosphere = atmosphere::UsStandard1976(-state.body.position_ned_m.z(), 0.0);
  in.ground = ground;
  in.mass = model.mass;
  in.mass.rotor_momentum_body =
      math::Vec3(model.propeller.rotating_inertia_kg_m2 * state.propeller_speed_radps, 0.0, 0.0);
  return in;
}

C172Evaluation EvaluateC172(const C172Model& model, const C172AirframeState& x,
                            const C172StepInputs& in) {
  C172Evaluation e;
  EvaluateC172Into(model, x, in, e);
  return e;
}

void EvaluateC172Into(const C172Model& model, const C172AirframeState& x, const C172StepInputs& in,
                      C172Evaluation& e) {
  const dynamics::RigidBodyState& body = x.body;

  // 1. Kinematics and air data: the aircraft flies in the air-relative velocity.
  const math::Mat3 r = dynamics::NedFromBody(body);
  e.air_velocity_body_mps = body.velocity_body_mps - r.transpose() * in.wind_ned_mps;
  e.air = dynamics::AirAnglesOf(e.air_velocity_body_mps);
  e.altitude_m = -body.position_ned_m.z();
  const double alpha_input =
      Clamp(e.air.alpha_rad, -kC172AlphaLagInputLimitRad, kC172AlphaLagInputLimitRad);
  constexpr double kPerLag = 1.0 / kC172AlphaLagTimeConstantS;
  e.alpha_dot_radps = Clamp((alpha_input - x.alpha_lag_rad) * kPerLag, -kC172AlphaDotLimitRadps,
                            kC172AlphaDotLimitRadps);
  e.rate.alpha_lag_rate_radps = e.alpha_dot_radps;
  e.envelope_flags = C172EnvelopeFlags(model, e.air.alpha_rad, e.air.beta_rad);

  // 2. Atmosphere: the step's static values with this stage's airspeed.
  const double v = e.air.airspeed_mps;
  e.air_data = in.atmosphere;
  const double rho = e.air_data.density_kg_m3;
  e.air_data.mach = v / e.air_data.speed_of_sound_mps;
  e.air_data.dynamic_pressure_pa = 0.5 * rho * v * v;

  // 3. Propulsion.
  const double u_air = e.air_velocity_body_mps.x();
  e.engine = C172Engine(model.engine, in.throttle, x.propeller_speed_radps,
                        e.air_data.static_pressure_pa, e.air_data.temperature_k);
  e.propeller =
      C172Propeller(model, x.propeller_speed_radps, u_air, rho, e.air_data.speed_of_sound_mps);
  e.rate.propeller_acceleration_radps2 = (e.engine.torque_nm - e.propeller.torque_nm) *
                                         model.propeller.inverse_rotating_inertia_per_kg_m2;
  const double slipstream = std::max(u_air + 2.0 * e.propeller.induced_velocity_mps, 0.0);
  e.slipstream_dynamic_pressure_pa = 0.5 * rho * slipstream * slipstream;
  if (x.propeller_speed_radps > model.engine.rated_speed_radps)
    e.envelope_flags |= kC172PropellerOverspeed;

  // 4. Aerodynamics, with ground effect on the wing's height above the terrain under it.
  e.height_over_span = 10.0;
  if (in.ground.near) {
    const double wing_altitude = -(body.position_ned_m.z() + r.row(2).dot(model.aero_ref_body_m));
    e.height_over_span =
        std::max(wing_altitude - in.ground.wing_terrain_height_m, 0.0) * model.inverse_span_per_m;
  }
  C172AeroInput aero;
  aero.alpha_rad = e.air.alpha_rad;
  aero.beta_rad = e.air.beta_rad;
  aero.airspeed_mps = std::max(v, kC172DampingMinAirspeedMps);
  aero.dynamic_pressure_pa = e.air_data.dynamic_pressure_pa;
  aero.slipstream_dynamic_pressure_pa = e.slipstream_dynamic_pressure_pa;
  aero.omega_body_radps = body.omega_body_radps;
  aero.alpha_dot_radps = e.alpha_dot_radps;
  aero.height_over_span = e.height_over_span;
  aero.stall_branch = in.stall_branch;
  e.aero = C172Aerodynamics(model, aero, in.surfaces);
  // Wind axes from the air-relative velocity itself (no trigonometry): x along it, z
  // normal to it in the plane of symmetry, y completing the triad.
  math::Vec3 force_aero = math::Vec3::Zero();
  if (v > dynamics::kMinimumAirspeedMps) {
    const math::Vec3 x_wind = e.air_velocity_body_mps * (1.0 / v);
    const double uw = std::sqrt(e.air_velocity_body_mps.x() * e.air_velocity_body_mps.x() +
                                e.air_velocity_body_mps.z() * e.air_velocity_body_mps.z());
    math::Vec3 z_wind(0.0, 0.0, 1.0);
    if (uw > dynamics::kMinimumAirspeedMps) {
      const double per_uw = 1.0 / uw;
      z_wind = math::Vec3(-e.air_velocity_body_mps.z() * per_uw, 0.0,
                          e.air_velocity_body_mps.x() * per_uw);
    }
    const math::Vec3 y_wind = z_wind.cross(x_wind);
    force_aero = -e.aero.drag_n * x_wind + e.aero.side_n * y_wind - e.aero.lift_n * z_wind;
  }

  // 5. Landing gear.
  C172GearInto(model, body, r, in.ground, in.wheels, e.gear);

  // 6. Forces and moments about the c.g. The engine's torque on the propeller reacts
  // on the airframe (a left-rolling moment for the clockwise propeller).
  const math::Vec3 thrust(e.propeller.thrust_n, 0.0, 0.0);
  e.force_body_n = force_aero + thrust + e.gear.force_body_n;
  e.moment_body_nm = e.aero.moment_nm + model.aero_ref_body_m.cross(force_aero) +
                     model.thrust_body_m.cross(thrust) + e.gear.moment_body_nm;
  e.moment_body_nm.x() -= e.engine.torque_nm;
  e.specific_force_body_mps2 = model.mass.inverse_mass_per_kg * e.force_body_n;
  const double per_g = 1.0 / model.gravity_mps2;
  e.load_factor_g =
      per_g * math::Vec3(e.specific_force_body_mps2.x(), e.specific_force_body_mps2.y(),
                         -e.specific_force_body_mps2.z());

  // 7. Rigid body, with the propeller's angular momentum (along +x: it turns clockwise
  // seen from the cockpit).
  e.rate.body = dynamics::RigidBodyDerivative(in.mass, body, r, e.force_body_n, e.moment_body_nm,
                                              model.gravity_mps2);
  e.angular_acceleration_radps2 = e.rate.body.omega_body_radps2;
  e.calibrated_airspeed_mps = 0.0;
}

double C172CalibratedAirspeed(const atmosphere::AirData& air, double v) {
  constexpr double kSeaLevelPressurePa = 101325.0;
  constexpr double kSeaLevelSpeedOfSoundMps = 340.294;
  const double m = v / air.speed_of_sound_mps;
  const double impact = air.static_pressure_pa * (std::pow(1.0 + 0.2 * m * m, 3.5) - 1.0);
  return kSeaLevelSpeedOfSoundMps *
         std::sqrt(5.0 * (std::pow(impact / kSeaLevelPressurePa + 1.0, 2.0 / 7.0) - 1.0));
}

C172Controls C172ControlsOf(const C172State& s) {
  return {s.throttle,   s.surface_rad.x(), s.surface_rad.y(), s.surface_rad.z(),
          s.brake_left, s.brake_right,     s.nose_steer_rad};
}

C172Evaluation EvaluateC172(const C172Model& model, const C172State& state,
                            const environment::Environment& env) {
  const C172Ground ground = SampleC172Ground(model, state.body, *env.terrain);
  const C172StepInputs in =
      PrepareC172Step(model, C172ControlsOf(state), state, ground, env.wind_ned_mps);
  C172Evaluation e = EvaluateC172(
      model, C172AirframeState{state.body, state.propeller_speed_radps, state.alpha_lag_rad}, in);
  e.calibrated_airspeed_mps = C172CalibratedAirspeed(e.air_data, e.air.airspeed_mps);
  return e;
}

std::expected<void, Fault> ValidateC172Controls(const C172Model& model, const C172Controls& u) {
  const auto check = [](std::string_view field, double value, double lo,
                        double hi) -> std::expected<void, Fault> {
    if (!std::isfinite(value)) return std::unexpected(Fault{field, "is not finite", value});
    if (value < lo || value > hi)
      return std::unexpected(Fault{field, "is outside its limits", value});
    return {};
  };
  if (auto ok = check("controls.throttle", u.throttle, 0.0, 1.0); !ok) return ok;
  if (auto ok = check("controls.elevator_rad", u.elevator_rad, model.elevator_min_rad,
                      model.elevator_max_rad);
      !ok)
    return ok;
  if (auto ok = check("controls.aileron_rad", u.aileron_rad, model.aileron_min_rad,
                      model.aileron_max_rad);
      !ok)
    return ok;
  if (auto ok =
          check("controls.rudder_rad", u.rudder_rad, -model.rudder_max_rad, model.rudder_max_rad);
      !ok)
    return ok;
  if (auto ok = check("controls.brake_left", u.brake_left, 0.0, 1.0); !ok) return ok;
  if (auto ok = check("controls.brake_right", u.brake_right, 0.0, 1.0); !ok) return ok;
  return check("controls.nose_steer_rad", u.nose_steer_rad, -model.nose_steer_max_rad,
               model.nose_steer_max_rad);
}

std::expected<void, Fault> ValidateC172State(const C172Model& model, const C172State& s) {
  if (auto finite = CheckFinite(s); !finite) return finite;
  const double norm = s.body.q_ned_from_body.norm();
  if (std::fabs(norm - 1.0) > 1e-6)
    return std::unexpected(Fault{"state.q_ned_from_body", "is not unit length", norm});
  if (s.propeller_speed_radps < 0.0 ||
      s.propeller_speed_radps > kMaxPropellerSpeedFactor * model.engine.rated_speed_radps)
    return std::unexpected(
        Fault{"state.propeller_speed_radps", "is outside its range", s.propeller_speed_radps});
  // The motor never passes its end stops; a little rounding past them is allowed.
  if (s.flap_rad < -1e-9 || s.flap_rad > 3.0 * model.flap_detent_rad + 1e-9)
    return std::unexpected(Fault{"state.flap_rad", "is outside its travel", s.flap_rad});
  if (s.pitch_trim < -1.0 || s.pitch_trim > 1.0)
    return std::unexpected(Fault{"state.pitch_trim", "is outside -1..1", s.pitch_trim});
  if (s.stall_branch != 0.0 && s.stall_branch != 1.0)
    return std::unexpected(Fault{"state.stall_branch", "is neither 0 nor 1", s.stall_branch});
  if (s.flap_detent > 3)
    return std::unexpected(
        Fault{"state.flap_detent", "is outside 0..3", static_cast<double>(s.flap_detent)});
  return {};
}

std::expected<void, Fault> StepC172(const C172Model& model, const C172Controls& controls,
                                    const environment::Environment& env, double dt_s,
                                    C172State& state) {
  if (auto ok = ValidateC172Controls(model, controls); !ok) return ok;
  if (auto ok = ValidateC172State(model, state); !ok) return ok;
  if (auto ok = environment::ValidateEnvironment(env); !ok) return ok;
  const C172Ground ground = SampleC172Ground(model, state.body, *env.terrain);
  return StepC172OnGround(model, controls, ground, env.wind_ned_mps, dt_s, state);
}

std::expected<void, Fault> StepC172OnGround(const C172Model& model, const C172Controls& controls,
                                            const C172Ground& ground, const math::Vec3& wind,
                                            double dt_s, C172State& state) {
  C172State next;
  if (auto stepped = StepC172Into(model, controls, ground, wind, dt_s, state, next); !stepped)
    return stepped;
  state = next;
  return {};
}

std::expected<void, Fault> StepC172Into(const C172Model& model, const C172Controls& controls,
                                        const C172Ground& ground, const math::Vec3& wind,
                                        double dt_s, const C172State& state, C172State& next) {
  if (ground.near && -state.body.position_ned_m.z() < ground.cg_terrain_height_m)
    return std::unexpected(Fault{"state.position_ned_m", "is under the terrain",
                                 -state.body.position_ned_m.z() - ground.cg_terrain_height_m});
  // Validation admits a quaternion within 1e-6 of unit length; the stages need it unit
  // to rounding.
  C172AirframeState start{state.body, state.propeller_speed_radps, state.alpha_lag_rad};
  dynamics::NormaliseAttitude(start.body);
  const C172StepInputs inputs = PrepareC172Step(model, controls, state, ground, wind);
  std::uint64_t flags = 0;
  // One evaluation record for the four stages: each overwrites every field.
  C172Evaluation e;
  const C172AirframeState end = dynamics::Rk4Step(start, dt_s, [&](const C172AirframeState& x) {
    EvaluateC172Into(model, x, inputs, e);
    flags |= e.envelope_flags;
    return e.rate;
  });

  next = state;
  next.body = end.body;
  dynamics::NormaliseAttitude(next.body);
  next.propeller_speed_radps = end.propeller_speed_radps;
  next.alpha_lag_rad = end.alpha_lag_rad;
  const math::Mat3 r = dynamics::NedFromBody(next.body);
  const math::Vec3 air = next.body.velocity_body_mps - r.transpose() * wind;
  const double alpha =
      air.norm() < dynamics::kMinimumAirspeedMps ? 0.0 : std::atan2(air.z(), air.x());
  next.stall_branch = C172NextStallBranch(model, state.stall_branch, alpha);
  next.gear_compression_m = Compressions(model, next.body, r, ground);
  next.surface_rad = math::Vec3(controls.elevator_rad, controls.aileron_rad, controls.rudder_rad);
  next.nose_steer_rad = controls.nose_steer_rad;
  next.throttle = controls.throttle;
  next.brake_left = controls.brake_left;
  next.brake_right = controls.brake_right;
  next.envelope_flags = flags;
  if (auto finite = CheckFinite(next); !finite) return finite;
  if (next.propeller_speed_radps < 0.0 ||
      next.propeller_speed_radps > kMaxPropellerSpeedFactor * model.engine.rated_speed_radps)
    return std::unexpected(
        Fault{"state.propeller_speed_radps", "ran away", next.propeller_speed_radps});
  return {};
}

int WriteC172Effectors(const C172State& s, std::span<double, kC172EffectorCount> out) {
  out[kC172EffectorElevator] = s.surface_rad.x();
  out[kC172EffectorAileron] = s.surface_rad.y();
  out[kC172EffectorRudder] = s.surface_rad.z();
  out[kC172EffectorFlaps] = s.flap_rad;
  out[kC172EffectorPropeller] = s.propeller_speed_radps;
  out[kC172EffectorNoseGear] = s.gear_compression_m[kNoseWheel];
  out[kC172EffectorLeftGear] = s.gear_compression_m[kLeftMainWheel];
  out[kC172EffectorRightGear] = s.gear_compression_m[kRightMainWheel];
  return kC172EffectorCount;
}

}  // namespace sortie::aircraft
