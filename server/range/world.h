// The World of one range session: its aircraft of every registered vehicle type, their
// input mailboxes, its targets, the rounds in flight, and the fixed 1 ms tick that flies
// every aircraft through its type's closed-loop step over the session's terrain in its
// wind, fires their guns, flies and adjudicates every round, detects crashes and
// isolates numerical faults. A library: it knows no sockets, clocks, disks or protocol,
// so tests drive it tick by tick. One thread (the simulation thread) owns a World; the
// assets and terrain it uses are shared and must outlive it.
//
// Each vehicle type's states live in one array of their own and are ticked in one loop
// (a direct call per aircraft, no virtual call and no type test inside the loop); the
// type-independent part of every aircraft (mailbox, gun, health, pose) lives in one
// list sorted by entity id.
//
// Determinism: the same sequence of calls (inputs, commands, steps) gives a
// bit-identical world, whatever the wall clock did.
#pragma once

#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/range/gun_mount.h"
#include "server/range/range_assets.h"
#include "server/range/scoreboard.h"
#include "server/range/spawn.h"
#include "server/range/target.h"
#include "server/range/target_placement.h"
#include "server/range/weapons.h"
#include "shared/common/error.h"
#include "shared/common/fault.h"
#include "shared/control/pilot_controls.h"
#include "shared/environment/terrain.h"
#include "shared/environment/wind.h"
#include "shared/vehicle/registry.h"
#include "shared/wire/entity_state.h"
#include "shared/wire/event.h"

namespace sortie::range {

using EntityId = std::uint32_t;
using Tick = std::uint64_t;  // completed 1 ms steps since the world began
using EventType = wire::EventType;
using Event = wire::Event;

inline constexpr double kTickSeconds = 1e-3;

// A pilot's input as the protocol carries it, already validated (finite, in range).
struct PilotInput {
  std::uint32_t sequence = 0;
  control::PilotControls controls;
  bool trigger = false;
};

enum class CrashPolicy { kRespawn, kRemove };

// Hits an aircraft takes before it is destroyed: the same as a target's default.
inline constexpr std::uint32_t kDefaultAircraftHealth = kDefaultTargetHealth;
inline constexpr std::size_t kMaxTargetsInWorld = 1000;

// A session's weather: the wind model (validated, built off the simulation thread: with
// turbulence it takes a fraction of a millisecond) and the seed its gusts start from.
struct SessionWeather {
  environment::WindModel wind = environment::WindModel::Calm();
  std::uint64_t seed = 1;
};

struct WorldConfig {
  const environment::Terrain* terrain = nullptr;  // never null; outlives the world
  SessionWeather weather;
  control::ControlMode control_mode = control::ControlMode::kNormal;
  std::uint32_t aircraft_health = kDefaultAircraftHealth;
  CrashPolicy crash_policy = CrashPolicy::kRespawn;
  Tick input_timeout_ticks = 500;  // no input for this long: stick neutral, throttle held, brakes on
};

// An aircraft in the world: what every type has. Its type's own state is in the
// World's array for that type, at `slot`.
struct Aircraft {
  EntityId id = 0;
  std::string callsign;
  vehicle::VehicleTypeIndex type = 0;
  std::uint32_t slot = 0;      // in its type's state array
  vehicle::Pose pose;          // after the last tick
  // Mailbox: the newest input received, applied from the next tick on.
  PilotInput input;
  bool has_input = false;
  Tick last_input_tick = 0;    // when the applied input arrived
  double held_throttle = 0.0;  // what a stale input holds
  bool frozen = false;
  std::uint32_t health = 0;
  std::uint32_t crashes = 0;
  std::uint32_t faults = 0;
  GunState gun;
  // Its gusts: the session's turbulence as this aircraft flies through it. Needed to
  // reproduce the future (seeded from the weather's seed and the aircraft's id).
  environment::TurbulenceState turbulence;
  math::Vec3 wind_ned_mps = math::Vec3::Zero();  // the air at the aircraft this tick

  // Scratch of one tick.
  control::PilotControls applied;  // what flew this tick
  vehicle::Pose start_pose;        // at the tick's start
  bool teleported = false;         // respawned or reset this tick: not swept
  std::optional<Fault> fault;
  vehicle::CrashCause crash;
};

class World {
 public:
  // `spawn` holds the session's spawn trims per type (computed off the simulation
  // thread: trimming takes milliseconds). Pre: `assets` and the config's terrain
  // outlive the world.
  World(const RangeAssets& assets, const WorldConfig& config, SpawnPlan spawn);

  // Adds an aircraft of `type` at its type's next spawn slot, held at the spawn trim.
  // Callsigns must be unique and 1..16 printable characters; the session must be able
  // to spawn the type (its spawn trim succeeded).
  std::expected<EntityId, Error> AddAircraft(std::string_view callsign, vehicle::VehicleTypeIndex type = 0);
  // Removes an aircraft (event kRemoved with `reason`). False if unknown.
  bool RemoveAircraft(EntityId id, std::string_view reason);

  // Mailbox: the latest input wins; one whose sequence is not newer than the last
  // received is ignored (returns false). Takes effect at the next Step.
  bool SubmitInput(EntityId id, const PilotInput& input);
  // A new connection took the aircraft over (a resumed trainee): its inputs count from
  // 1 again, so the next input is accepted whatever its sequence. The input in force
  // stays until then. False if there is no such aircraft.
  bool RestartInputSequence(EntityId id);
  // Whether the aircraft's input has gone stale (none for the input timeout): it flies
  // neutral controls with the throttle held and the brakes on.
  bool InputStale(const Aircraft& aircraft) const;

