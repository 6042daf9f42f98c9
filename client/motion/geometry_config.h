// Reads a motion platform's geometry from the [platform] table of its TOML file
// (deploy/motion/*.toml) into a validated PlatformGeometry. Called once at start-up, on
// any one thread; the caller owns the result. Sizes are millimetres and angles degrees
// in the file, SI inside.
//
// Schema ([platform]; unknown keys fail, every field is required unless marked):
//
//   kind = "stewart-linear" | "stewart-rotary" | "3rps" | "2dof"
//
//   stewart-linear and stewart-rotary:
//     neutral_height_mm          platform centre above the base plane at neutral
//     anchors, either by the paired layout (shared/motion/platform_geometry.h,
//     PairedAnchors):
//       base_radius_mm, platform_radius_mm,
//       base_pair_separation_deg, platform_pair_separation_deg,
//       layout_rotation_deg      (optional, default 0)
//     or explicitly, six [x, y, z] each (x forward, y right, z down; platform anchors
//     from the platform centre):
//       base_anchors_mm, platform_anchors_mm
//   stewart-rotary also:
//     arm_length_mm, rod_length_mm
//     arm_beta_deg = [6 numbers] each arm's direction when horizontal, from +x toward +y
//     mirrored = [6 booleans]    (optional, default all false) servo turns the other way
//   3rps (legs at 0°, 120°, 240° from +x toward +y):
//     base_radius_mm (g), platform_radius_mm (h), neutral_height_mm
//   2dof (pivot at neutral_height, vertical actuators at (x, -y) left and (x, +y) right):
//     neutral_height_mm, actuator_x_mm, actuator_y_mm
//
//   Actuator limits, as one [platform.actuator] table for every actuator or as
//   [[platform.actuator]] with one table per actuator (6, 6, 3 or 2 of them):
//     linear (stewart-linear, 3rps, 2dof; pin-to-pin leg length):
//       min_mm, max_mm, max_speed_mm_s, max_accel_mm_s2
//     stewart-rotary (arm angle above horizontal, tip up positive):
//       min_deg, max_deg, max_speed_deg_s, max_accel_deg_s2
#pragma once

#include <toml++/toml.h>

#include <expected>
#include <string>

#include "shared/common/error.h"
#include "shared/motion/platform_geometry.h"

namespace sortie::motion {

// The geometry described by `platform_table` (the [platform] table of `file`), checked
// with Validate(). Fails on a missing field, an unknown key, a wrong type, a list of the
// wrong length, an unknown kind, or a geometry Validate() rejects (for example one whose
// neutral pose is out of its actuators' range); every message starts with file:line.
std::expected<PlatformGeometry, Error> ReadPlatformGeometry(const toml::table& platform_table,
                                                            const std::string& file);

}  // namespace sortie::motion
