// The quadrotor's equations of motion and its RK4 step. The step is a free function of
// (model, rotor commands, ground, wind, state): no hidden members, no allocation, no
// I/O, no clock. Call it from the thread that owns the state; the model may be shared.
//
// Stages of one evaluation, in order (README.md here has the table):
//   1. kinematics and air data: attitude matrix, air-relative velocity (wind removed)
//   2. rotors: thrust kF w^2 along -z and reaction torque c kF w^2 about z at each hub,
//      rotor drag -|w| k_rd v_perp against the hub's air velocity in the rotor plane
//   3. skids: four spring-damper contacts with sliding friction on the tick's planes
//   4. force and moment sum about the c.g.
//   5. rigid-body derivative; each motor's first-order lag towards its command (the
//      up or down time constant by the sign of the error)
// Integration (classical RK4 at 1 ms, quaternion renormalised after each step) follows;
// after it the skid compressions are recorded.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <optional>
#include <span>

#include "shared/aircraft/quadrotor/quadrotor_model.h"
#include "shared/aircraft/quadrotor/quadrotor_state.h"
#include "shared/common/fault.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/environment/environment.h"
#include "shared/environment/terrain.h"

namespace sortie::aircraft {

// Sliding friction reaches its coefficient at this slip speed and is proportional to
// the slip below it (Coulomb friction regularised as the C172's tyres are, so a skid at
// rest is no discontinuity; |lambda| dt about 0.5 at 1 ms with all four skids loaded).
inline constexpr double kQuadrotorSkidSlipSpeedMps = 0.01;

// The part of a QuadrotorState that RK4 integrates.
struct QuadrotorAirframeState {
  dynamics::RigidBodyState body;
  std::array<double, kRotorCount> rotor_speed_radps{};
};

struct QuadrotorRate {
  dynamics::RigidBodyRate body;
  std::array<double, kRotorCount> rotor_acceleration_radps2{};
};

QuadrotorRate operator+(const QuadrotorRate& a, const QuadrotorRate& b);
QuadrotorRate operator*(double s, const QuadrotorRate& a);
// x + h * rate.
QuadrotorAirframeState Advanced(const QuadrotorAirframeState& x, const QuadrotorRate& rate,
                                double h);

// The terrain under the skids for one tick: the tangent plane under each at the tick's
// start, used in all four RK4 stages.
struct QuadrotorGround {
  bool near = false;  // false: the c.g. is higher than the model's proximity, skids off
  std::array<math::Vec3, kSkidCount> point_ned_m{};
  std::array<math::Vec3, kSkidCount> normal_ned{};
  std::array<environment::Surface, kSkidCount> surface{};
  double cg_terrain_height_m = 0.0;  // under the c.g. (when near)
};

// Samples the terrain for a tick starting at `body`: none above the terrain's highest
// point plus the proximity, one HeightAt under the c.g., and if near Terrain::At under
// each skid.
QuadrotorGround SampleQuadrotorGround(const QuadrotorModel& model,
                                      const dynamics::RigidBodyState& body,
                                      const environment::Terrain& terrain);

// Everything one evaluation computes.
struct QuadrotorEvaluation {
  math::Vec3 air_velocity_body_mps = math::Vec3::Zero();
  std::array<double, kRotorCount> thrust_n{};
  math::Vec3 rotor_drag_force_body_n = math::Vec3::Zero();    // the four rotors' drag
  math::Vec3 rotor_drag_moment_body_nm = math::Vec3::Zero();  // its moment about the c.g.
  std::array<double, kSkidCount> skid_normal_force_n{};
  std::array<double, kSkidCount> skid_compression_rate_mps{};  // positive compressing
  std::array<bool, kSkidCount> skid_contact{};
  math::Vec3 force_body_n = math::Vec3::Zero();    // rotors and skids, no gravity
  math::Vec3 moment_body_nm = math::Vec3::Zero();  // about the c.g.
  math::Vec3 specific_force_body_mps2 = math::Vec3::Zero();
  QuadrotorRate rate;
};

// Everything constant through one step.
struct QuadrotorStepInputs {
  std::array<double, kRotorCount> rotor_command_radps{};
  math::Vec3 wind_ned_mps = math::Vec3::Zero();
  QuadrotorGround ground;
};

// Evaluates the model at an airframe state, writing every field of `out`.
void EvaluateQuadrotorInto(const QuadrotorModel& model, const QuadrotorAirframeState& x,
                           const QuadrotorStepInputs& inputs, QuadrotorEvaluation& out);

// The rotors' drag and its moment at a state (stage 2 without the thrusts): what the
// flight control's inversion subtracts.
void QuadrotorRotorDrag(const QuadrotorModel& model, const dynamics::RigidBodyState& body,
                        const math::Mat3& r_ned_from_body,
                        std::span<const double, kRotorCount> rotor_speed_radps,
                        const math::Vec3& wind_ned_mps, math::Vec3& force_body_n,
                        math::Vec3& moment_body_nm);

// The evaluation of a whole state as the last tick left it (its rotor commands) in
// `environment`: for recording and replication. Pre: terrain non-null.
QuadrotorEvaluation EvaluateQuadrotor(const QuadrotorModel& model, const QuadrotorState& state,
                                      const environment::Environment& environment);

// Every field the step reads must be finite, the quaternion within 1e-6 of unit length,
// each rotor speed within 0..1.5 times the maximum. Fails naming the first offending
// field.
std::expected<void, Fault> ValidateQuadrotorState(const QuadrotorModel& model,
                                                  const QuadrotorState& state);

// One RK4 step of `dt_s` from `state` into `next` (a copy, stepped) with the rotor
// commands held, on the sampled ground. A c.g. under the terrain or a result that is
// not finite is a fault (then `next` is unspecified). Records the commands and the
// skid compressions in next's derived fields.
std::expected<void, Fault> StepQuadrotorInto(
    const QuadrotorModel& model, std::span<const double, kRotorCount> rotor_command_radps,
    const QuadrotorGround& ground, const math::Vec3& wind_ned_mps, double dt_s,
    const QuadrotorState& state, QuadrotorState& next);

// Whether any skid is on the ground at `body` (below its sampled plane).
bool QuadrotorOnGround(const QuadrotorModel& model, const dynamics::RigidBodyState& body,
                       const QuadrotorGround& ground);

// --- Crash rules.

// A skid meeting the ground faster than this breaks the airframe. No data: 3.5 times
// PX4's default landing descent (MPC_LAND_SPEED 0.7 m/s), a drop from 31 cm.
inline constexpr double kQuadrotorCrashSinkRateMps = 2.5;

enum class QuadrotorCrashReason {
  kHardLanding,      // a skid compressing faster than kQuadrotorCrashSinkRateMps
  kStructureStrike,  // a rotor tip or the body's top below the terrain
  kSkidsInWater,     // a skid in contact with a water surface
};
const char* ToString(
    QuadrotorCrashReason reason);  // "hard landing", "structure strike", "skids in water"

struct QuadrotorCrash {
  QuadrotorCrashReason reason = QuadrotorCrashReason::kHardLanding;
  int part = 0;        // QuadrotorSkid, or QuadrotorStructurePoint for a structure strike
  double value = 0.0;  // the sink rate (m/s) or the depth below the terrain (m)
};

// Why the vehicle in `state` has crashed, or nothing. Cheap away from the ground.
std::optional<QuadrotorCrash> CheckQuadrotorCrash(const QuadrotorModel& model,
                                                  const QuadrotorState& state,
                                                  const environment::Terrain& terrain);

}  // namespace sortie::aircraft
