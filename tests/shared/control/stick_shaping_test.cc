// Stick validation and shaping: bad values are rejected naming their field, values
// just outside the range are clamped, and the shaped command has the dead zone, the
// expo curve and the full-deflection rate the header promises.
#include "shared/control/stick_shaping.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string_view>

namespace sortie::control {
namespace {

// The four fields of a StickInput, so each rule is checked for every field.
struct Field {
  std::string_view name;
  double StickInput::*member;
  double lo, hi;  // the field's range
};

constexpr Field kFields[] = {
    {"stick.roll", &StickInput::roll, -1.0, 1.0},
    {"stick.pitch", &StickInput::pitch, -1.0, 1.0},
    {"stick.yaw", &StickInput::yaw, -1.0, 1.0},
    {"stick.throttle", &StickInput::throttle, 0.0, 1.0},
};

// A valid input with distinct values, so a field mixed up with another shows.
StickInput Centred() {
  StickInput in;
  in.roll = 0.1;
  in.pitch = -0.2;
  in.yaw = 0.3;
  in.throttle = 0.4;
  return in;
}

// Shaping with distinct rates per axis, so an axis wired to another's rate shows.
StickShaping TestShaping(double dead_zone, double expo) {
  StickShaping s;
  s.dead_zone = dead_zone;
  s.expo = expo;
  s.max_rate_radps = math::Vec3(3.0, 0.5, 0.05);
  return s;
}

// The shaped roll command for a roll stick of x (other axes centred).
double Roll(const StickShaping& s, double x) {
  StickInput in;
  in.roll = x;
  return ShapeStick(s, in).x();
}

TEST(ValidateStick, ValidInputPassesUnchanged) {
  const auto out = ValidateStick(Centred());
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->roll, 0.1);
  EXPECT_EQ(out->pitch, -0.2);
  EXPECT_EQ(out->yaw, 0.3);
  EXPECT_EQ(out->throttle, 0.4);
}

TEST(ValidateStick, RejectsNonFiniteValuesNamingTheField) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (const Field& f : kFields) {
    for (const double value : bad) {
      SCOPED_TRACE(std::string(f.name) + " = " + std::to_string(value));
      StickInput in = Centred();
      in.*f.member = value;
      const auto out = ValidateStick(in);
      ASSERT_FALSE(out.has_value());
      EXPECT_EQ(out.error().field, f.name);
      EXPECT_EQ(out.error().problem, "is not finite");
      if (std::isnan(value)) {
        EXPECT_TRUE(std::isnan(out.error().value));
      } else {
        EXPECT_EQ(out.error().value, value);
      }
    }
  }
}

TEST(ValidateStick, RejectsValuesBeyondTheClampMarginNamingTheField) {
  for (const Field& f : kFields) {
    // The first doubles past the margin on each side (computed as the code bounds
    // them), and values far beyond.
    const double beyond[] = {std::nextafter(f.hi + kStickClampMargin, 2.0),
                             std::nextafter(f.lo - kStickClampMargin, -2.0), f.hi + 0.5,
                             f.lo - 7.0};
    for (const double value : beyond) {
      SCOPED_TRACE(std::string(f.name) + " = " + std::to_string(value));
      StickInput in = Centred();
      in.*f.member = value;
      const auto out = ValidateStick(in);
      ASSERT_FALSE(out.has_value());
      EXPECT_EQ(out.error().field, f.name);
      EXPECT_EQ(out.error().problem, "is outside its range");
      EXPECT_EQ(out.error().value, value);
    }
  }
}

TEST(ValidateStick, ClampsValuesWithinTheMarginToTheRangeEnd) {
  for (const Field& f : kFields) {
    SCOPED_TRACE(std::string(f.name));
    const struct {
      double value, expected;
    } cases[] = {
        {f.hi + 0.03, f.hi},
        {f.lo - 0.02, f.lo},
        {f.hi + kStickClampMargin, f.hi},  // the margin itself is still accepted
        {f.lo - kStickClampMargin, f.lo},
        {f.hi, f.hi},
        {f.lo, f.lo},
    };
    for (const auto& c : cases) {
      StickInput in = Centred();
      in.*f.member = c.value;
      const auto out = ValidateStick(in);
      ASSERT_TRUE(out.has_value()) << c.value;
      EXPECT_EQ((*out).*f.member, c.expected) << c.value;
    }
  }
  // A station overshooting slightly: roll 1.03 reads as full right, throttle -0.02 as idle.
  StickInput in;
  in.roll = 1.03;
  in.throttle = -0.02;
  const auto out = ValidateStick(in);
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->roll, 1.0);
  EXPECT_EQ(out->throttle, 0.0);
}

TEST(ShapeStick, CommandsNothingInsideTheDeadZone) {
  const StickShaping s = TestShaping(0.03, 0.3);
  for (double x = 0.0; x <= 0.03; x += 0.001) {
    StickInput in;
    in.roll = x;
    in.pitch = -x;
    in.yaw = x;
    EXPECT_EQ(ShapeStick(s, in), math::Vec3::Zero()) << x;
  }
  // The dead zone's edge itself commands nothing.
  EXPECT_EQ(Roll(s, 0.03), 0.0);
  EXPECT_EQ(Roll(s, -0.03), 0.0);
}

