// The F-16's equations of motion and its 1 kHz RK4 step. The step is a free function of
// (model, controls, state): no hidden members, no allocation, no I/O, no clock. Call it
// from the thread that owns the state; the model may be shared.
//
// Stages of one evaluation, in order (see shared/dynamics/README.md for the table):
//   1. kinematics and air data: attitude matrix, V, alpha, beta
//   2. atmosphere: TP-1538 air data at the current altitude
//   3. aerodynamics: coefficient build-up
//   4. propulsion: throttle gearing, power lag, thrust
//   5. force and moment sum about the c.g.
//   6. rigid-body derivative
// Integration (classical RK4, quaternion renormalised after each step) follows.
#pragma once

#include <cstdint>
#include <expected>

#include "shared/aircraft/f16/f16_aero.h"
#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/atmosphere/tp1538.h"
#include "shared/common/fault.h"
#include "shared/dynamics/flight_path.h"

namespace sortie::aircraft {

// The part of an F16State that RK4 integrates (the airframe): small, so the four stage
// states of a step copy little.
struct F16AirframeState {
  dynamics::RigidBodyState body;
  double power_percent = 0.0;
};

// Its time derivative.
struct F16Rate {
  dynamics::RigidBodyRate body;
  double power_percent_per_s = 0.0;
};

F16Rate operator+(const F16Rate& a, const F16Rate& b);
F16Rate operator*(double s, const F16Rate& a);
// x + h * rate.
F16AirframeState Advanced(const F16AirframeState& x, const F16Rate& rate, double h);

// Below this airspeed the rate-damping terms use it in place of the true airspeed (the
// reference divides by VT). It only matters when the aircraft is nearly at rest, where
// dynamic pressure and so every aerodynamic force is negligible anyway.
inline constexpr double kF16DampingMinAirspeedMps = 1.0;

// Everything one evaluation of the model at (state, controls) computes.
struct F16Evaluation {
  dynamics::AirAngles air;              // V, alpha, beta
  double altitude_m = 0.0;              // above sea level
  atmosphere::AirData air_data;         // density, Mach, dynamic pressure, ...
  F16Coefficients coefficients;         // about the c.g.
  double power_command_percent = 0.0;   // from the throttle gearing
  double thrust_n = 0.0;                // along +body x through the c.g.
  math::Vec3 force_body_n = math::Vec3::Zero();   // aerodynamic + thrust, no gravity
  math::Vec3 moment_body_nm = math::Vec3::Zero(); // aerodynamic, about the c.g.
  // Specific force (what an accelerometer at the c.g. reads), body axes, m/s^2, and the
  // load factors along each axis in g (nz positive in a pull-up: -f_z / g).
  math::Vec3 specific_force_body_mps2 = math::Vec3::Zero();
  math::Vec3 load_factor_g = math::Vec3::Zero();
  std::uint64_t envelope_flags = 0;
  F16Rate rate;
};

// The controls as the stages use them, prepared once per step (they are constant
// through it): surface terms of the aerodynamics and the commanded engine power.
struct F16PreparedControls {
  double throttle = 0.0;
  double power_command_percent = 0.0;
  F16SurfaceTerms surfaces;
};
F16PreparedControls PrepareF16Controls(const F16Model& model, const F16Controls& controls);

// Evaluates the model. Pre: state and controls passed ValidateF16State/Controls.
F16Evaluation EvaluateF16(const F16Model& model, const F16AirframeState& airframe,
                          const F16PreparedControls& controls);
F16Evaluation EvaluateF16(const F16Model& model, const F16State& state,
                          const F16Controls& controls);

// The rate alone (what RK4 calls), also reporting the envelope flags of the point.
F16Rate F16Derivative(const F16Model& model, const F16AirframeState& airframe,
                      const F16PreparedControls& controls, std::uint64_t& envelope_flags);

// Controls must be finite, with the throttle within 0..1 and every surface within its
// deflection limit. Fails naming the first offending field.
std::expected<void, Fault> ValidateF16Controls(const F16Model& model, const F16Controls& controls);

// Every state field must be finite, the quaternion's norm within 1e-6 of one, and the
// power state within 0..100 percent. Fails naming the first offending field.
std::expected<void, Fault> ValidateF16State(const F16State& state);

// Advances `state` by one RK4 step of `dt_s` seconds with `controls` held constant.
// Inputs are validated first; a rejected input, or a step whose result is not finite,
// leaves the state untouched and returns the fault. envelope_flags holds the flags
// raised at any of the four stage points.
std::expected<void, Fault> StepF16(const F16Model& model, const F16Controls& controls, double dt_s,
                                   F16State& state);

}  // namespace sortie::aircraft
