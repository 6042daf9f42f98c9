#include "server/net/session_records.h"

#include <limits>

#include "shared/math/rotation.h"
#include "shared/math/units.h"

namespace sortie::server {
namespace {

static_assert(db::kMaxEffectors == vehicle::kMaxEffectors, "a sample stores every effector a type may have");

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

std::optional<db::Xyz> ToRecord(const std::optional<math::Vec3>& v) {
  if (!v) return std::nullopt;
  return db::Xyz{v->x(), v->y(), v->z()};
}

// The part of a sample every entity has: where it is (range and geodetic), its attitude
// and its velocity over the ground.
db::SampleRecord PoseSample(const range::RangeSession& session, std::uint32_t entity, const math::Vec3& position_ned_m,
                            const math::Quat& q_ned_from_body, const math::Vec3& velocity_ned_mps) {
  db::SampleRecord r;
  r.session_id = session.Id();
  r.entity_id = entity;
  r.tick = session.GetWorld().CurrentTick();
  r.north_m = position_ned_m.x();
  r.east_m = position_ned_m.y();
  r.down_m = position_ned_m.z();
  const geodesy::Geodetic g = session.Origin().GeodeticFromRange(position_ned_m);
  r.latitude_deg = g.latitude_deg;
  r.longitude_deg = g.longitude_deg;
  r.altitude_m = g.altitude_m;
  r.qw = q_ned_from_body.w();
  r.qx = q_ned_from_body.x();
  r.qy = q_ned_from_body.y();
  r.qz = q_ned_from_body.z();
  const math::EulerZyx euler = math::EulerFromQuat(q_ned_from_body);
  r.roll_rad = euler.roll_rad;
  r.pitch_rad = euler.pitch_rad;
  r.yaw_rad = euler.yaw_rad;
  r.v_north_mps = velocity_ned_mps.x();
  r.v_east_mps = velocity_ned_mps.y();
  r.v_down_mps = velocity_ned_mps.z();
  r.effectors.fill(kNone);
  return r;
}

}  // namespace

db::SessionState ToRecord(range::SessionState s) {
  switch (s) {
    case range::SessionState::kCreated: return db::SessionState::kCreated;
    case range::SessionState::kRunning: return db::SessionState::kRunning;
    case range::SessionState::kPaused: return db::SessionState::kPaused;
    case range::SessionState::kEnded: return db::SessionState::kEnded;
  }
  return db::SessionState::kCreated;
}

db::SessionRecord SessionRecordOf(const range::RangeSession& session, const std::string& created_utc) {
  const range::SessionConfig& c = session.Config();
  db::SessionRecord record;
  record.id = session.Id();
  record.name = c.name;
  record.created_utc = created_utc;
  record.origin_latitude_deg = c.origin.latitude_deg;
  record.origin_longitude_deg = c.origin.longitude_deg;
  record.origin_altitude_m = c.origin.altitude_m;
  record.snapshot_rate_hz = c.snapshot_rate_hz;
  record.sample_rate_hz = c.sample_rate_hz;
  record.crash_policy = c.crash_policy == range::CrashPolicy::kRemove ? "remove" : "respawn";
  return record;
}

db::EntityRecord AircraftRecordOf(const range::RangeSession& session, const range::Aircraft& a) {
  const vehicle::VehicleInfo& info = vehicle::InfoOf(a.type);
  db::EntityRecord r{session.Id(), a.id, "aircraft", std::string(info.name), a.callsign,
                     session.GetWorld().CurrentTick(), 0};
  r.display_name = info.display_name;
  r.acmi_type = info.acmi_type;
  for (std::string_view name : info.effectors) r.effectors.emplace_back(name);
  return r;
}

db::EntityRecord TargetRecordOf(const range::RangeSession& session, const range::Target& t) {
  db::EntityRecord r{session.Id(), t.id, "target", t.mesh_name, t.label, session.GetWorld().CurrentTick(), 0};
  if (auto mesh = session.GetWorld().Assets().FindMesh(t.mesh_name)) {
    r.display_name = (*mesh)->display_name;
    r.acmi_type = (*mesh)->acmi_type;
  }
  return r;
}

db::EventRecord EventRecordOf(range::SessionId session, range::Event e) {
  db::EventRecord record{session, e.tick, wire::ToString(e.type), e.entity, std::move(e.text)};
  record.other_entity_id = e.other;
  record.round_id = e.round;
  record.position_ned_m = ToRecord(e.position_ned_m);
  record.velocity_ned_mps = ToRecord(e.velocity_ned_mps);
  record.point_local_m = ToRecord(e.point_local_m);
  return record;
}

std::vector<db::SampleRecord> SampleRecordsOf(const range::RangeSession& session) {
  const range::World& world = session.GetWorld();
  std::vector<db::SampleRecord> samples;
  samples.reserve(world.AircraftList().size() + world.Targets().size());
  for (const range::Aircraft& a : world.AircraftList()) {
    db::SampleRecord r =
        PoseSample(session, a.id, a.pose.position_ned_m, a.pose.q_ned_from_body, a.pose.velocity_ned_mps);
    const vehicle::Observation o = world.Observe(a);
    r.airspeed_mps = o.airspeed_mps;
    r.alpha_rad = o.alpha_rad;
    r.beta_rad = o.beta_rad;
    r.mach = o.mach;
    r.p_radps = a.pose.omega_body_radps.x();
    r.q_radps = a.pose.omega_body_radps.y();
    r.r_radps = a.pose.omega_body_radps.z();
    const std::size_t effectors = vehicle::InfoOf(a.type).effectors.size();
    for (std::size_t i = 0; i < effectors; ++i) r.effectors[i] = o.effectors[i];
    r.throttle = a.held_throttle;
    r.nz_g = -o.specific_force_body_mps2.z() / units::kStandardGravityMps2;
    r.health = a.health;
    r.flags = world.Sample(a, o).flags;
    samples.push_back(r);
  }
  // Targets: where they are (moving ones move) and their health; no air data.
  for (const range::Target& t : world.Targets()) {
    const wire::EntitySample sample = world.Sample(t);
    db::SampleRecord r = PoseSample(session, t.id, sample.position_ned_m, sample.q_ned_from_body, sample.velocity_ned_mps);
    for (double* v : {&r.airspeed_mps, &r.alpha_rad, &r.beta_rad, &r.mach, &r.p_radps, &r.q_radps, &r.r_radps,
                      &r.throttle, &r.nz_g})
      *v = kNone;
    r.health = t.health;
    samples.push_back(r);
  }
  return samples;
}

std::vector<db::ScoreRecord> ScoreRecordsOf(const range::RangeSession& session) {
  std::vector<db::ScoreRecord> records;
  for (const range::ShooterScore& score : session.GetWorld().Scores().All()) {
    db::ScoreRecord r;
    r.session_id = session.Id();
    r.entity_id = score.entity;
    r.callsign = score.callsign;
    r.rounds_fired = score.rounds_fired;
    r.hits = score.hits;
    r.targets_destroyed = score.targets_destroyed;
    r.first_round_tick = score.first_round_tick;
    for (const range::Kill& k : score.kills) r.kills.push_back({k.target, k.tick});
    records.push_back(std::move(r));
  }
  return records;
}

}  // namespace sortie::server
