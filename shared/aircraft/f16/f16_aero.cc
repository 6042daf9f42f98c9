#include "shared/aircraft/f16/f16_aero.h"

#include <cmath>

namespace sortie::aircraft {

std::uint64_t F16EnvelopeFlags(double alpha_deg, double beta_deg) {
  std::uint64_t flags = 0;
  if (alpha_deg < kAlphaAxisDeg.Min()) flags |= kAlphaBelowTables;
  if (alpha_deg > kAlphaAxisDeg.Max()) flags |= kAlphaAboveTables;
  if (std::fabs(beta_deg) > kAbsBetaAxisDeg.Max()) flags |= kBetaBeyondTables;
  return flags;
}

F16SurfaceTerms F16PrepareSurfaces(const F16Model& model, double elevator_deg, double aileron_deg,
                                   double rudder_deg) {
  const F16AeroConstants& k = model.data.aero_constants;
  F16SurfaceTerms t;
  t.elevator_deg = elevator_deg;
  t.aileron_deg = aileron_deg;
  t.rudder_deg = rudder_deg;
  t.aileron_norm = aileron_deg / k.aileron_norm_deg;
  t.rudder_norm = rudder_deg / k.rudder_norm_deg;
  t.elevator = tables::Locate(kElevatorAxisDeg, elevator_deg);
  t.cy_surfaces = k.cy_aileron * t.aileron_norm + k.cy_rudder * t.rudder_norm;
  t.cz_elevator = k.cz_elevator * (elevator_deg / kF16CzElevatorNormDeg);
  return t;
}

F16Coefficients F16AeroCoefficients(const F16Model& model, const F16AeroInput& in,
                                    const F16SurfaceTerms& surfaces) {
  const F16AeroTables& t = model.data.aero;
  const F16AeroConstants& k = model.data.aero_constants;
  const F16MassData& m = model.data.mass;

  // Locate each independent variable once; the tables on one axis share its position.
  const tables::AxisPosition alpha = tables::Locate(kAlphaAxisDeg, in.alpha_deg);
  const tables::AxisPosition& elevator = surfaces.elevator;
  const tables::AxisPosition abs_beta = tables::Locate(kAbsBetaAxisDeg, std::fabs(in.beta_deg));
  const tables::AxisPosition beta = tables::Locate(kBetaAxisDeg, in.beta_deg);
  // Cl0 and Cn0 are tabulated for positive beta and odd in beta (sign(0) = +1, as in
  // the reference; both are zero there anyway).
  const double beta_sign = in.beta_deg < 0.0 ? -1.0 : 1.0;

  const double da = surfaces.aileron_norm;
  const double dr = surfaces.rudder_norm;
  const double beta_ratio = in.beta_deg / k.cz_beta_scale_deg;

  using P = F16PackedAero;
  const auto by_elevator = model.packed.by_alpha_elevator.At(alpha, elevator);
  const auto by_abs_beta = model.packed.by_alpha_abs_beta.At(alpha, abs_beta);
  const auto by_beta = model.packed.by_alpha_beta.At(alpha, beta);

  F16Coefficients c;
  c.cx = by_elevator[P::kCx];
  c.cy = k.cy_beta_per_deg * in.beta_deg + surfaces.cy_surfaces;
  c.cz = t.cz.At(alpha) * (1.0 - beta_ratio * beta_ratio) + surfaces.cz_elevator;
  c.cl = by_abs_beta[P::kCl] * beta_sign + by_beta[P::kDlda] * da + by_beta[P::kDldr] * dr;
  c.cm = by_elevator[P::kCm];
  c.cn = by_abs_beta[P::kCn] * beta_sign + by_beta[P::kDnda] * da + by_beta[P::kDndr] * dr;

  // Rate damping with the non-dimensional rates.
  const auto d = t.damping.AllAt(alpha);
  const double half_per_v = 0.5 / in.airspeed_mps;
  const double b2v = model.span_m * half_per_v;
  const double cq = model.chord_m * in.q_radps * half_per_v;
  c.cx += cq * d[kCXq];
  c.cy += b2v * (d[kCYr] * in.r_radps + d[kCYp] * in.p_radps);
  c.cz += cq * d[kCZq];
  c.cl += b2v * (d[kClr] * in.r_radps + d[kClp] * in.p_radps);
  // Moment transfer from the tables' reference point to the c.g., with the totals of
  // CZ and CY (damping included), exactly as the reference orders it.
  c.cm += cq * d[kCmq] + c.cz * (m.xcg_ref - model.xcg);
  c.cn += b2v * (d[kCnr] * in.r_radps + d[kCnp] * in.p_radps) -
          c.cy * (m.xcg_ref - model.xcg) * model.chord_m / model.span_m;
  return c;
}

}  // namespace sortie::aircraft
