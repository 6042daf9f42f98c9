// The C172's equations of motion and its RK4 step. The step is a free function of
// (model, controls, environment, state): no hidden members, no allocation, no I/O, no
// clock. Call it from the thread that owns the state; the model may be shared.
//
// Stages of one evaluation, in order (shared/aircraft/c172/README.md has the table):
//   1. kinematics and air data: attitude matrix, air-relative velocity (wind removed),
//      V, alpha, beta, the alpha-dot of the lag
//   2. atmosphere: U.S. Standard 1976 at the step's starting altitude (held through
//      the step: 6 cm of climb changes the density by 6e-6)
//   3. propulsion: manifold pressure, engine torque, propeller thrust and torque, the
//      slipstream's dynamic pressure (before the aerodynamics: the tail sits in it)
//   4. aerodynamics: the c172p build-up, with ground effect on the wing's height
//   5. landing gear: the three wheels on the tick's ground planes
//   6. force and moment sum about the c.g. (engine torque reaction, gyroscopics of the
//      propeller through the rotor momentum)
//   7. rigid-body derivative; the propeller's speed and the alpha lag's rates
// Integration (classical RK4, quaternion renormalised after each step) follows; after
// it the stall branch follows the hysteresis and the gear compressions are recorded.
#pragma once

#include <cstdint>
#include <expected>
#include <span>

#include "shared/aircraft/c172/c172_aero.h"
#include "shared/aircraft/c172/c172_engine.h"
#include "shared/aircraft/c172/c172_gear.h"
#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_state.h"
#include "shared/atmosphere/tp1538.h"
#include "shared/common/fault.h"
#include "shared/dynamics/flight_path.h"
#include "shared/environment/environment.h"