TEST(ShapeStick, IsContinuousAtTheDeadZoneEdge) {
  for (const double expo : {0.0, 0.3, 1.0}) {
    const StickShaping s = TestShaping(0.03, expo);
    // A stick h past the edge commands the curve at travel h / (1 - dead zone): it
    // starts from zero, with no jump, and shrinks with h.
    for (const double h : {1e-3, 1e-6, 1e-9}) {
      const double travel = h / (1.0 - s.dead_zone);
      const double expected =
          ((1.0 - expo) * travel + expo * travel * travel * travel) * s.max_rate_radps.x();
      // (dead zone + h) - dead zone cancels: relative error up to eps * 0.03 / h, which
      // is 7e-9 at h = 1e-9; 1e-6 leaves margin and still rejects any jump at the edge.
      EXPECT_NEAR(Roll(s, s.dead_zone + h), expected, 1e-6 * expected) << expo << " " << h;
      EXPECT_NEAR(Roll(s, -s.dead_zone - h), -expected, 1e-6 * expected) << expo << " " << h;
    }
  }
}

TEST(ShapeStick, FullDeflectionGivesExactlyTheMaximumRate) {
  for (const double dead_zone : {0.0, 0.03, 0.1}) {
    for (const double expo : {0.0, 0.3, 0.5, 1.0}) {
      SCOPED_TRACE(std::to_string(dead_zone) + " " + std::to_string(expo));
      const StickShaping s = TestShaping(dead_zone, expo);
      StickInput full;
      full.roll = 1.0;
      full.pitch = 1.0;
      full.yaw = 1.0;
      EXPECT_EQ(ShapeStick(s, full), s.max_rate_radps);
      StickInput opposite;
      opposite.roll = -1.0;
      opposite.pitch = -1.0;
      opposite.yaw = -1.0;
      EXPECT_EQ(ShapeStick(s, opposite), -s.max_rate_radps);
    }
  }
}

TEST(ShapeStick, EachAxisUsesItsOwnStickAndRate) {
  const StickShaping s = TestShaping(0.0, 0.0);
  StickInput in;
  in.roll = 0.5;
  in.pitch = -0.25;
  in.yaw = 1.0;
  in.throttle = 1.0;  // not a rate
  // Linear shaping without dead zone: command = stick * rate, exactly.
  EXPECT_EQ(ShapeStick(s, in), math::Vec3(0.5 * 3.0, -0.25 * 0.5, 0.05));
}

TEST(ShapeStick, IsOddInTheStick) {
  const StickShaping s = TestShaping(0.03, 0.3);
  for (double x = 0.0; x <= 1.0; x += 0.0137) {
    StickInput plus, minus;
    plus.roll = x;
    plus.pitch = x;
    plus.yaw = x;
    minus.roll = -x;
    minus.pitch = -x;
    minus.yaw = -x;
    EXPECT_EQ(ShapeStick(s, minus), -ShapeStick(s, plus)) << x;
  }
}

TEST(ShapeStick, IsMonotonicAcrossTheWholeTravel) {
  for (const double expo : {0.0, 0.3, 1.0}) {
    const StickShaping s = TestShaping(0.03, expo);
    double previous_x = -1.0;
    double previous = Roll(s, previous_x);
    for (int i = 1; i <= 2000; ++i) {
      const double x = -1.0 + i * 0.001;
      const double now = Roll(s, x);
      // Flat (zero) while both samples are inside the dead zone; strictly increasing
      // otherwise, where the slope is at least (1 - expo) / (1 - dead zone) > 0 or, for
      // expo 1, 3 t^2 > 0.
      if (std::fabs(x) <= s.dead_zone && std::fabs(previous_x) <= s.dead_zone) {
        EXPECT_EQ(now, previous) << expo << " " << x;
      } else {
        EXPECT_GT(now, previous) << expo << " " << x;
      }
      previous_x = x;
      previous = now;
    }
  }
}

TEST(ShapeStick, FollowsTheExpoCurveOnTheRescaledTravel) {
  const double dead_zone = 0.03, expo = 0.3;
  const StickShaping s = TestShaping(dead_zone, expo);
  for (double x = 0.05; x <= 1.0; x += 0.05) {
    const double t = (x - dead_zone) / (1.0 - dead_zone);
    const double expected = (1.0 - expo) * t + expo * t * t * t;
    StickInput in;
    in.roll = x;
    in.pitch = -x;
    in.yaw = x;
    const math::Vec3 out = ShapeStick(s, in);
    // Same formula evaluated independently: a few ulps of rounding at most.
    constexpr double kRounding = 1e-15;
    EXPECT_NEAR(out.x(), expected * s.max_rate_radps.x(), kRounding * s.max_rate_radps.x()) << x;
    EXPECT_NEAR(out.y(), -expected * s.max_rate_radps.y(), kRounding * s.max_rate_radps.y()) << x;
    EXPECT_NEAR(out.z(), expected * s.max_rate_radps.z(), kRounding * s.max_rate_radps.z()) << x;
  }
  // Half stick with expo is softer than linear: the curve lies below the straight line
  // (1 - e) t + e t^3 < t for 0 < t < 1.
  const double half = Roll(s, 0.5);
  const double linear = Roll(TestShaping(dead_zone, 0.0), 0.5);
  EXPECT_LT(half, linear);
}

}  // namespace
}  // namespace sortie::control
