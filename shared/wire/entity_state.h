// The replicated state of one entity at one tick, in SI core types: what the server
// puts in a snapshot for every entity and what a station reads back. Plain value.
#pragma once

#include <array>
#include <cstdint>

#include "shared/math/types.h"

namespace sortie::wire {

// The protocol's EntityFlag bits (entity_codec.cc checks them against it).
enum EntityFlag : std::uint32_t {
  kFlagFrozen = 1u << 0,
  kFlagOutsideTables = 1u << 1,
  kFlagSurfaceSaturated = 1u << 2,
  kFlagInputStale = 1u << 3,
  kFlagOnGround = 1u << 4,
  kFlagStalled = 1u << 5,
};

// A vehicle's replicated effectors: at most this many, SI, in the order its type lists
// them (the type's VehicleInfo::effectors, shared/vehicle/).
inline constexpr std::size_t kMaxEffectors = 8;

struct EntitySample {
  std::uint32_t entity_id = 0;
  math::Vec3 position_ned_m = math::Vec3::Zero();    // range coordinates
  math::Vec3 velocity_ned_mps = math::Vec3::Zero();
  math::Quat q_ned_from_body = math::Quat::Identity();
  math::Vec3 omega_body_radps = math::Vec3::Zero();
  std::array<double, kMaxEffectors> effectors{};    // surfaces, flaps, engine, gear: per type
  std::uint8_t effector_count = 0;
  double throttle = 0.0;                             // 0..1
  std::uint32_t health = 0;
  math::Vec3 specific_force_body_mps2 = math::Vec3::Zero();    // accelerometer at the c.g.
  math::Vec3 angular_accel_body_radps2 = math::Vec3::Zero();
  std::uint32_t flags = 0;                           // EntityFlag bits
  std::uint32_t last_input_sequence = 0;
  // Gunnery, for the station's display.
  std::uint32_t rounds_left = 0;
  std::uint32_t rounds_fired = 0;
  std::uint32_t hits = 0;
  std::uint32_t targets_destroyed = 0;
  // False for entities without flight dynamics (targets): their rates, specific force
  // and angular acceleration are zero and not sent.
  bool has_dynamics = true;
};

// The quantisation steps of the snapshot encoding (proto/sortie/v1/sortie.proto), so
// tests and tools can state what a round trip preserves.
inline constexpr double kPositionStepM = 0.01;
inline constexpr double kVelocityStepMps = 0.01;
inline constexpr double kQuaternionScale = 32767.0;
inline constexpr double kRateStepRadps = 0.001;
inline constexpr double kEffectorStep = 1e-4;  // in the effector's SI unit
inline constexpr double kSpecificForceStepMps2 = 0.001;
inline constexpr double kAngularAccelStepRadps2 = 0.001;

}  // namespace sortie::wire
