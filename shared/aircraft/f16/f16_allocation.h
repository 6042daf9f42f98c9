// Control allocation of the F-16: the surface commands that produce required roll,
// pitch and yaw moment coefficients at the current flight condition, within the
// surface limits. Pure and allocation-free; any thread may call it.
//
//  * Elevator from the pitching-moment equation
//      g(el) = Cm0(alpha, el) + cq Cmq + CZ(alpha, beta, el, q) (xcg_ref - xcg) - Cm_req = 0,
//    non-linear in el through the tables (and the c.g. term, since CZ has -0.19 el/25).
//    At fixed alpha, beta and q, g is piecewise linear in el with kinks only at the
//    table's breakpoints (-12, 0, 12 deg; beyond +-12 the end segments extrapolate). So
//    the root is bracketed by bisection over those segments and then solved exactly
//    within its segment: the limit a bisection on el converges to, in one step. With
//    several roots, the one nearest the present elevator wins (no jumps); with none,
//    the segment end where |g| is smallest (a limit, or the +12 deg kink where Cm0 is
//    not monotonic in el at high alpha), flagged saturated.
//  * Aileron and rudder from the roll and yaw equations, linear in both at the current
//    alpha and beta (2x2, Cramer). If one exceeds its limit it is clipped and the other
//    is re-solved from its own axis's equation with the clipped one fixed, then clipped.
#pragma once

#include "shared/aircraft/f16/f16_model.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

struct F16AllocationInput {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  math::Vec3 omega_body_radps = math::Vec3::Zero();
  double airspeed_mps = 0.0;  // > 0 (for the non-dimensional rates)
  math::Vec3 required_coefficients = math::Vec3::Zero();  // (Cl, Cm, Cn) about the c.g.
  double present_elevator_deg = 0.0;  // picks among several roots
};

struct F16Allocation {
  double elevator_deg = 0.0, aileron_deg = 0.0, rudder_deg = 0.0;  // within the limits
  bool elevator_saturated = false, aileron_saturated = false, rudder_saturated = false;
  // Achieved minus required (Cl, Cm, Cn) with these surfaces: zero (to rounding) unless
  // a surface saturated.
  math::Vec3 coefficient_shortfall = math::Vec3::Zero();
};

F16Allocation AllocateF16(const F16Model& model, const F16AllocationInput& in);

}  // namespace sortie::aircraft
