#include "client/bot/pattern.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::bot {

namespace {

constexpr double kGravityMps2 = units::kStandardGravityMps2;
constexpr double kOrbitBankDeg = 30.0;
constexpr double kFigureEightBankDeg = 45.0;
// Gains of the small autopilot the patterns share: bank error to roll rate (1/s),
// altitude error to flight-path angle (rad/m, capped), flight-path error to pitch rate.
constexpr double kBankGain = 1.5;
constexpr double kAltitudeGain = 0.002;
constexpr double kFlightPathGain = 1.0;

double Wrap(double angle_rad) { return std::remainder(angle_rad, 2.0 * std::numbers::pi); }

}  // namespace

const char* ToString(Pattern pattern) {
  switch (pattern) {
    case Pattern::kLevel:
      return "level";
    case Pattern::kOrbit:
      return "orbit";
    case Pattern::kFigureEight:
      return "figure-eight";
    case Pattern::kRandom:
      return "random";
    case Pattern::kStrafe:
      return "strafe";
    case Pattern::kCircuit:
      return "circuit";
  }
  return "unknown";
}

std::optional<Pattern> ParsePattern(std::string_view name) {
  for (Pattern p : kAllPatterns)
    if (name == ToString(p)) return p;
  for (Pattern p : {Pattern::kStrafe, Pattern::kCircuit})
    if (name == ToString(p)) return p;
  return std::nullopt;
}

PatternPilot::PatternPilot(Pattern pattern, std::uint32_t seed, RateStick stick)
    : pattern_(pattern), stick_(std::move(stick)), random_(seed) {}

control::StickInput HoldBankAndAltitude(const wire::EntitySample& own, double bank_rad, double altitude_m,
                                        double throttle, RateStick& rate_stick, double dt_s,
                                        double max_flight_path_rad) {
  const math::EulerZyx euler = math::EulerFromQuat(own.q_ned_from_body);
  const double speed = std::max(own.velocity_ned_mps.norm(), 1.0);
  const double flight_path = std::asin(std::clamp(-own.velocity_ned_mps.z() / speed, -1.0, 1.0));
  const double altitude = -own.position_ned_m.z();

  const double max_roll = units::DegToRad(kMaxRollRateDegS);
  const double max_pitch = units::DegToRad(kMaxPitchRateDegS);
  const double roll_rate =
      std::clamp(kBankGain * Wrap(bank_rad - euler.roll_rad), -max_roll, max_roll);
  // A level turn needs pitch rate omega * sin(bank), omega = g tan(bank) / V; on top of
  // it, steer the flight path toward the altitude (more pull the more the bank).
  const double bank = std::clamp(euler.roll_rad, -1.2, 1.2);
  const double turn = kGravityMps2 * std::tan(bank) / speed * std::sin(bank);
  const double wanted_path =
      std::clamp(kAltitudeGain * (altitude_m - altitude), -max_flight_path_rad, max_flight_path_rad);
  const double pitch_rate = std::clamp(
      turn + kFlightPathGain * (wanted_path - flight_path) / std::max(std::cos(bank), 0.5),
      -max_pitch, max_pitch);

  const math::Vec3 deflection =
      rate_stick.Stick(math::Vec3(roll_rate, pitch_rate, 0.0), own.omega_body_radps, dt_s);
  control::StickInput stick;
  stick.roll = deflection.x();
  stick.pitch = deflection.y();
  stick.yaw = rate_stick.CommandsRates() ? 0.0 : deflection.z();
  stick.throttle = throttle;
  return stick;
}

control::StickInput PatternPilot::Hold(const wire::EntitySample& own, double bank_rad, double dt_s) {
  return HoldBankAndAltitude(own, bank_rad, altitude_m_, throttle_, stick_, dt_s);
}

control::StickInput PatternPilot::Next(const wire::EntitySample& own, double dt_s) {
  const math::EulerZyx euler = math::EulerFromQuat(own.q_ned_from_body);
  if (!started_) {
    started_ = true;
    altitude_m_ = -own.position_ned_m.z();
    throttle_ = std::clamp(own.throttle, 0.0, 1.0);
    last_heading_rad_ = euler.yaw_rad;
  }
  switch (pattern_) {
    case Pattern::kLevel:
    case Pattern::kStrafe:   // flown by StrafePilot, which needs the targets; level without them
    case Pattern::kCircuit:  // flown by CircuitPilot, which needs the runway; level without it
      return Hold(own, 0.0, dt_s);
    case Pattern::kOrbit:
      return Hold(own, units::DegToRad(kOrbitBankDeg), dt_s);
    case Pattern::kFigureEight: {
      turned_rad_ += Wrap(euler.yaw_rad - last_heading_rad_);
      last_heading_rad_ = euler.yaw_rad;
      // One full circle each way: reverse once the heading has come all the way round.
      if (std::fabs(turned_rad_) >= 2.0 * std::numbers::pi) {
        direction_ = -direction_;
        turned_rad_ = 0.0;
      }
      return Hold(own, direction_ * units::DegToRad(kFigureEightBankDeg), dt_s);
    }
    case Pattern::kRandom: {
      random_left_s_ -= dt_s;
      if (random_left_s_ <= 0.0) {
        std::uniform_real_distribution<double> deflection(-kRandomMaxStick, kRandomMaxStick);
        random_stick_.roll = deflection(random_);
        random_stick_.pitch = 0.5 * deflection(random_);
        random_stick_.yaw = deflection(random_);
        random_left_s_ = kRandomHoldS;
      }
      // Outside the envelope the level autopilot takes over until the aircraft is back
      // inside, so the dice never fly it into the ground or upside down.
      const double altitude = -own.position_ned_m.z();
      if (std::fabs(euler.roll_rad) > units::DegToRad(kRandomBankLimitDeg) ||
          std::fabs(euler.pitch_rad) > units::DegToRad(kRandomPitchLimitDeg) ||
          std::fabs(altitude - altitude_m_) > kRandomAltitudeBandM)
        return Hold(own, 0.0, dt_s);
      control::StickInput stick = random_stick_;
      stick.throttle = throttle_;
      return stick;
    }
  }
  return {};
}

}  // namespace sortie::bot
