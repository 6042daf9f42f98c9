#include "shared/motion/actuator_limiter.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sortie::motion {
namespace {

// The largest speed toward a target `distance` away (>= 0) that can still stop there
// at `accel` after moving for dt at that speed: the positive root of
// v² + 2·accel·dt·v = 2·accel·distance. For a small distance it is distance/dt less a
// term in distance², so the remaining distance shrinks quadratically as it settles.
double StoppingSpeed(double distance, double accel, double dt) {
  const double a_dt = accel * dt;
  return std::sqrt(a_dt * a_dt + 2.0 * accel * distance) - a_dt;
}

}  // namespace

ActuatorLimiter::ActuatorLimiter(std::span<const ActuatorLimits> limits,
                                 const ActuatorCommand& start) {
  assert(limits.size() <= kMaxActuators);
  const std::size_t n = std::min(limits.size(), kMaxActuators);
  command_.count = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    limits_[i] = limits[i];
    const ActuatorLimits& l = limits_[i];
    assert(l.min < l.max && l.max_speed > 0.0 && l.max_accel > 0.0);
    const double s = i < start.count ? start.value[i] : 0.5 * (l.min + l.max);
    command_.value[i] = std::isfinite(s) ? std::clamp(s, l.min, l.max) : 0.5 * (l.min + l.max);
  }
}

const ActuatorCommand& ActuatorLimiter::Step(const ActuatorCommand& target, double dt_s) {
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) return command_;
  for (std::size_t i = 0; i < command_.count; ++i) {
    const ActuatorLimits& l = limits_[i];
    const double x = command_.value[i];
    const double v = velocity_[i];
    const double a_dt = l.max_accel * dt_s;
    const double goal = i < target.count ? target.value[i] : std::nan("");

    double v_new;
    if (std::isfinite(goal)) {
      const double error = std::clamp(goal, l.min, l.max) - x;
      const double speed = std::min(l.max_speed, StoppingSpeed(std::abs(error), l.max_accel, dt_s));
      v_new = std::clamp(std::copysign(speed, error), v - a_dt, v + a_dt);
    } else {
      // Hold: brake to rest.
      v_new = v > 0.0 ? std::max(0.0, v - a_dt) : std::min(0.0, v + a_dt);
    }

    // The stopping bound keeps x in range in exact arithmetic; the clamp catches rounding.
    const double x_new = std::clamp(x + v_new * dt_s, l.min, l.max);
    command_.value[i] = x_new;
    velocity_[i] = (x_new - x) / dt_s;
  }
  return command_;
}

}  // namespace sortie::motion
