// The actuator limiter under random and adversarial targets (NaN, ±inf, ±1e300,
// alternating extremes, random step lengths): never out of range, never faster than
// its speed limit, never a velocity change beyond accel·dt; and on a fixed reachable
// target it settles without passing it.
#include "shared/motion/actuator_limiter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace sortie::motion {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A linear actuator (0.40..0.50 m, 0.1 m/s, 2 m/s²) and a servo (±1 rad, 6 rad/s,
// 100 rad/s²).
const ActuatorLimits kLimits[] = {{0.40, 0.50, 0.1, 2.0}, {-1.0, 1.0, 6.0, 100.0}};

ActuatorCommand Command(double a, double b) {
  ActuatorCommand c;
  c.value = {a, b};
  c.count = 2;
  return c;
}

// Checks each step against the limits. The command is computed as x + v·dt and the
// velocity read back as its change over dt, so both carry rounding of a few ulps of x
// over dt: with x ≤ 1 and dt ≥ 0.5 ms that is < 1e-12 in velocity. Bounds are relative
// 1e-9 plus 1e-12 absolute.
class Checker {
 public:
  explicit Checker(const ActuatorLimiter& limiter)
      : previous_(limiter.command()), previous_velocity_{} {}

  void Check(const ActuatorLimiter& limiter, double dt) {
    const ActuatorCommand& now = limiter.command();
    for (std::size_t i = 0; i < limiter.count(); ++i) {
      const ActuatorLimits& l = kLimits[i];
      ASSERT_TRUE(std::isfinite(now.value[i]));
      ASSERT_GE(now.value[i], l.min);
      ASSERT_LE(now.value[i], l.max);
      const double v = (now.value[i] - previous_.value[i]) / dt;
      ASSERT_LE(std::abs(v), l.max_speed * (1 + 1e-9) + 1e-12) << "actuator " << i;
      const double dv = std::abs(v - previous_velocity_[i]);
      worst_accel_ratio_ = std::max(worst_accel_ratio_, dv / (l.max_accel * dt));
      ASSERT_LE(dv, l.max_accel * dt * (1 + 1e-9) + 1e-12) << "actuator " << i;
      ASSERT_NEAR(limiter.velocity()[i], v, 1e-12);
      previous_velocity_[i] = v;
    }
    previous_ = now;
  }
  double worst_accel_ratio() const { return worst_accel_ratio_; }

 private:
  ActuatorCommand previous_;
  std::array<double, kMaxActuators> previous_velocity_;
  double worst_accel_ratio_ = 0.0;
};

TEST(ActuatorLimiter, RandomAndAdversarialTargetsStayWithinLimits) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> dt_s(0.0005, 0.02);
  const double nasty[] = {kNaN, kInf, -kInf, 1e300, -1e300, 0.0, 0.45};
  ActuatorLimiter limiter(kLimits, Command(0.45, 0.0));
  Checker checker(limiter);
  for (int n = 0; n < 50000; ++n) {
    ActuatorCommand target;
    target.count = 2;
    for (std::size_t i = 0; i < 2; ++i) {
      const ActuatorLimits& l = kLimits[i];
      const double pick = unit(rng);
      if (pick < 0.2)
        target.value[i] = nasty[rng() % std::size(nasty)];
      else if (pick < 0.3)
        target.value[i] = (n / 7) % 2 ? l.max + 1.0 : l.min - 1.0;  // alternating extremes
      else
        target.value[i] = l.min + (l.max - l.min) * (2.0 * unit(rng) - 0.5);  // half out of range
    }
    // Now and then a command with fewer actuators: the missing one holds.
    if (n % 101 == 0) target.count = 1;
    const double dt = dt_s(rng);
    limiter.Step(target, dt);
    checker.Check(limiter, dt);
    if (testing::Test::HasFatalFailure()) return;
  }
  std::printf("limiter random: worst |dv| / (accel dt) = %.12f\n", checker.worst_accel_ratio());
}

