#include "shared/aircraft/f16/f16_allocation.h"

#include "shared/aircraft/f16/f16_aero.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sortie::aircraft {
namespace {

// The elevator's candidate segment ends: the limits and the table's interior kinks.
constexpr int kElevatorPoints = 5;

}  // namespace

F16Allocation AllocateF16(const F16Model& model, const F16AllocationInput& in) {
  const F16AeroTables& t = model.data.aero;
  const F16AeroConstants& k = model.data.aero_constants;
  const F16MassData& m = model.data.mass;
  F16Allocation out;

  const tables::AxisPosition alpha = tables::Locate(kAlphaAxisDeg, in.alpha_deg);
  const tables::AxisPosition abs_beta = tables::Locate(kAbsBetaAxisDeg, std::fabs(in.beta_deg));
  const tables::AxisPosition beta = tables::Locate(kBetaAxisDeg, in.beta_deg);
  const double beta_sign = in.beta_deg < 0.0 ? -1.0 : 1.0;
  const auto d = t.damping.AllAt(alpha);
  const double half_per_v = 0.5 / in.airspeed_mps;
  const double b2v = model.span_m * half_per_v;
  const double cq = model.chord_m * in.omega_body_radps.y() * half_per_v;
  const double p = in.omega_body_radps.x(), r = in.omega_body_radps.z();
  const double cg_arm = m.xcg_ref - model.xcg;

  // --- Elevator. Cm0 at this alpha, as a function of el alone: blend each elevator
  // column along alpha once (exactly Table2D::At's first step), then interpolate el.
  const auto& cm = t.cm;
  std::array<double, 5> cm_at_alpha;
  for (int c = 0; c < 5; ++c)
    cm_at_alpha[c] = tables::Blend(cm.values[alpha.near][c], cm.values[alpha.far][c], alpha.weight);
  const double beta_ratio = in.beta_deg / k.cz_beta_scale_deg;
  const double cz_fixed = t.cz.At(alpha) * (1.0 - beta_ratio * beta_ratio) + cq * d[kCZq];
  const double cm_required = in.required_coefficients.y();
  const auto g = [&](double el_deg) {
    const tables::AxisPosition e = tables::Locate(kElevatorAxisDeg, el_deg);
    const double cm0 = tables::Blend(cm_at_alpha[e.near], cm_at_alpha[e.far], e.weight);
    const double cz = cz_fixed + k.cz_elevator * (el_deg / kF16CzElevatorNormDeg);
    return cm0 + cq * d[kCmq] + cz * cg_arm - cm_required;
  };
  const double el_max = model.data.limits.elevator_max_deg;
  const std::array<double, kElevatorPoints> points = {-el_max, -12.0, 0.0, 12.0, el_max};
  std::array<double, kElevatorPoints> values;
  for (int i = 0; i < kElevatorPoints; ++i) values[i] = g(points[i]);
  bool found = false;
  double best_distance = 0.0;
  for (int i = 0; i + 1 < kElevatorPoints; ++i) {
    const double ga = values[i], gb = values[i + 1];
    if (ga == 0.0 || (ga < 0.0) != (gb < 0.0)) {
      // g is linear on [points[i], points[i+1]]: its root there is exact.
      const double root = ga == gb ? points[i] : points[i] + (points[i + 1] - points[i]) * ga / (ga - gb);
      const double distance = std::fabs(root - in.present_elevator_deg);
      if (!found || distance < best_distance) {
        out.elevator_deg = root;
        best_distance = distance;
        found = true;
      }
    }
  }
  if (!found) {
    // No root: g keeps one sign, and being piecewise linear its |g| is smallest at one
    // of the points. That is a limit where Cm0 falls monotonically with el, but an
    // interior kink where it does not (alpha above about 33 deg, where Cm0 is lowest
    // near +12 deg): the limit alone would give up nose-down moment and make the
    // elevator jump to the stop as the requirement passes the curve's bottom.
    out.elevator_saturated = true;
    int best = kElevatorPoints - 1;
    for (int i = 0; i < kElevatorPoints; ++i)
      if (std::fabs(values[i]) < std::fabs(values[best])) best = i;
    out.elevator_deg = points[best];
  }
  out.elevator_deg = std::clamp(out.elevator_deg, -el_max, el_max);
  out.coefficient_shortfall.y() = g(out.elevator_deg);

  // --- Aileron and rudder: Cl = Cl_base + DLDA da + DLDR dr; Cn = Cn_base + N_a da + N_r dr,
  // with da = ail/20, dr = rdr/30 and the c.g. transfer of CY folded into N_a, N_r.
  const double yaw_arm = cg_arm * model.chord_m / model.span_m;
  using P = F16PackedAero;
  const auto by_beta = model.packed.by_alpha_beta.At(alpha, beta);
  const auto by_abs_beta = model.packed.by_alpha_abs_beta.At(alpha, abs_beta);
  const double dlda = by_beta[P::kDlda], dldr = by_beta[P::kDldr];
  const double n_a = by_beta[P::kDnda] - k.cy_aileron * yaw_arm;
  const double n_r = by_beta[P::kDndr] - k.cy_rudder * yaw_arm;
  const double cy_base = k.cy_beta_per_deg * in.beta_deg + b2v * (d[kCYr] * r + d[kCYp] * p);
  const double cl_base = by_abs_beta[P::kCl] * beta_sign + b2v * (d[kClr] * r + d[kClp] * p);
  const double cn_base = by_abs_beta[P::kCn] * beta_sign + b2v * (d[kCnr] * r + d[kCnp] * p) - cy_base * yaw_arm;
  const double need_l = in.required_coefficients.x() - cl_base;
  const double need_n = in.required_coefficients.z() - cn_base;

  const double da_max = model.data.limits.aileron_max_deg / k.aileron_norm_deg;
  const double dr_max = model.data.limits.rudder_max_deg / k.rudder_norm_deg;
  const double det = dlda * n_r - dldr * n_a;
  double da, dr;
  if (std::fabs(det) > 1e-12) {
    da = (need_l * n_r - dldr * need_n) / det;
    dr = (dlda * need_n - need_l * n_a) / det;
  } else {
    // Roll and yaw effectiveness parallel (not met inside the tables): each surface on
    // its own axis.
    da = dlda != 0.0 ? need_l / dlda : 0.0;
    dr = n_r != 0.0 ? need_n / n_r : 0.0;
  }
  // Clip the surface furthest beyond its limit first, then re-solve the other alone.
  const double over_a = std::fabs(da) / da_max, over_r = std::fabs(dr) / dr_max;
  if (over_a > 1.0 && over_a >= over_r) {
    da = std::copysign(da_max, da);
    out.aileron_saturated = true;
    if (n_r != 0.0) dr = (need_n - n_a * da) / n_r;
  } else if (over_r > 1.0) {
    dr = std::copysign(dr_max, dr);
    out.rudder_saturated = true;
    if (dlda != 0.0) da = (need_l - dldr * dr) / dlda;
  }
  if (std::fabs(da) > da_max) {
    da = std::copysign(da_max, da);
    out.aileron_saturated = true;
  }
  if (std::fabs(dr) > dr_max) {
    dr = std::copysign(dr_max, dr);
    out.rudder_saturated = true;
  }
  out.aileron_deg = da * k.aileron_norm_deg;
  out.rudder_deg = dr * k.rudder_norm_deg;
  out.coefficient_shortfall.x() = dlda * da + dldr * dr - need_l;
  out.coefficient_shortfall.z() = n_a * da + n_r * dr - need_n;
  return out;
}

}  // namespace sortie::aircraft
