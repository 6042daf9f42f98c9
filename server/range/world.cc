#include "server/range/world.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

namespace sortie::range {
namespace {

constexpr std::size_t kMaxCallsignLength = 16;
constexpr std::int64_t kTickMicroseconds = 1000;

static_assert(vehicle::kMaxEffectors == wire::kMaxEffectors, "snapshots carry every effector a type may have");
// The vehicles' status bits are the protocol's entity flags for the same things.
constexpr bool SameBit(vehicle::StatusFlag status, wire::EntityFlag flag) {
  return static_cast<std::uint32_t>(status) == static_cast<std::uint32_t>(flag);
}
static_assert(SameBit(vehicle::kStatusOutsideTables, wire::kFlagOutsideTables));
static_assert(SameBit(vehicle::kStatusSurfaceSaturated, wire::kFlagSurfaceSaturated));
static_assert(SameBit(vehicle::kStatusOnGround, wire::kFlagOnGround));
static_assert(SameBit(vehicle::kStatusStalled, wire::kFlagStalled));

bool ValidCallsign(std::string_view callsign) {
  if (callsign.empty() || callsign.size() > kMaxCallsignLength) return false;
  return std::all_of(callsign.begin(), callsign.end(),
                     [](unsigned char c) { return std::isprint(c) != 0 && c != ','; });
}

// SplitMix64: seeds for random placements the instructor left to the server.
std::uint64_t NextSeed(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string Metres(const math::Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.1f, %.1f, %.1f) m", p.x(), p.y(), p.z());
  return text;
}

AirframeState AirframeOf(const vehicle::Pose& p) {
  return {p.position_ned_m, p.velocity_ned_mps, p.q_ned_from_body, p.omega_body_radps};
}

}  // namespace

World::World(const RangeAssets& assets, const WorldConfig& config, SpawnPlan spawn)
    : assets_(assets),
      config_(config),
      spawn_(std::move(spawn)),
      weapons_(assets.RoundBallistics(), assets.RoundGun(), kTickSeconds) {}

Aircraft* World::FindMutable(EntityId id) {
  const auto it = std::lower_bound(aircraft_.begin(), aircraft_.end(), id,
                                   [](const Aircraft& a, EntityId value) { return a.id < value; });
  return it != aircraft_.end() && it->id == id ? &*it : nullptr;
}

const Aircraft* World::Find(EntityId id) const { return const_cast<World*>(this)->FindMutable(id); }

Target* World::FindTargetMutable(EntityId id) {
  const auto it = std::lower_bound(targets_.begin(), targets_.end(), id,
                                   [](const Target& t, EntityId value) { return t.id < value; });
  return it != targets_.end() && it->id == id ? &*it : nullptr;
}

const Target* World::FindTarget(EntityId id) const { return const_cast<World*>(this)->FindTargetMutable(id); }

void World::ReindexFleets() {
  vehicle::ForEachVehicle([&]<class V>() {
    Fleet<V>& fleet = vehicle::Get<V>(fleets_);
    fleet.index.assign(fleet.states.size(), 0);
  });
  for (std::uint32_t i = 0; i < aircraft_.size(); ++i) {
    const Aircraft& a = aircraft_[i];
    vehicle::WithVehicle(a.type, [&]<class V>() { vehicle::Get<V>(fleets_).index[a.slot] = i; });
  }
}

std::expected<EntityId, Error> World::AddAircraft(std::string_view callsign, vehicle::VehicleTypeIndex type) {
  if (!ValidCallsign(callsign))
    return std::unexpected(Error{"callsign must be 1.." + std::to_string(kMaxCallsignLength) +
                                 " printable characters without commas, got '" + std::string(callsign) + "'"});
  if (type >= vehicle::kVehicleTypeCount)
    return std::unexpected(Error{"vehicle type " + std::to_string(type) + " is not registered"});
  for (const Aircraft& a : aircraft_)
    if (a.callsign == callsign) return std::unexpected(Error{"callsign '" + std::string(callsign) + "' is taken"});
  return vehicle::WithVehicle(type, [&]<class V>() -> std::expected<EntityId, Error> {
    const TypeSpawn<V>& spawn = vehicle::Get<V>(spawn_);
    if (!spawn.trim)
      return std::unexpected(Error{"this session cannot spawn a " + std::string(V::kInfo.name) + ": " +
                                   spawn.trim.error().message});
    // The type's next slot in its line, which must stand clear of the terrain.
    std::uint32_t& next_slot = next_spawn_slot_[type];
    const std::uint32_t slot_in_line = next_slot % spawn.layout.slots;
    typename V::State state = spawn.trim->state;
    V::MoveTo(state, spawn.layout.first_ned_m + static_cast<double>(slot_in_line) * spawn.layout.step_ned_m);
    const typename V::Model& model = assets_.Vehicles().Get<V>();
    if (auto crash = V::Crashed(model, state, *config_.terrain))
      return std::unexpected(Error{"spawn slot " + std::to_string(slot_in_line) + " of the " +
                                   std::string(V::kInfo.name) + " at " + Metres(V::PoseOf(state).position_ned_m) +
                                   " is not clear of the terrain (" + std::string(*crash) + ")"});
    ++next_slot;
    Fleet<V>& fleet = vehicle::Get<V>(fleets_);
    Aircraft a;
    a.id = next_id_++;
    a.callsign = std::string(callsign);
    a.type = type;
    a.slot = static_cast<std::uint32_t>(fleet.states.size());
    a.pose = V::PoseOf(state);
    a.held_throttle = spawn.trim->throttle;
    a.health = config_.aircraft_health;
    if (const weapons::GunType* gun = assets_.Gun(type)) a.gun = LoadedGun(*gun);
    a.turbulence = environment::MakeTurbulenceState(config_.weather.seed, a.id);
    fleet.states.push_back(state);
    fleet.spawns.push_back(state);
    fleet.index.push_back(static_cast<std::uint32_t>(aircraft_.size()));
    scores_.AddShooter(a.id, a.callsign);
    aircraft_.push_back(std::move(a));  // ids increase, so the list stays sorted
    AddEvent(EventType::kJoined, aircraft_.back().id,
             aircraft_.back().callsign + " spawned (" + std::string(V::kInfo.name) + ")");
    return aircraft_.back().id;
  });
}

bool World::RemoveAircraft(EntityId id, std::string_view reason) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  AddEvent(EventType::kRemoved, id, a->callsign + " removed: " + std::string(reason));
  // Its slot is taken by the last of its type's array.
  vehicle::WithVehicle(a->type, [&]<class V>() {
    Fleet<V>& fleet = vehicle::Get<V>(fleets_);
    const std::uint32_t last = static_cast<std::uint32_t>(fleet.states.size() - 1);
    if (a->slot != last) {
      fleet.states[a->slot] = fleet.states[last];
      fleet.spawns[a->slot] = fleet.spawns[last];
      aircraft_[fleet.index[last]].slot = a->slot;
    }
    fleet.states.pop_back();
    fleet.spawns.pop_back();
  });
  aircraft_.erase(aircraft_.begin() + (a - aircraft_.data()));
  ReindexFleets();
  return true;
}

