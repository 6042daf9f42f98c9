#include "shared/aircraft/c172/c172_flight_control.h"

#include <algorithm>
#include <cmath>

#include "shared/aircraft/c172/c172_step.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// Below this dynamic pressure (Pa) the allocation divides by this instead: the surfaces
// then saturate cleanly rather than dividing by (nearly) zero.
constexpr double kMinDynamicPressurePa = 1.0;
// Turn coordination divides by the airspeed; below this it uses this (the C172 stalls
// near 26 m/s, so it never applies in flight).
constexpr double kCoordinationMinAirspeedMps = 20.0;
// A shortfall of the achieved moment (N m) below this is rounding, not saturation.
constexpr double kShortfallToleranceNm = 1e-6;

std::expected<void, Fault> CheckDemand(const C172Demand& d) {
  const auto check = [](std::string_view field, double value, double lo,
                        double hi) -> std::expected<void, Fault> {
    if (!std::isfinite(value)) return std::unexpected(Fault{field, "is not finite", value});
    if (value < lo || value > hi)
      return std::unexpected(Fault{field, "is outside its range", value});
    return {};
  };
  if (auto ok = check("demand.stick.roll", d.stick.roll, -1.0, 1.0); !ok) return ok;
  if (auto ok = check("demand.stick.pitch", d.stick.pitch, -1.0, 1.0); !ok) return ok;
  if (auto ok = check("demand.stick.yaw", d.stick.yaw, -1.0, 1.0); !ok) return ok;
  if (auto ok = check("demand.stick.throttle", d.stick.throttle, 0.0, 1.0); !ok) return ok;
  if (auto ok = check("demand.brake_left", d.brake_left, 0.0, 1.0); !ok) return ok;
  if (auto ok = check("demand.brake_right", d.brake_right, 0.0, 1.0); !ok) return ok;
  if (d.mode != control::ControlMode::kNormal && d.mode != control::ControlMode::kAssisted)
    return std::unexpected(
        Fault{"demand.mode", "is not a control mode", static_cast<double>(d.mode)});
  return {};
}

std::expected<double, Fault> CheckBrake(std::string_view field, double value) {
  if (!std::isfinite(value)) return std::unexpected(Fault{field, "is not finite", value});
  if (value < -control::kStickClampMargin || value > 1.0 + control::kStickClampMargin)
    return std::unexpected(Fault{field, "is outside its range", value});
  return Clamp(value, 0.0, 1.0);
}

// The surfaces the rate loop asks for and whether each had to be clamped.
struct Allocation {
  math::Vec3 surface_rad = math::Vec3::Zero();   // elevator, aileron, rudder
  math::Vec3 shortfall_nm = math::Vec3::Zero();  // required - achieved (roll, pitch, yaw)
  bool saturated[3] = {false, false, false};     // elevator, aileron, rudder
};

// Required surface moments -> surfaces, inverting the linear control terms at the
// tick's flight condition: pitch from the elevator alone (in the slipstream), roll and
// yaw from aileron and rudder together (their cross terms Cldr, Cnda), then clamped.
Allocation Allocate(const C172Model& model, const math::Vec3& need_nm, double qbar,
                    double qbar_tail) {
  const C172AeroDerivatives& d = model.data.aero;
  const double qs = std::max(qbar, kMinDynamicPressurePa) * model.wing_area_m2;
  const double qs_tail = std::max(qbar_tail, kMinDynamicPressurePa) * model.wing_area_m2;
  const double b = model.span_m, c = model.chord_m;
  // Moment per radian: elevator on pitch; aileron and rudder on roll and yaw.
  const double m_e = qs_tail * c * d.cm_elevator;
  const double l_a = qs * b * d.cl_roll_aileron, l_r = qs * b * d.cl_roll_rudder;
  const double n_a = qs * b * d.cn_aileron, n_r = qs_tail * b * d.cn_rudder;
  Allocation a;
  const double elevator = need_nm.y() / m_e;
  const double det = l_a * n_r - l_r * n_a;
  const double aileron = (need_nm.x() * n_r - l_r * need_nm.z()) / det;
  const double rudder = (l_a * need_nm.z() - n_a * need_nm.x()) / det;
  a.surface_rad = math::Vec3(Clamp(elevator, model.elevator_min_rad, model.elevator_max_rad),
                             Clamp(aileron, model.aileron_min_rad, model.aileron_max_rad),
                             Clamp(rudder, -model.rudder_max_rad, model.rudder_max_rad));
  a.saturated[0] = a.surface_rad.x() != elevator;
  a.saturated[1] = a.surface_rad.y() != aileron;
  a.saturated[2] = a.surface_rad.z() != rudder;
  const math::Vec3 achieved(l_a * a.surface_rad.y() + l_r * a.surface_rad.z(),
                            m_e * a.surface_rad.x(),
                            n_a * a.surface_rad.y() + n_r * a.surface_rad.z());
  a.shortfall_nm = need_nm - achieved;
  return a;
}

}  // namespace

