#include "client/bot/strafe.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "client/bot/pattern.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "shared/weapons/gun_sight.h"

namespace sortie::bot {
namespace {

// Gains of the aiming loop: the sight's miss, as an angle seen from the gun. Vertical:
// to pitch rate (1/s); the rate loop tracks in about a tenth of a second, so a 1 s time
// constant on the aim is well damped. Lateral: to bank, as a pilot corrects, never to
// rudder: the fly-by-wire turns a yaw demand into sideslip, and a sideslipping gun
// throws its rounds sideways, more so the more it skids (in a crosswind the rudder
// loop chased its own drift and never fired). 20 rad of bank per rad of miss turns
// the nose at about 1.1 times the miss per second at 180 m/s.
constexpr double kAimPitchGain = 1.5;
constexpr double kAimBankGain = 20.0;
constexpr double kMaxAimBankRad = 1.0;
constexpr double kMaxAimPitchRateDegS = 8.0;
// The lateral integral: a crosswind drifts the aircraft and its rounds, which the
// proportional bank alone holds a few metres off. Gain (1/s); it runs once the lateral
// miss is within 10 mrad (the run-in's first seconds bring the nose onto the sight line,
// where large errors would wind it up) and holds at most 50 mrad s.
constexpr double kAimIntegralGain = 0.5;
constexpr double kAimIntegralStartRad = 0.01;
constexpr double kMaxAimIntegralRadS = 0.05;
// Turning back toward the target: bank per radian of bearing error, at most 70 degrees
// (a 2.9 g turn, within the patterns' 8 deg/s pitch rate at 180 m/s); the attack starts
// within this bearing.
constexpr double kTurnBankGain = 1.5;
constexpr double kMaxTurnBankRad = 70.0 * std::numbers::pi / 180.0;
constexpr double kAttackBearingRad = 0.15;
// Breaking off: climb at up to this flight-path angle back to the pattern altitude.
constexpr double kClimbFlightPathRad = 0.25;
// Out of rounds or targets: a gentle orbit.
constexpr double kOrbitBankRad = 30.0 * std::numbers::pi / 180.0;

double Wrap(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

double HorizontalDistance(const math::Vec3& a, const math::Vec3& b) { return std::hypot(b.x() - a.x(), b.y() - a.y()); }

double Bearing(const math::Vec3& from, const math::Vec3& to) { return std::atan2(to.y() - from.y(), to.x() - from.x()); }

}  // namespace

const char* ToString(StrafePilot::Phase phase) {
  switch (phase) {
    case StrafePilot::Phase::kOutbound:
      return "outbound";
    case StrafePilot::Phase::kTurnIn:
      return "turn-in";
    case StrafePilot::Phase::kAttack:
      return "attack";
    case StrafePilot::Phase::kBreak:
      return "break";
    case StrafePilot::Phase::kDone:
      return "done";
  }
  return "unknown";
}

StrafePilot::StrafePilot(const weapons::GunType& gun, const weapons::Ballistics& ballistics, RateStick stick,
                         StrafeOptions options)
    : gun_(gun), ballistics_(ballistics), stick_(std::move(stick)), options_(options) {}

const StrafeTarget* StrafePilot::Choose(const wire::EntitySample&, std::span<const StrafeTarget> targets) {
  // Keep the target chosen while it exists; else this pilot's share of those left.
  if (target_id_)
    for (const StrafeTarget& t : targets)
      if (t.id == *target_id_) return &t;
  if (targets.empty()) {
    target_id_.reset();
    return nullptr;
  }
  std::vector<const StrafeTarget*> by_id;
  for (const StrafeTarget& t : targets) by_id.push_back(&t);
  std::sort(by_id.begin(), by_id.end(), [](const StrafeTarget* a, const StrafeTarget* b) { return a->id < b->id; });
  const StrafeTarget* chosen = by_id[static_cast<std::size_t>(options_.pilot_index) % by_id.size()];
  target_id_ = chosen->id;
  ++targets_chosen_;
  return chosen;
}

StrafeCommand StrafePilot::Attack(const wire::EntitySample& own, const StrafeTarget& target, double dt_s) {
  const math::Mat3 r = own.q_ned_from_body.toRotationMatrix();
  const math::Vec3 muzzle = own.position_ned_m + r * gun_.muzzle_body_m;
  const math::Vec3 round_velocity = own.velocity_ned_mps + r * (gun_.muzzle_velocity_mps * gun_.boresight_body);
  // A target's reported position is its base: aim at the middle of a vehicle.
  math::Vec3 aim = target.position_ned_m;
  aim.z() -= options_.ground_aim_height_m;
  const weapons::SightSolution sight =
      weapons::SolveSight(ballistics_, muzzle, round_velocity, aim, target.velocity_ned_mps, gun_.max_time_of_flight_s);
  // The error to null, in body axes, as angles seen from the gun: the sight's miss when
  // it has a solution; beyond the rounds' reach, the line of sight against the gun line.
  const double range = std::max((aim - muzzle).norm(), 1.0);
  math::Vec3 error_body;
  if (sight.valid) {
    error_body = r.transpose() * sight.miss_ned_m / range;
  } else {
    const math::Vec3 los = r.transpose() * (aim - muzzle).normalized();
    const math::Vec3 gun_line = r.transpose() * round_velocity.normalized();
    error_body = gun_line - los;
  }
  // A miss below the target (+z body) wants the nose up; one to the right (+y) wants
  // it left, by banking left.
  const double max_pitch = units::DegToRad(kMaxAimPitchRateDegS);
  const double pitch_rate = std::clamp(kAimPitchGain * error_body.z(), -max_pitch, max_pitch);
  const math::EulerZyx euler = math::EulerFromQuat(own.q_ned_from_body);
  // The integral runs once the aim is close (the run-in's first seconds bring the nose
  // onto the line of sight, where large errors would wind it up).
  if (sight.valid && std::fabs(error_body.y()) < kAimIntegralStartRad)
    aim_integral_lateral_ = std::clamp(aim_integral_lateral_ + error_body.y() * dt_s, -kMaxAimIntegralRadS,
                                       kMaxAimIntegralRadS);
  const double bank = std::clamp(-kAimBankGain * (error_body.y() + kAimIntegralGain * aim_integral_lateral_),
                                 -kMaxAimBankRad, kMaxAimBankRad);
  const double roll_rate = std::clamp(1.5 * Wrap(bank - euler.roll_rad), -units::DegToRad(kMaxRollRateDegS),
                                      units::DegToRad(kMaxRollRateDegS));
  StrafeCommand c;
  const math::Vec3 stick = stick_.Stick(math::Vec3(roll_rate, pitch_rate, 0.0), own.omega_body_radps, dt_s);
  c.stick.roll = stick.x();
  c.stick.pitch = stick.y();
  c.stick.yaw = stick.z();
  c.stick.throttle = throttle_;
  c.trigger = sight.valid && sight.range_m <= options_.fire_range_m &&
              sight.miss_ned_m.norm() <= options_.aim_tolerance_m;
  return c;
}

StrafeCommand StrafePilot::Next(const wire::EntitySample& own, std::span<const StrafeTarget> targets, double dt_s) {
  if (!started_) {
    started_ = true;
    altitude_m_ = -own.position_ned_m.z();
    throttle_ = std::clamp(own.throttle, 0.0, 1.0);
  }
  StrafeCommand c;
  // An empty gun, or nothing left to shoot: the circuit is over.
  if (own.rounds_left == 0 && fired_) phase_ = Phase::kDone;
  const StrafeTarget* target = phase_ == Phase::kDone ? nullptr : Choose(own, targets);
  if (target == nullptr) {
    if (fired_ || phase_ == Phase::kDone) phase_ = Phase::kDone;
    c.stick = HoldBankAndAltitude(own, phase_ == Phase::kDone ? kOrbitBankRad : 0.0, altitude_m_, throttle_, stick_,
                                  dt_s);
    return c;
  }
  const math::EulerZyx euler = math::EulerFromQuat(own.q_ned_from_body);
  const double height = target->position_ned_m.z() - own.position_ned_m.z();  // above the target's base
  const double distance = HorizontalDistance(own.position_ned_m, target->position_ned_m);
  const double slant = (target->position_ned_m - own.position_ned_m).norm();
  // Against the ground track, not the nose: in a crosswind the two differ by the crab,
  // and it is the track that has to point at the target for a run.
  const double track = std::atan2(own.velocity_ned_mps.y(), own.velocity_ned_mps.x());
  const double bearing_error = Wrap(Bearing(own.position_ned_m, target->position_ned_m) - track);

  // Transitions first, then the phase's flying.
  switch (phase_) {
    case Phase::kAttack:
      if (slant < options_.break_range_m || height < options_.min_height_m ||
          euler.pitch_rad < -units::DegToRad(options_.max_dive_deg) || std::fabs(bearing_error) > 1.0)
        phase_ = Phase::kBreak;
      break;
    case Phase::kBreak:
      if (-own.position_ned_m.z() >= altitude_m_ - 50.0) phase_ = Phase::kOutbound;
      break;
    case Phase::kOutbound:
      // Past the target far enough to turn back onto a run: a teardrop. A target ahead
      // (the next one, chosen after a kill) needs no extension, only room.
      if ((distance > options_.extend_distance_m && std::fabs(bearing_error) > std::numbers::pi / 2.0) ||
          (std::fabs(bearing_error) <= std::numbers::pi / 2.0 && distance > options_.fire_range_m + options_.break_range_m))
        phase_ = Phase::kTurnIn;
      break;
    case Phase::kTurnIn:
      if (distance < options_.fire_range_m + options_.break_range_m) {
        phase_ = Phase::kOutbound;  // too close to set up a run: go round
      } else if (distance <= options_.run_in_distance_m && std::fabs(bearing_error) < kAttackBearingRad) {
        phase_ = Phase::kAttack;
        ++passes_;
        aim_integral_lateral_ = 0.0;
      }
      break;
    case Phase::kDone:
      break;
  }
  switch (phase_) {
    case Phase::kAttack: {
      c = Attack(own, *target, dt_s);
      if (c.trigger && own.rounds_left > 0) fired_ = true;
      return c;
    }
    case Phase::kBreak:
      c.stick = HoldBankAndAltitude(own, 0.0, altitude_m_, throttle_, stick_, dt_s, kClimbFlightPathRad);
      return c;
    case Phase::kOutbound:
      c.stick = HoldBankAndAltitude(own, 0.0, altitude_m_, throttle_, stick_, dt_s);
      return c;
    case Phase::kTurnIn:
      c.stick = HoldBankAndAltitude(
          own, std::clamp(kTurnBankGain * bearing_error, -kMaxTurnBankRad, kMaxTurnBankRad), altitude_m_, throttle_,
          stick_, dt_s);
      return c;
    case Phase::kDone:
      break;
  }
  return c;
}

}  // namespace sortie::bot
