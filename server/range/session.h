// A range session: its World, its state (created, running, paused, ended), its
// configuration and its publication schedule. A library like the World: no sockets,
// no clocks; the simulation thread owns every session.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "server/range/world.h"
#include "shared/geodesy/range_origin.h"

namespace sortie::range {

using SessionId = std::uint32_t;

enum class SessionState { kCreated, kRunning, kPaused, kEnded };
const char* ToString(SessionState state);  // "created", "running", "paused", "ended"

inline constexpr std::uint32_t kMinSnapshotRateHz = 10;
inline constexpr std::uint32_t kMaxSnapshotRateHz = 250;
inline constexpr std::uint32_t kDefaultSnapshotRateHz = 60;
inline constexpr std::uint32_t kDefaultSampleRateHz = 50;

struct SessionConfig {
  std::string name;
  geodesy::Geodetic origin;
  std::string join_code;
  std::uint32_t snapshot_rate_hz = kDefaultSnapshotRateHz;
  std::uint32_t sample_rate_hz = kDefaultSampleRateHz;
  CrashPolicy crash_policy = CrashPolicy::kRespawn;
  double spawn_airspeed_mps = 160.0;
  double spawn_altitude_m = 3000.0;
  bool spawn_in_air = false;  // types with landing gear too (else they start on the runway)
  control::ControlMode control_mode = control::ControlMode::kNormal;
};

// The spawn request of a session's configuration.
SpawnRequest SpawnRequestFor(const SessionConfig& config);

// The ground a session flies over: the range's own terrain (owned by the server, shared
// by every session at the range's origin), or ground of the session's own (flat at its
// origin's altitude, for a session placed elsewhere).
struct SessionTerrain {
  const environment::Terrain* terrain = nullptr;  // never null in a session
  std::unique_ptr<const environment::Terrain> owned;
};

class RangeSession {
 public:
  // Pre: `origin` is a valid range origin (RangeOrigin::Make succeeded), `spawn` planned
  // for this configuration over the terrain; `assets` (and a terrain the session does
  // not own) outlive the session.
  RangeSession(SessionId id, SessionConfig config, geodesy::RangeOrigin origin, const RangeAssets& assets,
               SessionTerrain terrain, SpawnPlan spawn, SessionWeather weather = {});

  SessionId Id() const { return id_; }
  const SessionConfig& Config() const { return config_; }
  const geodesy::RangeOrigin& Origin() const { return origin_; }
  SessionState State() const { return state_; }
  const environment::Terrain& Terrain() const { return *terrain_.terrain; }
  World& GetWorld() { return world_; }
  const World& GetWorld() const { return world_; }

  // State changes; false (and no change) if not allowed from the present state:
  // start from created; pause from running; resume from paused; end from anything but
  // ended. Each announces itself as an event.
  bool Start();
  bool Pause();
  bool Resume();
  bool End();
  bool Accepting() const { return state_ != SessionState::kEnded; }

  // Sets the snapshot rate; false if outside kMin..kMaxSnapshotRateHz.
  bool SetSnapshotRate(std::uint32_t hz);

  // Advances the world one tick if running (sim time stops while created or paused).
  // Returns true if it stepped.
  bool Advance();

  // Publication schedule. Snapshots follow the server's loop counter (so a paused
  // session keeps telling its members it is paused): exactly `rate` per 1000 loop ticks,
  // spaced as evenly as whole milliseconds allow. Samples follow sim time: every
  // 1000 / sample_rate ticks of the world, so a paused session records nothing.
  bool SnapshotDue(std::uint64_t loop_tick) const;
  bool SampleDue() const;

 private:
  SessionId id_;
  SessionConfig config_;
  geodesy::RangeOrigin origin_;
  SessionState state_ = SessionState::kCreated;
  SessionTerrain terrain_;  // before the world, which points into it
  World world_;
};

}  // namespace sortie::range
