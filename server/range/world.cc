#include "server/range/world.h"

#include <algorithm>
#include <cctype>

#include "shared/aircraft/f16/f16_step.h"
#include "shared/math/rotation.h"
#include "sortie/v1/sortie.pb.h"

namespace sortie::range {
namespace {

constexpr std::size_t kMaxCallsignLength = 16;

bool ValidCallsign(std::string_view callsign) {
  if (callsign.empty() || callsign.size() > kMaxCallsignLength) return false;
  return std::all_of(callsign.begin(), callsign.end(),
                     [](unsigned char c) { return std::isprint(c) != 0 && c != ','; });
}

// Places a trimmed state at a position and heading: the trim is computed heading north
// at the origin, so rotate its attitude about the vertical.
aircraft::F16State Placed(const aircraft::F16State& trimmed, const math::Vec3& position_ned_m, double heading_rad) {
  aircraft::F16State s = trimmed;
  const math::Quat yaw(Eigen::AngleAxisd(heading_rad, math::Vec3::UnitZ()));
  s.body.q_ned_from_body = (yaw * trimmed.body.q_ned_from_body).normalized();
  s.body.position_ned_m = position_ned_m;
  return s;
}

}  // namespace

const char* ToString(EventType type) {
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
  }
  return "unknown";
}

World::World(const aircraft::F16Model& model, const WorldConfig& config, const aircraft::F16Trim& spawn_trim)
    : model_(model), config_(config), spawn_trim_(spawn_trim) {}

Aircraft* World::FindMutable(EntityId id) {
  const auto it = std::lower_bound(aircraft_.begin(), aircraft_.end(), id,
                                   [](const Aircraft& a, EntityId value) { return a.id < value; });
  return it != aircraft_.end() && it->id == id ? &*it : nullptr;
}

const Aircraft* World::Find(EntityId id) const { return const_cast<World*>(this)->FindMutable(id); }

std::expected<EntityId, Error> World::AddAircraft(std::string_view callsign) {
  if (!ValidCallsign(callsign))
    return std::unexpected(Error{"callsign must be 1.." + std::to_string(kMaxCallsignLength) +
                                 " printable characters without commas, got '" + std::string(callsign) + "'"});
  for (const Aircraft& a : aircraft_)
    if (a.callsign == callsign) return std::unexpected(Error{"callsign '" + std::string(callsign) + "' is taken"});
  Aircraft a;
  a.id = next_id_++;
  a.callsign = std::string(callsign);
  const math::Vec3 spawn(0.0, config_.spawn_spacing_m * next_spawn_slot_++, spawn_trim_.state.body.position_ned_m.z());
  a.spawn_state = Placed(spawn_trim_.state, spawn, 0.0);
  aircraft::InitialiseF16FlightControl(model_, spawn_trim_.controls, a.spawn_state);
  a.spawn_throttle = spawn_trim_.controls.throttle;
  a.state = a.spawn_state;
  a.held_throttle = a.spawn_throttle;
  a.health = kFullHealth;
  aircraft_.push_back(std::move(a));  // ids increase, so the list stays sorted
  AddEvent(EventType::kJoined, aircraft_.back().id, aircraft_.back().callsign + " spawned");
  return aircraft_.back().id;
}

bool World::RemoveAircraft(EntityId id, std::string_view reason) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  AddEvent(EventType::kRemoved, id, a->callsign + " removed: " + std::string(reason));
  aircraft_.erase(aircraft_.begin() + (a - aircraft_.data()));
  return true;
}

bool World::SubmitInput(EntityId id, const PilotInput& input) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  if (a->has_input && input.sequence <= a->input.sequence) return false;  // stale or duplicate
  a->input = input;
  a->has_input = true;
  a->last_input_tick = tick_;
  a->held_throttle = input.stick.throttle;
  return true;
}

bool World::SetFrozen(EntityId id, bool frozen) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  if (a->frozen != frozen) {
    a->frozen = frozen;
    // A frozen aircraft is held where it is; the flight control restarts from rest so
    // nothing wound up while frozen comes out when released.
    aircraft::InitialiseF16FlightControl(
        model_, {a->held_throttle, a->state.surface_rad.x(), a->state.surface_rad.y(), a->state.surface_rad.z()},
        a->state);
    AddEvent(frozen ? EventType::kFrozen : EventType::kUnfrozen, id, a->callsign + (frozen ? " frozen" : " released"));
  }
  return true;
}

