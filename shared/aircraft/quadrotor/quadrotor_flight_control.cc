#include "shared/aircraft/quadrotor/quadrotor_flight_control.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "shared/aircraft/quadrotor/quadrotor_step.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::aircraft {
namespace {

double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

// A shortfall of the achieved moment (N m) or thrust (N) below this is rounding, not
// saturation.
constexpr double kShortfallTolerance = 1e-9;
// Angle mode divides the collective by the thrust axis's vertical component; beyond
// 60 deg of tilt it divides by this instead (an upset, not a manoeuvre).
constexpr double kMinTiltCosine = 0.5;

std::expected<void, Fault> CheckDemand(const QuadrotorDemand& d) {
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
  if (d.mode != control::ControlMode::kNormal && d.mode != control::ControlMode::kAssisted)
    return std::unexpected(
        Fault{"demand.mode", "is not a control mode", static_cast<double>(d.mode)});
  return {};
}

// Angle mode's climb-rate command (m/s, up) from the throttle: zero within the dead band
// about the hover throttle, linear to the limits at the ends.
double ClimbCommand(const QuadrotorModel& model, double throttle) {
  const double t = throttle - model.hover_throttle;
  const double band = model.climb_throttle_dead_band;
  if (t > band) return (t - band) / (1.0 - model.hover_throttle - band) * model.max_climb_rate_mps;
  if (t < -band) return (t + band) / (model.hover_throttle - band) * model.max_descent_rate_mps;
  return 0.0;
}

}  // namespace

control::StickShaping QuadrotorAcroShaping() {
  control::StickShaping s;
  s.dead_zone = 0.03;
  s.expo = 0.3;
  s.max_rate_radps =
      math::Vec3(units::DegToRad(220.0), units::DegToRad(220.0), units::DegToRad(120.0));
  return s;
}

control::StickShaping QuadrotorAngleShaping() {
  control::StickShaping s;
  s.dead_zone = 0.03;
  s.expo = 0.3;
  s.max_rate_radps =
      math::Vec3(units::DegToRad(35.0), units::DegToRad(35.0), units::DegToRad(90.0));
  return s;
}

control::RateLoopGains QuadrotorRateLoopGains() {
  constexpr double kZeta = 0.9;
  const math::Vec3 wn(12.0, 12.0, 6.0);  // rad/s
  control::RateLoopGains g;
  g.kp_per_s = 2.0 * kZeta * wn;
  g.ki_per_s2 = wn.cwiseProduct(wn);
  g.reference_time_constant_s = math::Vec3(0.05, 0.05, 0.1);
  return g;
}

std::expected<QuadrotorDemand, Fault> QuadrotorDemandFromControls(
    const QuadrotorModel&, const control::PilotControls& controls, control::ControlMode mode) {
  const auto stick = control::ValidateStick(controls.stick);
  if (!stick) return std::unexpected(stick.error());
  if (mode != control::ControlMode::kNormal && mode != control::ControlMode::kAssisted)
    return std::unexpected(Fault{"mode", "is not a control mode", static_cast<double>(mode)});
  return QuadrotorDemand{*stick, mode};
}

