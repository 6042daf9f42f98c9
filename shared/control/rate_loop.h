// The angular-rate loop every Sortie aircraft flies: a reference model shapes the
// pilot's rate command, and the desired angular acceleration
//   nu = omega_ref' + Kp (omega_ref - omega) + Ki integral(omega_ref - omega)
// (command feed-forward plus PI on the rate error) is turned into the moment that
// produces it by inverting the rigid-body moment equation:
//   M_req = J nu + omega x (J omega + h).
// With M_req realised, the error e = omega_ref - omega obeys e'' + Kp e' + Ki e = 0 per
// axis: linear, and asymptotically stable for Kp, Ki > 0 (docs/FLIGHT_CONTROL.md shows
// the gains and the margin left for the actuators). Each type then allocates M_req to
// its effectors. Pure functions; any thread may call them.
#pragma once

#include "shared/dynamics/rigid_body.h"
#include "shared/math/types.h"

namespace sortie::control {

struct RateLoopGains {
  math::Vec3 kp_per_s = math::Vec3::Zero();              // per axis (p, q, r)
  math::Vec3 ki_per_s2 = math::Vec3::Zero();
  math::Vec3 reference_time_constant_s = math::Vec3::Ones();
};

// The loop's gains prepared for one fixed step length.
struct RateLoop {
  RateLoopGains gains;
  math::Vec3 reference_decay = math::Vec3::Zero();  // exp(-dt / tau_ref) per axis
  double dt_s = 0.0;
};

RateLoop MakeRateLoop(const RateLoopGains& gains, double dt_s);

// The loop's memory: reference-model output and the error integral (per axis).
struct RateLoopState {
  math::Vec3 reference_radps = math::Vec3::Zero();
  math::Vec3 error_integral_rad = math::Vec3::Zero();
};

struct RateLoopOutput {
  math::Vec3 reference_radps = math::Vec3::Zero();        // omega_ref at this step
  math::Vec3 reference_rate_radps2 = math::Vec3::Zero();  // omega_ref' (feed-forward)
  math::Vec3 error_radps = math::Vec3::Zero();            // omega_ref - omega
  math::Vec3 desired_acceleration_radps2 = math::Vec3::Zero();  // nu
  math::Vec3 required_moment_nm = math::Vec3::Zero();    // M_req about the c.g., body axes
};

// The required moment at this step, for body rates `omega` and pilot command `command`.
RateLoopOutput ComputeRateLoop(const RateLoop& loop, const dynamics::MassProperties& mass,
                               const RateLoopState& state, const math::Vec3& omega_radps,
                               const math::Vec3& command_radps);

// Advances the loop's memory by one step: the reference model moves towards the
// command (exact solution of the first-order filter), and the error integral grows on
// every axis that is not frozen. Anti-windup: the caller freezes an axis whose
// effector saturated in the direction that would deepen the saturation.
void AdvanceRateLoop(const RateLoop& loop, const RateLoopOutput& output, const math::Vec3& command_radps,
                     const bool frozen[3], RateLoopState& state);

}  // namespace sortie::control
