// The C172's aerodynamics: the JSBSim c172p coefficient build-up (data README), with
// lift on a hysteresis between its attached and stalled branches, flaps, ground effect
// on the wing's height above the terrain, and the elevator and rudder in the
// propeller's slipstream. Pure and allocation-free; any thread may call it.
//
// With qbar = rho V^2 / 2 and qbar_prop = rho (u + 2 v_i)^2 / 2 (u the axial airspeed,
// v_i the propeller's induced velocity: the tail sits in the far wake):
//   lift  = qbar S {kCLge(h/b) [CLwbh(alpha, stall) + CLDf] + CLde de + c/2V (CLadot alpha' + CLq
//   q)} drag  = qbar S {CD0 + kCDge(h/b) [CDDf + CDwbh(alpha, flap)] + CDde |de| + CDbeta |beta|}
//   side  = qbar S {CYb(beta, flap) + CYda da + CYdr dr + b/2V (CYp(alpha, flap) p + CYr(alpha,
//   flap) r)} roll  = qbar S b {Clb(beta) + b/2V (Clp p + Clr(alpha, flap) r) + Clda da + Cldr dr}
//   pitch = qbar S c {Cm0 + Cmalpha alpha + c/2V (Cmq q + Cmadot alpha') + Cmdf} + qbar_prop S c
//   Cmde de yaw   = qbar S b {Cnb(beta) + b/2V (Cnp p + Cnr r) + Cnda da} + qbar_prop S b Cndr dr
// Lift, drag and side force act at the aerodynamic reference point along the wind axes
// (drag against the air-relative velocity, lift normal to it in the plane of symmetry,
// side force completing the triad); the moments are body-axis moments about that
// point. Tables clamp at their ends, as JSBSim's do.
#pragma once

#include <cstdint>

#include "shared/aircraft/c172/c172_model.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

// Where a flight condition lies relative to the tabulated envelope. The model keeps
// flying outside it (the tables hold their end values) and raises the flag.
enum C172EnvelopeFlag : std::uint64_t {
  kC172AlphaBeyondTables = 1u << 0,   // alpha outside the lift table's -0.09..0.36 rad
  kC172BetaBeyondTables = 1u << 1,    // |beta| beyond the side-force table's 0.349 rad
  kC172PropellerOverspeed = 1u << 2,  // above the engine's 2,700 rpm red line
};

// alpha-dot is the derivative of a first-order lag of alpha: alpha' = (alpha - alpha_lag)
// / tau. 20 ms puts the lag's corner (50 rad/s) a decade above the short period (about
// 3-6 rad/s), so there the estimate is within 0.5 % in gain and 7 deg in phase, and the
// lag is an ordinary integrated state: no algebraic loop through the alpha-dot terms.
inline constexpr double kC172AlphaLagTimeConstantS = 0.02;
// The lag follows alpha clamped to +-45 deg (beyond the tables nothing depends on its
// rate, and the wrap of alpha at +-180 deg in reversed flow must not read as a rate),
// and its rate is clamped to +-3 rad/s: a stall break stays within 2 rad/s, and at
// taxi speeds a gust swinging the air-relative direction would otherwise dominate.
inline constexpr double kC172AlphaLagInputLimitRad = 0.7853981633974483;
inline constexpr double kC172AlphaDotLimitRadps = 3.0;

// Below this airspeed the non-dimensional rates use it in place of V (their terms are
// proportional to V there, so the choice only avoids dividing by zero).
inline constexpr double kC172DampingMinAirspeedMps = 1.0;

// The terms that depend only on the surfaces and flaps, prepared once per tick.
struct C172SurfaceTerms {
  double elevator_rad = 0.0, aileron_rad = 0.0, rudder_rad = 0.0;
  double flap_deg = 0.0;
  double cl_flap = 0.0, cd_flap = 0.0, cm_flap = 0.0;  // CLDf, CDDf, Cmdf at the flap position
  BreakpointPosition cd_wbh_flap;                      // on CDwbh's flap axis
  BreakpointPosition cy_beta_flap, cy_p_flap, cy_r_flap, cl_r_flap;
};
C172SurfaceTerms C172PrepareSurfaces(const C172Model& model, double elevator_rad,
                                     double aileron_rad, double rudder_rad, double flap_rad);

struct C172AeroInput {
  double alpha_rad = 0.0, beta_rad = 0.0;
  double airspeed_mps = 0.0;         // for the non-dimensional rates, >= the minimum above
  double dynamic_pressure_pa = 0.0;  // qbar
  double slipstream_dynamic_pressure_pa = 0.0;  // qbar_prop, at the tail
  math::Vec3 omega_body_radps = math::Vec3::Zero();
  double alpha_dot_radps = 0.0;
  double height_over_span = 10.0;  // wing above the terrain / span; >= 1.1 is out of ground effect
  double stall_branch = 0.0;       // 0 attached, 1 stalled
};

struct C172Aero {
  // Coefficients on qbar S (and b or c for moments), the tail terms included through
  // qbar_prop / qbar where qbar > 0.
  double cl = 0.0, cd = 0.0, cy = 0.0;
  double c_roll = 0.0, c_pitch = 0.0, c_yaw = 0.0;
  double lift_n = 0.0, drag_n = 0.0, side_n = 0.0;  // wind axes, at the aerodynamic reference point
  math::Vec3 moment_nm = math::Vec3::Zero();  // body axes, about the aerodynamic reference point
  double k_cl_ground = 1.0, k_cd_ground = 1.0;
};

C172Aero C172Aerodynamics(const C172Model& model, const C172AeroInput& in,
                          const C172SurfaceTerms& surfaces);

// The envelope flags of a flight condition (the overspeed flag is the propulsion's).
std::uint64_t C172EnvelopeFlags(const C172Model& model, double alpha_rad, double beta_rad);

// The stall branch after a step that ended at `alpha_rad`: the stalled branch is taken
// above the data's 0.36 rad and left below 0.09 rad (JSBSim c172p's hysteresis limits).
double C172NextStallBranch(const C172Model& model, double stall_branch, double alpha_rad);

}  // namespace sortie::aircraft