control::StickShaping C172AssistedShaping() {
  control::StickShaping s;
  s.dead_zone = 0.03;
  s.expo = 0.3;
  s.max_rate_radps = math::Vec3(units::DegToRad(30.0), units::DegToRad(10.0), units::DegToRad(5.0));
  return s;
}

control::RateLoopGains C172RateLoopGains() {
  constexpr double kZeta = 0.9;
  const math::Vec3 wn(4.0, 3.0, 2.0);  // rad/s
  control::RateLoopGains g;
  g.kp_per_s = 2.0 * kZeta * wn;
  g.ki_per_s2 = wn.cwiseProduct(wn);
  g.reference_time_constant_s = math::Vec3(0.3, 0.4, 0.5);
  return g;
}

std::expected<C172Demand, Fault> C172DemandFromControls(const C172Model&,
                                                        const control::PilotControls& controls,
                                                        control::ControlMode mode) {
  const auto stick = control::ValidateStick(controls.stick);
  if (!stick) return std::unexpected(stick.error());
  const auto left = CheckBrake("controls.brake_left", controls.brake_left);
  if (!left) return std::unexpected(left.error());
  const auto right = CheckBrake("controls.brake_right", controls.brake_right);
  if (!right) return std::unexpected(right.error());
  if (mode != control::ControlMode::kNormal && mode != control::ControlMode::kAssisted)
    return std::unexpected(Fault{"mode", "is not a control mode", static_cast<double>(mode)});
  C172Demand d;
  d.stick = *stick;
  d.brake_left = *left;
  d.brake_right = *right;
  d.buttons = controls.buttons;
  d.mode = mode;
  return d;
}

C172Controls C172MechanicalControls(const C172Model& model, const C172Demand& d,
                                    double pitch_trim) {
  C172Controls u;
  u.throttle = d.stick.throttle;
  // Positive "nose up" travel moves the elevator trailing edge up (negative).
  const double pitch = Clamp(d.stick.pitch + pitch_trim, -1.0, 1.0);
  u.elevator_rad = pitch > 0.0 ? pitch * model.elevator_min_rad : -pitch * model.elevator_max_rad;
  const double roll = d.stick.roll;
  u.aileron_rad = roll > 0.0 ? roll * model.aileron_max_rad : -roll * model.aileron_min_rad;
  // Right pedal: rudder trailing edge right (negative), nose wheel turning right.
  u.rudder_rad = -d.stick.yaw * model.rudder_max_rad;
  u.nose_steer_rad = d.stick.yaw * model.nose_steer_max_rad;
  u.brake_left = d.brake_left;
  u.brake_right = d.brake_right;
  return u;
}

double C172TrimForElevator(const C172Model& model, double elevator_rad) {
  const double trim = elevator_rad < 0.0 ? elevator_rad / model.elevator_min_rad
                                         : -elevator_rad / model.elevator_max_rad;
  return Clamp(trim, -1.0, 1.0);
}

void HoldC172(const C172Model&, C172State& state) {
  state.rate_reference_radps = state.body.omega_body_radps;
  state.rate_error_integral_rad.setZero();
  state.rate_command_radps.setZero();
}

double C172AdvanceFlaps(const C172Model& model, double position, std::uint32_t detent,
                        double dt_s) {
  const double d = model.flap_detent_rad;
  const double target = static_cast<double>(detent) * d;
  double budget = dt_s;
  // At most one segment boundary is crossed per millisecond; four passes are plenty.
  for (int pass = 0; pass < 4 && budget > 0.0 && position != target; ++pass) {
    const bool up = target > position;
    int segment = up ? static_cast<int>(std::floor(position / d))
                     : static_cast<int>(std::ceil(position / d)) - 1;
    segment = std::clamp(segment, 0, 2);
    const double edge = up ? (segment + 1) * d : segment * d;
    const double stop = up ? std::min(edge, target) : std::max(edge, target);
    const double rate = model.flap_rate_radps[segment];
    const double time = std::fabs(stop - position) / rate;
    if (time <= budget) {
      position = stop;
      budget -= time;
    } else {
      position += (up ? rate : -rate) * budget;
      budget = 0.0;
    }
  }
  return position;
}

