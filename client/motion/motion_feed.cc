#include "client/motion/motion_feed.h"

#include <spdlog/spdlog.h>

#include <numbers>

#include "shared/wire/entity_codec.h"
#include "shared/wire/event.h"

namespace sortie::motion {
namespace {

constexpr std::uint64_t kLoggedMalformed = 5;

environment::TurbulenceSeverity SeverityOf(v1::Turbulence t) {
  switch (t) {
    case v1::TURBULENCE_LIGHT:
      return environment::TurbulenceSeverity::kLight;
    case v1::TURBULENCE_MODERATE:
      return environment::TurbulenceSeverity::kModerate;
    case v1::TURBULENCE_SEVERE:
      return environment::TurbulenceSeverity::kSevere;
    default:
      return environment::TurbulenceSeverity::kNone;
  }
}

}  // namespace

MotionFeed::MotionFeed(FollowTarget target) : target_(std::move(target)) {}

void MotionFeed::SetWeather(const v1::Weather& weather) {
  environment::WeatherConfig config;
  config.wind_speed_mps = weather.wind_speed_mps();
  config.wind_from_rad = weather.wind_from_deg() * std::numbers::pi / 180.0;
  config.turbulence = SeverityOf(weather.turbulence());
  // The server has checked the weather; one it sent that the model refuses (a newer
  // server's limits) leaves the platform without the turbulence effect, nothing else.
  if (auto model = environment::WindModel::Make(config)) {
    wind_ = std::move(*model);
  } else {
    wind_.reset();
    spdlog::warn("motion: the session's weather gives no turbulence effect: {}",
                 model.error().message);
  }
}

void MotionFeed::FollowFrom(const v1::EntityInfo& info) {
  if (status_.entity_id != 0 || target_.own || info.kind() != v1::ENTITY_KIND_AIRCRAFT) return;
  if (target_.callsign.empty() || info.callsign() == target_.callsign) {
    status_.entity_id = info.entity_id();
    sample_.aircraft_type = info.aircraft_type();
    spdlog::info("motion: following {} (entity {})", info.callsign(), info.entity_id());
  }
}

void MotionFeed::OnJoined(const v1::Joined& joined, double) {
  std::lock_guard lock(mutex_);
  status_.connected = true;
  status_.crashed = false;
  status_.session_running = joined.session().state() == v1::SESSION_STATE_RUNNING;
  const std::uint32_t before = status_.entity_id;
  status_.entity_id = target_.own ? joined.entity_id() : 0;
  for (const v1::EntityInfo& info : joined.session().entities()) {
    if (target_.own && info.entity_id() == status_.entity_id)
      sample_.aircraft_type = info.aircraft_type();
    FollowFrom(info);
  }
  // A new aircraft (a rejoin gave another one): its samples start afresh.
  if (status_.entity_id != before) {
    const int type = sample_.aircraft_type;
    sample_ = MotionSample{};
    sample_.aircraft_type = type;
  }
  status_.following = false;
  SetWeather(joined.session().weather());
}

void MotionFeed::OnSnapshot(const v1::Snapshot& snapshot, double arrival_s) {
  {
    std::lock_guard lock(mutex_);
    status_.session_running = snapshot.state() == v1::SESSION_STATE_RUNNING;
    if (status_.entity_id == 0) return;
    const v1::EntityState* found = nullptr;
    for (const v1::EntityState& e : snapshot.entities())
      if (e.entity_id() == status_.entity_id) {
        found = &e;
        break;
      }
    status_.following = found != nullptr;
    if (!found) return;
    auto decoded = wire::DecodeEntity(*found);
    if (!decoded) {
      if (++malformed_ <= kLoggedMalformed)
        spdlog::warn("motion: snapshot of tick {}: entity {} skipped: {}", snapshot.tick(),
                     status_.entity_id, decoded.error().message);
      return;
    }
    if (snapshot.tick() <= sample_.tick && sample_.serial != 0) return;  // old or repeated
    const bool was_on_ground = (sample_.entity.flags & wire::kFlagOnGround) != 0;
    if (!was_on_ground && sample_.serial != 0)
      sample_.touchdown_sink_mps = sample_.entity.velocity_ned_mps.z();
    if (sample_.serial != 0 && decoded->rounds_fired > sample_.entity.rounds_fired)
      sample_.last_fired_s = arrival_s;
    sample_.entity = *decoded;
    sample_.tick = snapshot.tick();
    sample_.arrival_s = arrival_s;
    // Height above the range's origin stands for height above the terrain: the feed has no
    // terrain, and the intensity changes slowly with height.
    sample_.turbulence_sigma_mps =
        wind_ && wind_->TurbulenceOn()
            ? wind_->Dryden(std::max(0.0, -decoded->position_ned_m.z())).sigma_w_mps
            : 0.0;
    ++sample_.serial;
  }
  changed_.notify_all();
}

void MotionFeed::OnEvents(const v1::EventBatch& batch) {
  std::lock_guard lock(mutex_);
  for (const v1::Event& e : batch.events()) {
    if (e.has_entity_info()) FollowFrom(e.entity_info());
    if (e.type() == v1::EVENT_TYPE_WEATHER && e.has_weather()) SetWeather(e.weather());
    if (e.entity_id() != status_.entity_id || status_.entity_id == 0) continue;
    if (e.type() == v1::EVENT_TYPE_CRASHED) status_.crashed = true;
    if (e.type() == v1::EVENT_TYPE_RESPAWNED) status_.crashed = false;
    if (e.type() == v1::EVENT_TYPE_LEFT || e.type() == v1::EVENT_TYPE_REMOVED) {
      status_.following = false;
      if (!target_.own) status_.entity_id = 0;  // follow the callsign's next aircraft
    }
  }
}

void MotionFeed::OnOwnState(const v1::OwnVehicleState& state) {
  std::lock_guard lock(mutex_);
  if (state.entity_id() != status_.entity_id || state.wind_ned_mps_size() != 3) return;
  const math::Vec3 wind(state.wind_ned_mps(0), state.wind_ned_mps(1), state.wind_ned_mps(2));
  if (wind.allFinite()) sample_.wind_ned_mps = wind;
}

void MotionFeed::OnConnectionLost(const std::string& reason) {
  {
    std::lock_guard lock(mutex_);
    status_.connected = false;
    status_.following = false;
    status_.reason = reason;
  }
}

MotionSample MotionFeed::Latest() const {
  std::lock_guard lock(mutex_);
  return sample_;
}

FeedStatus MotionFeed::Status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

std::uint64_t MotionFeed::MalformedSamples() const {
  std::lock_guard lock(mutex_);
  return malformed_;
}

void MotionFeed::WaitForNewer(std::uint64_t serial,
                              std::chrono::steady_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  changed_.wait_until(lock, deadline, [&] { return sample_.serial > serial || woken_; });
  woken_ = false;
}

void MotionFeed::Wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  changed_.notify_all();
}

}  // namespace sortie::motion
