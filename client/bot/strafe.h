// The strafing pilot: sortie-bot's gunnery pattern, and the pilot the World's gunnery
// tests fly. A gunnery circuit: it takes a target of its own (pilots of one fleet spread
// over the targets by their index), runs in on it in a shallow dive, aims with the
// gunsight (weapons::SolveSight, the server's own ballistics), fires bursts while the
// sight says the rounds will pass within a few metres, pulls off before it gets close
// or low, extends past the target climbing back to its pattern altitude, turns back
// and runs in again: on the same target while it stands, on the next when it is
// destroyed, until the gun is empty or no target is left (then it orbits).
// Pure logic (no clocks, no I/O); one pilot per object; any thread, one at a time.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "client/bot/rate_stick.h"
#include "shared/control/stick_shaping.h"
#include "shared/math/types.h"
#include "shared/weapons/ballistics.h"
#include "shared/weapons/gun.h"
#include "shared/wire/entity_state.h"

namespace sortie::bot {

struct StrafeOptions {
  double run_in_distance_m = 3500.0;  // horizontal distance the attack starts from
  double fire_range_m = 1800.0;       // fire only inside this slant range
  double break_range_m = 600.0;       // break off inside this slant range
  double extend_distance_m = 2500.0;  // after the pass, fly on this far past the target before turning back
  double min_height_m = 150.0;        // or below this height above the target
  double aim_tolerance_m = 2.5;       // fire when the sight's miss is within this
  double max_dive_deg = 20.0;         // steeper than this: break
  // A ground target's reported position is where it stands: aim this far above it,
  // at the middle of a vehicle.
  double ground_aim_height_m = 1.2;
  // Pilot k of a fleet of n takes target k mod n (by id) when it chooses, so a fleet
  // spreads over the targets instead of queueing on the nearest.
  int pilot_index = 0;
};

struct StrafeTarget {
  std::uint32_t id = 0;
  math::Vec3 position_ned_m = math::Vec3::Zero();
  math::Vec3 velocity_ned_mps = math::Vec3::Zero();
};

struct StrafeCommand {
  control::StickInput stick;
  bool trigger = false;
};

class StrafePilot {
 public:
  enum class Phase { kOutbound, kTurnIn, kAttack, kBreak, kDone };

  // Pre: `gun` and `ballistics` outlive the pilot. `stick` is how the pilot's type turns
  // wanted rates into stick.
  StrafePilot(const weapons::GunType& gun, const weapons::Ballistics& ballistics, RateStick stick,
              StrafeOptions options = {});

  // The stick and trigger for the next `dt_s` seconds, given the aircraft's latest
  // state and the targets in sight. The first call fixes the pattern altitude (the
  // aircraft's) and the throttle.
  StrafeCommand Next(const wire::EntitySample& own, std::span<const StrafeTarget> targets, double dt_s);

  Phase CurrentPhase() const { return phase_; }
  std::optional<std::uint32_t> TargetId() const { return target_id_; }
  std::uint32_t Passes() const { return passes_; }  // attacks begun
  std::uint32_t TargetsChosen() const { return targets_chosen_; }

 private:
  const StrafeTarget* Choose(const wire::EntitySample& own, std::span<const StrafeTarget> targets);
  StrafeCommand Attack(const wire::EntitySample& own, const StrafeTarget& target, double dt_s);

  const weapons::GunType& gun_;
  const weapons::Ballistics& ballistics_;
  RateStick stick_;
  StrafeOptions options_;
  bool started_ = false;
  double altitude_m_ = 0.0;
  double throttle_ = 0.0;
  Phase phase_ = Phase::kTurnIn;
  std::optional<std::uint32_t> target_id_;
  std::uint32_t passes_ = 0;
  // The aim's integral of the lateral miss (rad s), from the start of the pass: a
  // crosswind drifts the rounds, which a proportional bank alone holds off the target.
  double aim_integral_lateral_ = 0.0;
  std::uint32_t targets_chosen_ = 0;
  bool fired_ = false;  // has pulled the trigger with rounds left
};

const char* ToString(StrafePilot::Phase phase);

}  // namespace sortie::bot