  bool SetFrozen(EntityId id, bool frozen);
  // Sets the session's weather (event kWeather naming wind, turbulence and seed); every
  // aircraft's gusts restart from the new seed.
  void SetWeather(SessionWeather weather);
  const SessionWeather& Weather() const { return config_.weather; }

  // Puts an aircraft at `trim` (computed by the caller for the aircraft's type, placed
  // and headed). Fails naming the problem if the aircraft is unknown or the trim is of
  // another type.
  std::expected<void, Error> Reposition(EntityId id, const vehicle::AnyTrimmed& trim);

  // Places targets (one event kTargetPlaced each); their ids, or an error naming the
  // mesh or field that is wrong. A `seed` of 0 draws one from the world's own sequence
  // (deterministic) and reports it in the events' text.
  std::expected<std::vector<EntityId>, Error> PlaceTargets(const TargetPlacement& placement, std::uint64_t seed);
  // Removes a target (event kRemoved). False if unknown.
  bool RemoveTarget(EntityId id, std::string_view reason);

  // One 1 ms tick, in this order: targets move along their paths; the air at every
  // aircraft (steady wind and its gusts); every type's aircraft fly one closed-loop
  // tick with their inputs; faults and crashes are handled and triggers fire rounds at
  // their exact times within the tick (in id order); every round flies and is tested
  // against the terrain, the targets and the other aircraft; hits and kills follow.
  void Step();

  Tick CurrentTick() const { return tick_; }
  const std::vector<Aircraft>& AircraftList() const { return aircraft_; }  // sorted by id
  const Aircraft* Find(EntityId id) const;
  const std::vector<Target>& Targets() const { return targets_; }  // sorted by id
  const Target* FindTarget(EntityId id) const;
  const RangeAssets& Assets() const { return assets_; }
  const environment::Terrain& Terrain() const { return *config_.terrain; }
  const Scoreboard& Scores() const { return scores_; }
  const WeaponsPhase& Rounds() const { return weapons_; }
  const SpawnPlan& Spawn() const { return spawn_; }

  // The state of an aircraft of type V, or null if there is none with that id and type.
  template <class V>
  const typename V::State* StateOf(EntityId id) const;
  // Test hook: the same, writable (to inject a fault).
  template <class V>
  typename V::State* MutableStateForTest(EntityId id);

  // Events since the last call, in order.
  std::vector<Event> TakeEvents();
  // Whether an event other than a weapons event (IsWeaponsEvent) is waiting.
  bool HasUrgentEvents() const { return urgent_events_; }
  // Adds an event from outside the world (session state changes, joins).
  void AddEvent(EventType type, EntityId entity, std::string text);

  // What the aircraft's type observes of it now (air data, specific force, effectors).
  vehicle::Observation Observe(const Aircraft& aircraft) const;
  // The replicated state of an aircraft now (for snapshots), including the specific
  // force and angular acceleration a motion platform needs.
  wire::EntitySample Sample(const Aircraft& aircraft) const { return Sample(aircraft, Observe(aircraft)); }
  // The same from an observation the caller already made.
  wire::EntitySample Sample(const Aircraft& aircraft, const vehicle::Observation& observation) const;
  wire::EntitySample Sample(const Target& target) const;

 private:
  template <class V>
  struct Fleet {
    std::vector<typename V::State> states;  // by slot
    std::vector<typename V::State> spawns;  // where each respawns
    std::vector<std::uint32_t> index;       // slot -> position in aircraft_
  };

  Aircraft* FindMutable(EntityId id);
  Target* FindTargetMutable(EntityId id);
  // After aircraft_ changed: every fleet's slot -> index map again.
  void ReindexFleets();
  template <class V>
  void StepFleet();
  // Back at its spawn: state, throttle, health, gun.
  void Respawn(Aircraft& aircraft);
  // The controls that fly this tick: the input, or neutral with the throttle held and
  // the brakes on once it is stale.
  control::PilotControls ControlsNow(const Aircraft& aircraft) const;
  // The air at the aircraft: steady wind at its height over the terrain plus its gusts
  // (which advance one tick); a fault if the gust filter met a non-finite input.
  std::expected<math::Vec3, Fault> AirAt(Aircraft& aircraft);
  // Pulls the trigger of `aircraft` for this tick: the rounds it fires enter the
  // weapons phase.
  void FireGun(Aircraft& aircraft);
  void CollectHittables();
  void ApplyWeaponsResults(std::vector<EntityId>& aircraft_destroyed);
  void AddEvent(Event event);

  const RangeAssets& assets_;
  WorldConfig config_;
  SpawnPlan spawn_;
  Tick tick_ = 0;
  EntityId next_id_ = 1;
  std::array<std::uint32_t, vehicle::kVehicleTypeCount> next_spawn_slot_{};
  std::vector<Aircraft> aircraft_;  // sorted by id
  vehicle::PerVehicle<Fleet> fleets_;
  std::vector<Target> targets_;     // sorted by id
  std::vector<Event> events_;
  bool urgent_events_ = false;
  Scoreboard scores_;
  std::uint64_t placement_seeds_ = 0;  // drawn from for seed-0 placements
  std::uint32_t next_round_id_ = 1;

  // Scratch of the tick, kept to reuse its memory.
  std::vector<Hittable> hittables_;
  TriggerResult trigger_;
  WeaponsPhase weapons_;
  WeaponsStepResult weapons_result_;
};

template <class V>
const typename V::State* World::StateOf(EntityId id) const {
  const Aircraft* a = Find(id);
  if (a == nullptr || a->type != vehicle::kVehicleIndex<V>) return nullptr;
  return &vehicle::Get<V>(fleets_).states[a->slot];
}

template <class V>
typename V::State* World::MutableStateForTest(EntityId id) {
  return const_cast<typename V::State*>(StateOf<V>(id));
}

}  // namespace sortie::range
