// The motion platforms Sortie can drive, as plain geometry: where each actuator sits, how
// it moves the platform, and how far and how fast it may go. A geometry is built once at
// load (client/motion/geometry_config.h reads one from a file) and is const from then on;
// any thread may read it, and every function here returns values the caller owns.
//
// Axes are those of platform_pose.h: x forward, y right, z down, base plane z = 0, the
// platform above it. Angles "from +x toward +y" turn clockwise seen from above.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <variant>

#include "shared/common/error.h"
#include "shared/math/types.h"
#include "shared/motion/platform_pose.h"

namespace sortie::motion {

// How far and how fast one actuator may move, in its SI unit (see ActuatorCommand):
// metres for a linear actuator's pin-to-pin length, radians for a servo's arm angle.
struct ActuatorLimits {
  double min = 0.0;        // m or rad; min < max
  double max = 0.0;        // m or rad
  double max_speed = 0.0;  // m/s or rad/s, > 0
  double max_accel = 0.0;  // m/s^2 or rad/s^2, > 0
};

inline constexpr std::size_t kStewartLegs = 6;

// Rotary servos driving a Stewart platform through an arm (horn) and a rod (the closed
// form of notes 1b). The actuator value is the arm angle above horizontal (rad,
// positive tip up, toward the platform), the same sense for every servo.
struct RotaryServos {
  double arm_length_m = 0.0;  // shaft centre to the arm's ball joint
  double rod_length_m = 0.0;  // arm's ball joint to the platform's
  // The direction the arm points when horizontal (its plane of rotation), from +x
  // toward +y, per servo.
  std::array<double, kStewartLegs> arm_beta_rad{};
  // The servo's shaft turns the other way for a positive arm angle (mirrored pairs).
  // Kinematics ignores it; the driver flips that servo's pulse sign.
  std::array<bool, kStewartLegs> mirrored{};
};

// A 6-DOF Stewart-Gough platform with linear legs or rotary servos.
struct StewartGeometry {
  // Base axes: a linear leg's lower joint, or a servo's shaft centre (usually z = 0).
  std::array<math::Vec3, kStewartLegs> base_anchors_m{};
  // Platform axes, from the platform centre (usually z = 0): the legs' upper joints.
  std::array<math::Vec3, kStewartLegs> platform_anchors_m{};
  double neutral_height_m = 0.0;       // platform centre above the base plane at neutral
  std::optional<RotaryServos> rotary;  // empty: linear legs (value = leg length)
  std::array<ActuatorLimits, kStewartLegs> limits{};
};

// Six base and six platform anchors in the usual three-pair layout (notes 1b): base
// anchors at 120°·k ± base_pair_separation/2, platform anchors at 120°·k + 60° ±
// platform_pair_separation/2, all turned by layout_rotation (angles from +x toward +y).
// Legs 2k and 2k+1 share platform pair k; leg 2k comes from base pair k, leg 2k+1 from
// base pair k+1, so neighbouring legs cross. Anchors lie in z = 0 of their frame.
struct StewartAnchors {
  std::array<math::Vec3, kStewartLegs> base_m{};
  std::array<math::Vec3, kStewartLegs> platform_m{};
};
StewartAnchors PairedAnchors(double base_radius_m, double platform_radius_m,
                             double base_pair_separation_rad, double platform_pair_separation_rad,
                             double layout_rotation_rad = 0.0);

// A 3-RPS platform (notes 1a): three legs at 0°, 120°, 240° from +x toward +y, each a
// revolute joint on the base (axis tangent to the base circle), a prismatic leg (value =
// leg length, joint centre to joint centre) and a spherical joint on the platform. Its
// DOFs are roll, pitch and heave; the joints impose x, y and yaw (ParasiticMotion).
inline constexpr std::size_t kRps3Legs = 3;
struct Rps3Geometry {
  double base_radius_m = 0.0;      // g: base centre to each revolute joint
  double platform_radius_m = 0.0;  // h: platform centre to each spherical joint
  double neutral_height_m = 0.0;
  std::array<ActuatorLimits, kRps3Legs> limits{};
};

// A 2-DOF seat mover: the seat turns about a fixed universal joint (the pivot) at
// neutral_height above the base, pitch about a base-fixed y axis, then roll about the
// seat's x axis (R = Ry(pitch) Rx(roll), so the pose order with yaw = 0). Two vertical
// linear actuators (guided, so they stay vertical; a sliding joint at the top takes the
// attachment point's small horizontal motion) hold the seat at (actuator_x, -actuator_y)
// (actuator 0, left) and (actuator_x, +actuator_y) (actuator 1, right) in seat axes from
// the pivot. An actuator's value is its attachment point's height above the base plane:
//   l = neutral_height + actuator_x·sin(pitch) ± actuator_y·sin(roll)·cos(pitch),
// + for the left actuator, - for the right (roll right wing down lowers the right).
inline constexpr std::size_t kSeat2DofActuators = 2;
struct Seat2DofGeometry {
  double neutral_height_m = 0.0;  // pivot above the base plane: both lengths at neutral
  double actuator_x_m = 0.0;      // forward of the pivot (negative: behind), non-zero
  double actuator_y_m = 0.0;      // to each side, > 0
  std::array<ActuatorLimits, kSeat2DofActuators> limits{};
};

using PlatformGeometry = std::variant<StewartGeometry, Rps3Geometry, Seat2DofGeometry>;

// What the cueing may ask of the platform: Stewart all six; 3-RPS heave, roll, pitch;
// the 2-DOF seat roll and pitch. A pose's other DOFs are ignored by Solve().
DofSet PlatformDofs(const PlatformGeometry& geometry);

// How many actuators the platform has (6, 3 or 2).
std::size_t ActuatorCount(const PlatformGeometry& geometry);

// Each actuator's limits, ActuatorCount() of them. The span views `geometry`, which
// must outlive it.
std::span<const ActuatorLimits> LimitsOf(const PlatformGeometry& geometry);

// Checks that every size is finite and positive (the 2-DOF seat's actuator_x finite and
// non-zero, anchors finite), every limit finite with min < max and positive speed and
// acceleration, and that the neutral pose is reachable: each neutral actuator value
// within its limits, and for rotary servos a solution at all. The error names the
// field or the actuator and the values involved.
std::expected<void, Error> Validate(const PlatformGeometry& geometry);

}  // namespace sortie::motion
