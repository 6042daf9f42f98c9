// A station's decoded view of its session: every entity with what it is and where it
// is now (others interpolated, its own aircraft predicted), the events as they come,
// the server's clock, and whether the link is alive. Used by the cockpit station, the
// motion driver and (for what they need) the bots.
//
// Threads, and why a hand-off. The link runs on a network thread and must never wait
// for a frame; the render loop must never wait for the network. So the network side
// (the On* calls, from the link's handlers) only copies what arrived into an inbox under
// a mutex, and the render side calls Poll() once per frame, which swaps the inbox out
// (a few pointer moves under the same mutex) and decodes and integrates it on the
// render thread. Neither side holds the lock for longer than a swap; everything the
// accessors return belongs to the render thread and is valid until the next Poll.
// OnInputSent may come from a third thread (the input timer): it uses the same inbox.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "client/link/entity_track.h"
#include "client/link/own_prediction.h"
#include "client/link/session_listener.h"
#include "client/link/server_clock.h"
#include "shared/environment/terrain.h"
#include "shared/wire/event.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::link {

enum class LinkState {
  kConnecting,  // no session joined yet
  kLive,        // snapshots arriving
  kLost,        // the connection ended (OnConnectionLost) or the server fell silent
};

struct WorldViewStats {
  std::uint64_t snapshots = 0;
  std::uint64_t events = 0;
  std::uint64_t own_states = 0;
  std::uint64_t malformed_entities = 0;  // entity states that did not decode: skipped
  std::uint64_t malformed_events = 0;
  std::uint64_t rejected_own_states = 0;
};

// An entity as the view knows it.
struct ViewEntity {
  v1::EntityInfo info;  // what it is (type, callsign, mesh, effectors)
  EntityTrack track;
  bool removed = false;  // left, was removed or destroyed: kept one Poll for the station
};

class WorldView final : public SessionListener {
 public:
  // `models` outlives the view. A session's terrain comes with its Joined (flat
  // terrain, from its TerrainInfo) or from SetTerrain (a station that loaded the range's
  // elevation model by name and checksum).
  explicit WorldView(const vehicle::VehicleModels& models, PredictionOptions prediction = {});

  // ---- Network side: any thread; never blocks longer than a swap.
  void OnJoined(const v1::Joined& joined, double now_s) override;
  void OnSnapshot(const v1::Snapshot& snapshot, double arrival_s) override;
  void OnEvents(const v1::EventBatch& batch) override;
  void OnOwnState(const v1::OwnVehicleState& state) override;
  void OnInputSent(std::uint32_t sequence, const control::PilotControls& controls, double sent_s) override;
  void OnConnectionLost(const std::string& reason) override;

  // ---- Render side: once per frame, then the accessors.
  void Poll(double now_s);

  LinkState State() const { return state_; }
  const std::string& LostReason() const { return lost_reason_; }
  // Seconds since the last snapshot arrived (0 before any).
  double SilenceS() const { return silence_s_; }
  std::uint32_t OwnEntityId() const { return own_id_; }
  const v1::SessionInfo& Session() const { return session_; }
  const environment::Terrain& Terrain() const { return *terrain_; }
  // The same, shared: a holder keeps it alive, so a new terrain never reuses its address.
  std::shared_ptr<const environment::Terrain> SharedTerrain() const { return terrain_; }
  void SetTerrain(std::shared_ptr<const environment::Terrain> terrain);

  // The tick others are shown at: the server's newest minus the interpolation delay
  // (two snapshot intervals plus the measured jitter).
  double RenderTick() const { return render_tick_; }
  double InterpolationDelayTicks() const { return delay_ticks_; }
  const std::map<std::uint32_t, ViewEntity>& Entities() const { return entities_; }
  // An entity at the render tick (others) or predicted (own, when it has a state).
  std::optional<TrackedEntity> EntityNow(std::uint32_t id) const;
  // The own aircraft predicted at this Poll's time.
  const std::optional<PredictedPose>& Own() const { return own_; }
  // Events decoded since the previous Poll, in order.
  const std::vector<wire::Event>& NewEvents() const { return new_events_; }
  const ServerClock& Clock() const { return clock_; }
  const PredictionStats& Prediction() const { return prediction_ ? prediction_->Stats() : no_prediction_; }
  // The air at the own aircraft as the server last reported it (zero without one).
  math::Vec3 OwnWindNed() const { return prediction_ ? prediction_->WindNed() : math::Vec3::Zero(); }
  const WorldViewStats& Stats() const { return stats_; }

  // A server silent for this long counts as lost (its snapshots come at 10 Hz or more).
  static constexpr double kSilenceLostS = 1.0;

 private:
  struct Arrived {
    v1::Snapshot snapshot;
    double arrival_s = 0.0;
  };
  struct SentInput {
    std::uint32_t sequence = 0;
    control::PilotControls controls;
    double sent_s = 0.0;
  };
  // What the network side hands over.
  struct Inbox {
    std::optional<v1::Joined> joined;
    std::vector<Arrived> snapshots;
    std::vector<v1::EventBatch> events;
    std::vector<v1::OwnVehicleState> own_states;
    std::vector<SentInput> inputs;
    std::optional<std::string> lost;
  };

  // A fresh prediction over the current terrain in the session's control mode.
  void MakePrediction();
  void TakeJoined(const v1::Joined& joined);
  void TakeSnapshot(const Arrived& arrived);
  void TakeEvents(const v1::EventBatch& batch);

  std::mutex inbox_mutex_;
  Inbox inbox_;  // guarded by inbox_mutex_

  // Render side.
  const vehicle::VehicleModels& models_;
  PredictionOptions prediction_options_;
  std::unique_ptr<OwnPrediction> prediction_;
  std::shared_ptr<const environment::Terrain> terrain_;
  v1::SessionInfo session_;
  std::uint32_t own_id_ = 0;
  LinkState state_ = LinkState::kConnecting;
  std::string lost_reason_;
  std::optional<double> last_snapshot_s_;
  double silence_s_ = 0.0;
  ServerClock clock_;
  double render_tick_ = 0.0;
  double delay_ticks_ = 0.0;
  std::map<std::uint32_t, ViewEntity> entities_;
  std::optional<PredictedPose> own_;
  std::vector<wire::Event> new_events_;
  WorldViewStats stats_;
  PredictionStats no_prediction_;
};

}  // namespace sortie::link
