// One entity's recent snapshots and its state at any tick between or after them: what
// a station draws of everyone but itself. Between two snapshots the position follows
// the cubic (Hermite) curve through both positions with both velocities, the attitude
// the shortest rotation between them, the effectors and throttle straight lines; so a
// dropped snapshot leaves the path smooth, only a little less exact. After the newest
// snapshot the entity flies on with its velocity and rates for at most
// kMaxExtrapolationTicks, then is held there and flagged (the station shows it as
// stale). Plain value; one thread at a time.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "shared/wire/entity_state.h"

namespace sortie::link {

// How long an entity flies on without news: a quarter second is five snapshots lost at
// 20 Hz, longer than any ordinary hiccup and short enough that a held aircraft is not
// far from where it is.
inline constexpr double kMaxExtrapolationTicks = 250.0;

enum class TrackState {
  kInterpolated,  // between two snapshots
  kExtrapolated,  // after the newest, within the limit
  kHeld,          // after the newest, beyond the limit: held and flagged
};

struct TrackedEntity {
  wire::EntitySample sample;  // at the asked tick (position, attitude, rates, effectors)
  TrackState state = TrackState::kInterpolated;
  double age_ticks = 0.0;     // how far past the newest snapshot (0 when interpolated)
};

class EntityTrack {
 public:
  static constexpr std::size_t kCapacity = 32;

  // Adds the entity's state at server tick `tick`. An older or repeated tick is ignored.
  void Add(std::uint64_t tick, const wire::EntitySample& sample);
  // The entity at (fractional) server tick `tick`; nothing if it has no snapshot yet.
  // Before the oldest snapshot kept: the oldest.
  std::optional<TrackedEntity> At(double tick) const;
  std::optional<std::uint64_t> NewestTick() const;

 private:
  struct Entry {
    std::uint64_t tick = 0;
    wire::EntitySample sample;
  };
  std::array<Entry, kCapacity> ring_{};
  std::size_t count_ = 0;  // entries held (<= kCapacity)
  std::size_t next_ = 0;   // where the next goes
  const Entry& FromNewest(std::size_t back) const { return ring_[(next_ + kCapacity - 1 - back) % kCapacity]; }
};

}  // namespace sortie::link
