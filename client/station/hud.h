// What the pilot reads: the F-16's head-up display (pitch ladder and flight-path marker
// drawn where they lie in the view, heading tape, airspeed, altitude, g, alpha, Mach,
// rounds, the gun cross, a score line), the six basic instruments of a light aircraft
// (airspeed, attitude, altimeter, turn coordinator, heading, vertical speed), and the
// warnings (stall, over-g, ground proximity, out of ammunition, lost connection).
// Drawn with Dear ImGui's draw lists over the scene; pure drawing from the values given.
#pragma once

#include <optional>
#include <string>

#include "client/station/camera.h"
#include "shared/math/types.h"

struct ImDrawList;
struct ImFont;

namespace sortie::station {

// The flight values the instruments show, SI.
struct FlightValues {
  math::Vec3 position_ned_m = math::Vec3::Zero();
  math::Vec3 velocity_ned_mps = math::Vec3::Zero();  // over the ground
  math::Quat q_ned_from_body = math::Quat::Identity();
  math::Vec3 omega_body_radps = math::Vec3::Zero();
  double airspeed_mps = 0.0;        // true
  double calibrated_airspeed_mps = 0.0;
  double alpha_rad = 0.0;
  double mach = 0.0;
  double load_factor_g = 1.0;       // normal load factor
  double height_above_ground_m = 1e9;
};

struct Warnings {
  bool stall = false;       // the wing is stalled (the server says)
  bool stall_horn = false;  // beyond the type's stall-warning angle of attack
  bool over_g = false;
  bool ground_proximity = false;
  bool out_of_ammunition = false;
  std::string banner;  // e.g. "CONNECTION LOST: ..." (empty: none)
};

struct HudInfo {
  FlightValues flight;
  Warnings warnings;
  bool armed = true;            // draws the gun cross and the rounds
  std::uint32_t rounds_left = 0;
  std::string score_line;       // "HITS 12  KILLS 1"
  // The lead-computing gunsight: where rounds fired now pass the target in front, and
  // its range (nothing without one within the gun's reach).
  std::optional<math::Vec3> pipper_ned_m;
  double pipper_range_m = 0.0;
  double alpha_warning_rad = 0.0;  // the type's stall-warning angle (0: none)
};

// The F-16 HUD over the cockpit (or any) view.
void DrawFighterHud(ImDrawList& draw, ImFont* font, const Camera& camera, const HudInfo& hud, int width, int height);

// The six basic instruments in a row of `size`-pixel dials from the bottom left.
void DrawSixPack(ImDrawList& draw, ImFont* font, const FlightValues& flight, float size, int width, int height);

// Warnings as text bands; the lost-connection banner across the middle.
void DrawWarnings(ImDrawList& draw, ImFont* font, const Warnings& warnings, int width, int height);

// Euler angles and heading of an attitude (roll, pitch, heading), radians.
struct Attitude {
  double roll = 0.0, pitch = 0.0, heading = 0.0;
};
Attitude AttitudeOf(const math::Quat& q_ned_from_body);

}  // namespace sortie::station
