// The motion platform's view of its session: the newest state of the one aircraft the
// platform follows (the station's own, or a callsign's for a standalone motion computer),
// with its arrival time and what the supervisor must know (connected, session running,
// crashed, frozen). A SessionListener: the link's network thread decodes the followed
// entity of each snapshot here (one entity, not the whole snapshot) and puts it in a
// slot under a mutex held only for the copy; the motion loop takes a copy whenever it
// runs and is woken by the notifier at each new one, so a snapshot reaches the platform
// without waiting for the loop's next period, and neither thread ever waits on the other.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "client/link/session_listener.h"
#include "shared/environment/wind.h"
#include "shared/wire/entity_state.h"

namespace sortie::motion {

// Whom to follow: the trainee's own aircraft, or the first aircraft with this callsign.
struct FollowTarget {
  bool own = false;
  std::string callsign;
};

struct MotionSample {
  std::uint64_t serial = 0;  // 1, 2, ... per new snapshot of the followed aircraft; 0: none yet
  std::uint64_t tick = 0;    // the server tick of the snapshot
  double arrival_s = 0.0;    // local steady clock
  wire::EntitySample entity;
  int aircraft_type = 0;  // the protocol's AircraftType (eye point, stall warning)
  math::Vec3 wind_ned_mps = math::Vec3::Zero();  // the air at it (own aircraft; else still air)
  double turbulence_sigma_mps = 0.0;             // the session's Dryden sigma_w at its height
  double touchdown_sink_mps = 0.0;               // sink rate of the last airborne snapshot
  double last_fired_s = -1e9;  // arrival of the last snapshot with new rounds fired
};

struct FeedStatus {
  bool connected = false;
  bool following = false;  // the followed aircraft is known and in the session
  bool session_running = false;
  bool crashed = false;  // crashed, not yet respawned
  std::uint32_t entity_id = 0;
  std::string reason;  // the last loss, for the log
};

class MotionFeed final : public link::SessionListener {
 public:
  explicit MotionFeed(FollowTarget target);

  // ---- Network side (SessionListener).
  void OnJoined(const v1::Joined& joined, double now_s) override;
  void OnSnapshot(const v1::Snapshot& snapshot, double arrival_s) override;
  void OnEvents(const v1::EventBatch& batch) override;
  void OnOwnState(const v1::OwnVehicleState& state) override;
  void OnInputSent(std::uint32_t, const control::PilotControls&, double) override {}
  void OnConnectionLost(const std::string& reason) override;

  // ---- Motion side: copies, any thread.
  MotionSample Latest() const;
  FeedStatus Status() const;
  // Waits until a sample newer than `serial` arrives, Wake() is called (once per call)
  // or `deadline` passes, whichever is first. One waiting thread.
  void WaitForNewer(std::uint64_t serial, std::chrono::steady_clock::time_point deadline);
  void Wake();

  std::uint64_t MalformedSamples() const;

 private:
  void FollowFrom(const v1::EntityInfo& info);  // under mutex_
  void SetWeather(const v1::Weather& weather);  // under mutex_

  FollowTarget target_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  MotionSample sample_;                         // guarded by mutex_
  FeedStatus status_;                           // guarded by mutex_
  std::optional<environment::WindModel> wind_;  // guarded by mutex_
  std::uint64_t malformed_ = 0;                 // guarded by mutex_
  bool woken_ = false;                          // guarded by mutex_
};

}  // namespace sortie::motion
