#include "shared/aircraft/f16/f16_flight_control.h"

#include <algorithm>
#include <cmath>

#include "shared/aircraft/f16/detail/f16_step_internal.h"
#include "shared/aircraft/f16/f16_allocation.h"
#include "shared/aircraft/f16/f16_step.h"
#include "shared/atmosphere/tp1538.h"
#include "shared/dynamics/flight_path.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

// A rate command beyond this is not a pilot's or a script's but a fault (about 570 deg/s).
constexpr double kMaxRateCommandRadps = 10.0;
// Below this dynamic pressure (Pa) the required coefficients are computed as if it were
// this: they are then far beyond what the surfaces give, which saturates cleanly instead
// of dividing by (nearly) zero.
constexpr double kMinDynamicPressurePa = 1.0;
// A coefficient shortfall above this means the axis's equation was not met.
constexpr double kShortfallTolerance = 1e-9;
// Turn coordination divides by the airspeed; below this it uses this (a fighter below
// 50 m/s is not flying a coordinated turn).
constexpr double kCoordinationMinAirspeedMps = 50.0;

// The body yaw rate of a coordinated turn at the present attitude (r = R_ned_from_body):
// the heading rate g tan(phi) / V of a level turn, projected on the body z axis
// (cos(phi) cos(theta)).
double CoordinatedYawRate(const F16Model& model, const math::Mat3& r, double airspeed_mps) {
  // r(2,1) = sin(phi) cos(theta): the body y axis' downward component.
  return model.gravity_mps2 * r(2, 1) / std::max(airspeed_mps, kCoordinationMinAirspeedMps);
}

}  // namespace

control::StickShaping F16StickShaping() {
  control::StickShaping s;
  s.dead_zone = 0.03;
  s.expo = 0.3;
  s.max_rate_radps = math::Vec3(units::DegToRad(180.0), units::DegToRad(30.0), units::DegToRad(3.0));
  return s;
}

control::RateLoopGains F16RateLoopGains() {
  constexpr double kZeta = 0.9;
  const math::Vec3 wn(8.0, 5.0, 3.0);  // rad/s
  control::RateLoopGains g;
  g.kp_per_s = 2.0 * kZeta * wn;
  g.ki_per_s2 = wn.cwiseProduct(wn);
  g.reference_time_constant_s = math::Vec3(0.15, 0.12, 0.3);
  return g;
}

std::expected<F16Demand, Fault> F16DemandFromStick(const F16Model& model, const control::StickInput& stick) {
  const auto valid = control::ValidateStick(stick);
  if (!valid) return std::unexpected(valid.error());
  F16Demand demand;
  demand.rate_command_radps = control::ShapeStick(model.stick_shaping, *valid);
  demand.throttle = valid->throttle;
  demand.coordinate_turns = true;
  return demand;
}

std::uint64_t StepF16Actuators(const F16Model& model, const math::Vec3& command, F16State& state) {
  std::uint64_t flags = 0;
  constexpr std::uint64_t kRateFlags[3] = {kElevatorRateLimited, kAileronRateLimited, kRudderRateLimited};
  for (int i = 0; i < 3; ++i) {
    const control::ActuatorUpdate u = control::StepActuator(model.actuators[i], state.surface_rad[i], command[i]);
    state.surface_rad[i] = u.position_rad;
    if (u.rate_limited) flags |= kRateFlags[i];
  }
  return flags;
}

void InitialiseF16FlightControl(const F16Model&, const F16Controls& trim, F16State& state) {
  state.surface_rad = math::Vec3(trim.elevator_rad, trim.aileron_rad, trim.rudder_rad);
  state.surface_command_rad = state.surface_rad;
  state.rate_reference_radps = state.body.omega_body_radps;
  state.rate_command_radps = state.body.omega_body_radps;
  state.rate_error_integral_rad.setZero();
  state.control_flags = 0;
}

