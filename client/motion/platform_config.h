// A motion platform's whole configuration file: its geometry ([platform],
// geometry_config.h), its washout ([washout]), effects ([effects]), safety ([safety]),
// loop rate ([loop]) and output ([output], output_config.h). Read once at start; the
// result is a plain value. Every table but [platform] and [output] may be left out (the
// defaults are the literature's, shared/motion/washout.h says which); every key present
// is checked, and an unknown key or table is an error, so a typo never silently falls
// back to a default. deploy/motion/ holds one file per kind of platform.
//
// [washout] (units at the file's edge; arrays are [x, y, z] or [roll, pitch, yaw]):
//   translation_gain, translation_limit_mps2, translation_wn_radps, translation_zeta,
//   translation_wb_radps (3 numbers each); tilt_gain, tilt_limit_mps2, tilt_wn_radps,
//   tilt_zeta, tilt_rate_limit_deg_s (0 < .. <= 10), tilt_max_deg (0 < .. <= 30);
//   rotation_gain, rotation_limit_deg_s, rotation_wn_radps, rotation_zeta (3 each).
// [effects]: buffet, gun, rumble, touchdown, turbulence (true/false), and per effect
//   its frequency (<name>_hz) and amplitudes: buffet_heave_mm, buffet_roll_deg,
//   gun_surge_mm, gun_heave_mm, rumble_heave_mm, rumble_full_speed_mps,
//   touchdown_decay_s, touchdown_mm_per_mps, touchdown_max_mm,
//   turbulence_heave_mm_per_mps, turbulence_roll_deg_per_mps, turbulence_max_mm.
// [safety]: home_time_s, engage_time_s, ease_time_s (> 0), max_engagement_accel
//   (per s^2, > 0), missing_snapshot_ms (10..2000; 200 by default).
// [loop]: rate_hz (1..1000, default 200), max_rate_hz (the most updates a second
//   when snapshots come faster than rate_hz, default 1000, >= rate_hz),
//   max_extrapolation_ms (0..200, default 50).
#pragma once

#include <expected>
#include <filesystem>
#include <string>

#include "client/motion/output_config.h"
#include "shared/common/error.h"
#include "shared/motion/motion_effects.h"
#include "shared/motion/motion_supervisor.h"
#include "shared/motion/platform_geometry.h"
#include "shared/motion/washout.h"

namespace sortie::motion {

struct LoopParams {
  double rate_hz = 200.0;
  double max_rate_hz = 1000.0;
  double max_extrapolation_s = 0.05;
};

struct MotionConfig {
  std::string file;  // where it came from, for logs
  PlatformGeometry geometry;
  WashoutParams washout;  // dofs set from the geometry
  EffectsParams effects;
  SupervisorParams safety;
  LoopParams loop;
  OutputConfig output;
};

// Reads and checks `file`. Errors start with file:line where there is a line.
std::expected<MotionConfig, Error> LoadMotionConfig(const std::filesystem::path& file);
// The same from text (tests); `name` stands for the file in messages.
std::expected<MotionConfig, Error> ParseMotionConfig(std::string_view text,
                                                     const std::string& name);

}  // namespace sortie::motion
