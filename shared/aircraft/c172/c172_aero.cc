#include "shared/aircraft/c172/c172_aero.h"

#include <algorithm>
#include <cmath>

#include "shared/math/units.h"

namespace sortie::aircraft {

C172SurfaceTerms C172PrepareSurfaces(const C172Model& model, double elevator_rad,
                                     double aileron_rad, double rudder_rad, double flap_rad) {
  const C172AeroTables& t = model.data.tables;
  C172SurfaceTerms s;
  s.elevator_rad = elevator_rad;
  s.aileron_rad = aileron_rad;
  s.rudder_rad = rudder_rad;
  // The flap tables are printed in degrees.
  s.flap_deg = units::RadToDeg(flap_rad);
  s.cl_flap = t.cl_flap.At(s.flap_deg);
  s.cd_flap = t.cd_flap.At(s.flap_deg);
  s.cm_flap = t.cm_flap.At(s.flap_deg);
  s.cd_wbh_flap = t.cd_wbh.columns.Locate(s.flap_deg);
  s.cy_beta_flap = t.cy_beta.columns.Locate(s.flap_deg);
  s.cy_p_flap = t.cy_p.columns.Locate(s.flap_deg);
  s.cy_r_flap = t.cy_r.columns.Locate(s.flap_deg);
  s.cl_r_flap = t.cl_roll_r.columns.Locate(s.flap_deg);
  return s;
}

C172Aero C172Aerodynamics(const C172Model& model, const C172AeroInput& in,
                          const C172SurfaceTerms& s) {
  const C172AeroTables& t = model.data.tables;
  const C172AeroDerivatives& d = model.data.aero;
  const double alpha = in.alpha_rad, beta = in.beta_rad;
  const double p = in.omega_body_radps.x(), q = in.omega_body_radps.y(),
               r = in.omega_body_radps.z();
  const double inverse_v = 1.0 / in.airspeed_mps;
  const double half_b_over_v = 0.5 * model.span_m * inverse_v;
  const double half_c_over_v = 0.5 * model.chord_m * inverse_v;

  C172Aero a;
  // Out of ground effect (above the tables' last height) both factors are their end
  // values; in it, the two tables share their h/b breakpoints (the loader checks).
  if (in.height_over_span >= t.k_cl_ground.axis.x.back()) {
    a.k_cl_ground = t.k_cl_ground.y.back();
    a.k_cd_ground = t.k_cd_ground.y.back();
  } else {
    const BreakpointPosition ground = t.k_cl_ground.axis.Locate(in.height_over_span);
    a.k_cl_ground = t.k_cl_ground.At(ground);
    a.k_cd_ground = t.k_cd_ground.At(ground);
  }

  // One location on alpha per table (their breakpoints differ).
  const BreakpointPosition alpha_cl = t.cl_wbh.rows.Locate(alpha);
  // The stall branch is 0 or 1, the columns' breakpoints (the loader checks): no search.
  const BreakpointPosition stall{0, in.stall_branch};
  const BreakpointPosition alpha_lat =
      t.cy_p.rows.Locate(alpha);  // CYp, CYr and Clr share 0..0.094 rad
  const BreakpointPosition beta_cy =
      t.cy_beta.rows.Locate(beta);  // Clb and Cnb share it (the loader checks)

  const double lift_wing = t.cl_wbh.At(alpha_cl, stall) + s.cl_flap;
  a.cl = a.k_cl_ground * lift_wing + d.cl_elevator * s.elevator_rad +
         half_c_over_v * (d.cl_alpha_dot * in.alpha_dot_radps + d.cl_q * q);
  const double trim_drag = d.cd_elevator * std::fabs(s.elevator_rad) + d.cd_beta * std::fabs(beta);
  if (model.drag_polar == C172DragPolar::kParabolic) {
    // The lift-dependent drag follows the attached branch's lift at alpha on either
    // branch (as the data's CDwbh, which ignores the branch): a stalled wing's lift
    // falls, its drag does not.
    const double attached =
        in.stall_branch == 0.0 ? lift_wing
                               : t.cl_wbh.At(alpha_cl, BreakpointPosition{0, 0.0}) + s.cl_flap;
    a.cd = model.polar_cd0 +
           a.k_cd_ground * (s.cd_flap + model.polar_k * attached * attached) + trim_drag;
  } else {
    const BreakpointPosition alpha_cd = t.cd_wbh.rows.Locate(alpha);
    a.cd = d.cd0 + a.k_cd_ground * (s.cd_flap + t.cd_wbh.At(alpha_cd, s.cd_wbh_flap)) + trim_drag;
  }
  a.cy = t.cy_beta.At(beta_cy, s.cy_beta_flap) + d.cy_aileron * s.aileron_rad +
         d.cy_rudder * s.rudder_rad +
         half_b_over_v *
             (t.cy_p.At(alpha_lat, s.cy_p_flap) * p + t.cy_r.At(alpha_lat, s.cy_r_flap) * r);
  a.c_roll = t.cl_roll_beta.At(beta_cy) +
             half_b_over_v * (d.cl_roll_p * p + t.cl_roll_r.At(alpha_lat, s.cl_r_flap) * r) +
             d.cl_roll_aileron * s.aileron_rad + d.cl_roll_rudder * s.rudder_rad;
  const double cm_free = d.cm0 + d.cm_alpha * alpha +
                         half_c_over_v * (d.cm_q * q + d.cm_alpha_dot * in.alpha_dot_radps) +
                         s.cm_flap;
  const double cn_free = t.cn_beta.At(beta_cy) + half_b_over_v * (d.cn_p * p + d.cn_r * r) +
                         d.cn_aileron * s.aileron_rad;

  const double qs = in.dynamic_pressure_pa * model.wing_area_m2;
  const double qs_tail = in.slipstream_dynamic_pressure_pa * model.wing_area_m2;
  a.lift_n = qs * a.cl;
  a.drag_n = qs * a.cd;
  a.side_n = qs * a.cy;
  const double pitch_nm =
      qs * model.chord_m * cm_free + qs_tail * model.chord_m * d.cm_elevator * s.elevator_rad;
  const double yaw_nm =
      qs * model.span_m * cn_free + qs_tail * model.span_m * d.cn_rudder * s.rudder_rad;
  a.moment_nm = math::Vec3(qs * model.span_m * a.c_roll, pitch_nm, yaw_nm);
  // The totals as coefficients on the free-stream qbar, for output; at rest there are none.
  const double tail_ratio = in.dynamic_pressure_pa > 0.0
                                ? in.slipstream_dynamic_pressure_pa / in.dynamic_pressure_pa
                                : 0.0;
  a.c_pitch = cm_free + tail_ratio * d.cm_elevator * s.elevator_rad;
  a.c_yaw = cn_free + tail_ratio * d.cn_rudder * s.rudder_rad;
  return a;
}

std::uint64_t C172EnvelopeFlags(const C172Model& model, double alpha_rad, double beta_rad) {
  const C172AeroTables& t = model.data.tables;
  std::uint64_t flags = 0;
  if (alpha_rad < t.cl_wbh.rows.x.front() || alpha_rad > t.cl_wbh.rows.x.back())
    flags |= kC172AlphaBeyondTables;
  if (beta_rad < t.cy_beta.rows.x.front() || beta_rad > t.cy_beta.rows.x.back())
    flags |= kC172BetaBeyondTables;
  return flags;
}

double C172NextStallBranch(const C172Model& model, double stall_branch, double alpha_rad) {
  if (alpha_rad > model.data.aero.alpha_stall_set_rad) return 1.0;
  if (alpha_rad < model.data.aero.alpha_stall_clear_rad) return 0.0;
  return stall_branch;
}

}  // namespace sortie::aircraft
