// The F-16 aerodynamic coefficient build-up of the reference model: table look-ups,
// analytic side-force and normal-force terms, rate damping and the transfer of the
// moment reference from 0.35 cbar to the actual c.g. Pure and allocation-free; any
// thread may call it.
#pragma once

#include <cstdint>

#include "shared/aircraft/f16/f16_model.h"

namespace sortie::aircraft {

// Where a flight condition lies relative to the tabulated envelope. The model keeps
// flying outside it (tables extrapolate linearly, as the reference does) and raises
// the flag so a caller can tell its pilot or instructor.
enum F16EnvelopeFlag : std::uint64_t {
  kAlphaBelowTables = 1u << 0,  // alpha < -10 deg
  kAlphaAboveTables = 1u << 1,  // alpha > 45 deg
  kBetaBeyondTables = 1u << 2,  // |beta| > 30 deg
};

// The terms of the build-up that depend only on the surface positions. Controls are
// held constant through a step, so the step prepares these once for its four
// evaluations.
struct F16SurfaceTerms {
  double elevator_deg = 0.0;              // positive trailing edge down
  double aileron_deg = 0.0;               // positive gives left-wing-down roll
  double rudder_deg = 0.0;                // positive trailing edge left
  double aileron_norm = 0.0;              // aileron / 20 deg
  double rudder_norm = 0.0;               // rudder / 30 deg
  tables::AxisPosition elevator;          // on the elevator axis of CX0 and Cm0
  double cy_surfaces = 0.0;               // 0.021 aileron/20 + 0.086 rudder/30
  double cz_elevator = 0.0;               // -0.19 elevator/25
};

// Prepares the surface terms for surface positions in degrees.
F16SurfaceTerms F16PrepareSurfaces(const F16Model& model, double elevator_deg, double aileron_deg,
                                   double rudder_deg);

// The flight condition the coefficients depend on besides the surfaces.
// The elevator deflection at which the tabulated CZ increment cz_el applies.
inline constexpr double kF16CzElevatorNormDeg = 25.0;

struct F16AeroInput {
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  double p_radps = 0.0, q_radps = 0.0, r_radps = 0.0;
  double airspeed_mps = 0.0;  // for the non-dimensional rates; > 0
};

// Body-axis force and moment coefficients about the actual c.g.
struct F16Coefficients {
  double cx = 0.0, cy = 0.0, cz = 0.0;  // X = qbar S CX, ...
  double cl = 0.0, cm = 0.0, cn = 0.0;  // L = qbar S b Cl, M = qbar S cbar Cm, N = qbar S b Cn
};

// The coefficient build-up (see shared/aircraft/f16/README.md for the equations).
F16Coefficients F16AeroCoefficients(const F16Model& model, const F16AeroInput& in,
                                    const F16SurfaceTerms& surfaces);

// The envelope flags of a flight condition.
std::uint64_t F16EnvelopeFlags(double alpha_deg, double beta_deg);

}  // namespace sortie::aircraft