namespace {

std::expected<void, Fault> ValidateDemand(const F16Demand& demand) {
  for (int i = 0; i < 3; ++i) {
    const double c = demand.rate_command_radps[i];
    if (!std::isfinite(c)) return std::unexpected(Fault{"demand.rate_command_radps", "is not finite", c});
    if (std::fabs(c) > kMaxRateCommandRadps)
      return std::unexpected(Fault{"demand.rate_command_radps", "is outside its range", c});
  }
  return {};
}

// The tick after validation; `env` null in calm air. There the arithmetic is the calm
// model's, so calm-air ticks stay bit-identical. One function for both (see f16_step.cc).
std::expected<void, Fault> Tick(const F16Model& model, const F16Demand& demand, const environment::Environment* env,
                                F16State& state) {
  // Flight condition at the start of the tick, relative to the air.
  const math::Vec3& omega = state.body.omega_body_radps;
  // The attitude matrix, where the wind or turn coordination needs it (once for both).
  const math::Mat3 r_ned_from_body = env != nullptr || demand.coordinate_turns ? dynamics::NedFromBody(state.body)
                                                                               : math::Mat3(math::Mat3::Identity());
  const math::Vec3 velocity_air_body =
      env != nullptr ? math::Vec3(state.body.velocity_body_mps - detail::BodyFromNed(r_ned_from_body, env->wind_ned_mps))
                     : state.body.velocity_body_mps;
  const dynamics::AirAngles air = dynamics::AirAnglesOf(velocity_air_body);
  const atmosphere::AirData air_data =
      atmosphere::Tp1538AirData(model.data.atmosphere, air.airspeed_mps, -state.body.position_ned_m.z());

  // The rate command, with turn coordination if asked for: the roll command is then
  // about the velocity vector (body p cos(alpha), r p sin(alpha)), so rolling does not
  // trade angle of attack for sideslip, and the turn's yaw rate is added.
  math::Vec3 rate_command = demand.rate_command_radps;
  if (demand.coordinate_turns) {
    const double roll = rate_command.x();
    rate_command.x() = roll * std::cos(air.alpha_rad);
    rate_command.z() += roll * std::sin(air.alpha_rad) + CoordinatedYawRate(model, r_ned_from_body, air.airspeed_mps);
  }

  // Rate loop: the moment that gives the desired angular acceleration.
  const control::RateLoopState loop{state.rate_reference_radps, state.rate_error_integral_rad};
  const control::RateLoopOutput out = control::ComputeRateLoop(model.rate_loop, model.mass, loop, omega, rate_command);
  const double qs = std::max(air_data.dynamic_pressure_pa, kMinDynamicPressurePa) * model.wing_area_m2;
  const math::Vec3 required(out.required_moment_nm.x() / (qs * model.span_m),
                            out.required_moment_nm.y() / (qs * model.chord_m),
                            out.required_moment_nm.z() / (qs * model.span_m));

  // Allocation at the same condition.
  F16AllocationInput in;
  in.alpha_deg = air.alpha_rad * model.deg_per_rad_air_angles;
  in.beta_deg = air.beta_rad * model.deg_per_rad_air_angles;
  in.omega_body_radps = omega;
  in.airspeed_mps = std::max(air.airspeed_mps, kF16DampingMinAirspeedMps);
  in.required_coefficients = required;
  in.present_elevator_deg = units::RadToDeg(state.surface_rad.x());
  const F16Allocation a = AllocateF16(model, in);
  const math::Vec3 command(units::DegToRad(a.elevator_deg), units::DegToRad(a.aileron_deg),
                           units::DegToRad(a.rudder_deg));

  // Airframe: the surfaces where the actuators have them now drive this step.
  F16State next = state;
  const F16Controls controls{demand.throttle, state.surface_rad.x(), state.surface_rad.y(), state.surface_rad.z()};
  // The state (and the wind) were validated above.
  if (auto stepped = detail::StepF16WithCheckedState(model, controls, dynamics::kStepSeconds,
                                                     env != nullptr ? &env->wind_ned_mps : nullptr, velocity_air_body,
                                                     next);
      !stepped)
    return stepped;

  // The actuators move towards the new command for the next tick.
  std::uint64_t flags = StepF16Actuators(model, command, next);
  if (a.elevator_saturated) flags |= kElevatorSaturated;
  if (a.aileron_saturated) flags |= kAileronSaturated;
  if (a.rudder_saturated) flags |= kRudderSaturated;

  // Anti-windup: hold an axis's integral while its moment falls short in the direction
  // the error pushes (integrating would only deepen the saturation), and while its
  // actuator travels at its rate limit (the surface cannot yet give what is asked, and
  // integrating the error meanwhile would overshoot once it arrives). Coefficient i
  // (Cl, Cm, Cn) serves axis i (roll, pitch, yaw); roll <- aileron, pitch <- elevator,
  // yaw <- rudder.
  constexpr std::uint64_t kFrozenFlags[3] = {kRollIntegratorFrozen, kPitchIntegratorFrozen, kYawIntegratorFrozen};
  constexpr std::uint64_t kAxisRateLimited[3] = {kAileronRateLimited, kElevatorRateLimited, kRudderRateLimited};
  bool frozen[3] = {false, false, false};
  for (int axis = 0; axis < 3; ++axis) {
    const double shortfall = a.coefficient_shortfall[axis];
    const bool short_of_demand = std::fabs(shortfall) > kShortfallTolerance && shortfall * out.error_radps[axis] < 0.0;
    if (short_of_demand || (flags & kAxisRateLimited[axis]) != 0) {
      frozen[axis] = true;
      flags |= kFrozenFlags[axis];
    }
  }

  // The loop's memory advances to the next tick.
  control::RateLoopState advanced = loop;
  control::AdvanceRateLoop(model.rate_loop, out, rate_command, frozen, advanced);
  next.rate_reference_radps = advanced.reference_radps;
  next.rate_error_integral_rad = advanced.error_integral_rad;
  next.rate_command_radps = rate_command;
  next.surface_command_rad = command;
  next.control_flags = flags;
  state = next;
  return {};
}

}  // namespace

std::expected<void, Fault> TickF16(const F16Model& model, const F16Demand& demand, F16State& state) {
  if (auto ok = ValidateDemand(demand); !ok) return ok;
  if (auto ok = ValidateF16State(state); !ok) return ok;
  return Tick(model, demand, nullptr, state);
}

std::expected<void, Fault> TickF16(const F16Model& model, const F16Demand& demand, const environment::Environment& env,
                                   F16State& state) {
  if (auto ok = ValidateDemand(demand); !ok) return ok;
  if (auto ok = ValidateF16State(state); !ok) return ok;
  if (auto ok = ValidateF16Environment(env); !ok) return ok;
  const math::Vec3& w = env.wind_ned_mps;
  const bool calm = w.x() == 0.0 && w.y() == 0.0 && w.z() == 0.0;
  return Tick(model, demand, calm ? nullptr : &env, state);
}

}  // namespace sortie::aircraft
