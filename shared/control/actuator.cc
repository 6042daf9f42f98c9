#include "shared/control/actuator.h"

#include <cmath>

namespace sortie::control {

ActuatorStep MakeActuatorStep(const ActuatorLimits& limits, double dt_s) {
  return {std::exp(-dt_s / limits.time_constant_s), limits.rate_limit_radps * dt_s, limits.position_limit_rad};
}

ActuatorUpdate StepActuator(const ActuatorStep& step, double position, double command) {
  ActuatorUpdate out;
  const double lagged = command + (position - command) * step.decay;
  double change = lagged - position;
  if (std::fabs(change) > step.max_change_rad) {
    change = std::copysign(step.max_change_rad, change);
    out.rate_limited = true;
  }
  out.position_rad = position + change;
  if (std::fabs(out.position_rad) > step.position_limit_rad) {
    out.position_rad = std::copysign(step.position_limit_rad, out.position_rad);
    out.position_limited = true;
  }
  return out;
}

}  // namespace sortie::control