bool World::Reposition(EntityId id, const aircraft::F16Trim& trim, const math::Vec3& position_ned_m, double heading_rad) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  a->state = Placed(trim.state, position_ned_m, heading_rad);
  aircraft::InitialiseF16FlightControl(model_, trim.controls, a->state);
  a->held_throttle = trim.controls.throttle;
  AddEvent(EventType::kRepositioned, id, a->callsign + " repositioned");
  return true;
}

void World::Respawn(Aircraft& a) {
  a.state = a.spawn_state;
  a.held_throttle = a.spawn_throttle;
  a.health = kFullHealth;
}

void World::Step() {
  ++tick_;
  std::vector<EntityId> removed;
  for (Aircraft& a : aircraft_) {
    if (a.frozen) continue;
    // The applied input, or neutral stick with the throttle held once it is stale.
    control::StickInput stick{0.0, 0.0, 0.0, a.held_throttle};
    const bool stale = !a.has_input || tick_ - a.last_input_tick > config_.input_timeout_ticks;
    if (!stale) stick = a.input.stick;
    const auto demand = aircraft::F16DemandFromStick(model_, stick);
    // Inputs are validated before they reach the mailbox; should one slip through, fly
    // neutral rather than stop.
    const aircraft::F16Demand d =
        demand ? *demand : aircraft::F16Demand{math::Vec3::Zero(), a.held_throttle, true};
    if (auto ticked = aircraft::TickF16(model_, d, a.state); !ticked) {
      // Fault isolation: this aircraft goes back to its spawn; everyone else flies on.
      ++a.faults;
      AddEvent(EventType::kFault, a.id, a.callsign + ": " + Describe(ticked.error()) + "; reset to spawn");
      Respawn(a);
      continue;
    }
    if (-a.state.body.position_ned_m.z() <= config_.ground_altitude_m) {
      ++a.crashes;
      AddEvent(EventType::kCrashed, a.id, a.callsign + " hit the ground");
      if (config_.crash_policy == CrashPolicy::kRespawn) {
        Respawn(a);
        AddEvent(EventType::kRespawned, a.id, a.callsign + " respawned");
      } else {
        removed.push_back(a.id);
      }
    }
  }
  for (EntityId id : removed) RemoveAircraft(id, "crashed");
}

std::vector<Event> World::TakeEvents() {
  std::vector<Event> out;
  out.swap(events_);
  return out;
}

void World::AddEvent(EventType type, EntityId entity, std::string text) {
  events_.push_back({tick_, type, entity, std::move(text)});
}

wire::EntitySample World::Sample(const Aircraft& a) const {
  const aircraft::F16State& s = a.state;
  const aircraft::F16Controls controls{a.held_throttle, s.surface_rad.x(), s.surface_rad.y(), s.surface_rad.z()};
  const aircraft::F16Evaluation e = aircraft::EvaluateF16(model_, s, controls);
  wire::EntitySample out;
  out.entity_id = a.id;
  out.position_ned_m = s.body.position_ned_m;
  out.velocity_ned_mps = s.body.q_ned_from_body * s.body.velocity_body_mps;
  out.q_ned_from_body = s.body.q_ned_from_body;
  out.omega_body_radps = s.body.omega_body_radps;
  out.surfaces_rad = s.surface_rad;
  out.throttle = a.held_throttle;
  out.afterburner = s.power_percent > model_.data.engine.power_mil;
  out.health = a.health;
  out.specific_force_body_mps2 = e.specific_force_body_mps2;
  out.angular_accel_body_radps2 = e.rate.body.omega_body_radps2;
  std::uint32_t flags = 0;
  if (a.frozen) flags |= v1::ENTITY_FLAG_FROZEN;
  if (s.envelope_flags != 0) flags |= v1::ENTITY_FLAG_OUTSIDE_TABLES;
  if (s.control_flags & (aircraft::kElevatorSaturated | aircraft::kAileronSaturated | aircraft::kRudderSaturated))
    flags |= v1::ENTITY_FLAG_SURFACE_SATURATED;
  if (!a.has_input || tick_ - a.last_input_tick > config_.input_timeout_ticks) flags |= v1::ENTITY_FLAG_INPUT_STALE;
  out.flags = flags;
  out.last_input_sequence = a.has_input ? a.input.sequence : 0;
  return out;
}

}  // namespace sortie::range