bool World::SubmitInput(EntityId id, const PilotInput& input) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  // Stale or duplicate (sequence 0 after a restart: anything from 1 on is new).
  if (a->has_input && input.sequence <= a->input.sequence) return false;
  a->input = input;
  a->has_input = true;
  a->last_input_tick = tick_;
  a->held_throttle = input.controls.stick.throttle;
  return true;
}

bool World::RestartInputSequence(EntityId id) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  a->input.sequence = 0;
  return true;
}

bool World::SetFrozen(EntityId id, bool frozen) {
  Aircraft* a = FindMutable(id);
  if (!a) return false;
  if (a->frozen != frozen) {
    a->frozen = frozen;
    // A frozen aircraft is held where it is; its control system restarts from rest so
    // nothing wound up while frozen comes out when released.
    vehicle::WithVehicle(a->type, [&]<class V>() {
      V::Hold(assets_.Vehicles().Get<V>(), vehicle::Get<V>(fleets_).states[a->slot]);
    });
    AddEvent(frozen ? EventType::kFrozen : EventType::kUnfrozen, id, a->callsign + (frozen ? " frozen" : " released"));
  }
  return true;
}

std::expected<void, Error> World::Reposition(EntityId id, const vehicle::AnyTrimmed& trim) {
  Aircraft* a = FindMutable(id);
  if (!a) return std::unexpected(Error{"no aircraft " + std::to_string(id)});
  if (trim.index() != a->type)
    return std::unexpected(Error{"the trim is for a " + std::string(vehicle::InfoOf(static_cast<vehicle::VehicleTypeIndex>(trim.index())).name) +
                                 ", aircraft " + std::to_string(id) + " is a " + std::string(vehicle::InfoOf(a->type).name)});
  auto placed = vehicle::WithVehicle(a->type, [&]<class V>() -> std::expected<void, Error> {
    const auto& trimmed = std::get<vehicle::kVehicleIndex<V>>(trim);
    if (auto crash = V::Crashed(assets_.Vehicles().Get<V>(), trimmed.state, *config_.terrain))
      return std::unexpected(Error{"the new position " + Metres(V::PoseOf(trimmed.state).position_ned_m) +
                                   " is not clear of the terrain (" + std::string(*crash) + ")"});
    vehicle::Get<V>(fleets_).states[a->slot] = trimmed.state;
    a->pose = V::PoseOf(trimmed.state);
    a->held_throttle = trimmed.throttle;
    return {};
  });
  if (!placed) return placed;
  AddEvent(EventType::kRepositioned, id, a->callsign + " repositioned");
  return {};
}

