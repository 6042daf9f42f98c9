#include "server/net/session_messages.h"

#include <algorithm>
#include <cmath>

#include "shared/math/units.h"
#include "shared/vehicle/state_pack.h"
#include "shared/wire/entity_codec.h"
#include "shared/wire/event_codec.h"
#include "shared/wire/framing.h"

namespace sortie::server {

Frame EncodeFrame(const v1::ServerMessage& message) {
  return std::make_shared<const std::string>(wire::EncodeFrame(message));
}

v1::SessionState ToProto(range::SessionState s) {
  switch (s) {
    case range::SessionState::kCreated: return v1::SESSION_STATE_CREATED;
    case range::SessionState::kRunning: return v1::SESSION_STATE_RUNNING;
    case range::SessionState::kPaused: return v1::SESSION_STATE_PAUSED;
    case range::SessionState::kEnded: return v1::SESSION_STATE_ENDED;
  }
  return v1::SESSION_STATE_UNSPECIFIED;
}

namespace {

v1::Turbulence ToProto(environment::TurbulenceSeverity t) {
  switch (t) {
    case environment::TurbulenceSeverity::kNone: return v1::TURBULENCE_NONE;
    case environment::TurbulenceSeverity::kLight: return v1::TURBULENCE_LIGHT;
    case environment::TurbulenceSeverity::kModerate: return v1::TURBULENCE_MODERATE;
    case environment::TurbulenceSeverity::kSevere: return v1::TURBULENCE_SEVERE;
  }
  return v1::TURBULENCE_UNSPECIFIED;
}

v1::ControlMode ToProto(control::ControlMode mode) {
  return mode == control::ControlMode::kAssisted ? v1::CONTROL_MODE_ASSISTED : v1::CONTROL_MODE_NORMAL;
}

void DescribeTerrain(const environment::Terrain& terrain, v1::TerrainInfo& out) {
  out.set_name(terrain.Name());
  out.set_checksum(terrain.Checksum());
  if (terrain.IsFlat()) out.set_flat_elevation_m(terrain.MinHeight());
  for (const environment::Runway& r : terrain.Runways()) {
    v1::Runway* runway = out.add_runways();
    runway->set_name(r.name);
    runway->set_threshold_north_m(r.threshold_north_m);
    runway->set_threshold_east_m(r.threshold_east_m);
    runway->set_elevation_m(r.elevation_m);
    runway->set_heading_deg(units::RadToDeg(r.heading_rad));
    runway->set_length_m(r.length_m);
    runway->set_width_m(r.width_m);
  }
}

}  // namespace

environment::WeatherConfig WeatherFromProto(const v1::Weather& w) {
  environment::WeatherConfig config;
  config.wind_speed_mps = w.wind_speed_mps();
  config.wind_from_rad = units::DegToRad(w.wind_from_deg());
  switch (w.turbulence()) {
    case v1::TURBULENCE_LIGHT: config.turbulence = environment::TurbulenceSeverity::kLight; break;
    case v1::TURBULENCE_MODERATE: config.turbulence = environment::TurbulenceSeverity::kModerate; break;
    case v1::TURBULENCE_SEVERE: config.turbulence = environment::TurbulenceSeverity::kSevere; break;
    default: config.turbulence = environment::TurbulenceSeverity::kNone; break;
  }
  // Oktas beyond int's range stay out of 0..8 (refused), never wrap into it.
  config.clouds.coverage_oktas =
      static_cast<int>(std::min<std::uint32_t>(w.cloud_coverage_oktas(), 1000u));
  config.clouds.base_m = w.cloud_base_m();
  config.clouds.tops_m = w.cloud_tops_m();
  return config;
}

void DescribeWeather(const range::SessionWeather& weather, v1::Weather& out) {
  const environment::WeatherConfig& w = weather.wind.Config();
  out.set_wind_speed_mps(w.wind_speed_mps);
  out.set_wind_from_deg(units::RadToDeg(w.wind_from_rad));
  out.set_turbulence(ToProto(w.turbulence));
  out.set_seed(weather.seed);
  if (w.clouds.coverage_oktas > 0) {
    out.set_cloud_coverage_oktas(static_cast<std::uint32_t>(w.clouds.coverage_oktas));
    out.set_cloud_base_m(w.clouds.base_m);
    out.set_cloud_tops_m(w.clouds.tops_m);
  }
}

void DescribeAircraft(const range::Aircraft& a, std::uint32_t max_health, v1::EntityInfo& e) {
  const vehicle::VehicleInfo& info = vehicle::InfoOf(a.type);
  e.set_entity_id(a.id);
  e.set_kind(v1::ENTITY_KIND_AIRCRAFT);
  e.set_aircraft_type(static_cast<v1::AircraftType>(info.wire_type));
  e.set_callsign(a.callsign);
  e.set_mesh(std::string(info.collision_mesh));
  e.set_max_health(max_health);
  e.set_display_name(std::string(info.display_name));
  for (std::string_view name : info.effectors) e.add_effectors(std::string(name));
}

void DescribeTarget(const range::Target& t, const range::RangeAssets& assets, v1::EntityInfo& e) {
  e.set_entity_id(t.id);
  e.set_kind(v1::ENTITY_KIND_TARGET);
  e.set_callsign(t.label);
  e.set_mesh(t.mesh_name);
  e.set_max_health(t.max_health);
  if (auto mesh = assets.FindMesh(t.mesh_name)) e.set_display_name((*mesh)->display_name);
}

v1::SessionInfo DescribeSession(const range::RangeSession& s, bool with_join_code) {
  v1::SessionInfo info;
  const range::SessionConfig& c = s.Config();
  info.set_session_id(s.Id());
  info.set_name(c.name);
  info.set_state(ToProto(s.State()));
  info.mutable_range_origin()->set_latitude_deg(c.origin.latitude_deg);
  info.mutable_range_origin()->set_longitude_deg(c.origin.longitude_deg);
  info.mutable_range_origin()->set_altitude_m(c.origin.altitude_m);
  if (with_join_code) info.set_join_code(c.join_code);
  info.set_snapshot_rate_hz(c.snapshot_rate_hz);
  info.set_sample_rate_hz(c.sample_rate_hz);
  info.set_crash_policy(c.crash_policy == range::CrashPolicy::kRemove ? v1::CRASH_POLICY_REMOVE
                                                                       : v1::CRASH_POLICY_RESPAWN);
  info.set_control_mode(ToProto(c.control_mode));
  info.set_tick(s.GetWorld().CurrentTick());
  for (const range::Aircraft& a : s.GetWorld().AircraftList())
    DescribeAircraft(a, range::kDefaultAircraftHealth, *info.add_entities());
  for (const range::Target& t : s.GetWorld().Targets())
    DescribeTarget(t, s.GetWorld().Assets(), *info.add_entities());
  DescribeTerrain(s.Terrain(), *info.mutable_terrain());
  DescribeWeather(s.GetWorld().Weather(), *info.mutable_weather());
  return info;
}

Frame SnapshotEncoder::Encode(const range::RangeSession& session) {
  const range::World& world = session.GetWorld();
  v1::Snapshot* snapshot = scratch_.mutable_snapshot();
  snapshot->set_session_id(session.Id());
  snapshot->set_tick(world.CurrentTick());
  snapshot->set_state(ToProto(session.State()));
  // Reuse the entity messages of the last encoding: Clear() keeps their memory.
  auto* entities = snapshot->mutable_entities();
  const auto& aircraft = world.AircraftList();
  const auto& targets = world.Targets();
  const int count = static_cast<int>(aircraft.size() + targets.size());
  while (entities->size() > count) entities->RemoveLast();
  int i = 0;
  const auto next = [&]() { return i < entities->size() ? entities->Mutable(i++) : (++i, entities->Add()); };
  for (const range::Aircraft& a : aircraft) wire::EncodeEntity(world.Sample(a), *next());
  for (const range::Target& t : targets) wire::EncodeEntity(world.Sample(t), *next());
  return EncodeFrame(scratch_);
}

EventMessages EncodeEvents(const range::RangeSession& session, const std::vector<range::Event>& events) {
  EventMessages out;
  out.all.mutable_events()->set_session_id(session.Id());
  out.instructors.mutable_events()->set_session_id(session.Id());
  for (const range::Event& e : events) {
    v1::ServerMessage& to = e.type == range::EventType::kRecorderError ? out.instructors : out.all;
    v1::Event* encoded = to.mutable_events()->add_events();
    wire::EncodeEvent(e, *encoded);
    // What a newcomer is, so that members learn it without asking.
    if (e.type == range::EventType::kTargetPlaced)
      if (const range::Target* t = session.GetWorld().FindTarget(e.entity))
        DescribeTarget(*t, session.GetWorld().Assets(), *encoded->mutable_entity_info());
    if (e.type == range::EventType::kJoined)
      if (const range::Aircraft* a = session.GetWorld().Find(e.entity))
        DescribeAircraft(*a, range::kDefaultAircraftHealth, *encoded->mutable_entity_info());
    // The new weather itself, so that stations follow it (their clouds) without parsing text.
    if (e.type == range::EventType::kWeather)
      DescribeWeather(session.GetWorld().Weather(), *encoded->mutable_weather());
  }
  return out;
}

Frame EncodeOwnState(const range::World& world, const range::Aircraft& a, v1::ServerMessage& scratch) {
  v1::OwnVehicleState& own = *scratch.mutable_own_state();
  own.set_entity_id(a.id);
  own.set_tick(world.CurrentTick());
  own.set_type(static_cast<v1::AircraftType>(vehicle::InfoOf(a.type).wire_type));
  own.set_last_input_sequence(a.has_input ? a.input.sequence : 0);
  own.set_input_arrived_tick(a.last_input_tick);
  own.set_frozen(a.frozen);
  own.set_input_stale(world.InputStale(a));
  own.clear_wind_ned_mps();
  for (int i = 0; i < 3; ++i) own.add_wind_ned_mps(a.wind_ned_mps[i]);
  static thread_local std::vector<double> packed;
  vehicle::WithVehicle(a.type, [&]<class V>() { vehicle::PackState<V>(*world.StateOf<V>(a.id), packed); });
  own.mutable_state()->Assign(packed.begin(), packed.end());
  return EncodeFrame(scratch);
}

}  // namespace sortie::server
