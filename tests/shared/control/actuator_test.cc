// The surface actuator: an exact first-order lag while unconstrained, never faster than
// its rate limit nor beyond its position limit, and flags that say exactly when a limit
// acted. Checked with the F-16's elevator, aileron and rudder.
#include "shared/control/actuator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "shared/math/units.h"

namespace sortie::control {
namespace {

using units::DegToRad;

constexpr double kDt = 1e-3;  // the simulation's 1 kHz step
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The F-16's actuators (shared/aircraft/f16/data/model_constants.csv).
// The spacing of doubles at x (x >= 0).
double Ulp(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()) - x; }

struct NamedActuator {
  std::string name;
  ActuatorLimits limits;
};

NamedActuator F16Actuator(int i) {
  constexpr double kTau = 0.0495;
  const double rate_deg_s[3] = {60.0, 80.0, 120.0};
  const double limit_deg[3] = {25.0, 21.5, 30.0};
  const char* names[3] = {"elevator", "aileron", "rudder"};
  return {names[i], {kTau, DegToRad(rate_deg_s[i]), DegToRad(limit_deg[i])}};
}

TEST(Actuator, MakeActuatorStepPreparesDecayRateAndLimit) {
  for (int i = 0; i < 3; ++i) {
    const NamedActuator a = F16Actuator(i);
    SCOPED_TRACE(a.name);
    const ActuatorStep step = MakeActuatorStep(a.limits, kDt);
    EXPECT_EQ(step.decay, std::exp(-kDt / 0.0495));
    EXPECT_EQ(step.max_change_rad, a.limits.rate_limit_radps * kDt);
    EXPECT_EQ(step.position_limit_rad, a.limits.position_limit_rad);
  }
}

TEST(Actuator, SmallStepFollowsTheExactFirstOrderSolution) {
  for (int i = 0; i < 3; ++i) {
    const NamedActuator a = F16Actuator(i);
    SCOPED_TRACE(a.name);
    const ActuatorStep step = MakeActuatorStep(a.limits, kDt);
    // 1 deg: the first step's change, 1 deg (1 - exp(-dt/tau)) = 0.020 deg, is below
    // every rate limit's 0.06..0.12 deg per step, so nothing limits the lag.
    const double command = DegToRad(1.0);
    double position = 0.0;
    constexpr int kSteps = 300;  // 6 time constants
    for (int n = 1; n <= kSteps; ++n) {
      const ActuatorUpdate u = StepActuator(step, position, command);
      ASSERT_FALSE(u.rate_limited) << n;
      ASSERT_FALSE(u.position_limited) << n;
      position = u.position_rad;
      const double exact = command * (1.0 - std::exp(-n * kDt / 0.0495));
      // Each step rounds the update (a few eps of the command) and the product of n
      // rounded decays departs from exp(-n dt / tau) by about n eps: 4 n eps of the
      // command bounds both. A first-order integration error would be 1e-2 of it.
      EXPECT_NEAR(position, exact, 4.0 * n * kEps * command) << n;
    }
  }
}

TEST(Actuator, NeverMovesFasterThanItsRateLimit) {
  for (int i = 0; i < 3; ++i) {
    const NamedActuator a = F16Actuator(i);
    SCOPED_TRACE(a.name);
    const ActuatorStep step = MakeActuatorStep(a.limits, kDt);
    const double limit = a.limits.position_limit_rad;
    // Full-travel reversals, both ways, and a step from centre.
    const double starts[] = {-limit, limit, 0.0};
    const double commands[] = {limit, -limit, 0.9 * limit};
    for (int c = 0; c < 3; ++c) {
      double position = starts[c];
      int limited_steps = 0;
      for (int n = 0; n < 1000; ++n) {
        const ActuatorUpdate u = StepActuator(step, position, commands[c]);
        // The change applied is at most max_change exactly; storing position + change
        // rounds the sum to the position's last bit, so the difference read back may
        // exceed it by that one rounding (half an ulp of the position, 3e-17 rad at
        // 0.4 rad: 3e-14 of a step's travel). Any real overshoot is far larger.
        const double rounding =
            0.5 * Ulp(std::fmax(std::fabs(position), std::fabs(u.position_rad)));
        EXPECT_LE(std::fabs(u.position_rad - position), step.max_change_rad + rounding)
            << c << " " << n;
        if (u.rate_limited) ++limited_steps;
        position = u.position_rad;
      }
      // The rate limit held for most of the travel: at 60 deg/s the elevator needs
      // 50 deg / 60 deg/s = 0.83 s for the full reversal, less the last 3 deg of lag.
      EXPECT_GT(limited_steps, 100) << c;
    }
  }
}

TEST(Actuator, RateLimitedFlagIsSetExactlyWhenTheRateLimitActs) {
  for (int i = 0; i < 3; ++i) {
    const NamedActuator a = F16Actuator(i);
    SCOPED_TRACE(a.name);
    const ActuatorStep step = MakeActuatorStep(a.limits, kDt);
    // The lag's change from p towards c is (c - p)(1 - decay); the limit acts when it
    // exceeds max_change, i.e. beyond a distance of max_change / (1 - decay) (3.0, 4.0
    // and 6.0 deg). Distances 1 % either side of it are far from rounding's reach.
    const double threshold = step.max_change_rad / (1.0 - step.decay);
    for (const double position : {DegToRad(-10.0), 0.0, DegToRad(7.0)}) {
      for (const double sign : {-1.0, 1.0}) {
        for (const double factor : {0.1, 0.5, 0.99, 1.01, 1.5, 3.0}) {
          const double command = position + sign * factor * threshold;
          const ActuatorUpdate u = StepActuator(step, position, command);
          EXPECT_EQ(u.rate_limited, factor > 1.0) << position << " " << sign << " " << factor;
          EXPECT_FALSE(u.position_limited);
          if (u.rate_limited) {
            // At the limit the surface moves by exactly max_change towards the command.
            EXPECT_EQ(u.position_rad, position + sign * step.max_change_rad);
          } else {
            // Otherwise it is the exact lag, to the rounding of position + change (a
            // few ulps of the position).
            EXPECT_DOUBLE_EQ(u.position_rad, command + (position - command) * step.decay);
          }
        }
      }
    }
  }
}

TEST(Actuator, NeverGoesBeyondItsPositionLimit) {
  for (int i = 0; i < 3; ++i) {
    const NamedActuator a = F16Actuator(i);
    SCOPED_TRACE(a.name);
    const ActuatorStep step = MakeActuatorStep(a.limits, kDt);
    const double limit = a.limits.position_limit_rad;
    for (const double command : {1.6 * limit, -1.6 * limit, 1e6, -1e6}) {
      double position = 0.0;
      bool reached = false;
      for (int n = 0; n < 2000; ++n) {
        const ActuatorUpdate u = StepActuator(step, position, command);
        ASSERT_LE(std::fabs(u.position_rad), limit) << command << " " << n;
        if (std::fabs(position) + step.max_change_rad < limit) {
          // One step's travel cannot reach the limit yet: nothing to clip.
          EXPECT_FALSE(u.position_limited) << command << " " << n;
        }
        if (u.position_limited) {
          // Clipped to the limit on the command's side, exactly.
          EXPECT_EQ(u.position_rad, std::copysign(limit, command)) << command << " " << n;
        }
        if (reached) {
          // Held at the limit while the command lies beyond it: flagged every step.
          EXPECT_TRUE(u.position_limited) << command << " " << n;
        }
        reached = reached || u.position_limited;
        position = u.position_rad;
      }
      // Two seconds are enough to get there (at most 1.6 * 30 deg at 60 deg/s), and it
      // is held exactly at the limit on the command's side.
      EXPECT_TRUE(reached) << command;
      EXPECT_EQ(position, std::copysign(limit, command)) << command;
    }
  }
}

TEST(Actuator, ReturnsTowardsZeroMonotonicallyWithoutOvershoot) {
  for (int i = 0; i < 3; ++i) {
    const NamedActuator a = F16Actuator(i);
    SCOPED_TRACE(a.name);
    const ActuatorStep step = MakeActuatorStep(a.limits, kDt);
    for (const double start_deg : {20.0, -20.0, 2.0, -0.5}) {
      double position = DegToRad(start_deg);
      for (int n = 0; n < 1000; ++n) {
        const double next = StepActuator(step, position, 0.0).position_rad;
        // Closer every step, and never across zero (the exact lag only approaches it).
        ASSERT_LT(std::fabs(next), std::fabs(position)) << start_deg << " " << n;
        ASSERT_GT(next * std::copysign(1.0, start_deg), 0.0) << start_deg << " " << n;
        position = next;
      }
      // After 1 s: at most 0.33 s at the rate limit, then at least 0.67 s = 13.5 time
      // constants of lag from 3..6 deg, which leaves below 6 deg * exp(-13.5) = 8e-6
      // deg. 1e-4 deg allows for the exact rate-limited duration.
      EXPECT_LT(std::fabs(position), DegToRad(1e-4)) << start_deg;
    }
  }
}

}  // namespace
}  // namespace sortie::control
