// A scripted pilot flying an airfield circuit from the range's runway, as a student
// does on a first solo: the take-off roll on the centreline, rotation, climb-out, a
// left-hand circuit (crosswind, downwind, base, final) at circuit height, a stabilised
// approach on a 3 degree glide path, the flare, the landing roll and a stop on the
// runway with the brakes. For any type with landing gear and circuit speeds
// (shared/vehicle/vehicle.h); the type's own numbers come from its registration.
//
// Plain values and pure logic (no clocks, no I/O: time comes in as the input interval),
// as pattern.h. One pilot per object; any thread, one at a time.
#pragma once

#include <cstddef>
#include <cstdint>

#include "client/bot/rate_stick.h"
#include "shared/control/pilot_controls.h"
#include "shared/math/types.h"
#include "shared/vehicle/vehicle.h"
#include "shared/wire/entity_state.h"

namespace sortie::bot {

// The runway flown from, in range coordinates (as the session's TerrainInfo gives it).
struct CircuitRunway {
  math::Vec3 threshold_ned_m = math::Vec3::Zero();  // centre of the threshold, on the surface
  double heading_rad = 0.0;                          // from the threshold along the runway
  double length_m = 0.0;
};

struct CircuitOptions {
  double circuit_height_m = 300.0;     // 1,000 ft above the runway, the usual light-aircraft circuit
  double turn_crosswind_height_m = 150.0;  // 500 ft: climb-out ends, the crosswind turn begins
  double downwind_offset_m = 1200.0;   // downwind leg from the centreline (left of it)
  double base_turn_before_threshold_m = 1400.0;  // downwind ends this far before the threshold
  double glide_path_rad = 0.0524;      // 3 deg
  double aim_point_m = 150.0;          // past the threshold, where the glide path meets the runway
  double flare_height_m = 6.0;         // wheels above the runway: the flare begins
  double max_bank_rad = 0.436;         // 25 deg: a student's circuit turns
  // The session's steady wind (NED, m/s), so the leg speeds are airspeeds.
  math::Vec3 wind_ned_mps = math::Vec3::Zero();
};

enum class CircuitLeg : std::uint8_t {
  kTakeoffRoll,
  kClimbOut,
  kCrosswind,
  kDownwind,
  kBase,
  kFinal,
  kFlare,
  kLandingRoll,
  kStopped,  // at rest on the runway, brakes on
};

inline constexpr std::size_t kCircuitLegCount = static_cast<std::size_t>(CircuitLeg::kStopped) + 1;

const char* ToString(CircuitLeg leg);

class CircuitPilot {
 public:
  // `air_stick` flies the type in the air in the session's control mode; on the wheels
  // the controls are mechanical in every mode (the pedals steer the nose wheel), so the
  // pilot flies them through a direct stick of its own.
  CircuitPilot(const CircuitRunway& runway, const vehicle::CircuitSpeeds& speeds, RateStick air_stick,
               const CircuitOptions& options = {});

  // The controls for the next `dt_s` seconds given the aircraft's latest state. The
  // first call must come while it stands on the runway (it measures its height there).
  // Every value returned is within the controls' ranges.
  control::PilotControls Next(const wire::EntitySample& own, double dt_s);

  CircuitLeg Leg() const { return leg_; }
  // Seconds spent in the current leg.
  double LegSeconds() const { return leg_s_; }

 private:
  // Position in the runway's frame: along it from the threshold, to its right, up.
  struct RunwayFrame {
    double along_m, right_m, height_m;
  };
  RunwayFrame InRunwayFrame(const math::Vec3& position_ned_m) const;
  void Enter(CircuitLeg leg);
  // The wanted ground track to follow the line through `(along, right)` heading
  // `line_heading_rad`, from where the aircraft is.
  double TrackToLine(const RunwayFrame& at, double along_m, double right_m, double line_heading_rad) const;
  control::PilotControls OnTheWheels(const wire::EntitySample& own, const RunwayFrame& at, double dt_s);
  control::PilotControls InTheAir(const wire::EntitySample& own, const RunwayFrame& at, double dt_s);
  std::uint32_t FlapButton(double dt_s);

  CircuitRunway runway_;
  vehicle::CircuitSpeeds speeds_;
  RateStick air_stick_;
  RateStick ground_stick_;
  CircuitOptions options_;
  CircuitLeg leg_ = CircuitLeg::kTakeoffRoll;
  double leg_s_ = 0.0;
  bool started_ = false;
  double gear_height_m_ = 0.0;   // the c.g.'s height above the runway standing on it
  double pitch_target_rad_ = 0.0;  // climb: the attitude the speed-on-pitch loop holds
  double throttle_integral_ = 0.0;
  // Flap presses still to make, and the button's phase (a press is a held button then
  // a released one, so the type sees one edge per detent).
  int flap_presses_left_ = 0;
  double flap_button_s_ = 0.0;
};

}  // namespace sortie::bot