namespace sortie::aircraft {

// The part of a C172State that RK4 integrates.
struct C172AirframeState {
  dynamics::RigidBodyState body;
  double propeller_speed_radps = 0.0;
  double alpha_lag_rad = 0.0;
};

struct C172Rate {
  dynamics::RigidBodyRate body;
  double propeller_acceleration_radps2 = 0.0;
  double alpha_lag_rate_radps = 0.0;
};

C172Rate operator+(const C172Rate& a, const C172Rate& b);
C172Rate operator*(double s, const C172Rate& a);
// x + h * rate.
C172AirframeState Advanced(const C172AirframeState& x, const C172Rate& rate, double h);

// Everything constant through one step, prepared once.
struct C172StepInputs {
  double throttle = 0.0;
  C172SurfaceTerms surfaces;
  C172WheelControls wheels;
  double stall_branch = 0.0;
  math::Vec3 wind_ned_mps = math::Vec3::Zero();
  atmosphere::AirData atmosphere;  // static values at the starting altitude (Mach and qbar unused)
  C172Ground ground;
  // The model's mass with the propeller's angular momentum at the step's start (its
  // speed changes by well under 0.1 % in a step).
  dynamics::MassProperties mass;
};

// Prepares the step's inputs. Pre: controls and state valid (ValidateC172*).
C172StepInputs PrepareC172Step(const C172Model& model, const C172Controls& controls,
                               const C172State& state, const C172Ground& ground,
                               const math::Vec3& wind_ned_mps);

// Everything one evaluation of the model computes.
struct C172Evaluation {
  dynamics::AirAngles air;  // air-relative V, alpha, beta
  math::Vec3 air_velocity_body_mps = math::Vec3::Zero();
  double altitude_m = 0.0;               // of the c.g. above sea level
  atmosphere::AirData air_data;          // density, ..., Mach and qbar at V
  double calibrated_airspeed_mps = 0.0;  // filled by EvaluateC172 only (output)
  double alpha_dot_radps = 0.0;          // from the alpha lag
  double height_over_span = 0.0;  // the wing's height above the terrain / span (large when far)
  C172EngineOutput engine;
  C172PropellerOutput propeller;
  double slipstream_dynamic_pressure_pa = 0.0;
  C172Aero aero;
  C172GearForces gear;
  math::Vec3 force_body_n = math::Vec3::Zero();  // aerodynamic + thrust + gear, no gravity
  math::Vec3 moment_body_nm =
      math::Vec3::Zero();  // about the c.g., incl. the engine's torque reaction
  // Specific force at the c.g. (what an accelerometer reads), body axes, and the load
  // factors along each axis in g (nz positive in a pull-up: -f_z / g).
  math::Vec3 specific_force_body_mps2 = math::Vec3::Zero();
  math::Vec3 load_factor_g = math::Vec3::Zero();
  math::Vec3 angular_acceleration_radps2 = math::Vec3::Zero();
  std::uint64_t envelope_flags = 0;
  C172Rate rate;
};

// Evaluates the model at an airframe state. Pre: inputs from PrepareC172Step.
C172Evaluation EvaluateC172(const C172Model& model, const C172AirframeState& airframe,
                            const C172StepInputs& inputs);
// The same, writing every field of `out` (so one record serves the four RK4 stages
// without being cleared for each).
void EvaluateC172Into(const C172Model& model, const C172AirframeState& airframe,
                      const C172StepInputs& inputs, C172Evaluation& out);

// The evaluation of a whole state as the last tick left it (its controls, flaps, stall
// branch) in `environment`, for recording and replication: one terrain sample, the
// calibrated airspeed included. Pre: the state passed ValidateC172State, terrain non-null.
C172Evaluation EvaluateC172(const C172Model& model, const C172State& state,
                            const environment::Environment& environment);

// Calibrated airspeed from true airspeed and the air's static values (the standard
// sea-level pressure and speed of sound, isentropic, subsonic).
double C172CalibratedAirspeed(const atmosphere::AirData& air, double true_airspeed_mps);

// The controls of the last tick as the state records them.
C172Controls C172ControlsOf(const C172State& state);

// Controls must be finite, the throttle and brakes within 0..1, every surface and the
// nose wheel within their travel. Fails naming the first offending field.
std::expected<void, Fault> ValidateC172Controls(const C172Model& model,
                                                const C172Controls& controls);

// Every integrated field must be finite, the quaternion's norm within 1e-6 of one, the
// propeller speed within 0..2.5 times the rated speed, flaps, trim, stall branch and
// lever within their ranges. Fails naming the first offending field.
std::expected<void, Fault> ValidateC172State(const C172Model& model, const C172State& state);


// Advances `state` by one RK4 step of `dt_s` with `controls` held constant, in
// `environment` (terrain sampled once at the step's start). Inputs are validated
// first; a rejected input, a c.g. under the terrain, or a step whose result is not
// finite leaves the state untouched and returns the fault. Records the controls and
// the gear compressions in the state's derived fields.
std::expected<void, Fault> StepC172(const C172Model& model, const C172Controls& controls,
                                    const environment::Environment& environment, double dt_s,
                                    C172State& state);

// StepC172 with the ground already sampled for this step (SampleC172Ground at the
// state's position) and the controls and state already validated.
std::expected<void, Fault> StepC172OnGround(const C172Model& model, const C172Controls& controls,
                                            const C172Ground& ground,
                                            const math::Vec3& wind_ned_mps, double dt_s,
                                            C172State& state);
// The same from `state` into `next` (a copy of the state, stepped), for a caller that
// has more to write before it commits; on a fault `next` is unspecified.
std::expected<void, Fault> StepC172Into(const C172Model& model, const C172Controls& controls,
                                        const C172Ground& ground, const math::Vec3& wind_ned_mps,
                                        double dt_s, const C172State& state, C172State& next);

// --- Replication: the values that move the aircraft's visible parts at a station.

// Effector order: elevator, aileron (left), rudder, flaps (rad); propeller speed
// (rad/s); nose, left main, right main gear compression (m).
enum C172Effector {
  kC172EffectorElevator,
  kC172EffectorAileron,
  kC172EffectorRudder,
  kC172EffectorFlaps,
  kC172EffectorPropeller,
  kC172EffectorNoseGear,
  kC172EffectorLeftGear,
  kC172EffectorRightGear,
  kC172EffectorCount,
};
// Writes the state's effector values in the order above; returns how many (8).
int WriteC172Effectors(const C172State& state, std::span<double, kC172EffectorCount> out);

}  // namespace sortie::aircraft