std::expected<void, Fault> TickC172(const C172Model& model, const C172Demand& demand,
                                    const environment::Environment& environment, C172State& state) {
  if (auto ok = CheckDemand(demand); !ok) return ok;
  if (auto ok = ValidateC172State(model, state); !ok) return ok;
  if (auto ok = environment::ValidateEnvironment(environment); !ok) return ok;
  constexpr double dt = dynamics::kStepSeconds;
  const C172Ground ground = SampleC172Ground(model, state.body, *environment.terrain);

  // Buttons: a flap button moves the lever one detent on its press; a held trim button
  // runs the trim (for the next tick: this tick flies the trim it starts with).
  const std::uint32_t pressed = demand.buttons & ~state.previous_buttons;
  std::uint32_t detent = state.flap_detent;
  if ((pressed & control::kButtonFlapsDown) != 0 && detent < 3) ++detent;
  if ((pressed & control::kButtonFlapsUp) != 0 && detent > 0) --detent;
  double trim_direction = 0.0;
  if ((demand.buttons & control::kButtonTrimNoseUp) != 0) trim_direction += 1.0;
  if ((demand.buttons & control::kButtonTrimNoseDown) != 0) trim_direction -= 1.0;

  // The controls stage.
  C172Controls controls = C172MechanicalControls(model, demand, state.pitch_trim);
  control::RateLoopState loop{state.rate_reference_radps, state.rate_error_integral_rad};
  math::Vec3 rate_command = math::Vec3::Zero();
  std::uint64_t flags = 0;
  // Only the assisted mode needs to know whether the wheels touch.
  bool airborne = !ground.near;
  if (!airborne && demand.mode == control::ControlMode::kAssisted) {
    const math::Mat3 r = dynamics::NedFromBody(state.body);
    airborne = true;
    for (int i = 0; i < kWheelCount; ++i) {
      const math::Vec3 at = state.body.position_ned_m + r * model.wheel_body_m[i];
      if ((at - ground.wheels[i].point_ned_m).dot(ground.wheels[i].normal_ned) < 0.0)
        airborne = false;
    }
  }
  const bool assisted = demand.mode == control::ControlMode::kAssisted && airborne;
  if (assisted) {
    flags |= kC172AssistedEngaged;
    // The moments at this condition with the surfaces neutral: what the surfaces must add to.
    C172Controls neutral = controls;
    neutral.elevator_rad = neutral.aileron_rad = neutral.rudder_rad = 0.0;
    const C172StepInputs inputs =
        PrepareC172Step(model, neutral, state, ground, environment.wind_ned_mps);
    const C172Evaluation e = EvaluateC172(
        model, C172AirframeState{state.body, state.propeller_speed_radps, state.alpha_lag_rad},
        inputs);
    rate_command = control::ShapeStick(model.assisted_shaping, demand.stick);
    // Coordinated turns: the yaw rate of a level turn at the present bank, g sin(phi) cos(theta) /
    // V.
    const math::Mat3 r = dynamics::NedFromBody(state.body);
    rate_command.z() +=
        model.gravity_mps2 * r(2, 1) / std::max(e.air.airspeed_mps, kCoordinationMinAirspeedMps);
    const control::RateLoopOutput out = control::ComputeRateLoop(
        model.rate_loop, inputs.mass, loop, state.body.omega_body_radps, rate_command);
    const Allocation a = Allocate(model, out.required_moment_nm - e.moment_body_nm,
                                  e.air_data.dynamic_pressure_pa, e.slipstream_dynamic_pressure_pa);
    controls.elevator_rad = a.surface_rad.x();
    controls.aileron_rad = a.surface_rad.y();
    controls.rudder_rad = a.surface_rad.z();
    constexpr std::uint64_t kSaturated[3] = {kC172ElevatorSaturated, kC172AileronSaturated,
                                             kC172RudderSaturated};
    for (int i = 0; i < 3; ++i)
      if (a.saturated[i]) flags |= kSaturated[i];
    // Anti-windup: hold an axis's integral while its moment falls short in the
    // direction the error pushes; integrating would only deepen the saturation.
    constexpr std::uint64_t kFrozen[3] = {kC172RollIntegratorFrozen, kC172PitchIntegratorFrozen,
                                          kC172YawIntegratorFrozen};
    bool frozen[3] = {false, false, false};
    for (int axis = 0; axis < 3; ++axis) {
      const double shortfall = a.shortfall_nm[axis];
      if (std::fabs(shortfall) > kShortfallToleranceNm && shortfall * out.error_radps[axis] > 0.0) {
        frozen[axis] = true;
        flags |= kFrozen[axis];
      }
    }
    control::AdvanceRateLoop(model.rate_loop, out, rate_command, frozen, loop);
  } else {
    // Mechanical: the loop waits, tracking the body rates with no integral, so that it
    // takes over smoothly when the wheels leave the ground.
    loop.reference_radps = state.body.omega_body_radps;
    loop.error_integral_rad.setZero();
  }

  // The airframe.
  C172State next;
  if (auto stepped =
          StepC172Into(model, controls, ground, environment.wind_ned_mps, dt, state, next);
      !stepped)
    return stepped;

  // The flap motor, the trim and the loop's memory advance to the next tick.
  next.flap_detent = detent;
  next.flap_rad = C172AdvanceFlaps(model, state.flap_rad, detent, dt);
  next.pitch_trim =
      Clamp(state.pitch_trim + trim_direction * model.trim_rate_per_s * dt, -1.0, 1.0);
  next.previous_buttons = demand.buttons;
  next.rate_reference_radps = loop.reference_radps;
  next.rate_error_integral_rad = loop.error_integral_rad;
  next.rate_command_radps = rate_command;
  next.control_flags = flags;
  if (!std::isfinite(next.rate_reference_radps.norm()) ||
      !std::isfinite(next.rate_error_integral_rad.norm()))
    return std::unexpected(Fault{"state.rate_reference_radps", "is not finite"});
  state = next;
  return {};
}

}  // namespace sortie::aircraft
