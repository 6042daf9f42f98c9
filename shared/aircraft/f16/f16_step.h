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
//
// Wind: the forms taking a wind (or an environment::Environment) fly the aircraft
// through air that moves uniformly at wind_ned. The aerodynamics, air data and rate
// damping see the air-relative velocity v_air_body = v_body - R_body_from_ned wind_ned
// (at each RK4 stage, with that stage's attitude); the state keeps the inertial velocity
// v_body, and position follows the ground track. The wind is constant through a step.
// A uniform wind leaves the air-relative equations of motion unchanged, so the step
// integrates those (a Galilean change of frame, see StepF16) and a trim stays a trim,
// drifting with the air. The calm-air forms are the zero-wind case: a zero wind takes
// exactly their path (bit-identical results).
#pragma once

#include <cstdint>
#include <expected>

#include "shared/aircraft/f16/f16_aero.h"
#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/atmosphere/tp1538.h"
#include "shared/common/fault.h"
#include "shared/dynamics/flight_path.h"
#include "shared/environment/environment.h"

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
  math::Vec3 velocity_air_body_mps = math::Vec3::Zero();  // relative to the air, body axes (= v_body in calm air)
  dynamics::AirAngles air;              // V, alpha, beta of the air-relative velocity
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

// The air-relative body velocity of a state in a uniform wind (NED, m/s):
// v_body - R_body_from_ned wind_ned.
math::Vec3 F16AirRelativeVelocity(const dynamics::RigidBodyState& body, const math::Vec3& wind_ned_mps);

// Evaluates the model in calm air. Pre: state and controls passed
// ValidateF16State/Controls.
F16Evaluation EvaluateF16(const F16Model& model, const F16AirframeState& airframe,
                          const F16PreparedControls& controls);
F16Evaluation EvaluateF16(const F16Model& model, const F16State& state,
                          const F16Controls& controls);

// Evaluates the model in a uniform wind (velocity of the air, NED, m/s): air data,
// aerodynamics, specific force and load factors relative to the air. A zero wind gives
// exactly the calm-air evaluation. The F-16 does not use env.terrain (it may be null).
// Pre: as above, and the wind finite (ValidateF16Environment).
F16Evaluation EvaluateF16(const F16Model& model, const F16AirframeState& airframe,
                          const F16PreparedControls& controls, const math::Vec3& wind_ned_mps);
F16Evaluation EvaluateF16(const F16Model& model, const F16State& state, const F16Controls& controls,
                          const environment::Environment& env);

// The rate alone (what RK4 calls), also reporting the envelope flags of the point; in
// calm air or in a uniform wind.
F16Rate F16Derivative(const F16Model& model, const F16AirframeState& airframe,
                      const F16PreparedControls& controls, std::uint64_t& envelope_flags);
F16Rate F16Derivative(const F16Model& model, const F16AirframeState& airframe,
                      const F16PreparedControls& controls, const math::Vec3& wind_ned_mps,
                      std::uint64_t& envelope_flags);

// Controls must be finite, with the throttle within 0..1 and every surface within its
// deflection limit. Fails naming the first offending field.
std::expected<void, Fault> ValidateF16Controls(const F16Model& model, const F16Controls& controls);

// Every state field must be finite, the quaternion's norm within 1e-6 of one, and the
// power state within 0..100 percent. Fails naming the first offending field.
std::expected<void, Fault> ValidateF16State(const F16State& state);

// The environment's wind must be finite. Fails naming "environment.wind_ned_mps".
std::expected<void, Fault> ValidateF16Environment(const environment::Environment& env);

// Advances `state` by one RK4 step of `dt_s` seconds with `controls` held constant, in
// calm air. Inputs are validated first; a rejected input, or a step whose result is not
// finite, leaves the state untouched and returns the fault. envelope_flags holds the
// flags raised at any of the four stage points.
std::expected<void, Fault> StepF16(const F16Model& model, const F16Controls& controls, double dt_s,
                                   F16State& state);

// The same step in the environment's wind (held constant through the step); a zero wind
// is exactly the calm-air step. A non-finite wind is rejected like any other input.
// It converts the body velocity to the air-relative one, runs RK4 on the air-relative
// motion (each stage's position moved by wind * its time in the step, so the atmosphere
// sees the true altitude), and converts back: every stage sees exactly
// v_stage - R_body_from_ned wind, and the result agrees with RK4 on the inertial form
// to the integrator's truncation (f16_step_test.cc checks both).
std::expected<void, Fault> StepF16(const F16Model& model, const F16Controls& controls, double dt_s,
                                   const environment::Environment& env, F16State& state);

}  // namespace sortie::aircraft