QuadrotorAllocation AllocateQuadrotor(const QuadrotorModel& model, const math::Vec4& wanted,
                                      bool collective_may_rise) {
  QuadrotorAllocation a;
  const Eigen::Matrix4d& mix = model.thrust_from_wrench;
  const double f_max = model.max_rotor_thrust_n;
  const math::Vec4 collective = mix.col(0);  // thrust per rotor per newton of T (uniform, 1/4)
  math::Vec4 d_rp = mix.col(1) * wanted[1] + mix.col(2) * wanted[2];
  const math::Vec4 d_yaw = mix.col(3) * wanted[3];

  // Roll and pitch first: scaled together only if they alone need more than the range.
  const double spread_rp = d_rp.maxCoeff() - d_rp.minCoeff();
  double yaw_share = 1.0;
  if (spread_rp > f_max) {
    d_rp *= f_max / spread_rp;
    a.flags |= kQuadrotorRollPitchSaturated;
    yaw_share = 0.0;
  } else {
    // Then yaw: the largest share of it whose spread still fits, pair by pair.
    for (int i = 0; i < kRotorCount; ++i)
      for (int j = 0; j < kRotorCount; ++j) {
        const double b = d_yaw[i] - d_yaw[j];
        if (b <= 0.0) continue;
        yaw_share = std::min(yaw_share, (f_max - (d_rp[i] - d_rp[j])) / b);
      }
    yaw_share = std::max(yaw_share, 0.0);
  }
  if (yaw_share < 1.0 && wanted[3] != 0.0) a.flags |= kQuadrotorYawSaturated;
  math::Vec4 d = d_rp + yaw_share * d_yaw;

  // Last the collective: shifted so that every rotor is within its range.
  double lo = -1e300, hi = 1e300;
  for (int i = 0; i < kRotorCount; ++i) {
    lo = std::max(lo, -d[i] / collective[i]);
    hi = std::min(hi, (f_max - d[i]) / collective[i]);
  }
  double thrust = wanted[0];
  if (!collective_may_rise && thrust < lo) {
    // On the ground: the moments give way instead, to what the collective allows.
    double scale = 1.0;
    for (int i = 0; i < kRotorCount; ++i)
      if (d[i] < 0.0) scale = std::min(scale, std::max(thrust, 0.0) * collective[i] / -d[i]);
    d *= scale;
    a.flags |= kQuadrotorRollPitchSaturated;
    thrust = std::max(thrust, 0.0);
  } else {
    const double shifted = Clamp(thrust, lo, hi);
    if (std::fabs(shifted - thrust) > kShortfallTolerance) a.flags |= kQuadrotorCollectiveShifted;
    thrust = shifted;
  }
  for (int i = 0; i < kRotorCount; ++i)
    a.thrust_n[i] = Clamp(collective[i] * thrust + d[i], 0.0, f_max);
  a.achieved = model.wrench_from_thrust *
               math::Vec4(a.thrust_n[0], a.thrust_n[1], a.thrust_n[2], a.thrust_n[3]);
  return a;
}

void HoldQuadrotor(const QuadrotorModel&, QuadrotorState& state) {
  state.rate_reference_radps = state.body.omega_body_radps;
  state.rate_error_integral_rad.setZero();
  state.climb_error_integral_m = 0.0;
  state.rate_command_radps.setZero();
}

