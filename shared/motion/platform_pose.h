// What the cueing asks of a motion platform and what its kinematics answer: the pose of
// the moving platform relative to its neutral pose, and the actuator values that put it
// there. Plain values; any thread.
//
// Axes are the aircraft's, so a cue reads the same as the flight it comes from: x
// forward, y right, z down, with the base plane at z = 0 and the platform above it (its
// neutral centre at z = -neutral height). Angles are applied yaw, then pitch, then roll
// (R = Rz(yaw) Ry(pitch) Rx(roll)), positive as the aircraft's: roll right wing down,
// pitch nose up, yaw nose right.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "shared/math/types.h"

namespace sortie::motion {

struct PlatformPose {
  math::Vec3 position_m = math::Vec3::Zero();  // surge, sway, heave (down positive) from neutral
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
};

// base_from_platform: maps a vector in platform axes to base axes.
inline math::Mat3 RotationOf(const PlatformPose& pose) {
  return (Eigen::AngleAxisd(pose.yaw_rad, math::Vec3::UnitZ()) *
          Eigen::AngleAxisd(pose.pitch_rad, math::Vec3::UnitY()) *
          Eigen::AngleAxisd(pose.roll_rad, math::Vec3::UnitX()))
      .toRotationMatrix();
}

// The pose a fraction `t` (0..1) of the way from neutral to `pose`: how a pose that
// cannot be reached is scaled back.
inline PlatformPose Scaled(const PlatformPose& pose, double t) {
  return PlatformPose{pose.position_m * t, pose.roll_rad * t, pose.pitch_rad * t, pose.yaw_rad * t};
}

inline bool IsFinite(const PlatformPose& pose) {
  return pose.position_m.allFinite() && std::isfinite(pose.roll_rad) &&
         std::isfinite(pose.pitch_rad) && std::isfinite(pose.yaw_rad);
}

// A platform's degrees of freedom, in the order of PlatformPose: what a geometry can do
// (platform_geometry.h PlatformDofs) and so what the cueing computes.
enum class Dof : std::uint8_t { kSurge, kSway, kHeave, kRoll, kPitch, kYaw };

struct DofSet {
  std::uint8_t bits = 0;  // bit (1 << Dof)

  constexpr bool Has(Dof dof) const { return (bits >> static_cast<unsigned>(dof)) & 1u; }
  constexpr DofSet With(Dof dof) const {
    return DofSet{static_cast<std::uint8_t>(bits | (1u << static_cast<unsigned>(dof)))};
  }
};

inline constexpr DofSet kAllDofs{0b111111};

// A platform moves at most six actuators.
inline constexpr std::size_t kMaxActuators = 6;

// What a platform's actuators are commanded to, in their SI unit: metres of leg length
// for linear actuators, radians of arm angle for rotary servos.
struct ActuatorCommand {
  std::array<double, kMaxActuators> value{};
  std::uint8_t count = 0;
};

}  // namespace sortie::motion
