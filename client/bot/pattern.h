// The flying of one scripted pilot: from its own aircraft's latest state (as decoded
// from a snapshot) to the next stick input, for the patterns sortie-bot offers. Plain
// values and pure logic (no clocks, no I/O: time comes in as the input interval), so
// the same seed and the same states give the same inputs. One pilot per object; any
// thread, one at a time.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <string_view>

#include "client/bot/rate_stick.h"
#include "shared/control/stick_shaping.h"
#include "shared/wire/entity_state.h"

namespace sortie::bot {

enum class Pattern {
  kLevel,        // wings level at the altitude it started at (small corrections)
  kOrbit,        // a constant 30 degree bank to the right, holding altitude
  kFigureEight,  // 45 degrees of bank, reversed after each full circle
  kRandom,       // random stick from a fixed seed, bounded, inside an envelope
  kStrafe,       // gun runs on the nearest target in the snapshots (strafe.h); not in "mixed"
  kCircuit,      // take-off, a circuit and a landing on the session's runway (circuit.h); not in "mixed"
};

inline constexpr Pattern kAllPatterns[] = {Pattern::kLevel, Pattern::kOrbit, Pattern::kFigureEight,
                                           Pattern::kRandom};

const char* ToString(Pattern pattern);  // "level", "orbit", "figure-eight", "random", "strafe", "circuit"
// One of the names above; nothing for anything else ("mixed" is the caller's business).
std::optional<Pattern> ParsePattern(std::string_view name);

// Bounds of the pattern's commands, so that no pattern flies anything violent.
inline constexpr double kMaxRollRateDegS = 20.0;
inline constexpr double kMaxPitchRateDegS = 8.0;
inline constexpr double kRandomMaxStick = 0.3;
// The random pattern's envelope: beyond any of these the level autopilot flies.
inline constexpr double kRandomBankLimitDeg = 60.0;
inline constexpr double kRandomPitchLimitDeg = 20.0;
inline constexpr double kRandomAltitudeBandM = 500.0;  // about the starting altitude
inline constexpr double kRandomHoldS = 0.5;            // a random stick position is held this long

class PatternPilot {
 public:
  // `seed` only matters for kRandom (fixed per pilot, so runs repeat); `stick` is how
  // the pilot's type turns wanted rates into stick.
  PatternPilot(Pattern pattern, std::uint32_t seed, RateStick stick);

  // The stick for the next `dt_s` seconds given the aircraft's latest state. The first
  // call fixes the altitude to hold and the throttle (held as the aircraft had it).
  // Every value returned is within the stick's range.
  control::StickInput Next(const wire::EntitySample& own, double dt_s);

  Pattern GetPattern() const { return pattern_; }
  // Figure-eight: the bank's sign now (+1 right, -1 left); 1 for the others.
  int TurnDirection() const { return direction_; }

 private:
  // Stick toward a bank angle while holding the starting altitude.
  control::StickInput Hold(const wire::EntitySample& own, double bank_rad, double dt_s);

  Pattern pattern_;
  RateStick stick_;
  std::mt19937 random_;
  bool started_ = false;
  double altitude_m_ = 0.0;
  double throttle_ = 0.0;
  // Figure-eight: heading turned since the last reversal.
  int direction_ = 1;
  double last_heading_rad_ = 0.0;
  double turned_rad_ = 0.0;
  // Random: the current stick and how long it is still held.
  control::StickInput random_stick_;
  double random_left_s_ = 0.0;
};

// The patterns' small autopilot: stick toward `bank_rad` while steering the flight path
// toward `altitude_m` (at most `max_flight_path_rad` up or down), throttle as given,
// through `stick` for the next `dt_s` seconds.
inline constexpr double kMaxFlightPathRad = 0.05;
control::StickInput HoldBankAndAltitude(const wire::EntitySample& own, double bank_rad, double altitude_m,
                                        double throttle, RateStick& stick, double dt_s,
                                        double max_flight_path_rad = kMaxFlightPathRad);

}  // namespace sortie::bot