std::expected<void, Fault> TickQuadrotor(const QuadrotorModel& model, const QuadrotorDemand& demand,
                                         const environment::Environment& environment,
                                         QuadrotorState& state) {
  if (auto ok = CheckDemand(demand); !ok) return ok;
  if (auto ok = ValidateQuadrotorState(model, state); !ok) return ok;
  if (auto ok = environment::ValidateEnvironment(environment); !ok) return ok;
  constexpr double dt = dynamics::kStepSeconds;
  const QuadrotorGround ground = SampleQuadrotorGround(model, state.body, *environment.terrain);
  const bool on_ground = QuadrotorOnGround(model, state.body, ground);
  const math::Mat3 r = dynamics::NedFromBody(state.body);
  const math::Vec3& omega = state.body.omega_body_radps;
  std::uint64_t flags = on_ground ? std::uint64_t{kQuadrotorOnGround} : 0;

  // The stick to a body-rate demand and a collective.
  math::Vec3 rate_command = math::Vec3::Zero();
  double collective = 0.0;
  const bool angle_mode = demand.mode == control::ControlMode::kAssisted;
  double climb_error = 0.0;
  bool climb_frozen = true;
  if (angle_mode) {
    flags |= kQuadrotorAngleMode;
    // Attitude: Euler-angle rates towards the stick's angles (the yaw rate as the stick
    // says), turned into body rates by the exact kinematics.
    const math::Vec3 shaped = control::ShapeStick(model.angle_shaping, demand.stick);
    const math::EulerZyx e = math::EulerFromRotation(r);
    const double k = model.attitude_gain_per_s, limit = model.max_tilt_rate_radps;
    const double roll_rate = Clamp(k * (shaped.x() - e.roll_rad), -limit, limit);
    const double pitch_rate = Clamp(k * (shaped.y() - e.pitch_rad), -limit, limit);
    const double yaw_rate = shaped.z();
    const double sp = std::sin(e.roll_rad), cp = std::cos(e.roll_rad);
    const double st = std::sin(e.pitch_rad), ct = std::cos(e.pitch_rad);
    rate_command = math::Vec3(roll_rate - yaw_rate * st, pitch_rate * cp + yaw_rate * sp * ct,
                              -pitch_rate * sp + yaw_rate * cp * ct);
    // Height: the throttle's climb rate through a PI on the vertical acceleration, the
    // collective divided by the thrust axis's vertical component.
    const double climb_command = ClimbCommand(model, demand.stick.throttle);
    const double climb = -(r.row(2).dot(state.body.velocity_body_mps));
    climb_error = climb_command - climb;
    if (on_ground && climb_command <= 0.0) {
      collective = 0.0;  // landed, or staying down: motors stopped
    } else {
      const double accel =
          model.climb_kp_per_s * climb_error + model.climb_ki_per_s2 * state.climb_error_integral_m;
      const double wanted =
          model.mass.mass_kg * (model.gravity_mps2 + accel) / std::max(r(2, 2), kMinTiltCosine);
      collective = Clamp(wanted, 0.0, model.max_thrust_n);
      climb_frozen =
          (collective != wanted && (wanted - collective) * climb_error > 0.0) || on_ground;
    }
  } else {
    rate_command = control::ShapeStick(model.acro_shaping, demand.stick);
    collective = demand.stick.throttle * model.max_thrust_n;
  }

  // The rate loop, less the moment the rotors' drag already makes, then the allocation.
  control::RateLoopState loop{state.rate_reference_radps, state.rate_error_integral_rad};
  const control::RateLoopOutput out =
      control::ComputeRateLoop(model.rate_loop, model.mass, loop, omega, rate_command);
  math::Vec3 drag_force, drag_moment;
  QuadrotorRotorDrag(model, state.body, r, state.rotor_speed_radps, environment.wind_ned_mps,
                     drag_force, drag_moment);
  const math::Vec3 need = out.required_moment_nm - drag_moment;
  const QuadrotorAllocation a =
      AllocateQuadrotor(model, math::Vec4(collective, need.x(), need.y(), need.z()), !on_ground);
  flags |= a.flags;

  // Anti-windup: hold an axis's integral while its moment falls short in the direction
  // the error pushes; on the ground hold them all at zero (the skids, not the loop,
  // hold the attitude there).
  bool frozen[3] = {on_ground, on_ground, on_ground};
  constexpr std::uint64_t kFrozen[3] = {kQuadrotorRollIntegratorFrozen,
                                        kQuadrotorPitchIntegratorFrozen,
                                        kQuadrotorYawIntegratorFrozen};
  for (int axis = 0; axis < 3; ++axis) {
    const double shortfall = need[axis] - a.achieved[axis + 1];
    if (std::fabs(shortfall) > kShortfallTolerance && shortfall * out.error_radps[axis] > 0.0)
      frozen[axis] = true;
    if (frozen[axis]) flags |= kFrozen[axis];
  }
  if (angle_mode && !climb_frozen) {
    const double shortfall = collective - a.achieved[0];
    climb_frozen = std::fabs(shortfall) > kShortfallTolerance && shortfall * climb_error > 0.0;
  }
  if (angle_mode && climb_frozen) flags |= kQuadrotorClimbIntegratorFrozen;

  std::array<double, kRotorCount> command{};
  const double per_kf = 1.0 / model.thrust_coefficient;
  for (int i = 0; i < kRotorCount; ++i) command[i] = std::sqrt(a.thrust_n[i] * per_kf);

  // The airframe.
  QuadrotorState next;
  if (auto stepped =
          StepQuadrotorInto(model, command, ground, environment.wind_ned_mps, dt, state, next);
      !stepped)
    return stepped;

  // The loops' memory advances to the next tick.
  control::AdvanceRateLoop(model.rate_loop, out, rate_command, frozen, loop);
  if (on_ground) loop.error_integral_rad.setZero();
  next.rate_reference_radps = loop.reference_radps;
  next.rate_error_integral_rad = loop.error_integral_rad;
  next.climb_error_integral_m =
      !angle_mode || on_ground
          ? 0.0
          : state.climb_error_integral_m + (climb_frozen ? 0.0 : climb_error * dt);
  next.rate_command_radps = rate_command;
  next.collective_thrust_n = a.achieved[0];
  next.control_flags = flags;
  if (!std::isfinite(next.rate_reference_radps.norm()) ||
      !std::isfinite(next.rate_error_integral_rad.norm()) ||
      !std::isfinite(next.climb_error_integral_m))
    return std::unexpected(Fault{"state.rate_reference_radps", "is not finite"});
  state = next;
  return {};
}