void World::Respawn(Aircraft& a) {
  vehicle::WithVehicle(a.type, [&]<class V>() {
    Fleet<V>& fleet = vehicle::Get<V>(fleets_);
    fleet.states[a.slot] = fleet.spawns[a.slot];
    a.pose = V::PoseOf(fleet.states[a.slot]);
    const auto& trim = vehicle::Get<V>(spawn_).trim;
    a.held_throttle = trim ? trim->throttle : 0.0;
  });
  a.health = config_.aircraft_health;
  if (const weapons::GunType* gun = assets_.Gun(a.type)) a.gun = LoadedGun(*gun);  // a new sortie
}

std::expected<std::vector<EntityId>, Error> World::PlaceTargets(const TargetPlacement& placement, std::uint64_t seed) {
  auto mesh = assets_.FindMesh(placement.mesh);
  if (!mesh) return std::unexpected(mesh.error());
  const bool drawn = seed == 0;
  if (drawn) seed = NextSeed(placement_seeds_);
  auto placed = ResolvePlacement(placement, **mesh, *config_.terrain, seed);
  if (!placed) return std::unexpected(placed.error());
  if (targets_.size() + placed->size() > kMaxTargetsInWorld)
    return std::unexpected(Error{"the range holds at most " + std::to_string(kMaxTargetsInWorld) + " targets (" +
                                 std::to_string(targets_.size()) + " placed)"});
  std::vector<EntityId> ids;
  const bool random = placed->size() > 1 || placement.radius_m > 0.0;
  for (Target& t : *placed) {
    t.id = next_id_++;
    t.label = placement.label.empty() ? t.mesh_name + "-" + std::to_string(t.id)
              : placed->size() == 1   ? placement.label
                                      : placement.label + "-" + std::to_string(ids.size() + 1);
    ids.push_back(t.id);
    Event e;
    e.type = EventType::kTargetPlaced;
    e.entity = t.id;
    e.text = t.label + " (" + t.mesh_name + ", " + std::to_string(t.max_health) + " hits) at " +
             Metres(t.pose.position_ned_m) + (random ? ", seed " + std::to_string(seed) : std::string());
    e.position_ned_m = t.pose.position_ned_m;
    AddEvent(std::move(e));
    targets_.push_back(std::move(t));  // ids increase, so the list stays sorted
  }
  return ids;
}

bool World::RemoveTarget(EntityId id, std::string_view reason) {
  Target* t = FindTargetMutable(id);
  if (!t) return false;
  AddEvent(EventType::kRemoved, id, t->label + " removed: " + std::string(reason));
  targets_.erase(targets_.begin() + (t - targets_.data()));
  return true;
}

bool World::InputStale(const Aircraft& a) const {
  return !a.has_input || tick_ - a.last_input_tick > config_.input_timeout_ticks;
}

control::PilotControls World::ControlsNow(const Aircraft& a) const {
  if (!InputStale(a)) return a.input.controls;
  // A stale input: stick centred, throttle held, and the wheel brakes on, so an
  // aircraft on the ground whose pilot's link dropped comes to rest.
  control::PilotControls held;
  held.stick.throttle = a.held_throttle;
  held.brake_left = held.brake_right = 1.0;
  return held;
}

