// The state of one quadrotor. Plain values: the simulation thread owns each vehicle's
// state; copies may go anywhere.
//
// The fields needed to reproduce the future are listed once, in VisitQuadrotorState
// below. Snapshots, recordings, state packing and the determinism tests use that list;
// a test checks that every byte of QuadrotorState is covered by it, so a new field
// must be listed there, as integrated or as derived.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "shared/aircraft/quadrotor/quadrotor_model.h"
#include "shared/dynamics/field_role.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/math/types.h"

namespace sortie::aircraft {

struct QuadrotorState {
  // --- Integrated by RK4 (the airframe and the motors); needed to reproduce the future.
  dynamics::RigidBodyState body;
  std::array<double, kRotorCount>
      rotor_speed_radps{};  // each rotor, rad/s, >= 0 (QuadrotorRotor order)

  // --- Advanced once per tick by the flight control; needed to reproduce the future.
  math::Vec3 rate_reference_radps =
      math::Vec3::Zero();  // rate loop: reference model output (p, q, r)
  math::Vec3 rate_error_integral_rad = math::Vec3::Zero();  // rate loop: PI integral (p, q, r)
  double climb_error_integral_m = 0.0;  // angle mode: integral of the climb-rate error, m

  // --- Derived: written by the last tick; recomputable, not needed for the future.
  std::array<double, kRotorCount> rotor_command_radps{};  // the motors' speed commands
  math::Vec3 rate_command_radps = math::Vec3::Zero();     // the body-rate demand (p, q, r)
  double collective_thrust_n = 0.0;                       // the collective the mixer gave
  std::array<double, kSkidCount> skid_compression_m{};    // along the terrain normal, tick's end
  std::uint64_t control_flags = 0;                        // QuadrotorControlFlag bits
};

// Calls visit(name, field, role) for every field of the state, in declaration order.
// State may be const or not, so one list serves reading and writing.
template <class State, class Visit>
void VisitQuadrotorState(State& s, Visit&& visit) {
  using dynamics::FieldRole;
  visit(std::string_view("position_ned_m"), s.body.position_ned_m, FieldRole::kIntegrated);
  visit(std::string_view("velocity_body_mps"), s.body.velocity_body_mps, FieldRole::kIntegrated);
  visit(std::string_view("q_ned_from_body"), s.body.q_ned_from_body, FieldRole::kIntegrated);
  visit(std::string_view("omega_body_radps"), s.body.omega_body_radps, FieldRole::kIntegrated);
  visit(std::string_view("front_right_rotor_radps"), s.rotor_speed_radps[0],
        FieldRole::kIntegrated);
  visit(std::string_view("back_left_rotor_radps"), s.rotor_speed_radps[1], FieldRole::kIntegrated);
  visit(std::string_view("front_left_rotor_radps"), s.rotor_speed_radps[2], FieldRole::kIntegrated);
  visit(std::string_view("back_right_rotor_radps"), s.rotor_speed_radps[3], FieldRole::kIntegrated);
  visit(std::string_view("rate_reference_radps"), s.rate_reference_radps, FieldRole::kIntegrated);
  visit(std::string_view("rate_error_integral_rad"), s.rate_error_integral_rad,
        FieldRole::kIntegrated);
  visit(std::string_view("climb_error_integral_m"), s.climb_error_integral_m,
        FieldRole::kIntegrated);
  visit(std::string_view("front_right_command_radps"), s.rotor_command_radps[0],
        FieldRole::kDerived);
  visit(std::string_view("back_left_command_radps"), s.rotor_command_radps[1], FieldRole::kDerived);
  visit(std::string_view("front_left_command_radps"), s.rotor_command_radps[2],
        FieldRole::kDerived);
  visit(std::string_view("back_right_command_radps"), s.rotor_command_radps[3],
        FieldRole::kDerived);
  visit(std::string_view("rate_command_radps"), s.rate_command_radps, FieldRole::kDerived);
  visit(std::string_view("collective_thrust_n"), s.collective_thrust_n, FieldRole::kDerived);
  visit(std::string_view("front_right_skid_m"), s.skid_compression_m[0], FieldRole::kDerived);
  visit(std::string_view("front_left_skid_m"), s.skid_compression_m[1], FieldRole::kDerived);
  visit(std::string_view("back_left_skid_m"), s.skid_compression_m[2], FieldRole::kDerived);
  visit(std::string_view("back_right_skid_m"), s.skid_compression_m[3], FieldRole::kDerived);
  visit(std::string_view("control_flags"), s.control_flags, FieldRole::kDerived);
}

}  // namespace sortie::aircraft
