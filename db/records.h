// What a session store holds: plain records the server fills from its World and the
// debrief reads back. No simulation or network types: db/ knows these records only.
// Values; any thread may copy them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sortie::db {

using SessionId = std::uint32_t;
using EntityId = std::uint32_t;
using Tick = std::uint64_t;  // 1 tick = 1 ms of the session's sim time

// A vehicle's effectors per sample: at most this many (the vehicle seam's limit).
inline constexpr std::size_t kMaxEffectors = 8;

// As in the protocol (proto/sortie/v1/sortie.proto, SessionState); stored as text.
enum class SessionState { kCreated, kRunning, kPaused, kEnded, kAborted };

const char* ToString(SessionState state);                  // "created", "running", ...
bool SessionStateFromString(const std::string& text, SessionState& state);

struct SessionRecord {
  SessionId id = 0;             // assigned by the store
  std::string name;
  SessionState state = SessionState::kCreated;
  std::string created_utc;      // ISO 8601, e.g. "2026-12-12T07:16:06.123Z"
  std::string started_utc;      // empty until started
  std::string ended_utc;        // empty until ended or aborted
  double origin_latitude_deg = 0.0;
  double origin_longitude_deg = 0.0;
  double origin_altitude_m = 0.0;
  std::uint32_t snapshot_rate_hz = 60;
  std::uint32_t sample_rate_hz = 50;
  std::string crash_policy;     // "respawn" or "remove"
  Tick last_tick = 0;           // the newest tick recorded
};

struct ParticipantRecord {
  SessionId session_id = 0;
  std::string client_name;
  std::string role;             // "instructor", "trainee", "observer"
  std::string callsign;         // trainees
  EntityId entity_id = 0;       // trainees' aircraft, else 0
  std::string aircraft_type;    // the vehicle type's name ("f16", ...), empty for non-pilots
  std::string joined_utc;
  Tick joined_tick = 0;
};

struct EntityRecord {
  SessionId session_id = 0;
  EntityId entity_id = 0;
  std::string kind;             // "aircraft" or "target"
  std::string type;             // the vehicle type's name ("f16", ...) or the target's mesh name ("truck", ...)
  std::string callsign;
  Tick created_tick = 0;
  Tick removed_tick = 0;        // 0 while in the world
  // How the debrief shows it, as the server knew when it was added.
  std::string display_name = {};  // "F-16C", "Truck"
  std::string acmi_type = {};     // Tacview tags, "Air+FixedWing"
  // Aircraft: what its samples' effectors are, in order, each name with its unit
  // ("elevator_rad", "afterburner_ratio").
  std::vector<std::string> effectors = {};
};

// A point or vector in metres or metres per second; the frame is in the field's name.
struct Xyz {
  double x = 0.0, y = 0.0, z = 0.0;
};

// The optionals start as std::nullopt explicitly so that positional initialisers naming
// only the first fields ({session, tick, type, entity, text}) stay clean under -Wextra.
// A NaN component is stored as NULL and reads back as NaN; a value whose three components
// are all NaN therefore reads back as empty. -0.0 reads back as +0.0.
struct EventRecord {
  SessionId session_id = 0;
  Tick tick = 0;
  std::string type;             // "crashed", "joined", ... (the protocol's EventType, lower case)
  EntityId entity_id = 0;       // 0 if none
  std::string text;
  EntityId other_entity_id = 0;           // HIT/DESTROYED: the shooter; 0 if none
  std::uint32_t round_id = 0;             // ROUND_FIRED/ROUND_IMPACT/HIT: the round; 0 if none
  std::optional<Xyz> position_ned_m = std::nullopt;    // range coordinates (north, east, down), metres
  std::optional<Xyz> velocity_ned_mps = std::nullopt;  // (north, east, down), metres per second
  std::optional<Xyz> point_local_m = std::nullopt;     // HIT: the impact point in the target's own frame
};

// One target a shooter destroyed.
struct KillRecord {
  EntityId target_id = 0;
  Tick tick = 0;
};

// A shooter's score in a session, as it stood when the session ended.
struct ScoreRecord {
  SessionId session_id = 0;
  EntityId entity_id = 0;
  std::string callsign;
  std::uint32_t rounds_fired = 0;
  std::uint32_t hits = 0;
  std::uint32_t targets_destroyed = 0;
  Tick first_round_tick = 0;              // 0: never fired
  std::vector<KillRecord> kills = {};     // in tick order
};

// One entity at one tick. SI; range coordinates are north/east of the origin and down
// from mean sea level; geodetic from the range's flat-earth mapping. Effectors beyond an
// entity's own (and every effector of a target) are NaN.
struct SampleRecord {
  SessionId session_id = 0;
  EntityId entity_id = 0;
  Tick tick = 0;
  double north_m = 0, east_m = 0, down_m = 0;
  double latitude_deg = 0, longitude_deg = 0, altitude_m = 0;
  double qw = 1, qx = 0, qy = 0, qz = 0;          // q_ned_from_body
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0; // z-y-x Euler of the same attitude
  double v_north_mps = 0, v_east_mps = 0, v_down_mps = 0;
  double airspeed_mps = 0, alpha_rad = 0, beta_rad = 0, mach = 0;
  double p_radps = 0, q_radps = 0, r_radps = 0;
  double throttle = 0;
  double nz_g = 0;
  std::array<double, kMaxEffectors> effectors = {};  // as the entity's record lists them
  std::uint32_t health = 0;
  std::uint32_t flags = 0;                         // the protocol's EntityFlag bits
};

}  // namespace sortie::db
