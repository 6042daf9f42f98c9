// The seam between the range and the vehicles it flies. A vehicle type is a struct of
// static functions over its own immutable Model and plain State (the F-16 in
// shared/vehicle/f16/, the Cessna 172 in shared/vehicle/c172/); the `Vehicle` concept
// below is the whole contract, and the registration table (registry.h) lists the
// types. The World keeps one array of states per type and ticks each array in its own
// loop, so a type's tick is a direct call, never virtual; code above the seam (server,
// wire, database, clients) sees a type only through the generic values declared here.
//
// Everything here is plain data or pure functions; any thread may use them. A model is
// built once at start and shared by const reference.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <string_view>

#include "shared/common/error.h"
#include "shared/common/fault.h"
#include "shared/control/pilot_controls.h"
#include "shared/environment/environment.h"
#include "shared/environment/terrain.h"
#include "shared/math/types.h"
#include "shared/weapons/gun.h"

namespace sortie::vehicle {

// The replicated effectors of one vehicle: a small array whose meaning each type lists
// in VehicleInfo::effectors (name with its unit suffix, SI). Snapshots and records carry
// at most this many.
inline constexpr std::size_t kMaxEffectors = 8;
using Effectors = std::array<double, kMaxEffectors>;

// What the range needs to know about a type, fixed at compile time.
// How a scripted pilot flies an airfield circuit in the type (client/bot's circuit
// pattern), for types with landing gear: the speeds of each leg, as airspeeds, and how
// many presses of the flap-down button each leg wants (the wire's buttons: one detent
// a press). Zero speeds: the type flies no circuit.
struct CircuitSpeeds {
  double rotate_mps = 0.0;    // the take-off roll's rotation
  double climb_mps = 0.0;     // climb-out and crosswind (best rate of climb)
  double downwind_mps = 0.0;  // level, on the downwind leg
  double approach_mps = 0.0;  // base leg and final
  int base_flap_presses = 0;  // from clean, pressed when turning base
  int final_flap_presses = 0; // more, pressed when turning final
};

struct VehicleInfo {
  std::string_view name;          // "f16": records, logs, command lines (lower case)
  int wire_type = 0;              // its value of the protocol's AircraftType
  std::string_view display_name;  // "F-16C": the debrief's and Tacview's Name
  std::string_view acmi_type;     // Tacview object tags, e.g. "Air+FixedWing"
  std::string_view collision_mesh;  // a mesh of the range's library: what rounds hit
  std::string_view display_mesh;    // what stations draw
  std::span<const std::string_view> effectors;  // names with units, e.g. "elevator_rad"
  bool landing_gear = false;      // rolls on wheels: starts on the range's runway if it has one
  bool armed = false;             // carries a gun (V::Gun gives it)
  // The airspeed it spawns at in the air when the session's spawn airspeed is outside
  // its envelope (a trainer cannot trim at a fighter's 160 m/s).
  double cruise_airspeed_mps = 0.0;
  double max_airspeed_mps = 0.0;  // the highest airspeed its trim may be asked for
  CircuitSpeeds circuit;          // types with landing gear
  // A stall-warning horn sounds beyond this angle of attack (0: the type has none).
  double stall_warning_alpha_rad = 0.0;
  // The pilot's eye from the c.g., body axes (m): where the cockpit view is drawn from
  // and a motion platform's specific force is taken (an accelerometer there reads the
  // c.g.'s plus the rotation's terms).
  std::array<double, 3> eye_body_m{};
};

// Where a vehicle is and how it moves: the part of its state every generic layer reads
// (snapshots, hit tests, the gun's muzzle, the wind model).
struct Pose {
  math::Vec3 position_ned_m = math::Vec3::Zero();  // c.g., range coordinates
  math::Vec3 velocity_ned_mps = math::Vec3::Zero();
  math::Quat q_ned_from_body = math::Quat::Identity();
  math::Vec3 omega_body_radps = math::Vec3::Zero();
};

// A steady condition to start a vehicle in.
struct TrimRequest {
  enum class Kind {
    kAir,       // straight and level (or at a flight-path angle) at airspeed and altitude
    kOnGround,  // at rest on the terrain at (north, east), brakes on, engine idle
  };
  Kind kind = Kind::kAir;
  double airspeed_mps = 0.0;
  double altitude_m = 0.0;  // above mean sea level
  double north_m = 0.0;     // position of the c.g.; kAir: altitude as given
  double east_m = 0.0;
  double heading_rad = 0.0;
  double flight_path_angle_rad = 0.0;
  // kAir: the steady wind at the trim point (NED, m/s). The trim is relative to the air
  // and the state moves with it, so a spawn into wind starts steady.
  math::Vec3 wind_ned_mps = math::Vec3::Zero();
};

// A trimmed vehicle, placed and with its control system initialised, ready to tick.
template <class State>
struct Trimmed {
  State state;
  double throttle = 0.0;  // what the pilot holds to stay trimmed (0..1)
};

// Generic status bits of a vehicle (the protocol's EntityFlag values for them).
enum StatusFlag : std::uint32_t {
  kStatusOutsideTables = 1u << 1,     // the model is extrapolating its data
  kStatusSurfaceSaturated = 1u << 2,  // a control surface at its limit
  kStatusOnGround = 1u << 4,          // weight on wheels
  kStatusStalled = 1u << 5,           // the wing is stalled
};

// What snapshots and records carry of a vehicle beyond its pose, SI.
struct Observation {
  math::Vec3 specific_force_body_mps2 = math::Vec3::Zero();  // accelerometer at the c.g.
  math::Vec3 angular_accel_body_radps2 = math::Vec3::Zero();
  double airspeed_mps = 0.0;  // true
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
  double mach = 0.0;
  Effectors effectors{};      // as VehicleInfo::effectors lists them; the rest zero
  std::uint32_t status = 0;   // StatusFlag bits
};

// Why a vehicle crashed (static text), or nothing.
using CrashCause = std::optional<std::string_view>;

// The contract of a vehicle type V:
//   V::kInfo                              its VehicleInfo
//   V::Model, V::State, V::Demand          immutable model, state, one tick's demand
//   V::LoadModel()                        the model from the data compiled in
//   V::Gun(model)                         its gun, or null
//   V::DemandFrom(model, controls, mode)  the pilot's controls shaped into a demand
//   V::RateShaping(model, mode)           the stick's shaping where it commands body
//                                         rates in that mode, nothing where it moves
//                                         the surfaces (a scripted pilot's inverse)
//   V::Tick(model, demand, env, state)    one 1 ms closed-loop tick (a fault leaves the
//                                         state untouched)
//   V::Trim(model, request, terrain)      a trimmed, placed state
//   V::PoseOf(state)                      its Pose
//   V::MoveTo(state, position)            the same state with its c.g. elsewhere (spawn
//                                         slots along a runway or a line abreast)
//   V::Observe(model, state, env)         its Observation
//   V::Crashed(model, state, terrain)     whether it has crashed, and why
//   V::Hold(model, state)                 resets its control system's memory where the
//                                         aircraft is (freeze, release)
//   V::VisitState(state, visit)           its list of state fields (integrated/derived)
template <class V>
concept Vehicle = requires(const typename V::Model& model, typename V::State& state,
                           const typename V::State& const_state, const typename V::Demand& demand,
                           const environment::Environment& env, const environment::Terrain& terrain,
                           const control::PilotControls& controls, control::ControlMode mode,
                           const TrimRequest& request) {
  { V::kInfo } -> std::convertible_to<VehicleInfo>;
  { V::LoadModel() } -> std::same_as<std::expected<typename V::Model, Error>>;
  { V::Gun(model) } -> std::same_as<const weapons::GunType*>;
  { V::DemandFrom(model, controls, mode) } -> std::same_as<std::expected<typename V::Demand, Fault>>;
  { V::RateShaping(model, mode) } -> std::same_as<std::optional<control::StickShaping>>;
  { V::Tick(model, demand, env, state) } -> std::same_as<std::expected<void, Fault>>;
  { V::Trim(model, request, terrain) } -> std::same_as<std::expected<Trimmed<typename V::State>, Error>>;
  { V::PoseOf(const_state) } -> std::same_as<Pose>;
  { V::MoveTo(state, math::Vec3()) } -> std::same_as<void>;
  { V::Observe(model, const_state, env) } -> std::same_as<Observation>;
  { V::Crashed(model, const_state, terrain) } -> std::same_as<CrashCause>;
  { V::Hold(model, state) } -> std::same_as<void>;
};

// The structure points of a vehicle (body axes, from the c.g.) checked against the
// terrain: the first below the ground, if any. For types whose crash rule is "any part
// of the airframe meets the ground".
std::optional<std::size_t> FirstPointBelowGround(std::span<const math::Vec3> points_body_m, const Pose& pose,
                                                 const environment::Terrain& terrain);

}  // namespace sortie::vehicle
