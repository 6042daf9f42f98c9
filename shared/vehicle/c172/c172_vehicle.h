// The Cessna 172 on the vehicle seam (shared/vehicle/vehicle.h): the c172p-lineage model
// (shared/aircraft/c172/) with its landing gear, engine and propeller, mechanical
// controls and the beginner's rate-command mode, behind the generic contract. It starts
// on the range's runway when there is one. Static functions only; any thread may call
// them, the state belongs to its caller.
#pragma once

#include <array>
#include <expected>
#include <string_view>

#include "shared/aircraft/c172/c172_flight_control.h"
#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_state.h"
#include "shared/vehicle/vehicle.h"

namespace sortie::vehicle {

struct C172Vehicle {
  using Model = aircraft::C172Model;
  using State = aircraft::C172State;
  using Demand = aircraft::C172Demand;

  // Replicated effectors: the surfaces where the controls have them (the left aileron),
  // the flaps as a fraction of their 30 degrees (Tacview's Flaps), the propeller's
  // speed, and each gear leg's spring compression.
  static constexpr std::array<std::string_view, 8> kEffectors = {
      "elevator_rad", "aileron_rad", "rudder_rad", "flaps_ratio", "propeller_radps", "nose_gear_m", "left_gear_m",
      "right_gear_m"};
  static constexpr VehicleInfo kInfo{
      .name = "c172",
      .wire_type = 2,
      .display_name = "Cessna 172",
      .acmi_type = "Air+FixedWing",
      .collision_mesh = "c172",
      .display_mesh = "c172",
      .effectors = kEffectors,
      .landing_gear = true,
      .armed = false,
      .cruise_airspeed_mps = 55.0,  // about 107 kt: a 65 % power cruise low down
      .max_airspeed_mps = 84.0,     // Vne 163 KIAS
      // The handbook's normal procedures (172N): rotate at 55 KIAS, climb at Vy 73,
      // downwind at about 90 kt, approach 65-75 KIAS with flaps 10 on base and 30 on
      // final (two more detents).
      .circuit = {.rotate_mps = 28.3, .climb_mps = 37.6, .downwind_mps = 46.3, .approach_mps = 35.0,
                  .base_flap_presses = 1, .final_flap_presses = 2},
      // The handbook's horn sounds 5 to 10 kt above the stall. Clean at 51 KCAS, 5 kt
      // above is CL = (51/56)^2 CLmax = 0.83 x 1.47 = 1.22, which the data's lift curve
      // reaches at about 0.22 rad (CLmax at 0.28 rad).
      .stall_warning_alpha_rad = 0.22,
      // The data's EYEPOINT (37, 0, 48 in) from its c.g. (41, 0, 36.5 in), structural
      // axes (x aft, z up) turned to body axes.
      .eye_body_m = {4.0 * 0.0254, 0.0, -11.5 * 0.0254},
  };

  // The data's aircraft at its maximum gross weight, 2,300 lb.
  static std::expected<Model, Error> LoadModel();
  static const weapons::GunType* Gun(const Model&) { return nullptr; }
  // Normal: mechanical controls (stick to surfaces, nose wheel from the pedals, trim and
  // flaps from the buttons, brakes); assisted: stick to body-rate demand in the air.
  static std::expected<Demand, Fault> DemandFrom(const Model& model, const control::PilotControls& controls,
                                                 control::ControlMode mode);
  static std::optional<control::StickShaping> RateShaping(const Model& model, control::ControlMode mode) {
    if (mode == control::ControlMode::kAssisted) return model.assisted_shaping;
    return std::nullopt;
  }
  static std::expected<void, Fault> Tick(const Model& model, const Demand& demand, const environment::Environment& env,
                                         State& state);
  // In the air: straight and level at the airspeed and altitude, flaps up. On the
  // ground: at rest on the terrain at the point, on its gear, engine idling, brakes on.
  static std::expected<Trimmed<State>, Error> Trim(const Model& model, const TrimRequest& request,
                                                   const environment::Terrain& terrain);
  static Pose PoseOf(const State& state);
  static void MoveTo(State& state, const math::Vec3& position_ned_m) { state.body.position_ned_m = position_ned_m; }
  static Observation Observe(const Model& model, const State& state, const environment::Environment& env);
  // A touchdown too hard, a wing tip, the propeller, the tail or the belly on the
  // ground, or the wheels in water.
  static CrashCause Crashed(const Model& model, const State& state, const environment::Terrain& terrain);
  static void Hold(const Model& model, State& state) { aircraft::HoldC172(model, state); }
  template <class S, class Visit>
  static void VisitState(S& state, Visit&& visit) {
    aircraft::VisitC172State(state, visit);
  }
};

static_assert(Vehicle<C172Vehicle>);

}  // namespace sortie::vehicle