TEST(ActuatorLimiter, AlternatingExtremesEveryStep) {
  for (int period : {1, 2, 3, 17, 200}) {
    ActuatorLimiter limiter(kLimits, Command(0.40, -1.0));
    Checker checker(limiter);
    for (int n = 0; n < 5000; ++n) {
      const bool high = (n / period) % 2 == 0;
      limiter.Step(Command(high ? 1e300 : -1e300, high ? kInf : -kInf), 0.001);
      checker.Check(limiter, 0.001);
      if (testing::Test::HasFatalFailure()) return;
    }
  }
}

TEST(ActuatorLimiter, SettlesOnAReachableTargetWithoutOvershoot) {
  // From rest at 0.40 m to 0.48 m at 1 ms steps: accelerate to 0.1 m/s (in 0.05 s,
  // 2.5 mm), cruise, brake at 2 m/s² (2.5 mm): about 0.08/0.1 + 0.1/2 = 0.85 s.
  ActuatorLimiter limiter(kLimits, Command(0.40, 0.5));
  Checker checker(limiter);
  const ActuatorCommand target = Command(0.48, -0.3);
  int settled_at = -1;
  for (int n = 1; n <= 2000; ++n) {
    limiter.Step(target, 0.001);
    checker.Check(limiter, 0.001);
    ASSERT_LE(limiter.command().value[0], 0.48);  // never past the target
    ASSERT_GE(limiter.command().value[1], -0.3);
    if (settled_at < 0 && std::abs(limiter.command().value[0] - 0.48) < 1e-12 &&
        std::abs(limiter.command().value[1] + 0.3) < 1e-12)
      settled_at = n;
  }
  ASSERT_GT(settled_at, 0);
  // Within a few steps of the bang-coast-bang time of the slower actuator (0.85 s).
  EXPECT_LT(settled_at, 870);
  EXPECT_GT(settled_at, 840);
  EXPECT_NEAR(limiter.velocity()[0], 0.0, 1e-9);
  EXPECT_NEAR(limiter.velocity()[1], 0.0, 1e-9);
  std::printf("limiter settled in %d steps of 1 ms\n", settled_at);
}

TEST(ActuatorLimiter, ANonFiniteTargetBrakesToRestAndHolds) {
  ActuatorLimiter limiter(kLimits, Command(0.40, -1.0));
  Checker checker(limiter);
  for (int n = 0; n < 200; ++n) {  // up to full speed
    limiter.Step(Command(0.50, 1.0), 0.001);
    checker.Check(limiter, 0.001);
  }
  ASSERT_NEAR(limiter.velocity()[0], 0.1, 1e-12);
  double speed = limiter.velocity()[0];
  for (int n = 0; n < 200; ++n) {
    limiter.Step(Command(kNaN, kInf), 0.001);
    checker.Check(limiter, 0.001);
    ASSERT_LE(limiter.velocity()[0], speed + 1e-15);  // only slowing
    ASSERT_GE(limiter.velocity()[0], 0.0);
    speed = limiter.velocity()[0];
  }
  EXPECT_EQ(limiter.velocity()[0], 0.0);
  const double held = limiter.command().value[0];
  limiter.Step(Command(kNaN, kNaN), 0.001);
  EXPECT_EQ(limiter.command().value[0], held);
}

TEST(ActuatorLimiter, StartIsClampedAndABadStepLengthChangesNothing) {
  ActuatorLimiter limiter(kLimits, Command(7.0, kNaN));
  EXPECT_EQ(limiter.command().value[0], 0.50);
  EXPECT_EQ(limiter.command().value[1], 0.0);  // middle of the range
  EXPECT_EQ(limiter.velocity()[0], 0.0);
  for (double dt : {0.0, -0.001, kNaN, kInf}) {
    limiter.Step(Command(0.40, 1.0), dt);
    EXPECT_EQ(limiter.command().value[0], 0.50);
    EXPECT_EQ(limiter.command().value[1], 0.0);
  }
}

}  // namespace
}  // namespace sortie::motion