std::expected<math::Vec3, Fault> World::AirAt(Aircraft& a) {
  const environment::WindModel& wind = config_.weather.wind;
  if (!wind.TurbulenceOn() && wind.Config().wind_speed_mps == 0.0) return math::Vec3::Zero();
  // How fast it flies through the frozen gust field: its airspeed at the last tick.
  const double airspeed = (a.pose.velocity_ned_mps - a.wind_ned_mps).norm();
  return environment::StepWind(
      wind, {environment::HeightAboveTerrain(*config_.terrain, a.pose.position_ned_m), airspeed, a.pose.q_ned_from_body},
      a.turbulence);
}

void World::SetWeather(SessionWeather weather) {
  config_.weather = std::move(weather);
  for (Aircraft& a : aircraft_) a.turbulence = environment::MakeTurbulenceState(config_.weather.seed, a.id);
  const environment::WeatherConfig& w = config_.weather.wind.Config();
  // The cloud layer only when there is one, as a METAR puts it ("BKN 6/8").
  char clouds[96] = "";
  if (w.clouds.coverage_oktas > 0)
    std::snprintf(clouds, sizeof clouds, ", clouds %s %d/8 base %.0f m tops %.0f m",
                  environment::CloudCoverName(w.clouds.coverage_oktas), w.clouds.coverage_oktas,
                  w.clouds.base_m, w.clouds.tops_m);
  char text[256];
  std::snprintf(text, sizeof text,
                "weather: wind from %03.0f deg at %.1f m/s, turbulence %s%s, seed %llu",
                w.wind_from_rad * 180.0 / 3.14159265358979323846, w.wind_speed_mps,
                environment::ToString(w.turbulence), clouds,
                static_cast<unsigned long long>(config_.weather.seed));
  AddEvent(EventType::kWeather, 0, text);
}

template <class V>
void World::StepFleet() {
  Fleet<V>& fleet = vehicle::Get<V>(fleets_);
  const typename V::Model& model = assets_.Vehicles().Get<V>();
  const environment::Terrain& terrain = *config_.terrain;
  for (std::size_t slot = 0; slot < fleet.states.size(); ++slot) {
    Aircraft& a = aircraft_[fleet.index[slot]];
    if (a.frozen || a.fault) continue;
    typename V::State& state = fleet.states[slot];
    // Inputs are validated before they reach the mailbox; should one slip through, fly
    // neutral controls rather than stop.
    auto demand = V::DemandFrom(model, a.applied, config_.control_mode);
    if (!demand) demand = V::DemandFrom(model, control::PilotControls{}, config_.control_mode);
    const environment::Environment env{&terrain, a.wind_ned_mps};
    if (auto ticked = V::Tick(model, *demand, env, state); !ticked) {
      // Fault isolation: this aircraft goes back to its spawn; everyone else flies on.
      a.fault = ticked.error();
      continue;
    }
    a.pose = V::PoseOf(state);
    a.crash = V::Crashed(model, state, terrain);
  }
}

void World::Step() {
  ++tick_;
  for (Target& t : targets_) AdvanceTarget(t, kTickSeconds, *config_.terrain);

  // The type-independent part: where each aircraft starts, what flies it, the air.
  for (Aircraft& a : aircraft_) {
    a.start_pose = a.pose;
    a.teleported = false;
    a.fault.reset();
    a.crash.reset();
    a.applied = ControlsNow(a);
    if (auto air = AirAt(a)) {
      a.wind_ned_mps = *air;
    } else {
      a.fault = air.error();  // handled with the vehicles' own faults below
      a.wind_ned_mps.setZero();
    }
  }
  // Each type's aircraft in their own loop.
  vehicle::ForEachVehicle([&]<class V>() { StepFleet<V>(); });

  // Faults, crashes and guns, in id order.
  std::vector<EntityId> removed;
  for (Aircraft& a : aircraft_) {
    if (a.fault) {
      ++a.faults;
      AddEvent(EventType::kFault, a.id, a.callsign + ": " + Describe(*a.fault) + "; reset to spawn");
      Respawn(a);
      a.turbulence = environment::MakeTurbulenceState(config_.weather.seed, a.id);
      a.teleported = true;
      continue;
    }
    if (a.crash) {
      ++a.crashes;
      AddEvent(EventType::kCrashed, a.id, a.callsign + " crashed: " + std::string(*a.crash));
      a.teleported = true;
      if (config_.crash_policy == CrashPolicy::kRespawn) {
        Respawn(a);
        AddEvent(EventType::kRespawned, a.id, a.callsign + " respawned");
      } else {
        removed.push_back(a.id);
      }
      continue;
    }
    if (!a.frozen) FireGun(a);
  }

  CollectHittables();
  weapons_.Step(hittables_, *config_.terrain, weapons_result_);
  std::vector<EntityId> destroyed;
  ApplyWeaponsResults(destroyed);
  for (EntityId id : destroyed) {
    Aircraft* a = FindMutable(id);
    if (!a) continue;
    if (config_.crash_policy == CrashPolicy::kRespawn) {
      Respawn(*a);
      AddEvent(EventType::kRespawned, a->id, a->callsign + " respawned");
    } else {
      RemoveAircraft(a->id, "destroyed");
    }
  }
  for (EntityId id : removed) RemoveAircraft(id, "crashed");
}

