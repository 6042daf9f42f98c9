// The World of one range session: its aircraft, their input mailboxes, and the fixed
// 1 ms tick that flies them through the core's flight control and RK4 step, detects
// crashes and isolates numerical faults. A library: it knows no sockets, clocks or
// disks, so tests drive it tick by tick. One thread (the simulation thread) owns a
// World; the aircraft model it flies is shared and must outlive it.
//
// Determinism: the same sequence of calls (inputs, commands, steps) gives a
// bit-identical world, whatever the wall clock did.
#pragma once

#include <cstdint>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/aircraft/f16/f16_trim.h"
#include "shared/common/error.h"
#include "shared/common/fault.h"
#include "shared/wire/entity_state.h"

namespace sortie::range {

using EntityId = std::uint32_t;
using Tick = std::uint64_t;  // completed 1 ms steps since the world began

inline constexpr double kTickSeconds = 1e-3;

// What happened, for the stations, the instructor and the record. Mirrors the
// protocol's EventType (proto/sortie/v1/sortie.proto).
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
};
const char* ToString(EventType type);  // "crashed", ... (lower case, as stored)

struct Event {
  Tick tick = 0;
  EventType type = EventType::kSessionCreated;
  EntityId entity = 0;  // 0 if none
  std::string text;
};

// A pilot's input as the protocol carries it, already validated (finite, in range).
struct PilotInput {
  std::uint32_t sequence = 0;
  control::StickInput stick;
  bool trigger = false;
  std::uint32_t buttons = 0;
};

enum class CrashPolicy { kRespawn, kRemove };

struct WorldConfig {
  double ground_altitude_m = 0.0;  // flat terrain at this altitude above sea level
  CrashPolicy crash_policy = CrashPolicy::kRespawn;
  double spawn_spacing_m = 500.0;  // spawn points east of the origin, one per aircraft
  Tick input_timeout_ticks = 500;  // no input for this long: stick neutral, throttle held
};

// An aircraft in the world.
struct Aircraft {
  EntityId id = 0;
  std::string callsign;
  aircraft::F16State state;
  aircraft::F16State spawn_state;  // trimmed, flight control initialised
  double spawn_throttle = 0.0;
  // Mailbox: the newest input received, applied from the next tick on.
  PilotInput input;
  bool has_input = false;
  Tick last_input_tick = 0;   // when the applied input arrived
  double held_throttle = 0.0; // what a stale input holds
  bool frozen = false;
  std::uint32_t health = 0;
  std::uint32_t crashes = 0;
  std::uint32_t faults = 0;
};

inline constexpr std::uint32_t kFullHealth = 100;

class World {
 public:
  // `spawn_trim` is the straight-and-level trim aircraft spawn in (computed by the
  // caller off the simulation thread: trimming takes milliseconds). Pre: `model`
  // outlives the world.
  World(const aircraft::F16Model& model, const WorldConfig& config, const aircraft::F16Trim& spawn_trim);

  // Adds an aircraft at the next spawn point, held straight and level at the spawn
  // trim. Callsigns must be unique and 1..16 printable characters.
  std::expected<EntityId, Error> AddAircraft(std::string_view callsign);
  // Removes an aircraft (event kRemoved with `reason`). False if unknown.
  bool RemoveAircraft(EntityId id, std::string_view reason);

  // Mailbox: the latest input wins; one whose sequence is not newer than the last
  // received is ignored (returns false). Takes effect at the next Step.
  bool SubmitInput(EntityId id, const PilotInput& input);

  bool SetFrozen(EntityId id, bool frozen);
  // Puts an aircraft at `trim` (a straight-and-level trim the caller computed) at the
  // given place and heading.
  bool Reposition(EntityId id, const aircraft::F16Trim& trim, const math::Vec3& position_ned_m, double heading_rad);

  // One 1 ms tick: every aircraft (in id order) flies one closed-loop tick with its
  // input, then crashes and faults are handled.
  void Step();

  Tick CurrentTick() const { return tick_; }
  const std::vector<Aircraft>& AircraftList() const { return aircraft_; }
  const Aircraft* Find(EntityId id) const;
  const aircraft::F16Model& Model() const { return model_; }

  // Events since the last call, in order.
  std::vector<Event> TakeEvents();
  // Adds an event from outside the world (session state changes, joins).
  void AddEvent(EventType type, EntityId entity, std::string text);

  // The replicated state of an aircraft now (for snapshots), including the specific
  // force and angular acceleration a motion platform needs.
  wire::EntitySample Sample(const Aircraft& aircraft) const;

 private:
  Aircraft* FindMutable(EntityId id);
  void Respawn(Aircraft& aircraft);

  const aircraft::F16Model& model_;
  WorldConfig config_;
  aircraft::F16Trim spawn_trim_;
  Tick tick_ = 0;
  EntityId next_id_ = 1;
  std::uint32_t next_spawn_slot_ = 0;
  std::vector<Aircraft> aircraft_;  // sorted by id
  std::vector<Event> events_;
};

}  // namespace sortie::range
