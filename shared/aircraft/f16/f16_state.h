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

#include "shared/dynamics/rigid_body.h"

namespace sortie::aircraft {

// Surface positions and throttle that drive the model (after any actuators).
struct F16Controls {
  double throttle = 0.0;      // 0..1; 0.77 is military power, 1 maximum afterburner
  double elevator_rad = 0.0;  // positive trailing edge down (nose-down moment)
  double aileron_rad = 0.0;   // positive gives a left-wing-down rolling moment
  double rudder_rad = 0.0;    // positive trailing edge left (nose-left moment)
};

struct F16State {
  // --- Integrated: written by the integration stage; needed to reproduce the future.
  dynamics::RigidBodyState body;
  double power_percent = 0.0;  // engine power state: 0 idle, 50 military, 100 max afterburner

  // --- Derived: written by the aerodynamics stage during the last step; recomputable.
  std::uint64_t envelope_flags = 0;  // F16EnvelopeFlag bits raised in any RK4 stage
};

enum class FieldRole { kIntegrated, kDerived };

// Calls visit(name, field, role) for every field of the state, in declaration order.
// State may be const or not, so one list serves reading and writing.
template <class State, class Visit>
void VisitF16State(State& s, Visit&& visit) {
  visit(std::string_view("position_ned_m"), s.body.position_ned_m, FieldRole::kIntegrated);
  visit(std::string_view("velocity_body_mps"), s.body.velocity_body_mps, FieldRole::kIntegrated);
  visit(std::string_view("q_ned_from_body"), s.body.q_ned_from_body, FieldRole::kIntegrated);
  visit(std::string_view("omega_body_radps"), s.body.omega_body_radps, FieldRole::kIntegrated);
  visit(std::string_view("power_percent"), s.power_percent, FieldRole::kIntegrated);
  visit(std::string_view("envelope_flags"), s.envelope_flags, FieldRole::kDerived);
}

}  // namespace sortie::aircraft
