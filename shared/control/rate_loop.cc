#include "shared/control/rate_loop.h"

#include <cmath>

namespace sortie::control {

RateLoop MakeRateLoop(const RateLoopGains& gains, double dt_s) {
  RateLoop loop;
  loop.gains = gains;
  loop.dt_s = dt_s;
  for (int i = 0; i < 3; ++i) loop.reference_decay[i] = std::exp(-dt_s / gains.reference_time_constant_s[i]);
  return loop;
}

RateLoopOutput ComputeRateLoop(const RateLoop& loop, const dynamics::MassProperties& mass,
                               const RateLoopState& state, const math::Vec3& omega, const math::Vec3& command) {
  RateLoopOutput out;
  const RateLoopGains& g = loop.gains;
  out.reference_radps = state.reference_radps;
  out.reference_rate_radps2 = (command - state.reference_radps).cwiseQuotient(g.reference_time_constant_s);
  out.error_radps = state.reference_radps - omega;
  out.desired_acceleration_radps2 = out.reference_rate_radps2 + g.kp_per_s.cwiseProduct(out.error_radps) +
                                    g.ki_per_s2.cwiseProduct(state.error_integral_rad);
  // Dynamic inversion of J omega' + omega x (J omega + h) = M.
  const math::Vec3 momentum = mass.inertia_kg_m2 * omega + mass.rotor_momentum_body;
  out.required_moment_nm = mass.inertia_kg_m2 * out.desired_acceleration_radps2 + omega.cross(momentum);
  return out;
}

void AdvanceRateLoop(const RateLoop& loop, const RateLoopOutput& output, const math::Vec3& command,
                     const bool frozen[3], RateLoopState& state) {
  for (int i = 0; i < 3; ++i) {
    if (!frozen[i]) state.error_integral_rad[i] += output.error_radps[i] * loop.dt_s;
    state.reference_radps[i] = command[i] + (state.reference_radps[i] - command[i]) * loop.reference_decay[i];
  }
}

}  // namespace sortie::control
