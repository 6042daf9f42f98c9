#include "server/range/session.h"

#include <utility>

namespace sortie::range {

const char* ToString(SessionState state) {
  switch (state) {
    case SessionState::kCreated: return "created";
    case SessionState::kRunning: return "running";
    case SessionState::kPaused: return "paused";
    case SessionState::kEnded: return "ended";
  }
  return "unknown";
}

namespace {

WorldConfig WorldConfigFor(const SessionConfig& config, const environment::Terrain& terrain, SessionWeather weather) {
  WorldConfig w;
  w.terrain = &terrain;
  w.weather = std::move(weather);
  w.crash_policy = config.crash_policy;
  w.control_mode = config.control_mode;
  return w;
}

}  // namespace

SpawnRequest SpawnRequestFor(const SessionConfig& config) {
  SpawnRequest r;
  r.airspeed_mps = config.spawn_airspeed_mps;
  r.altitude_m = config.spawn_altitude_m;
  r.in_air = config.spawn_in_air;
  return r;
}

RangeSession::RangeSession(SessionId id, SessionConfig config, geodesy::RangeOrigin origin,
                           const RangeAssets& assets, SessionTerrain terrain, SpawnPlan spawn, SessionWeather weather)
    : id_(id),
      config_(std::move(config)),
      origin_(std::move(origin)),
      terrain_(std::move(terrain)),
      world_(assets, WorldConfigFor(config_, *terrain_.terrain, std::move(weather)), std::move(spawn)) {
  world_.AddEvent(EventType::kSessionCreated, 0, "session '" + config_.name + "' created");
}

bool RangeSession::Start() {
  if (state_ != SessionState::kCreated) return false;
  state_ = SessionState::kRunning;
  world_.AddEvent(EventType::kSessionStarted, 0, "session started");
  return true;
}

bool RangeSession::Pause() {
  if (state_ != SessionState::kRunning) return false;
  state_ = SessionState::kPaused;
  world_.AddEvent(EventType::kSessionPaused, 0, "session paused");
  return true;
}

bool RangeSession::Resume() {
  if (state_ != SessionState::kPaused) return false;
  state_ = SessionState::kRunning;
  world_.AddEvent(EventType::kSessionResumed, 0, "session resumed");
  return true;
}

bool RangeSession::End() {
  if (state_ == SessionState::kEnded) return false;
  state_ = SessionState::kEnded;
  world_.AddEvent(EventType::kSessionEnded, 0, "session ended");
  return true;
}

bool RangeSession::SetSnapshotRate(std::uint32_t hz) {
  if (hz < kMinSnapshotRateHz || hz > kMaxSnapshotRateHz) return false;
  config_.snapshot_rate_hz = hz;
  world_.AddEvent(EventType::kSnapshotRate, 0, "snapshot rate " + std::to_string(hz) + " Hz");
  return true;
}

bool RangeSession::Advance() {
  if (state_ != SessionState::kRunning) return false;
  world_.Step();
  return true;
}

bool RangeSession::SnapshotDue(std::uint64_t loop_tick) const {
  // The count of snapshots due by tick k is floor(k * rate / 1000); publish when it grows.
  const std::uint64_t rate = config_.snapshot_rate_hz;
  return loop_tick == 0 || (loop_tick * rate) / 1000 != ((loop_tick - 1) * rate) / 1000;
}

bool RangeSession::SampleDue() const {
  const std::uint64_t interval = std::max<std::uint64_t>(1, 1000 / config_.sample_rate_hz);
  return world_.CurrentTick() % interval == 0;
}

}  // namespace sortie::range
