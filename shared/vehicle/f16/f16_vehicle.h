// The F-16 on the vehicle seam (shared/vehicle/vehicle.h): the TP-1538 model and its
// rate-command flight control (shared/aircraft/f16/) behind the generic contract. No
// landing gear is modelled, so it always starts in the air. Static functions only; any
// thread may call them, the state belongs to its caller.
#pragma once

#include <array>
#include <expected>
#include <string_view>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/vehicle/vehicle.h"
#include "shared/weapons/gun.h"

namespace sortie::vehicle {

struct F16Vehicle {
  using Model = aircraft::F16Model;
  using State = aircraft::F16State;
  using Demand = aircraft::F16Demand;

  // Replicated effectors: the three surfaces where the actuators have them, the engine's
  // power state (0 idle, 50 military, 100 full afterburner) and how far into the
  // afterburner it is (0..1, Tacview's Afterburner).
  static constexpr std::array<std::string_view, 5> kEffectors = {"elevator_rad", "aileron_rad", "rudder_rad",
                                                                 "power_percent", "afterburner_ratio"};
  static constexpr VehicleInfo kInfo{
      .name = "f16",
      .wire_type = 1,
      .display_name = "F-16C",
      .acmi_type = "Air+FixedWing",
      .collision_mesh = "f16",
      .display_mesh = "f16",
      .effectors = kEffectors,
      .landing_gear = false,
      .armed = true,
      .cruise_airspeed_mps = 160.0,
      .max_airspeed_mps = 400.0,
      .circuit = {},  // no landing gear modelled: it flies no circuit
      // An estimate (TP-1538 gives no cockpit): the canopy's eye 4.5 m ahead of and
      // 0.9 m above the c.g. of a 15 m aircraft.
      .eye_body_m = {4.5, 0.0, -0.9},
  };

  // The exact-constants model at the default c.g. (0.35 cbar), with its M61A1.
  static std::expected<Model, Error> LoadModel();
  static const weapons::GunType* Gun(const Model& model);
  // Rate command through the F-16's stick shaping, turns coordinated; the brakes and
  // buttons do nothing in the air, and the fly-by-wire has no other mode.
  static std::expected<Demand, Fault> DemandFrom(const Model& model, const control::PilotControls& controls,
                                                 control::ControlMode mode);
  // The fly-by-wire always commands rates.
  static std::optional<control::StickShaping> RateShaping(const Model& model, control::ControlMode) {
    return model.stick_shaping;
  }
  static std::expected<void, Fault> Tick(const Model& model, const Demand& demand, const environment::Environment& env,
                                         State& state);
  // Straight and level at the requested airspeed and altitude, placed and heading as
  // asked; an on-ground request fails (no gear).
  static std::expected<Trimmed<State>, Error> Trim(const Model& model, const TrimRequest& request,
                                                   const environment::Terrain& terrain);
  static Pose PoseOf(const State& state);
  static void MoveTo(State& state, const math::Vec3& position_ned_m) { state.body.position_ned_m = position_ned_m; }
  static Observation Observe(const Model& model, const State& state, const environment::Environment& env);
  // Any part of the airframe (nose, tail, fin tip, wing tips, belly) meeting the ground.
  static CrashCause Crashed(const Model& model, const State& state, const environment::Terrain& terrain);
  static void Hold(const Model& model, State& state);
  template <class S, class Visit>
  static void VisitState(S& state, Visit&& visit) {
    aircraft::VisitF16State(state, visit);
  }
};

static_assert(Vehicle<F16Vehicle>);

}  // namespace sortie::vehicle
