// The simulation thread's side of the server: every range session, the clients'
// roles and memberships as the simulation sees them, and the handling of their
// requests. It owns the Worlds and is called from one thread only (the simulation
// thread): Handle() for each request drained from the inbound queue, Tick() once per
// 1 ms loop tick, TakeOutbound() to collect what the network thread must send. It
// never touches a socket or the disk: frames go out through Outbound (built by
// session_messages.h), records through the SessionLog (built by session_records.h),
// trims go to the TrimWorker.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "server/net/inbound.h"
#include "server/net/outbound.h"
#include "server/net/session_log.h"
#include "server/net/session_messages.h"
#include "server/net/trim_worker.h"
#include "server/range/session.h"

namespace sortie::server {

// How often the session list is rebuilt while sessions run (loop ticks).
inline constexpr std::uint64_t kSummaryRefreshTicks = 100;

struct SimulationOptions {
  range::SessionId first_session_id = 1;   // above every id in the store
  std::uint64_t reconnect_grace_ticks = 30'000;  // a dropped trainee's aircraft waits this long
  std::string server_version;
};

struct SimulationStats {
  std::uint64_t inputs_applied = 0;
  std::uint64_t inputs_stale = 0;      // older sequence than the last: ignored
  std::uint64_t snapshots_published = 0;
  std::uint64_t snapshot_bytes = 0;    // of all published snapshots (one encoding each)
  std::uint64_t samples_recorded = 0;
  std::uint64_t events = 0;
  std::uint64_t event_bytes = 0;       // of all published event batches
};

class Simulation {
 public:
  // `assets`, `log` and `trims` must outlive the simulation; the worker's jobs come
  // back through the inbound queue as RepositionTrimmed requests.
  Simulation(const range::RangeAssets& assets, SessionLog& log, TrimWorker& trims, SimulationOptions options);

  void Handle(Inbound request);
  // One loop tick: running sessions advance one world tick; snapshots, samples and
  // events due are published; disconnected aircraft past their grace are removed.
  // Weapons events (rounds fired, impacts, hits) wait for the session's next snapshot
  // and go out in one batch just before it; every other event goes out at once.
  void Tick(std::uint64_t loop_tick);
  Outbound TakeOutbound();

  // Ends every session that has not ended (server shutdown), with events and records.
  void EndAllSessions(const std::string& reason);

  const SimulationStats& Stats() const { return stats_; }
  std::size_t SessionCount() const { return sessions_.size(); }
  std::size_t AircraftCount() const;
  // For tests: a session by id, or null.
  const range::RangeSession* FindSessionForTest(range::SessionId id) const;

 private:
  struct Client {
    v1::Role role = v1::ROLE_UNSPECIFIED;
    std::string name;
    range::SessionId session = 0;
    range::EntityId entity = 0;  // trainees
    std::string resume_token;
  };
  // A trainee's aircraft whose connection dropped, kept for the grace period.
  struct Orphan {
    range::SessionId session = 0;
    range::EntityId entity = 0;
    std::uint64_t deadline_loop_tick = 0;
    std::string client_name;
  };

  void OnCreate(ConnectionId from, std::uint32_t request_id, CreateSessionRequest& request);
  void OnJoin(ConnectionId from, std::uint32_t request_id, const JoinSessionRequest& request);
  void OnLeave(ConnectionId from, std::uint32_t request_id, const LeaveSessionRequest& request);
  void OnInput(ConnectionId from, const InputRequest& request);
  void OnResume(ConnectionId from, std::uint32_t request_id, const ResumeRequest& request);
  void OnCommand(ConnectionId from, std::uint32_t request_id, const CommandRequest& request);
  void OnPlaceTargets(ConnectionId from, std::uint32_t request_id, range::RangeSession& session,
                      const v1::InstructorCommand::PlaceTargets& command);
  // A reposition: its trim to the worker (the ack follows in OnRepositionTrimmed).
  void PostReposition(ConnectionId from, std::uint32_t request_id, const range::RangeSession& session,
                      const v1::InstructorCommand::Reposition& reposition);
  void OnRepositionTrimmed(ConnectionId from, std::uint32_t request_id, const RepositionTrimmed& done);
  void OnScores(ConnectionId from, std::uint32_t request_id, const ScoresRequest& request);
  void OnClosed(ConnectionId from);
  void OnRecorderFailure(const RecorderFailure& failure);

  // Takes a connection out of its session (aircraft removed unless `orphan`).
  void Detach(ConnectionId connection, Client& client, bool orphan);

  void Reply(ConnectionId to, std::uint32_t request_id, v1::ServerMessage message, bool close_after = false);
  void ReplyError(ConnectionId to, std::uint32_t request_id, v1::ErrorCode code, const std::string& message);
  void PublishSnapshot(range::RangeSession& session);
  void PublishEvents(range::RangeSession& session);
  void RecordSamples(range::RangeSession& session);
  void PublishSummaries();
  // The session has ended: its scores go to the store.
  void RecordScores(const range::RangeSession& session);
  std::string NewToken();

  const range::RangeAssets& assets_;
  SessionLog& log_;
  TrimWorker& trims_;
  SimulationOptions options_;
  range::SessionId next_session_id_;
  std::uint64_t loop_tick_ = 0;
  std::uint64_t token_counter_ = 0;
  std::map<range::SessionId, std::unique_ptr<range::RangeSession>> sessions_;
  std::unordered_map<ConnectionId, Client> clients_;
  std::unordered_map<std::string, Orphan> orphans_;  // by resume token
  Outbound outbound_;
  bool summaries_dirty_ = true;
  SimulationStats stats_;
  SnapshotEncoder snapshots_;
  v1::ServerMessage own_state_scratch_;  // reused by every own-state encoding
};

}  // namespace sortie::server
