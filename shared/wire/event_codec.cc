#include "shared/wire/event_codec.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "shared/wire/entity_state.h"

namespace sortie::wire {
namespace {

// The mapping, in the core enum's order.
constexpr std::array<std::pair<EventType, v1::EventType>, kEventTypeCount> kEventTypes = {{
    {EventType::kSessionCreated, v1::EVENT_TYPE_SESSION_CREATED},
    {EventType::kSessionStarted, v1::EVENT_TYPE_SESSION_STARTED},
    {EventType::kSessionPaused, v1::EVENT_TYPE_SESSION_PAUSED},
    {EventType::kSessionResumed, v1::EVENT_TYPE_SESSION_RESUMED},
    {EventType::kSessionEnded, v1::EVENT_TYPE_SESSION_ENDED},
    {EventType::kJoined, v1::EVENT_TYPE_JOINED},
    {EventType::kLeft, v1::EVENT_TYPE_LEFT},
    {EventType::kCrashed, v1::EVENT_TYPE_CRASHED},
    {EventType::kRespawned, v1::EVENT_TYPE_RESPAWNED},
    {EventType::kRemoved, v1::EVENT_TYPE_REMOVED},
    {EventType::kFault, v1::EVENT_TYPE_FAULT},
    {EventType::kFrozen, v1::EVENT_TYPE_FROZEN},
    {EventType::kUnfrozen, v1::EVENT_TYPE_UNFROZEN},
    {EventType::kRepositioned, v1::EVENT_TYPE_REPOSITIONED},
    {EventType::kSnapshotRate, v1::EVENT_TYPE_SNAPSHOT_RATE},
    {EventType::kRecorderError, v1::EVENT_TYPE_RECORDER_ERROR},
    {EventType::kDisconnected, v1::EVENT_TYPE_DISCONNECTED},
    {EventType::kReconnected, v1::EVENT_TYPE_RECONNECTED},
    {EventType::kTargetPlaced, v1::EVENT_TYPE_TARGET_PLACED},
    {EventType::kRoundFired, v1::EVENT_TYPE_ROUND_FIRED},
    {EventType::kRoundImpact, v1::EVENT_TYPE_ROUND_IMPACT},
    {EventType::kHit, v1::EVENT_TYPE_HIT},
    {EventType::kDestroyed, v1::EVENT_TYPE_DESTROYED},
    {EventType::kExplosion, v1::EVENT_TYPE_EXPLOSION},
    {EventType::kOutOfAmmunition, v1::EVENT_TYPE_OUT_OF_AMMUNITION},
    {EventType::kWeather, v1::EVENT_TYPE_WEATHER},
}};

// Every core value at its own index, and every protocol value but UNSPECIFIED exactly
// once: a value added to either enum without the other fails the build here.
consteval bool MappingIsComplete() {
  if (kEventTypes.size() != static_cast<std::size_t>(v1::EventType_ARRAYSIZE - 1)) return false;
  std::array<bool, v1::EventType_ARRAYSIZE> seen{};
  for (std::size_t i = 0; i < kEventTypes.size(); ++i) {
    const auto [core, proto] = kEventTypes[i];
    if (static_cast<std::size_t>(core) != i) return false;
    if (proto <= v1::EVENT_TYPE_UNSPECIFIED || proto > v1::EventType_MAX || seen[proto]) return false;
    seen[proto] = true;
  }
  return true;
}
static_assert(MappingIsComplete(), "wire::EventType and v1::EventType must list the same events");

void Put(const math::Vec3& v, double step, google::protobuf::RepeatedField<std::int32_t>* out) {
  for (int i = 0; i < 3; ++i) out->Add(static_cast<std::int32_t>(std::clamp(std::round(v[i] / step), -2e9, 2e9)));
}

std::expected<std::optional<math::Vec3>, Error> Get(const google::protobuf::RepeatedField<std::int32_t>& in,
                                                    double step, const char* field) {
  if (in.empty()) return std::optional<math::Vec3>();
  if (in.size() != 3)
    return std::unexpected(
        Error{std::string("Event.") + field + ": expected 3 components, found " + std::to_string(in.size())});
  return std::optional<math::Vec3>(math::Vec3(in[0] * step, in[1] * step, in[2] * step));
}

constexpr double kLocalPositionStepM = 0.001;

}  // namespace

v1::EventType ToProto(EventType type) { return kEventTypes[static_cast<std::size_t>(type)].second; }

std::optional<EventType> FromProto(v1::EventType type) {
  for (const auto& [core, proto] : kEventTypes)
    if (proto == type) return core;
  return std::nullopt;
}

void EncodeEvent(const Event& e, v1::Event& out) {
  out.Clear();
  out.set_tick(e.tick);
  out.set_type(ToProto(e.type));
  out.set_entity_id(e.entity);
  out.set_text(e.text);
  out.set_other_entity_id(e.other);
  out.set_round_id(e.round);
  if (e.position_ned_m) Put(*e.position_ned_m, kPositionStepM, out.mutable_position_cm());
  if (e.velocity_ned_mps) Put(*e.velocity_ned_mps, kVelocityStepMps, out.mutable_velocity_cm_s());
  if (e.point_local_m) Put(*e.point_local_m, kLocalPositionStepM, out.mutable_local_position_mm());
}

std::expected<Event, Error> DecodeEvent(const v1::Event& in) {
  Event e;
  const auto type = FromProto(in.type());
  if (!type) return std::unexpected(Error{"Event.type: unknown value " + std::to_string(in.type())});
  e.type = *type;
  e.tick = in.tick();
  e.entity = in.entity_id();
  e.text = in.text();
  e.other = in.other_entity_id();
  e.round = in.round_id();
  auto position = Get(in.position_cm(), kPositionStepM, "position_cm");
  if (!position) return std::unexpected(position.error());
  auto velocity = Get(in.velocity_cm_s(), kVelocityStepMps, "velocity_cm_s");
  if (!velocity) return std::unexpected(velocity.error());
  auto local = Get(in.local_position_mm(), kLocalPositionStepM, "local_position_mm");
  if (!local) return std::unexpected(local.error());
  e.position_ned_m = *position;
  e.velocity_ned_mps = *velocity;
  e.point_local_m = *local;
  return e;
}

}  // namespace sortie::wire
