#include "client/bot/circuit.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::bot {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGravityMps2 = units::kStandardGravityMps2;

// Ground handling: the heading steered toward the centreline from this far ahead, and
// the heading error to yaw rate (1/s), capped at a taxiing turn's rate.
constexpr double kCentrelineLookaheadM = 40.0;
constexpr double kGroundHeadingGain = 0.8;
constexpr double kMaxGroundYawRateRadps = 0.15;
// In the air: a track line is intercepted from this far ahead (a 45 deg intercept at
// this distance off it); track error to bank; bank error to roll rate (1/s).
constexpr double kTrackLookaheadM = 400.0;
constexpr double kMaxInterceptRad = kPi / 3.0;
constexpr double kTrackToBankGain = 2.0;
constexpr double kBankGain = 1.5;
constexpr double kMaxRollRateRadps = 0.35;   // 20 deg/s
constexpr double kMaxPitchRateRadps = 0.14;  // 8 deg/s
// Speed on pitch in the climb: the attitude moves 0.6 deg/s per m/s of excess speed.
constexpr double kSpeedToPitchGain = 0.01;
constexpr double kMaxClimbPitchRad = 0.26;  // 15 deg
constexpr double kRotationPitchRad = 0.14;  // 8 deg: lift-off attitude
constexpr double kPitchGain = 1.0;          // attitude error to pitch rate (1/s)
// Height on the flight path (rad per m, capped), flight-path error to pitch rate.
constexpr double kHeightGain = 0.004;
constexpr double kFlightPathGain = 1.0;
constexpr double kMaxClimbPathRad = 0.06;
constexpr double kMaxDescentPathRad = 0.10;
// Speed on throttle (per m/s, and per m of integrated error), around a mid setting.
constexpr double kThrottleBase = 0.5;
constexpr double kThrottleGain = 0.1;
constexpr double kThrottleIntegralGain = 0.03;
constexpr double kThrottleIntegralLimit = 0.5;
// The flare: the sink rate is brought down with height, to this at touchdown.
constexpr double kTouchdownSinkMps = 0.3;
constexpr double kFlareSinkPerHeight = 0.25;  // 1/s
constexpr double kMaxFlarePitchRad = 0.2;     // 11 deg, clear of a tail strike
constexpr double kFlareSinkGain = 0.08;       // sink-rate error to pitch rate (rad/s per m/s)
// After touchdown: the brakes come on once the nose wheel is down, at this much.
constexpr double kLandingBrakeDelayS = 2.0;
constexpr double kLandingBrake = 0.6;
constexpr double kStoppedSpeedMps = 0.5;
// A flap press: the button held, then released, for this long each.
constexpr double kButtonPhaseS = 0.3;
// The climb-out ends this far below circuit height and the level-off starts.
constexpr double kLevelOffBandM = 15.0;
// Legs end this far before their line's turn point (about the turn's radius at the
// approach speed and the circuit's bank).
constexpr double kTurnLeadM = 300.0;
// The least time on the downwind leg before it may end (so a short circuit flies one).
constexpr double kMinDownwindS = 10.0;

double Wrap(double angle_rad) { return std::remainder(angle_rad, 2.0 * kPi); }

}  // namespace

const char* ToString(CircuitLeg leg) {
  switch (leg) {
    case CircuitLeg::kTakeoffRoll:
      return "take-off roll";
    case CircuitLeg::kClimbOut:
      return "climb-out";
    case CircuitLeg::kCrosswind:
      return "crosswind";
    case CircuitLeg::kDownwind:
      return "downwind";
    case CircuitLeg::kBase:
      return "base";
    case CircuitLeg::kFinal:
      return "final";
    case CircuitLeg::kFlare:
      return "flare";
    case CircuitLeg::kLandingRoll:
      return "landing roll";
    case CircuitLeg::kStopped:
      return "stopped";
  }
  return "unknown";
}

CircuitPilot::CircuitPilot(const CircuitRunway& runway, const vehicle::CircuitSpeeds& speeds, RateStick air_stick,
                           const CircuitOptions& options)
    : runway_(runway),
      speeds_(speeds),
      air_stick_(std::move(air_stick)),
      ground_stick_(std::nullopt),
      options_(options) {}

