// Moves each actuator of a platform toward its newest target within its range, speed
// and acceleration, so that whatever the cueing asks (NaN, infinities, jumps between the
// extremes) the command sent to the hardware is one the hardware can follow. One
// limiter per platform, used by one thread (the motion loop); it allocates nothing and
// returns references to its own state, valid until the next Step().
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "shared/motion/platform_geometry.h"
#include "shared/motion/platform_pose.h"

namespace sortie::motion {

class ActuatorLimiter {
 public:
  // Starts at `start` (e.g. Solve() of the neutral pose) at rest. A start value outside
  // its range is clamped into it; a non-finite one starts at the middle of the range.
  // Pre: limits.size() <= kMaxActuators; each limit finite with min < max and positive
  // speed and acceleration (what Validate() checks).
  ActuatorLimiter(std::span<const ActuatorLimits> limits, const ActuatorCommand& start);

  // Advances every actuator by dt_s toward `target` (clamped into its range) and returns
  // the new command. Each actuator's velocity v (its change over dt) is the largest
  // toward the target with |v| <= max_speed, |v - v_before| <= max_accel·dt and
  //   v² + 2·max_accel·dt·v <= 2·max_accel·distance,
  // i.e. after this step it can still stop at the target at max_accel: it never passes
  // a target it was heading for, and it settles on a fixed one. When the target turns
  // back it brakes at max_accel. A non-finite target, or one missing because
  // target.count is smaller, holds that actuator: it brakes to rest at max_accel.
  // Whatever the input the command stays in range and its change and its velocity's
  // change stay within max_speed·dt and max_accel·dt (up to rounding).
  // A non-finite or non-positive dt_s changes nothing.
  const ActuatorCommand& Step(const ActuatorCommand& target, double dt_s);

  const ActuatorCommand& command() const { return command_; }
  // Each actuator's velocity over the last step (m/s or rad/s), count() of them.
  const std::array<double, kMaxActuators>& velocity() const { return velocity_; }
  std::size_t count() const { return command_.count; }

 private:
  std::array<ActuatorLimits, kMaxActuators> limits_{};
  ActuatorCommand command_;
  std::array<double, kMaxActuators> velocity_{};
};

}  // namespace sortie::motion