std::expected<QuadrotorTrim, Error> TrimQuadrotor(const QuadrotorModel& model,
                                                  const QuadrotorTrimRequest& request,
                                                  const environment::Terrain& terrain) {
  const auto text = [](const char* format, double a, double b = 0.0) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, format, a, b);
    return Error{buffer};
  };
  if (!std::isfinite(request.north_m) || !std::isfinite(request.east_m) ||
      !std::isfinite(request.heading_rad) || !std::isfinite(request.altitude_m) ||
      !std::isfinite(request.airspeed_mps) || !std::isfinite(request.flight_path_angle_rad) ||
      !request.wind_ned_mps.allFinite())
    return std::unexpected(Error{"quadrotor trim: a requested value is not finite"});
  const double ground_m = terrain.HeightAt(request.north_m, request.east_m);
  const double skid_depth_m = model.skid_body_m[0].z();
  QuadrotorTrim trim;
  QuadrotorState& s = trim.state;

  if (request.on_ground) {
    // At rest on the skids: each carries a quarter of the weight.
    const double deflection = model.weight_n / (kSkidCount * model.skid_spring_n_per_m);
    s.body.position_ned_m =
        math::Vec3(request.north_m, request.east_m, -(ground_m + skid_depth_m - deflection));
    s.body.q_ned_from_body = math::QuatFromEuler({0.0, 0.0, request.heading_rad});
    for (int i = 0; i < kSkidCount; ++i) s.skid_compression_m[i] = deflection;
    trim.throttle = 0.0;
    return trim;
  }

  if (request.airspeed_mps < 0.0 || request.airspeed_mps > kQuadrotorMaxTrimAirspeedMps)
    return std::unexpected(text("quadrotor trim: airspeed %.1f m/s is outside 0..%.0f m/s",
                                request.airspeed_mps, kQuadrotorMaxTrimAirspeedMps));
  if (std::fabs(request.flight_path_angle_rad) > units::DegToRad(30.0))
    return std::unexpected(text("quadrotor trim: flight path angle %.1f deg is beyond +-30 deg",
                                units::RadToDeg(request.flight_path_angle_rad)));
  if (request.altitude_m - skid_depth_m <= ground_m)
    return std::unexpected(
        text("quadrotor trim: altitude %.1f m puts the skids under the terrain (%.1f m there)",
             request.altitude_m, ground_m));

  // Wings level at the pitch where the thrust's tilt balances the rotors' drag:
  // x: -k_rd W V cos(theta - gamma) - m g sin(theta) = 0, z: T = m g cos(theta), with W
  // the sum of the rotor speeds, which the thrust sets; a fixed point converges in a
  // few passes (W changes by cos(theta)^(1/2)). The rotors' drag moment (they sit above
  // the c.g.) is trimmed by the mixer.
  const double v = request.airspeed_mps, gamma = request.flight_path_angle_rad;
  const double mg = model.weight_n;
  std::array<double, kRotorCount> w;
  w.fill(model.hover_rotor_speed_radps);
  double theta = 0.0, thrust = mg;
  for (int pass = 0; pass < 40; ++pass) {
    double sum_w = 0.0;
    for (double wi : w) sum_w += wi;
    const double drag = model.rotor_drag_coefficient * sum_w * v;
    theta = std::atan(-drag * std::cos(gamma) / (mg + drag * std::sin(gamma)));
    thrust = mg * std::cos(theta);
    s.body.q_ned_from_body = math::QuatFromEuler({0.0, theta, request.heading_rad});
    s.body.velocity_body_mps =
        math::Vec3(v * std::cos(theta - gamma), 0.0, v * std::sin(theta - gamma));
    math::Vec3 drag_force, drag_moment;
    QuadrotorRotorDrag(model, s.body, dynamics::NedFromBody(s.body), w, math::Vec3::Zero(),
                       drag_force, drag_moment);
    const math::Vec4 f = model.thrust_from_wrench *
                         math::Vec4(thrust, -drag_moment.x(), -drag_moment.y(), -drag_moment.z());
    for (int i = 0; i < kRotorCount; ++i) {
      if (f[i] < 0.0 || f[i] > model.max_rotor_thrust_n)
        return std::unexpected(
            text("quadrotor trim: no trim at %.1f m/s within the rotors' range", v));
      w[i] = std::sqrt(f[i] / model.thrust_coefficient);
    }
  }
  s.body.position_ned_m = math::Vec3(request.north_m, request.east_m, -request.altitude_m);
  // Relative to the air: in a wind the vehicle moves with it.
  s.body.velocity_body_mps += s.body.q_ned_from_body.conjugate() * request.wind_ned_mps;
  s.rotor_speed_radps = w;
  s.rotor_command_radps = w;
  s.collective_thrust_n = thrust;
  trim.throttle = thrust / model.max_thrust_n;
  return trim;
}

}  // namespace sortie::aircraft
