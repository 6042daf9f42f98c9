#include "client/bot/pattern.h"

#include <gtest/gtest.h>

#include <cmath>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::bot {
namespace {

// The patterns fly an F-16 here: its rate-command stick.
RateStick F16Stick() { return RateStick(aircraft::F16StickShaping()); }

// An aircraft at `altitude_m`, flying at 160 m/s along its heading, with the attitude given.
wire::EntitySample Flying(double roll_deg, double heading_deg = 0.0, double altitude_m = 3000.0,
                          double climb_mps = 0.0) {
  wire::EntitySample s;
  s.entity_id = 1;
  s.position_ned_m = math::Vec3(0.0, 0.0, -altitude_m);
  const double heading = units::DegToRad(heading_deg);
  s.velocity_ned_mps = math::Vec3(160.0 * std::cos(heading), 160.0 * std::sin(heading), -climb_mps);
  s.q_ned_from_body = math::QuatFromEuler({units::DegToRad(roll_deg), 0.02, heading});
  s.throttle = 0.42;
  return s;
}

void ExpectInRange(const control::StickInput& stick) {
  EXPECT_TRUE(std::isfinite(stick.roll) && std::isfinite(stick.pitch) && std::isfinite(stick.yaw));
  EXPECT_LE(std::fabs(stick.roll), 1.0);
  EXPECT_LE(std::fabs(stick.pitch), 1.0);
  EXPECT_LE(std::fabs(stick.yaw), 1.0);
  EXPECT_GE(stick.throttle, 0.0);
  EXPECT_LE(stick.throttle, 1.0);
}

TEST(Pattern, NamesRoundTrip) {
  for (Pattern p : kAllPatterns) EXPECT_EQ(ParsePattern(ToString(p)), p);
  EXPECT_FALSE(ParsePattern("mixed"));
  EXPECT_FALSE(ParsePattern("loop"));
}

TEST(Pattern, StickForRateInvertsTheShaping) {
  const control::StickShaping shaping = aircraft::F16StickShaping();
  for (int axis : {0, 1}) {
    for (double rate : {-0.3, -0.05, 0.01, 0.1, 0.4}) {
      const double stick = StickForRate(shaping, axis, rate);
      control::StickInput input;
      (axis == 0 ? input.roll : input.pitch) = stick;
      EXPECT_NEAR(control::ShapeStick(shaping, input)[axis], rate, 1e-6)
          << "axis " << axis << " rate " << rate;
    }
  }
  EXPECT_EQ(StickForRate(shaping, 0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(StickForRate(shaping, 1, 100.0), 1.0) << "beyond full stick: full stick";
  EXPECT_DOUBLE_EQ(StickForRate(shaping, 1, -100.0), -1.0);
}

TEST(Pattern, LevelRollsTowardWingsLevel) {
  PatternPilot right(Pattern::kLevel, 1, F16Stick());
  EXPECT_LT(right.Next(Flying(20.0), 0.01).roll, 0.0);
  PatternPilot left(Pattern::kLevel, 1, F16Stick());
  EXPECT_GT(left.Next(Flying(-20.0), 0.01).roll, 0.0);
  PatternPilot level(Pattern::kLevel, 1, F16Stick());
  const control::StickInput stick = level.Next(Flying(0.0), 0.01);
  EXPECT_NEAR(stick.roll, 0.0, 1e-9);
  EXPECT_LT(std::fabs(stick.pitch), 0.1) << "level at the start altitude: small corrections only";
  EXPECT_DOUBLE_EQ(stick.throttle, 0.42) << "holds the throttle it found";
}

TEST(Pattern, LevelHoldsItsStartingAltitude) {
  PatternPilot p(Pattern::kLevel, 1, F16Stick());
  p.Next(Flying(0.0, 0.0, 3000.0), 0.01);
  EXPECT_GT(p.Next(Flying(0.0, 0.0, 2900.0), 0.01).pitch, 0.0) << "below: pull";
  EXPECT_LT(p.Next(Flying(0.0, 0.0, 3100.0), 0.01).pitch, 0.0) << "above: push";
}

TEST(Pattern, OrbitBanksRightAndHoldsIt) {
  PatternPilot p(Pattern::kOrbit, 1, F16Stick());
  EXPECT_GT(p.Next(Flying(0.0), 0.01).roll, 0.0);
  EXPECT_NEAR(p.Next(Flying(30.0), 0.01).roll, 0.0, 1e-9) << "at the bank: no more roll";
  EXPECT_GT(p.Next(Flying(30.0), 0.01).pitch, 0.0) << "a level turn needs some pull";
}

TEST(Pattern, FigureEightReversesAfterAFullCircle) {
  PatternPilot p(Pattern::kFigureEight, 1, F16Stick());
  EXPECT_EQ(p.TurnDirection(), 1);
  EXPECT_GT(p.Next(Flying(0.0, 0.0), 0.01).roll, 0.0);
  // Turn right through a full circle in 5 degree steps.
  for (int heading = 5; heading <= 365; heading += 5) p.Next(Flying(45.0, heading), 0.01);
  EXPECT_EQ(p.TurnDirection(), -1);
  EXPECT_LT(p.Next(Flying(45.0, 0.0), 0.01).roll, 0.0) << "now toward the left bank";
}

TEST(Pattern, RandomIsRepeatableAndBounded) {
  PatternPilot a(Pattern::kRandom, 99, F16Stick()), b(Pattern::kRandom, 99, F16Stick()), c(Pattern::kRandom, 100, F16Stick());
  bool differs = false;
  for (int i = 0; i < 500; ++i) {
    const control::StickInput sa = a.Next(Flying(10.0), 0.01);
    const control::StickInput sb = b.Next(Flying(10.0), 0.01);
    const control::StickInput sc = c.Next(Flying(10.0), 0.01);
    EXPECT_EQ(sa.roll, sb.roll);
    EXPECT_EQ(sa.pitch, sb.pitch);
    EXPECT_EQ(sa.yaw, sb.yaw);
    differs = differs || sa.roll != sc.roll;
    EXPECT_LE(std::fabs(sa.roll), kRandomMaxStick);
    EXPECT_LE(std::fabs(sa.pitch), kRandomMaxStick);
    EXPECT_LE(std::fabs(sa.yaw), kRandomMaxStick);
    ExpectInRange(sa);
  }
  EXPECT_TRUE(differs) << "another seed, other dice";
}

TEST(Pattern, RandomRollsBackPastTheBankLimit) {
  for (std::uint32_t seed = 0; seed < 20; ++seed) {
    PatternPilot right(Pattern::kRandom, seed, F16Stick()), left(Pattern::kRandom, seed, F16Stick());
    EXPECT_LT(right.Next(Flying(kRandomBankLimitDeg + 10.0), 0.01).roll, 0.0);
    EXPECT_GT(left.Next(Flying(-kRandomBankLimitDeg - 10.0), 0.01).roll, 0.0);
  }
}

TEST(Pattern, RandomStaysNearItsStartingAltitude) {
  PatternPilot p(Pattern::kRandom, 3, F16Stick());
  p.Next(Flying(0.0, 0.0, 3000.0), 0.01);
  EXPECT_GT(p.Next(Flying(0.0, 0.0, 3000.0 - kRandomAltitudeBandM - 100.0), 0.01).pitch, 0.0);
  EXPECT_LT(p.Next(Flying(0.0, 0.0, 3000.0 + kRandomAltitudeBandM + 100.0), 0.01).pitch, 0.0);
}

TEST(Pattern, EveryPatternStaysInRangeWhateverTheAttitude) {
  for (Pattern pattern : kAllPatterns) {
    PatternPilot p(pattern, 5, F16Stick());
    for (double roll = -180.0; roll <= 180.0; roll += 15.0)
      for (double climb : {-150.0, 0.0, 150.0})
        ExpectInRange(p.Next(Flying(roll, 33.0, 2500.0, climb), 0.01));
  }
}

}  // namespace
}  // namespace sortie::bot

namespace sortie::bot {
namespace {

TEST(RateStick, DirectControlsCloseALoopOnTheMeasuredRate) {
  // A type whose stick moves its surfaces: the stick follows the rate error and its
  // integral, and never leaves its range.
  RateStick stick(std::nullopt);
  EXPECT_FALSE(stick.CommandsRates());
  const math::Vec3 wanted(0.1, -0.05, 0.0);
  const math::Vec3 first = stick.Stick(wanted, math::Vec3::Zero(), 0.01);
  EXPECT_GT(first.x(), 0.0);
  EXPECT_LT(first.y(), 0.0);
  EXPECT_EQ(first.z(), 0.0);
  math::Vec3 later = first;
  for (int i = 0; i < 1000; ++i) later = stick.Stick(wanted, math::Vec3::Zero(), 0.01);
  EXPECT_GT(later.x(), first.x()) << "the integral builds while the rate stays short";
  EXPECT_LE(later.cwiseAbs().maxCoeff(), 1.0);
  // At the wanted rate only the integral's part remains, and it holds.
  const math::Vec3 held = stick.Stick(wanted, wanted, 0.01);
  EXPECT_NEAR(held.x(), RateStick::kIntegralLimit, 1e-12);
}

}  // namespace
}  // namespace sortie::bot
