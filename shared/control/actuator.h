// A control-surface actuator: first-order lag towards its command, with a rate limit and
// a position limit. Updated once per simulation step; the surface is then held through
// the step's RK4 stages. Pure functions; any thread may call them.
#pragma once

namespace sortie::control {

struct ActuatorLimits {
  double time_constant_s = 0.0;     // first-order lag
  double rate_limit_radps = 0.0;
  double position_limit_rad = 0.0;  // symmetric, +-
};

// An actuator's update for one fixed step length, prepared once (the exponential is
// not recomputed every millisecond).
struct ActuatorStep {
  double decay = 0.0;               // exp(-dt / tau)
  double max_change_rad = 0.0;      // rate limit * dt
  double position_limit_rad = 0.0;
};

ActuatorStep MakeActuatorStep(const ActuatorLimits& limits, double dt_s);

struct ActuatorUpdate {
  double position_rad = 0.0;
  bool rate_limited = false;      // the lag asked for more than the rate limit
  bool position_limited = false;  // the result was clipped to the position limit
};

// The position one step later of a first-order lag from `position` towards `command`:
// the exact solution command + (position - command) exp(-dt / tau), then the change
// limited to rate_limit dt, then the position limited. Exact for the lag itself, so the
// step adds no integration error to it; holding the surface through the step
// (zero-order hold) displaces it by at most one step's travel (0.12 deg at 120 deg/s).
ActuatorUpdate StepActuator(const ActuatorStep& step, double position_rad, double command_rad);

}  // namespace sortie::control
