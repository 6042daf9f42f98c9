// The quadrotor on the vehicle seam (shared/vehicle/vehicle.h): the PX4 SITL Iris
// (shared/aircraft/quadrotor/) with its four rotors and motors, skids, and its acro and
// angle-mode flight control, behind the generic contract. It starts on its skids on
// the range's runway when there is one and takes off vertically. Static functions
// only; any thread may call them, the state belongs to its caller.
#pragma once

#include <array>
#include <expected>
#include <string_view>

#include "shared/aircraft/quadrotor/quadrotor_flight_control.h"
#include "shared/aircraft/quadrotor/quadrotor_model.h"
#include "shared/aircraft/quadrotor/quadrotor_state.h"
#include "shared/vehicle/vehicle.h"

namespace sortie::vehicle {

struct QuadrotorVehicle {
  using Model = aircraft::QuadrotorModel;
  using State = aircraft::QuadrotorState;
  using Demand = aircraft::QuadrotorDemand;

  // Replicated effectors: each rotor's speed (what turns the props at a station) and
  // each skid's compression.
  static constexpr std::array<std::string_view, 8> kEffectors = {
      "front_right_rotor_radps", "back_left_rotor_radps", "front_left_rotor_radps",
      "back_right_rotor_radps",  "front_right_skid_m",    "front_left_skid_m",
      "back_left_skid_m",        "back_right_skid_m"};
  static constexpr VehicleInfo kInfo{
      .name = "quadrotor",
      .wire_type = 3,  // AIRCRAFT_TYPE_QUADROTOR
      .display_name = "Iris quadrotor",
      .acmi_type = "Air+Rotorcraft",
      .collision_mesh = "quadrotor",
      .display_mesh = "quadrotor",
      .effectors = kEffectors,
      // Skids, not wheels, but the same meaning to the range: it can start at rest on
      // the ground (and lifts off vertically, so no circuit speeds).
      .landing_gear = true,
      .armed = false,
      // Cruise 8 m/s (16 deg of pitch against the rotors' drag); the trim's limit 16 m/s.
      .cruise_airspeed_mps = 8.0,
      .max_airspeed_mps = aircraft::kQuadrotorMaxTrimAirspeedMps,
      .circuit = {},
      // A forward-looking camera on the nose of the body (the view a drone pilot flies).
      .eye_body_m = {0.12, 0.0, 0.02},
  };

  // The Iris at its SITL mass (1.545 kg).
  static std::expected<Model, Error> LoadModel() { return aircraft::MakeEmbeddedQuadrotorModel(); }
  static const weapons::GunType* Gun(const Model&) { return nullptr; }
  // Normal: acro (stick to body rates, throttle to collective); assisted: angle mode
  // (stick to attitude, throttle to climb rate). Brakes and buttons do nothing.
  static std::expected<Demand, Fault> DemandFrom(const Model& model,
                                                 const control::PilotControls& controls,
                                                 control::ControlMode mode) {
    return aircraft::QuadrotorDemandFromControls(model, controls, mode);
  }
  static std::optional<control::StickShaping> RateShaping(const Model& model,
                                                          control::ControlMode mode) {
    if (mode == control::ControlMode::kNormal) return model.acro_shaping;
    return std::nullopt;
  }
  static std::expected<void, Fault> Tick(const Model& model, const Demand& demand,
                                         const environment::Environment& env, State& state) {
    return aircraft::TickQuadrotor(model, demand, env, state);
  }
  // In the air: level flight at the airspeed (hover at 0) and altitude. On the ground:
  // at rest on the skids at the point, rotors stopped.
  static std::expected<Trimmed<State>, Error> Trim(const Model& model, const TrimRequest& request,
                                                   const environment::Terrain& terrain);
  static Pose PoseOf(const State& s) {
    return {s.body.position_ned_m, s.body.q_ned_from_body * s.body.velocity_body_mps,
            s.body.q_ned_from_body, s.body.omega_body_radps};
  }
  static void MoveTo(State& state, const math::Vec3& position_ned_m) {
    state.body.position_ned_m = position_ned_m;
  }
  static Observation Observe(const Model& model, const State& state,
                             const environment::Environment& env);
  // A skid meeting the ground too fast, a rotor or the body's top on the ground, or the
  // skids in water.
  static CrashCause Crashed(const Model& model, const State& state,
                            const environment::Terrain& terrain);
  static void Hold(const Model& model, State& state) { aircraft::HoldQuadrotor(model, state); }
  template <class S, class Visit>
  static void VisitState(S& state, Visit&& visit) {
    aircraft::VisitQuadrotorState(state, visit);
  }
};

static_assert(Vehicle<QuadrotorVehicle>);

}  // namespace sortie::vehicle
