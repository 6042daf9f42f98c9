// The state of one Cessna 172 and the control positions that drive its model. Plain
// values: the simulation thread owns each aircraft's state; copies may go anywhere.
//
// The fields needed to reproduce the future are listed once, in VisitC172State below.
// Snapshots, recordings and the determinism tests use that list; a test checks that
// every byte of C172State is covered by it, so a new field must be listed there, as
// integrated or as derived.
#pragma once

#include <cstdint>
#include <string_view>

#include "shared/dynamics/field_role.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

using dynamics::FieldRole;

// What drives one step of the bare airframe (StepC172): the surfaces where the
// controls have put them, the throttle, the brakes and the nose-wheel steering. The
// flaps are state (their motor moves them), not an input.
struct C172Controls {
  double throttle = 0.0;        // 0..1
  double elevator_rad = 0.0;    // positive trailing edge down (nose-down moment)
  double aileron_rad = 0.0;     // the left aileron, positive trailing edge down (right roll)
  double rudder_rad = 0.0;      // positive trailing edge left (nose-left moment)
  double brake_left = 0.0;      // 0..1
  double brake_right = 0.0;     // 0..1
  double nose_steer_rad = 0.0;  // nose-wheel angle, positive turning right
};

struct C172State {
  // --- Integrated by RK4 (the airframe); needed to reproduce the future.
  dynamics::RigidBodyState body;
  double propeller_speed_radps = 0.0;  // engine and propeller, rad/s (2,700 rpm = 282.7)
  // Angle of attack through a 20 ms first-order lag: (alpha - alpha_lag) / tau is the
  // alpha-dot the CLadot and Cmadot terms use (c172_aero.h explains the lag).
  double alpha_lag_rad = 0.0;

  // --- Advanced once per tick by the controls stage; needed to reproduce the future.
  double flap_rad = 0.0;  // flap position (the motor's), 0..30 deg
  double pitch_trim =
      0.0;  // elevator trim, normalised -1..1 of the stick's travel, positive nose up
  double stall_branch =
      0.0;  // 0 attached, 1 stalled: the CLwbh column (hysteresis, see c172_aero.h)
  math::Vec3 rate_reference_radps =
      math::Vec3::Zero();  // assisted mode: reference model output (p, q, r)
  math::Vec3 rate_error_integral_rad = math::Vec3::Zero();  // assisted mode: PI integral
  std::uint32_t previous_buttons =
      0;                          // the last tick's button bits (a flap button acts on its press)
  std::uint32_t flap_detent = 0;  // flap lever 0..3 (0, 10, 20, 30 deg)

  // --- Derived: written by the last tick; recomputable, not needed for the future.
  // The controls of the last tick (what EvaluateC172 of this state uses).
  math::Vec3 surface_rad = math::Vec3::Zero();  // (elevator, aileron, rudder) positions
  double nose_steer_rad = 0.0;                  // nose-wheel angle
  double throttle = 0.0;                        // 0..1
  double brake_left = 0.0, brake_right = 0.0;   // 0..1
  math::Vec3 gear_compression_m =
      math::Vec3::Zero();  // (nose, left main, right main) at the tick's end
  math::Vec3 rate_command_radps = math::Vec3::Zero();  // assisted mode: the body-rate demand
  std::uint64_t envelope_flags = 0;  // C172EnvelopeFlag bits raised in any RK4 stage
  std::uint64_t control_flags = 0;   // C172ControlFlag bits of the last controls stage
};

// Calls visit(name, field, role) for every field of the state, in declaration order.
// State may be const or not, so one list serves reading and writing.
template <class State, class Visit>
void VisitC172State(State& s, Visit&& visit) {
  visit(std::string_view("position_ned_m"), s.body.position_ned_m, FieldRole::kIntegrated);
  visit(std::string_view("velocity_body_mps"), s.body.velocity_body_mps, FieldRole::kIntegrated);
  visit(std::string_view("q_ned_from_body"), s.body.q_ned_from_body, FieldRole::kIntegrated);
  visit(std::string_view("omega_body_radps"), s.body.omega_body_radps, FieldRole::kIntegrated);
  visit(std::string_view("propeller_speed_radps"), s.propeller_speed_radps, FieldRole::kIntegrated);
  visit(std::string_view("alpha_lag_rad"), s.alpha_lag_rad, FieldRole::kIntegrated);
  visit(std::string_view("flap_rad"), s.flap_rad, FieldRole::kIntegrated);
  visit(std::string_view("pitch_trim"), s.pitch_trim, FieldRole::kIntegrated);
  visit(std::string_view("stall_branch"), s.stall_branch, FieldRole::kIntegrated);
  visit(std::string_view("rate_reference_radps"), s.rate_reference_radps, FieldRole::kIntegrated);
  visit(std::string_view("rate_error_integral_rad"), s.rate_error_integral_rad,
        FieldRole::kIntegrated);
  visit(std::string_view("previous_buttons"), s.previous_buttons, FieldRole::kIntegrated);
  visit(std::string_view("flap_detent"), s.flap_detent, FieldRole::kIntegrated);
  visit(std::string_view("surface_rad"), s.surface_rad, FieldRole::kDerived);
  visit(std::string_view("nose_steer_rad"), s.nose_steer_rad, FieldRole::kDerived);
  visit(std::string_view("throttle"), s.throttle, FieldRole::kDerived);
  visit(std::string_view("brake_left"), s.brake_left, FieldRole::kDerived);
  visit(std::string_view("brake_right"), s.brake_right, FieldRole::kDerived);
  visit(std::string_view("gear_compression_m"), s.gear_compression_m, FieldRole::kDerived);
  visit(std::string_view("rate_command_radps"), s.rate_command_radps, FieldRole::kDerived);
  visit(std::string_view("envelope_flags"), s.envelope_flags, FieldRole::kDerived);
  visit(std::string_view("control_flags"), s.control_flags, FieldRole::kDerived);
}

}  // namespace sortie::aircraft