CircuitPilot::RunwayFrame CircuitPilot::InRunwayFrame(const math::Vec3& position_ned_m) const {
  const math::Vec3 rel = position_ned_m - runway_.threshold_ned_m;
  const double c = std::cos(runway_.heading_rad), s = std::sin(runway_.heading_rad);
  return {.along_m = c * rel.x() + s * rel.y(), .right_m = -s * rel.x() + c * rel.y(), .height_m = -rel.z()};
}

void CircuitPilot::Enter(CircuitLeg leg) {
  leg_ = leg;
  leg_s_ = 0.0;
  if (leg == CircuitLeg::kBase) flap_presses_left_ += speeds_.base_flap_presses;
  if (leg == CircuitLeg::kFinal) flap_presses_left_ += speeds_.final_flap_presses;
}

double CircuitPilot::TrackToLine(const RunwayFrame& at, double along_m, double right_m,
                                 double line_heading_rad) const {
  // Cross-track error, positive to the right of the line's direction.
  const double relative = line_heading_rad - runway_.heading_rad;
  const double a = at.along_m - along_m, r = at.right_m - right_m;
  const double cross = -a * std::sin(relative) + r * std::cos(relative);
  return line_heading_rad - std::clamp(std::atan(cross / kTrackLookaheadM), -kMaxInterceptRad, kMaxInterceptRad);
}

std::uint32_t CircuitPilot::FlapButton(double dt_s) {
  if (flap_presses_left_ <= 0) return 0;
  flap_button_s_ += dt_s;
  if (flap_button_s_ <= kButtonPhaseS) return control::kButtonFlapsDown;
  if (flap_button_s_ > 2.0 * kButtonPhaseS) {
    --flap_presses_left_;
    flap_button_s_ = 0.0;
  }
  return 0;
}

control::PilotControls CircuitPilot::Next(const wire::EntitySample& own, double dt_s) {
  const RunwayFrame at = InRunwayFrame(own.position_ned_m);
  if (!started_) {
    started_ = true;
    gear_height_m_ = at.height_m;
  }
  leg_s_ += dt_s;
  const bool on_ground = (own.flags & wire::kFlagOnGround) != 0;
  const double wheels_m = at.height_m - gear_height_m_;
  const double ground_speed = own.velocity_ned_mps.norm();

  switch (leg_) {
    case CircuitLeg::kTakeoffRoll:
      if (!on_ground && wheels_m > 3.0) {
        pitch_target_rad_ = math::EulerFromQuat(own.q_ned_from_body).pitch_rad;
        Enter(CircuitLeg::kClimbOut);
      }
      break;
    case CircuitLeg::kClimbOut:
      if (wheels_m > options_.turn_crosswind_height_m) Enter(CircuitLeg::kCrosswind);
      break;
    case CircuitLeg::kCrosswind:
      if (at.right_m < -(options_.downwind_offset_m - kTurnLeadM)) Enter(CircuitLeg::kDownwind);
      break;
    case CircuitLeg::kDownwind:
      if (leg_s_ > kMinDownwindS && at.along_m < -(options_.base_turn_before_threshold_m - kTurnLeadM))
        Enter(CircuitLeg::kBase);
      break;
    case CircuitLeg::kBase:
      if (at.right_m > -kTurnLeadM) Enter(CircuitLeg::kFinal);
      break;
    case CircuitLeg::kFinal:
      if (wheels_m < options_.flare_height_m) Enter(CircuitLeg::kFlare);
      break;
    case CircuitLeg::kFlare:
      if (on_ground) Enter(CircuitLeg::kLandingRoll);
      break;
    case CircuitLeg::kLandingRoll:
      if (ground_speed < kStoppedSpeedMps) Enter(CircuitLeg::kStopped);
      break;
    case CircuitLeg::kStopped:
      break;
  }

  control::PilotControls controls;
  switch (leg_) {
    case CircuitLeg::kTakeoffRoll:
    case CircuitLeg::kLandingRoll:
    case CircuitLeg::kStopped:
      controls = OnTheWheels(own, at, dt_s);
      break;
    default:
      controls = InTheAir(own, at, dt_s);
      break;
  }
  controls.buttons |= FlapButton(dt_s);
  return controls;
}

