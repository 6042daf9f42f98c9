// The weapons phase of a tick: every round in flight is flown one 1 ms step, and its
// swept segment (from where it was to where it is) is tested against everything it
// could hit: a broad phase over a spatial hash of bounding spheres, then the segment in
// each candidate's own frame at both ends of the step (so moving and rotating targets
// are exact) against that mesh's BVH. The earliest hit along the segment wins, the
// ground included; a round hits at most once and never its own shooter before it has
// flown clear.
//
// Rounds live in flat arrays (one 48-byte record each): 20,000 of them must take a fraction
// of a millisecond. Owned by a World, used by its thread only; no allocation in Step
// once the arrays have grown to their working size.
#pragma once

#include <cstdint>
#include <vector>

#include "server/range/ground_ceiling.h"
#include "server/range/target.h"
#include "shared/environment/terrain.h"
#include "shared/math/types.h"
#include "shared/weapons/ballistics.h"

namespace sortie::range {

// Something rounds can hit this tick: a target or an aircraft, at its pose at the start
// (0) and the end (1) of the step. Poses map the object's own frame to range
// coordinates: p_ned = position + rotation * p_local.
struct Hittable {
  std::uint32_t entity = 0;
  TargetModel model;
  math::Mat3 rotation0 = math::Mat3::Identity(), rotation1 = math::Mat3::Identity();
  math::Vec3 position0 = math::Vec3::Zero(), position1 = math::Vec3::Zero();
};

struct RoundHit {
  std::uint32_t round = 0;
  std::uint32_t shooter = 0;
  std::uint32_t target = 0;                     // the Hittable's entity
  math::Vec3 point_local = math::Vec3::Zero();  // on the mesh, in the target's own frame
  math::Vec3 point_ned = math::Vec3::Zero();
  math::Vec3 velocity_ned_mps = math::Vec3::Zero();  // the round's, at impact
};

struct RoundImpact {
  std::uint32_t round = 0;
  std::uint32_t shooter = 0;
  math::Vec3 point_ned = math::Vec3::Zero();  // on the ground
  math::Vec3 velocity_ned_mps = math::Vec3::Zero();
};

struct RoundExpiry {
  std::uint32_t round = 0;
  std::uint32_t shooter = 0;
};

struct WeaponsStepResult {
  std::vector<RoundHit> hits;
  std::vector<RoundImpact> impacts;   // rounds that hit the ground
  std::vector<RoundExpiry> expired;   // reached the maximum time of flight
  void Clear() {
    hits.clear();
    impacts.clear();
    expired.clear();
  }
};

// Rounds faster than this (relative to the range) are refused: the broad phase's cells
// are sized by the distance a round can travel in a step.
inline constexpr double kMaxRoundSpeedMps = 2500.0;

class WeaponsPhase {
 public:
  // Pre: `ballistics` outlives the phase.
  WeaponsPhase(const weapons::Ballistics& ballistics, const weapons::GunType& gun, double step_s);

  // Adds a round fired `fraction_of_step` (0, 1] of a step before the end of the coming
  // Step, at the given state: it flies only that part of the step. False (and nothing
  // added) for a non-finite state, a speed above kMaxRoundSpeedMps or a fraction
  // outside (0, 1].
  bool AddRound(std::uint32_t round_id, std::uint32_t shooter, const math::Vec3& position_ned_m,
                const math::Vec3& velocity_ned_mps, double fraction_of_step);

  // One step: fly, collide, retire; a round that meets the terrain impacts on it. What
  // happened replaces `out`'s contents, in a deterministic order.
  void Step(const std::vector<Hittable>& hittables, const environment::Terrain& terrain, WeaponsStepResult& out);

  std::size_t RoundsInFlight() const { return state_.size(); }
  // Round i's state now (i < RoundsInFlight(); order changes as rounds retire).
  math::Vec3 Position(std::size_t i) const { return {state_[i].x, state_[i].y, state_[i].z}; }
  math::Vec3 Velocity(std::size_t i) const { return {state_[i].vx, state_[i].vy, state_[i].vz}; }
  std::uint32_t RoundId(std::size_t i) const { return id_[i]; }
  std::uint32_t Shooter(std::size_t i) const { return shooter_[i]; }

  // Drops every round (a session reset); nothing is reported for them.
  void Clear();

 private:
  // A hittable as the broad and narrow phases need it this step.
  struct Candidate {
    const Hittable* hittable = nullptr;
    double radius_m = 0.0;        // the mesh's bounding sphere about its origin
    double reach_m = 0.0;         // radius grown by everything that moves in a step
  };
  struct Cell {
    std::int64_t key = 0;
    std::uint32_t first = 0, count = 0;  // into cell_members_; count 0: empty slot
  };

  void BuildGrid(const std::vector<Hittable>& hittables);
  const Cell* FindCell(std::int64_t key) const;
  // Round i's step, from state_[i] to next_[i] (flown for `fraction` of the step),
  // against the ground and its cell's candidates: a hit, impact or expiry goes into
  // `out` and the round into retired_.
  void Collide(std::size_t i, double fraction, const environment::Terrain& terrain, WeaponsStepResult& out);
  // Drops the rounds listed in retired_ (ascending indices).
  void RemoveRetired();

  const weapons::Ballistics& ballistics_;
  double step_s_;
  std::uint32_t max_age_steps_;
  std::uint32_t safe_age_steps_;  // up to this age a round cannot hit its shooter
  double max_round_step_m_;       // the farthest a round can fly in a step

  // The rounds, one entry per array each.
  std::vector<weapons::Ballistics::RoundState> state_;
  // Rounds [0, settled_) have flown a step and take whole ones; those added since, at
  // the end, fly new_fraction_[i - settled_] of the next.
  std::size_t settled_ = 0;
  std::vector<double> new_fraction_;
  std::vector<std::uint32_t> id_, shooter_;
  std::vector<std::uint64_t> born_;  // steps_ when added: a round's age is steps_ - born
  std::uint64_t steps_ = 0;          // Step calls so far
  // Scratch of a step: the rounds' state at its end, and which rounds retire.
  std::vector<weapons::Ballistics::RoundState> next_;
  std::vector<std::uint32_t> attention_;  // the sieve's rounds, ascending
  std::vector<std::uint32_t> retired_;    // indices, ascending

  // Broad phase: horizontal cells (north, east) of kCellSizeM, hashed with open
  // addressing to the candidates whose reach overlaps them. A round looks up the one
  // cell its step ends in: a candidate it can reach overlaps that cell, because the
  // reach includes the whole step's travel.
  std::vector<Candidate> candidates_;
  // The sieve's ground: built for the terrain last stepped over (a session's terrain
  // does not change; a new one is recognised by its address and checksum).
  GroundCeiling ground_;
  const environment::Terrain* ground_of_ = nullptr;
  std::uint64_t ground_checksum_ = 0;
  std::vector<Cell> cells_;                  // power-of-two table of 2^cell_bits_ slots
  int cell_bits_ = 4;
  std::vector<std::uint64_t> occupied_;     // filter: a bit per cell (aliased every 256 cells)
  std::vector<std::uint32_t> cell_members_;  // candidate indices, grouped by cell
  std::vector<std::pair<std::int64_t, std::uint32_t>> cell_build_;  // (cell, candidate), sorted
};

}  // namespace sortie::range
