// The state of one F-16 in flight and the controls that drive its model. Plain values:
// the simulation thread owns each aircraft's state; copies may go anywhere.
//
// The fields needed to reproduce the future are listed once, in VisitF16State below.
// Snapshots, recordings and the determinism tests use that list; a test checks that
// every byte of F16State is covered by it, so a new field must be listed there, as
// integrated or as derived.
#pragma once

#include <cstdint>
#include <string_view>

#include "shared/dynamics/field_role.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

// Surface positions and throttle that drive the model (after any actuators).
struct F16Controls {
  double throttle = 0.0;      // 0..1; 0.77 is military power, 1 maximum afterburner
  double elevator_rad = 0.0;  // positive trailing edge down (nose-down moment)
  double aileron_rad = 0.0;   // positive gives a left-wing-down rolling moment
  double rudder_rad = 0.0;    // positive trailing edge left (nose-left moment)
};

struct F16State {
  // --- Integrated by RK4 (the airframe); needed to reproduce the future.
  dynamics::RigidBodyState body;
  double power_percent = 0.0;  // engine power state: 0 idle, 50 military, 100 max afterburner

  // --- Advanced once per step by the flight-control stage; needed to reproduce the
  // future. Surface positions are the actuators' outputs: when the aircraft flies
  // through TickF16 they, not the commands, drive the model.
  math::Vec3 surface_rad = math::Vec3::Zero();               // (elevator, aileron, rudder) positions
  math::Vec3 rate_reference_radps = math::Vec3::Zero();      // rate loop's reference model output
  math::Vec3 rate_error_integral_rad = math::Vec3::Zero();   // rate loop's PI integral

  // --- Derived: written by the last step; recomputable, not needed for the future.
  math::Vec3 rate_command_radps = math::Vec3::Zero();        // pilot's rate command (p, q, r)
  math::Vec3 surface_command_rad = math::Vec3::Zero();       // allocation's output, before the actuators
  std::uint64_t envelope_flags = 0;  // F16EnvelopeFlag bits raised in any RK4 stage
  std::uint64_t control_flags = 0;   // F16ControlFlag bits of the last flight-control stage
};

using dynamics::FieldRole;

// Calls visit(name, field, role) for every field of the state, in declaration order.
// State may be const or not, so one list serves reading and writing.
template <class State, class Visit>
void VisitF16State(State& s, Visit&& visit) {
  visit(std::string_view("position_ned_m"), s.body.position_ned_m, FieldRole::kIntegrated);
  visit(std::string_view("velocity_body_mps"), s.body.velocity_body_mps, FieldRole::kIntegrated);
  visit(std::string_view("q_ned_from_body"), s.body.q_ned_from_body, FieldRole::kIntegrated);
  visit(std::string_view("omega_body_radps"), s.body.omega_body_radps, FieldRole::kIntegrated);
  visit(std::string_view("power_percent"), s.power_percent, FieldRole::kIntegrated);
  visit(std::string_view("surface_rad"), s.surface_rad, FieldRole::kIntegrated);
  visit(std::string_view("rate_reference_radps"), s.rate_reference_radps, FieldRole::kIntegrated);
  visit(std::string_view("rate_error_integral_rad"), s.rate_error_integral_rad, FieldRole::kIntegrated);
  visit(std::string_view("rate_command_radps"), s.rate_command_radps, FieldRole::kDerived);
  visit(std::string_view("surface_command_rad"), s.surface_command_rad, FieldRole::kDerived);
  visit(std::string_view("envelope_flags"), s.envelope_flags, FieldRole::kDerived);
  visit(std::string_view("control_flags"), s.control_flags, FieldRole::kDerived);
}

}  // namespace sortie::aircraft