control::PilotControls CircuitPilot::OnTheWheels(const wire::EntitySample& own, const RunwayFrame& at,
                                                 double dt_s) {
  const math::EulerZyx euler = math::EulerFromQuat(own.q_ned_from_body);
  const double airspeed = (own.velocity_ned_mps - options_.wind_ned_mps).norm();
  // Steer for a point on the centreline ahead.
  const double heading_wanted = runway_.heading_rad - std::atan(at.right_m / kCentrelineLookaheadM);
  const double yaw_rate = std::clamp(kGroundHeadingGain * Wrap(heading_wanted - euler.yaw_rad),
                                     -kMaxGroundYawRateRadps, kMaxGroundYawRateRadps);
  const math::Vec3 ground = ground_stick_.Stick(math::Vec3(0.0, 0.0, yaw_rate), own.omega_body_radps, dt_s);

  control::PilotControls controls;
  controls.stick.yaw = ground.z();
  if (leg_ == CircuitLeg::kTakeoffRoll) {
    controls.stick.throttle = 1.0;
    // Rotate at the type's speed to the lift-off attitude, wings level; before it the
    // stick stays centred (the elevator has no authority to speak of yet).
    if (airspeed >= speeds_.rotate_mps) {
      const double roll_rate = std::clamp(-kBankGain * euler.roll_rad, -kMaxRollRateRadps, kMaxRollRateRadps);
      const double pitch_rate =
          std::clamp(kPitchGain * (kRotationPitchRad - euler.pitch_rad), -kMaxPitchRateRadps, kMaxPitchRateRadps);
      const math::Vec3 air = air_stick_.Stick(math::Vec3(roll_rate, pitch_rate, 0.0), own.omega_body_radps, dt_s);
      controls.stick.roll = air.x();
      controls.stick.pitch = air.y();
    }
    return controls;
  }
  controls.stick.throttle = 0.0;
  if (leg_ == CircuitLeg::kStopped) {
    controls.stick.yaw = 0.0;
    controls.brake_left = controls.brake_right = 1.0;
    return controls;
  }
  // The landing roll: the nose lowered gently, brakes once it is down.
  if (leg_s_ > kLandingBrakeDelayS) controls.brake_left = controls.brake_right = kLandingBrake;
  return controls;
}