void World::FireGun(Aircraft& a) {
  const weapons::GunType* gun = assets_.Gun(a.type);
  if (gun == nullptr) return;  // an unarmed type's trigger does nothing
  PullTrigger(*gun, !InputStale(a) && a.input.trigger, kTickMicroseconds, a.gun, trigger_);
  if (trigger_.out_of_ammunition)
    AddEvent(EventType::kOutOfAmmunition, a.id, a.callsign + ": trigger pulled with no rounds left");
  if (trigger_.fire_offsets_us.empty()) return;
  const AirframeState start = AirframeOf(a.start_pose);
  const AirframeState end = AirframeOf(a.pose);
  for (const std::int64_t offset_us : trigger_.fire_offsets_us) {
    const double at = static_cast<double>(offset_us) / kTickMicroseconds;
    const MuzzleState muzzle = Muzzle(*gun, Interpolate(start, end, at));
    const std::uint32_t round = next_round_id_++;
    if (!weapons_.AddRound(round, a.id, muzzle.position_ned_m, muzzle.velocity_ned_mps, 1.0 - at)) continue;
    scores_.Fired(a.id, tick_);
    Event e;
    e.type = EventType::kRoundFired;
    e.entity = a.id;
    e.round = round;
    e.position_ned_m = muzzle.position_ned_m;
    e.velocity_ned_mps = muzzle.velocity_ned_mps;
    // The event's tick is the tick the round flew its first part of; the station starts
    // it where the muzzle was, `at` of the way through that tick.
    AddEvent(std::move(e));
  }
}

void World::CollectHittables() {
  hittables_.clear();
  for (const Target& t : targets_) {
    Hittable h;
    h.entity = t.id;
    h.model = t.model;
    h.rotation0 = TargetRotation(t.previous_pose);
    h.rotation1 = TargetRotation(t.pose);
    h.position0 = t.previous_pose.position_ned_m;
    h.position1 = t.pose.position_ned_m;
    hittables_.push_back(h);
  }
  for (const Aircraft& a : aircraft_) {
    Hittable h;
    h.entity = a.id;
    h.model = assets_.CollisionMesh(a.type);
    h.rotation1 = a.pose.q_ned_from_body.toRotationMatrix();
    h.position1 = a.pose.position_ned_m;
    // An aircraft that jumped (respawn, reset) is not swept from where it was.
    if (a.teleported) {
      h.rotation0 = h.rotation1;
      h.position0 = h.position1;
    } else {
      h.rotation0 = a.start_pose.q_ned_from_body.toRotationMatrix();
      h.position0 = a.start_pose.position_ned_m;
    }
    hittables_.push_back(h);
  }
}

