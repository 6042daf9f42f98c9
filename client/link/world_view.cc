#include "client/link/world_view.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "shared/wire/entity_codec.h"
#include "shared/wire/event_codec.h"

namespace sortie::link {
namespace {

// At least this much interpolation delay, in ticks, whatever the measured jitter: a
// snapshot that is a millisecond late must not push others into extrapolation.
constexpr double kMinDelayTicks = 10.0;
// Malformed input is logged this many times, then only counted.
constexpr std::uint64_t kLoggedMalformed = 5;

std::shared_ptr<const environment::Terrain> FlatTerrainOf(const v1::SessionInfo& session) {
  const v1::TerrainInfo& info = session.terrain();
  const double elevation = info.name() == "flat" || info.name().empty() ? info.flat_elevation_m()
                                                                        : session.range_origin().altitude_m();
  std::vector<environment::Runway> runways;
  for (const v1::Runway& r : info.runways())
    if (std::fabs(r.elevation_m() - elevation) < 0.5)
      runways.push_back({r.name(), r.threshold_north_m(), r.threshold_east_m(), r.elevation_m(),
                         r.heading_deg() * M_PI / 180.0, r.length_m(), r.width_m()});
  auto flat = environment::Terrain::Flat(elevation, std::move(runways));
  if (!flat) flat = environment::Terrain::Flat(0.0);  // an elevation outside the terrain's limits
  return std::make_shared<const environment::Terrain>(std::move(*flat));
}

}  // namespace

WorldView::WorldView(const vehicle::VehicleModels& models, PredictionOptions prediction)
    : models_(models), prediction_options_(prediction), terrain_(FlatTerrainOf(v1::SessionInfo{})) {}

// ---- Network side

void WorldView::OnJoined(const v1::Joined& joined, double) {
  std::lock_guard lock(inbox_mutex_);
  inbox_.joined = joined;
  inbox_.lost.reset();
}

void WorldView::OnSnapshot(const v1::Snapshot& snapshot, double arrival_s) {
  std::lock_guard lock(inbox_mutex_);
  inbox_.snapshots.push_back({snapshot, arrival_s});
}

void WorldView::OnEvents(const v1::EventBatch& batch) {
  std::lock_guard lock(inbox_mutex_);
  inbox_.events.push_back(batch);
}

void WorldView::OnOwnState(const v1::OwnVehicleState& state) {
  std::lock_guard lock(inbox_mutex_);
  inbox_.own_states.push_back(state);
}

void WorldView::OnInputSent(std::uint32_t sequence, const control::PilotControls& controls, double sent_s) {
  std::lock_guard lock(inbox_mutex_);
  inbox_.inputs.push_back({sequence, controls, sent_s});
}

void WorldView::OnConnectionLost(const std::string& reason) {
  std::lock_guard lock(inbox_mutex_);
  inbox_.lost = reason;
}

// ---- Render side

void WorldView::SetTerrain(std::shared_ptr<const environment::Terrain> terrain) {
  terrain_ = std::move(terrain);
  // The prediction flies over the terrain it was made with: a new one from the next
  // server state on.
  if (prediction_) MakePrediction();
}

void WorldView::MakePrediction() {
  const control::ControlMode mode = session_.control_mode() == v1::CONTROL_MODE_ASSISTED
                                        ? control::ControlMode::kAssisted
                                        : control::ControlMode::kNormal;
  prediction_ = std::make_unique<OwnPrediction>(models_, *terrain_, mode, prediction_options_);
}

void WorldView::TakeJoined(const v1::Joined& joined) {
  session_ = joined.session();
  own_id_ = joined.entity_id();
  entities_.clear();
  for (const v1::EntityInfo& info : session_.entities()) entities_[info.entity_id()].info = info;
  if (!terrain_ || terrain_->Name() != session_.terrain().name() || terrain_->Checksum() != session_.terrain().checksum())
    terrain_ = FlatTerrainOf(session_);
  MakePrediction();
  clock_ = ServerClock{};
  state_ = LinkState::kConnecting;
  lost_reason_.clear();
  last_snapshot_s_.reset();
}

void WorldView::TakeSnapshot(const Arrived& a) {
  ++stats_.snapshots;
  clock_.OnSnapshot(a.snapshot.tick(), a.arrival_s);
  last_snapshot_s_ = a.arrival_s;
  if (state_ != LinkState::kLost || lost_reason_.rfind("no snapshot", 0) == 0) {
    state_ = LinkState::kLive;
    lost_reason_.clear();
  }
  for (const v1::EntityState& e : a.snapshot.entities()) {
    auto sample = wire::DecodeEntity(e);
    if (!sample) {
      if (++stats_.malformed_entities <= kLoggedMalformed)
        spdlog::warn("snapshot of tick {}: entity {} skipped: {}", a.snapshot.tick(), e.entity_id(),
                     sample.error().message);
      continue;
    }
    entities_[e.entity_id()].track.Add(a.snapshot.tick(), *sample);
  }
}

void WorldView::TakeEvents(const v1::EventBatch& batch) {
  for (const v1::Event& e : batch.events()) {
    auto event = wire::DecodeEvent(e);
    if (!event) {
      if (++stats_.malformed_events <= kLoggedMalformed)
        spdlog::warn("event of tick {} skipped: {}", e.tick(), event.error().message);
      continue;
    }
    ++stats_.events;
    if (e.has_entity_info() && e.entity_info().entity_id() != 0) entities_[e.entity_info().entity_id()].info = e.entity_info();
    if (event->type == wire::EventType::kWeather && e.has_weather())
      *session_.mutable_weather() = e.weather();
    const auto it = entities_.find(event->entity);
    const bool gone = event->type == wire::EventType::kRemoved ||
                      (event->type == wire::EventType::kDestroyed && it != entities_.end() &&
                       it->second.info.kind() == v1::ENTITY_KIND_TARGET);
    if (gone && it != entities_.end()) it->second.removed = true;
    new_events_.push_back(std::move(*event));
  }
}

void WorldView::Poll(double now_s) {
  Inbox in;
  {
    std::lock_guard lock(inbox_mutex_);
    std::swap(in, inbox_);
  }
  // Entities removed at the last Poll have been seen once: they go now.
  std::erase_if(entities_, [](const auto& entry) { return entry.second.removed; });
  new_events_.clear();

  if (in.joined) TakeJoined(*in.joined);
  if (prediction_)
    for (const SentInput& i : in.inputs) prediction_->OnInputSent(i.sequence, i.controls, i.sent_s);
  for (const Arrived& a : in.snapshots) TakeSnapshot(a);
  for (const v1::EventBatch& b : in.events) TakeEvents(b);
  for (const v1::OwnVehicleState& s : in.own_states) {
    ++stats_.own_states;
    if (!prediction_) continue;
    if (auto taken = prediction_->OnServerState(s); !taken) {
      if (++stats_.rejected_own_states <= kLoggedMalformed) spdlog::warn("{}", taken.error().message);
    }
  }
  if (in.lost) {
    state_ = LinkState::kLost;
    lost_reason_ = *in.lost;
  }

  silence_s_ = last_snapshot_s_ ? std::max(0.0, now_s - *last_snapshot_s_) : 0.0;
  if (state_ == LinkState::kLive && silence_s_ > kSilenceLostS) {
    state_ = LinkState::kLost;
    lost_reason_ = "no snapshot for " + std::to_string(static_cast<int>(silence_s_ * 1000.0)) + " ms";
  }
  if (const auto tick = clock_.TickAt(now_s)) {
    delay_ticks_ = std::max(kMinDelayTicks, 2.0 * clock_.IntervalTicks() + clock_.JitterMs());
    render_tick_ = *tick - delay_ticks_;
  }
  own_ = prediction_ ? prediction_->PoseAt(now_s) : std::nullopt;
}

std::optional<TrackedEntity> WorldView::EntityNow(std::uint32_t id) const {
  const auto it = entities_.find(id);
  if (it == entities_.end()) return std::nullopt;
  if (id == own_id_ && own_) {
    // The replicated fields from the newest snapshot, the pose predicted.
    auto newest = it->second.track.At(static_cast<double>(it->second.track.NewestTick().value_or(0)));
    TrackedEntity t = newest ? *newest : TrackedEntity{};
    t.sample.entity_id = id;
    t.sample.position_ned_m = own_->pose.position_ned_m;
    t.sample.velocity_ned_mps = own_->pose.velocity_ned_mps;
    t.sample.q_ned_from_body = own_->pose.q_ned_from_body;
    t.sample.omega_body_radps = own_->pose.omega_body_radps;
    t.state = TrackState::kInterpolated;
    t.age_ticks = 0.0;
    return t;
  }
  return it->second.track.At(render_tick_);
}

}  // namespace sortie::link