control::PilotControls CircuitPilot::InTheAir(const wire::EntitySample& own, const RunwayFrame& at, double dt_s) {
  const math::EulerZyx euler = math::EulerFromQuat(own.q_ned_from_body);
  const math::Vec3& v = own.velocity_ned_mps;
  const double speed = std::max(v.norm(), 1.0);
  const double airspeed = std::max((v - options_.wind_ned_mps).norm(), 1.0);
  const double track = std::atan2(v.y(), v.x());
  const double flight_path = std::asin(std::clamp(-v.z() / speed, -1.0, 1.0));
  const double wheels_m = at.height_m - gear_height_m_;
  const double heading = runway_.heading_rad;

  // Lateral: the leg's line, or the crosswind leg's track.
  double track_wanted = heading;
  switch (leg_) {
    case CircuitLeg::kClimbOut:
    case CircuitLeg::kFinal:
    case CircuitLeg::kFlare:
      track_wanted = TrackToLine(at, 0.0, 0.0, heading);
      break;
    case CircuitLeg::kCrosswind:
      track_wanted = heading - kPi / 2.0;
      break;
    case CircuitLeg::kDownwind:
      track_wanted = TrackToLine(at, 0.0, -options_.downwind_offset_m, heading + kPi);
      break;
    case CircuitLeg::kBase:
      track_wanted = TrackToLine(at, -options_.base_turn_before_threshold_m, 0.0, heading + kPi / 2.0);
      break;
    default:
      break;
  }
  double bank_limit = options_.max_bank_rad;
  // Near the ground the wings stay nearly level.
  if (wheels_m < 30.0) bank_limit = std::min(bank_limit, 0.1);
  const double bank_wanted =
      std::clamp(kTrackToBankGain * Wrap(track_wanted - track), -bank_limit, bank_limit);
  const double roll_rate =
      std::clamp(kBankGain * Wrap(bank_wanted - euler.roll_rad), -kMaxRollRateRadps, kMaxRollRateRadps);
  // A level turn's rates: turn rate g tan(bank) / V, seen in body pitch and yaw.
  const double bank = std::clamp(euler.roll_rad, -1.2, 1.2);
  const double turn_rate = kGravityMps2 * std::tan(bank) / speed;
  const double turn_pitch = turn_rate * std::sin(bank);
  const double turn_yaw = turn_rate * std::cos(bank);

  // Vertical and speed.
  double pitch_rate = 0.0;
  double throttle = 0.0;
  const bool climbing = (leg_ == CircuitLeg::kClimbOut || leg_ == CircuitLeg::kCrosswind ||
                         leg_ == CircuitLeg::kDownwind) &&
                        wheels_m < options_.circuit_height_m - kLevelOffBandM;
  const auto hold_path = [&](double path_wanted) {
    return turn_pitch + kFlightPathGain * (path_wanted - flight_path) / std::max(std::cos(bank), 0.5);
  };
  const auto throttle_for = [&](double speed_wanted) {
    const double error = speed_wanted - airspeed;
    throttle_integral_ = std::clamp(throttle_integral_ + kThrottleIntegralGain * error * dt_s,
                                    -kThrottleIntegralLimit, kThrottleIntegralLimit);
    return std::clamp(kThrottleBase + kThrottleGain * error + throttle_integral_, 0.0, 1.0);
  };
  if (climbing) {
    // Full power; the speed held with the attitude.
    pitch_target_rad_ = std::clamp(pitch_target_rad_ + kSpeedToPitchGain * (airspeed - speeds_.climb_mps) * dt_s,
                                   0.0, kMaxClimbPitchRad);
    pitch_rate = turn_pitch + kPitchGain * (pitch_target_rad_ - euler.pitch_rad);
    throttle = 1.0;
  } else if (leg_ == CircuitLeg::kCrosswind || leg_ == CircuitLeg::kDownwind) {
    const double path = std::clamp(kHeightGain * (options_.circuit_height_m - wheels_m), -kMaxDescentPathRad,
                                   kMaxClimbPathRad);
    pitch_rate = hold_path(path);
    throttle = throttle_for(speeds_.downwind_mps);
  } else if (leg_ == CircuitLeg::kBase || leg_ == CircuitLeg::kFinal) {
    // The glide path's height at this distance from the aim point (along the base leg
    // and the final still to fly), never above the circuit.
    const double to_go =
        options_.aim_point_m - at.along_m + (leg_ == CircuitLeg::kBase ? std::fabs(at.right_m) : 0.0);
    const double height_wanted =
        std::min(options_.circuit_height_m, std::tan(options_.glide_path_rad) * std::max(to_go, 0.0));
    const double path = std::clamp(-options_.glide_path_rad + kHeightGain * (height_wanted - wheels_m),
                                   -kMaxDescentPathRad, kMaxClimbPathRad);
    pitch_rate = hold_path(path);
    throttle = throttle_for(speeds_.approach_mps);
  } else {  // the flare: power off, the sink rate brought down with height
    // Flown on the sink rate itself: at the flare's speed a flight-path error of a
    // metre per second is under 2 deg, too little to pitch on.
    const double sink_wanted = std::max(kTouchdownSinkMps, kFlareSinkPerHeight * std::max(wheels_m, 0.0));
    pitch_rate = kFlareSinkGain * (v.z() - sink_wanted);  // v.z(): the sink rate
    if (euler.pitch_rad > kMaxFlarePitchRad) pitch_rate = std::min(pitch_rate, 0.0);
    throttle = 0.0;
  }
  pitch_rate = std::clamp(pitch_rate, -kMaxPitchRateRadps, kMaxPitchRateRadps);

  const math::Vec3 deflection =
      air_stick_.Stick(math::Vec3(roll_rate, pitch_rate, turn_yaw), own.omega_body_radps, dt_s);
  control::PilotControls controls;
  controls.stick.roll = deflection.x();
  controls.stick.pitch = deflection.y();
  controls.stick.yaw = air_stick_.CommandsRates() ? 0.0 : deflection.z();
  controls.stick.throttle = throttle;
  return controls;
}

}  // namespace sortie::bot