void World::ApplyWeaponsResults(std::vector<EntityId>& aircraft_destroyed) {
  for (const RoundImpact& impact : weapons_result_.impacts) {
    Event e;
    e.type = EventType::kRoundImpact;
    e.entity = impact.shooter;
    e.round = impact.round;
    e.position_ned_m = impact.point_ned;
    e.velocity_ned_mps = impact.velocity_ned_mps;
    AddEvent(std::move(e));
  }
  std::vector<EntityId> targets_destroyed;
  for (const RoundHit& hit : weapons_result_.hits) {
    scores_.Hit(hit.shooter);
    Target* target = FindTargetMutable(hit.target);
    Aircraft* aircraft = target ? nullptr : FindMutable(hit.target);
    std::uint32_t* health = target ? &target->health : aircraft ? &aircraft->health : nullptr;
    const std::string& name = target ? target->label : aircraft ? aircraft->callsign : std::string();
    const Aircraft* shooter = Find(hit.shooter);
    const std::string by = shooter ? shooter->callsign : "entity " + std::to_string(hit.shooter);
    Event e;
    e.type = EventType::kHit;
    e.entity = hit.target;
    e.other = hit.shooter;
    e.round = hit.round;
    e.position_ned_m = hit.point_ned;
    e.velocity_ned_mps = hit.velocity_ned_mps;
    e.point_local_m = hit.point_local;
    // Several rounds can strike in the same tick as the one that destroys: they hit
    // the wreck and count for their shooter, but there is nothing left to destroy.
    const bool alive = health && *health > 0;
    if (alive) --*health;
    e.text = name + " hit by " + by + (health ? ", " + std::to_string(*health) + " left" : std::string());
    AddEvent(std::move(e));
    if (!alive || *health > 0) continue;
    scores_.Destroyed(hit.shooter, hit.target, tick_);
    Event destroyed;
    destroyed.type = EventType::kDestroyed;
    destroyed.entity = hit.target;
    destroyed.other = hit.shooter;
    destroyed.text = name + " destroyed by " + by;
    Event explosion;
    explosion.type = EventType::kExplosion;
    explosion.entity = hit.target;
    explosion.position_ned_m = target ? target->pose.position_ned_m : aircraft->pose.position_ned_m;
    explosion.text = name + " exploded";
    AddEvent(std::move(destroyed));
    AddEvent(std::move(explosion));
    (target ? targets_destroyed : aircraft_destroyed).push_back(hit.target);
  }
  // Destroyed targets leave the world (and so the snapshots and the hit tests).
  for (EntityId id : targets_destroyed)
    if (Target* t = FindTargetMutable(id)) targets_.erase(targets_.begin() + (t - targets_.data()));
}

std::vector<Event> World::TakeEvents() {
  std::vector<Event> out;
  out.swap(events_);
  urgent_events_ = false;
  return out;
}

void World::AddEvent(EventType type, EntityId entity, std::string text) {
  Event e;
  e.type = type;
  e.entity = entity;
  e.text = std::move(text);
  AddEvent(std::move(e));
}

void World::AddEvent(Event event) {
  event.tick = tick_;
  if (!wire::IsWeaponsEvent(event.type)) urgent_events_ = true;
  events_.push_back(std::move(event));
}

vehicle::Observation World::Observe(const Aircraft& a) const {
  return vehicle::WithVehicle(a.type, [&]<class V>() {
    const environment::Environment env{config_.terrain, a.wind_ned_mps};
    return V::Observe(assets_.Vehicles().Get<V>(), vehicle::Get<V>(fleets_).states[a.slot], env);
  });
}

wire::EntitySample World::Sample(const Aircraft& a, const vehicle::Observation& o) const {
  wire::EntitySample out;
  out.entity_id = a.id;
  out.position_ned_m = a.pose.position_ned_m;
  out.velocity_ned_mps = a.pose.velocity_ned_mps;
  out.q_ned_from_body = a.pose.q_ned_from_body;
  out.omega_body_radps = a.pose.omega_body_radps;
  out.effectors = o.effectors;
  out.effector_count = static_cast<std::uint8_t>(vehicle::InfoOf(a.type).effectors.size());
  out.throttle = a.held_throttle;
  out.health = a.health;
  out.specific_force_body_mps2 = o.specific_force_body_mps2;
  out.angular_accel_body_radps2 = o.angular_accel_body_radps2;
  std::uint32_t flags = o.status;
  if (a.frozen) flags |= wire::kFlagFrozen;
  if (InputStale(a)) flags |= wire::kFlagInputStale;
  out.flags = flags;
  out.last_input_sequence = a.has_input ? a.input.sequence : 0;
  out.rounds_left = a.gun.rounds_left;
  if (const ShooterScore* score = scores_.Find(a.id)) {
    out.rounds_fired = score->rounds_fired;
    out.hits = score->hits;
    out.targets_destroyed = score->targets_destroyed;
  }
  return out;
}

wire::EntitySample World::Sample(const Target& t) const {
  wire::EntitySample out;
  out.entity_id = t.id;
  out.has_dynamics = false;
  out.position_ned_m = t.pose.position_ned_m;
  out.velocity_ned_mps = TargetVelocity(t, kTickSeconds);
  out.q_ned_from_body = math::Quat(TargetRotation(t.pose));
  out.health = t.health;
  return out;
}

}  // namespace sortie::range
