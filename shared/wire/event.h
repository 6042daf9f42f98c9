// What happens in a session, as core types: the event vocabulary the World raises, the
// server publishes and records, and clients decode (shared/wire/event_codec.h converts
// to and from the protocol's Event, with the mapping checked at compile time). Plain
// values without protobuf, so the World and the stations' views use them directly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "shared/math/types.h"

namespace sortie::wire {

// Mirrors the protocol's EventType (proto/sortie/v1/sortie.proto); event_codec.cc
// checks at compile time that every value has its counterpart.
enum class EventType : std::uint8_t {
  kSessionCreated,
  kSessionStarted,
  kSessionPaused,
  kSessionResumed,
  kSessionEnded,
  kJoined,
  kLeft,
  kCrashed,
  kRespawned,
  kRemoved,
  kFault,
  kFrozen,
  kUnfrozen,
  kRepositioned,
  kSnapshotRate,
  kRecorderError,
  kDisconnected,
  kReconnected,
  kTargetPlaced,
  kRoundFired,
  kRoundImpact,
  kHit,
  kDestroyed,
  kExplosion,
  kOutOfAmmunition,
  kWeather,
};
inline constexpr int kEventTypeCount = static_cast<int>(EventType::kWeather) + 1;

// "crashed", ... (lower case, as stored). Inline, like the rest of this header, so the
// World uses the vocabulary without linking the protocol.
inline const char* ToString(EventType type) {
  switch (type) {
    case EventType::kSessionCreated: return "session_created";
    case EventType::kSessionStarted: return "session_started";
    case EventType::kSessionPaused: return "session_paused";
    case EventType::kSessionResumed: return "session_resumed";
    case EventType::kSessionEnded: return "session_ended";
    case EventType::kJoined: return "joined";
    case EventType::kLeft: return "left";
    case EventType::kCrashed: return "crashed";
    case EventType::kRespawned: return "respawned";
    case EventType::kRemoved: return "removed";
    case EventType::kFault: return "fault";
    case EventType::kFrozen: return "frozen";
    case EventType::kUnfrozen: return "unfrozen";
    case EventType::kRepositioned: return "repositioned";
    case EventType::kSnapshotRate: return "snapshot_rate";
    case EventType::kRecorderError: return "recorder_error";
    case EventType::kDisconnected: return "disconnected";
    case EventType::kReconnected: return "reconnected";
    case EventType::kTargetPlaced: return "target_placed";
    case EventType::kRoundFired: return "round_fired";
    case EventType::kRoundImpact: return "round_impact";
    case EventType::kHit: return "hit";
    case EventType::kDestroyed: return "destroyed";
    case EventType::kExplosion: return "explosion";
    case EventType::kOutOfAmmunition: return "out_of_ammunition";
    case EventType::kWeather: return "weather";
  }
  return "unknown";
}

// The type named by ToString's text, if any.
inline std::optional<EventType> EventTypeFromString(const std::string& text) {
  for (int i = 0; i < kEventTypeCount; ++i)
    if (text == ToString(static_cast<EventType>(i))) return static_cast<EventType>(i);
  return std::nullopt;
}

// Weapons events come many per second while guns fire; a publisher may batch them.
inline bool IsWeaponsEvent(EventType type) {
  switch (type) {
    case EventType::kRoundFired:
    case EventType::kRoundImpact:
    case EventType::kHit:
    case EventType::kOutOfAmmunition: return true;
    default: return false;
  }
}

struct Event {
  std::uint64_t tick = 0;
  EventType type = EventType::kSessionCreated;
  std::uint32_t entity = 0;  // 0 if none
  std::string text;
  // Gunnery events (see the protocol's EventType for which carry what).
  std::uint32_t other = 0;  // hit, destroyed: the shooter
  std::uint32_t round = 0;
  std::optional<math::Vec3> position_ned_m;
  std::optional<math::Vec3> velocity_ned_mps;
  std::optional<math::Vec3> point_local_m;  // hit: in the target's own frame
};

}  // namespace sortie::wire
