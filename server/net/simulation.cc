#include "server/net/simulation.h"

#include "db/store.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "server/net/session_messages.h"
#include "server/net/session_records.h"
#include "shared/math/units.h"

namespace sortie::server {
namespace {

const char* RoleName(v1::Role role) {
  switch (role) {
    case v1::ROLE_INSTRUCTOR: return "instructor";
    case v1::ROLE_TRAINEE: return "trainee";
    case v1::ROLE_OBSERVER: return "observer";
    default: return "unknown";
  }
}

}  // namespace

Simulation::Simulation(const range::RangeAssets& assets, SessionLog& log, TrimWorker& trims, SimulationOptions options)
    : assets_(assets),
      log_(log),
      trims_(trims),
      options_(std::move(options)),
      next_session_id_(options_.first_session_id) {}

std::size_t Simulation::AircraftCount() const {
  std::size_t n = 0;
  for (const auto& [id, session] : sessions_) n += session->GetWorld().AircraftList().size();
  return n;
}

const range::RangeSession* Simulation::FindSessionForTest(range::SessionId id) const {
  const auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second.get();
}

Outbound Simulation::TakeOutbound() {
  if (summaries_dirty_) PublishSummaries();
  Outbound out;
  std::swap(out, outbound_);
  return out;
}

void Simulation::Reply(ConnectionId to, std::uint32_t request_id, v1::ServerMessage message, bool close_after) {
  message.set_request_id(request_id);
  outbound_.replies.push_back({to, EncodeFrame(message), close_after});
}

void Simulation::ReplyError(ConnectionId to, std::uint32_t request_id, v1::ErrorCode code, const std::string& text) {
  v1::ServerMessage m;
  m.mutable_error()->set_code(code);
  m.mutable_error()->set_message(text);
  Reply(to, request_id, std::move(m));
}

std::string Simulation::NewToken() {
  // Unguessable: a trainee's aircraft can only be taken back with it.
  static thread_local std::mt19937_64 random{std::random_device{}()};
  char text[40];
  std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(random()),
                static_cast<unsigned long long>(random() ^ ++token_counter_));
  return text;
}

void Simulation::Handle(Inbound request) {
  const ConnectionId from = request.connection;
  const std::uint32_t id = request.request_id;
  std::visit(
      [&](auto& body) {
        using T = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<T, ConnectionOpened>) {
          clients_[from] = Client{body.role, body.client_name, 0, 0, {}};
        } else if constexpr (std::is_same_v<T, ConnectionClosed>) {
          OnClosed(from);
        } else if constexpr (std::is_same_v<T, CreateSessionRequest>) {
          OnCreate(from, id, body);
        } else if constexpr (std::is_same_v<T, JoinSessionRequest>) {
          OnJoin(from, id, body);
        } else if constexpr (std::is_same_v<T, LeaveSessionRequest>) {
          OnLeave(from, id, body);
        } else if constexpr (std::is_same_v<T, InputRequest>) {
          OnInput(from, body);
        } else if constexpr (std::is_same_v<T, ResumeRequest>) {
          OnResume(from, id, body);
        } else if constexpr (std::is_same_v<T, CommandRequest>) {
          OnCommand(from, id, body);
        } else if constexpr (std::is_same_v<T, RepositionTrimmed>) {
          OnRepositionTrimmed(from, id, body);
        } else if constexpr (std::is_same_v<T, ScoresRequest>) {
          OnScores(from, id, body);
        } else if constexpr (std::is_same_v<T, Refused>) {
          ReplyError(from, id, body.code, body.message);
        } else if constexpr (std::is_same_v<T, RecorderFailure>) {
          OnRecorderFailure(body);
        }
      },
      request.body);
}

void Simulation::OnCreate(ConnectionId from, std::uint32_t request_id, CreateSessionRequest& request) {
  const auto client = clients_.find(from);
  if (client == clients_.end() || client->second.role != v1::ROLE_INSTRUCTOR)
    return ReplyError(from, request_id, v1::ERROR_CODE_PERMISSION_DENIED, "only an instructor may create a session");
  const range::SessionId sid = next_session_id_++;
  auto session = std::make_unique<range::RangeSession>(sid, request.config, *request.origin, assets_,
                                                       std::move(request.terrain), std::move(request.spawn),
                                                       std::move(request.weather));
  log_.SessionCreated(SessionRecordOf(*session, db::UtcNow()));
  v1::ServerMessage reply;
  *reply.mutable_session_info() = DescribeSession(*session, /*with_join_code=*/true);
  sessions_.emplace(sid, std::move(session));
  summaries_dirty_ = true;
  Reply(from, request_id, std::move(reply));
}

void Simulation::OnJoin(ConnectionId from, std::uint32_t request_id, const JoinSessionRequest& request) {
  const auto c = clients_.find(from);
  if (c == clients_.end()) return;
  Client& client = c->second;
  const auto s = sessions_.find(request.session);
  if (s == sessions_.end())
    return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_SESSION,
                      "no session " + std::to_string(request.session));
  range::RangeSession& session = *s->second;
  if (!session.Accepting())
    return ReplyError(from, request_id, v1::ERROR_CODE_SESSION_CLOSED,
                      "session " + std::to_string(request.session) + " has ended");
  if (client.role != v1::ROLE_INSTRUCTOR && request.join_code != session.Config().join_code)
    return ReplyError(from, request_id, v1::ERROR_CODE_WRONG_JOIN_CODE,
                      "wrong join code for session " + std::to_string(request.session));
  range::EntityId entity = 0;
  const range::Aircraft* own = client.session == session.Id() && client.entity != 0
                                   ? session.GetWorld().Find(client.entity)
                                   : nullptr;
  if (own && own->callsign == request.callsign) {
    // Joining again under its own callsign: it is already there; answer as before.
    v1::ServerMessage reply;
    *reply.mutable_joined()->mutable_session() = DescribeSession(session, false);
    reply.mutable_joined()->set_entity_id(client.entity);
    reply.mutable_joined()->set_resume_token(client.resume_token);
    return Reply(from, request_id, std::move(reply));
  }
  if (client.role == v1::ROLE_TRAINEE) {
    for (const range::Aircraft& a : session.GetWorld().AircraftList())
      if (a.callsign == request.callsign)
        return ReplyError(from, request_id, v1::ERROR_CODE_DUPLICATE_CALLSIGN,
                          "callsign '" + request.callsign + "' is taken in session " + std::to_string(request.session));
    if (client.session != 0) Detach(from, client, /*orphan=*/false);
    auto added = session.GetWorld().AddAircraft(request.callsign, request.type);
    if (!added) return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT, added.error().message);
    entity = *added;
    log_.EntityAdded(AircraftRecordOf(session, *session.GetWorld().Find(entity)));
  } else if (client.session != 0) {
    Detach(from, client, /*orphan=*/false);
  }
  client.session = session.Id();
  client.entity = entity;
  client.resume_token = entity != 0 ? NewToken() : std::string();
  log_.ParticipantJoined({session.Id(), client.name, RoleName(client.role), request.callsign, entity,
                          entity != 0 ? std::string(vehicle::InfoOf(request.type).name) : std::string(), db::UtcNow(),
                          session.GetWorld().CurrentTick()});
  v1::ServerMessage reply;
  v1::Joined* joined = reply.mutable_joined();
  *joined->mutable_session() = DescribeSession(session, client.role == v1::ROLE_INSTRUCTOR);
  joined->set_entity_id(entity);
  joined->set_resume_token(client.resume_token);
  Reply(from, request_id, std::move(reply));
  outbound_.memberships.push_back({from, session.Id(), entity});
  if (entity == 0)
    session.GetWorld().AddEvent(range::EventType::kJoined, 0, client.name + " joined as " + RoleName(client.role));
  summaries_dirty_ = true;
}

void Simulation::Detach(ConnectionId connection, Client& client, bool orphan) {
  const auto s = sessions_.find(client.session);
  if (s != sessions_.end()) {
    range::World& world = s->second->GetWorld();
    if (client.entity != 0) {
      if (orphan && s->second->Accepting()) {
        orphans_[client.resume_token] = {client.session, client.entity, loop_tick_ + options_.reconnect_grace_ticks,
                                         client.name};
        world.AddEvent(range::EventType::kDisconnected, client.entity,
                       client.name + " disconnected; aircraft held for " +
                           std::to_string(options_.reconnect_grace_ticks / 1000) + " s");
      } else {
        world.RemoveAircraft(client.entity, client.name + " left");
        log_.EntityRemoved(client.session, client.entity, world.CurrentTick());
      }
    } else {
      world.AddEvent(range::EventType::kLeft, 0, client.name + " left");
    }
  }
  outbound_.memberships.push_back({connection, 0, 0});
  client.session = 0;
  client.entity = 0;
  summaries_dirty_ = true;
}

void Simulation::OnLeave(ConnectionId from, std::uint32_t request_id, const LeaveSessionRequest& request) {
  const auto c = clients_.find(from);
  if (c == clients_.end()) return;
  if (c->second.session == 0 || c->second.session != request.session)
    return ReplyError(from, request_id, v1::ERROR_CODE_NOT_IN_SESSION,
                      "not in session " + std::to_string(request.session));
  const std::uint64_t tick = sessions_.at(request.session)->GetWorld().CurrentTick();
  Detach(from, c->second, /*orphan=*/false);
  v1::ServerMessage reply;
  reply.mutable_ack()->set_session_id(request.session);
  reply.mutable_ack()->set_tick(tick);
  Reply(from, request_id, std::move(reply));
}

void Simulation::OnInput(ConnectionId from, const InputRequest& request) {
  const auto c = clients_.find(from);
  if (c == clients_.end() || c->second.entity == 0) return;  // the network thread already told the client
  const auto s = sessions_.find(c->second.session);
  if (s == sessions_.end()) return;
  if (s->second->GetWorld().SubmitInput(c->second.entity, request.input))
    ++stats_.inputs_applied;
  else
    ++stats_.inputs_stale;
}

void Simulation::OnResume(ConnectionId from, std::uint32_t request_id, const ResumeRequest& request) {
  const auto o = orphans_.find(request.resume_token);
  const auto c = clients_.find(from);
  if (c == clients_.end()) return;
  if (o == orphans_.end())
    return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT, "resume token unknown or expired");
  const Orphan orphan = o->second;
  orphans_.erase(o);
  const auto s = sessions_.find(orphan.session);
  if (s == sessions_.end() || !s->second->GetWorld().Find(orphan.entity))
    return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_ENTITY, "the aircraft is gone");
  Client& client = c->second;
  client.role = v1::ROLE_TRAINEE;
  client.session = orphan.session;
  client.entity = orphan.entity;
  client.resume_token = request.resume_token;
  // The new connection counts its inputs from 1: without this its stick would be
  // ignored until its sequence passed the old connection's.
  s->second->GetWorld().RestartInputSequence(orphan.entity);
  s->second->GetWorld().AddEvent(range::EventType::kReconnected, orphan.entity, client.name + " reconnected");
  v1::ServerMessage reply;
  *reply.mutable_joined()->mutable_session() = DescribeSession(*s->second, false);
  reply.mutable_joined()->set_entity_id(orphan.entity);
  reply.mutable_joined()->set_resume_token(client.resume_token);
  Reply(from, request_id, std::move(reply));
  outbound_.memberships.push_back({from, orphan.session, orphan.entity});
}

void Simulation::OnCommand(ConnectionId from, std::uint32_t request_id, const CommandRequest& request) {
  const auto c = clients_.find(from);
  if (c == clients_.end() || c->second.role != v1::ROLE_INSTRUCTOR)
    return ReplyError(from, request_id, v1::ERROR_CODE_PERMISSION_DENIED,
                      "instructor commands need the instructor role");
  const auto s = sessions_.find(request.session);
  if (s == sessions_.end())
    return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_SESSION, "no session " + std::to_string(request.session));
  range::RangeSession& session = *s->second;
  range::World& world = session.GetWorld();
  const v1::InstructorCommand& command = request.command;
  const auto state_change = [&](bool ok, const char* verb) {
    if (!ok) {
      ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT,
                 std::string("cannot ") + verb + " a session that is " + range::ToString(session.State()));
      return false;
    }
    log_.SessionStateChanged(session.Id(), ToRecord(session.State()), world.CurrentTick());
    summaries_dirty_ = true;
    return true;
  };
  const auto unknown_entity = [&](std::uint32_t entity) {
    ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_ENTITY,
               "no aircraft " + std::to_string(entity) + " in session " + std::to_string(session.Id()));
  };
  switch (command.command_case()) {
    case v1::InstructorCommand::kStart:
      if (!state_change(session.Start(), "start")) return;
      break;
    case v1::InstructorCommand::kPause:
      if (!state_change(session.Pause(), "pause")) return;
      break;
    case v1::InstructorCommand::kResume:
      if (!state_change(session.Resume(), "resume")) return;
      break;
    case v1::InstructorCommand::kEnd:
      if (!state_change(session.End(), "end")) return;
      RecordScores(session);
      break;
    case v1::InstructorCommand::kFreeze:
      if (!world.SetFrozen(command.freeze().entity_id(), command.freeze().frozen()))
        return unknown_entity(command.freeze().entity_id());
      break;
    case v1::InstructorCommand::kReposition:
      // Trimmed on the worker; acknowledged when the trim comes back and is applied.
      return PostReposition(from, request_id, session, command.reposition());
    case v1::InstructorCommand::kRemove:
      if (!world.RemoveAircraft(command.remove().entity_id(), "removed by the instructor"))
        return unknown_entity(command.remove().entity_id());
      log_.EntityRemoved(session.Id(), command.remove().entity_id(), world.CurrentTick());
      // The trainee flying it stays in the session as a spectator.
      for (auto& [connection, client] : clients_)
        if (client.session == session.Id() && client.entity == command.remove().entity_id()) {
          client.entity = 0;
          outbound_.memberships.push_back({connection, session.Id(), 0});
        }
      summaries_dirty_ = true;
      break;
    case v1::InstructorCommand::kSetSnapshotRate:
      if (!session.SetSnapshotRate(command.set_snapshot_rate().hz()))
        return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT,
                          "snapshot rate must be within " + std::to_string(range::kMinSnapshotRateHz) + ".." +
                              std::to_string(range::kMaxSnapshotRateHz) + " Hz");
      break;
    case v1::InstructorCommand::kPlaceTargets:
      return OnPlaceTargets(from, request_id, session, command.place_targets());
    case v1::InstructorCommand::kRemoveTarget:
      if (!world.RemoveTarget(command.remove_target().entity_id(), "removed by the instructor"))
        return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_ENTITY,
                          "no target " + std::to_string(command.remove_target().entity_id()) + " in session " +
                              std::to_string(session.Id()));
      log_.EntityRemoved(session.Id(), command.remove_target().entity_id(), world.CurrentTick());
      break;
    case v1::InstructorCommand::kSetWeather:
      if (!request.weather || !*request.weather)
        return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT,
                          "SetWeather: " + (request.weather ? request.weather->error().message : "no wind model"));
      if (!session.Accepting())
        return ReplyError(from, request_id, v1::ERROR_CODE_SESSION_CLOSED,
                          "session " + std::to_string(session.Id()) + " has ended");
      world.SetWeather(**request.weather);
      break;
    case v1::InstructorCommand::COMMAND_NOT_SET:
      return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT, "instructor command without a command");
  }
  v1::ServerMessage reply;
  reply.mutable_ack()->set_session_id(session.Id());
  reply.mutable_ack()->set_tick(world.CurrentTick());
  Reply(from, request_id, std::move(reply));
}

void Simulation::PostReposition(ConnectionId from, std::uint32_t request_id, const range::RangeSession& session,
                                const v1::InstructorCommand::Reposition& r) {
  const range::Aircraft* a = session.GetWorld().Find(r.entity_id());
  if (a == nullptr)
    return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_ENTITY,
                      "no aircraft " + std::to_string(r.entity_id()) + " in session " + std::to_string(session.Id()));
  vehicle::TrimRequest trim;
  trim.kind = vehicle::TrimRequest::Kind::kAir;
  trim.airspeed_mps = r.airspeed_mps();
  trim.altitude_m = r.altitude_m();
  trim.north_m = r.north_m();
  trim.east_m = r.east_m();
  trim.heading_rad = units::DegToRad(r.heading_deg());
  // Trimmed in the steady wind there, so it flies on steady.
  trim.wind_ned_mps = session.GetWorld().Weather().wind.SteadyWindNed(
      r.altitude_m() - session.Terrain().HeightAt(r.north_m(), r.east_m()));
  // Sessions are never erased, so the terrain outlives the job; the assets outlive the
  // worker.
  trims_.Post([from, request_id, trim, type = a->type, entity = a->id, id = session.Id(), &assets = assets_,
               &terrain = session.Terrain()] {
    return Inbound{from, request_id, RepositionTrimmed{id, entity, vehicle::TrimAny(assets.Vehicles(), type, trim, terrain)}};
  });
}

void Simulation::OnRepositionTrimmed(ConnectionId from, std::uint32_t request_id, const RepositionTrimmed& done) {
  const auto s = sessions_.find(done.session);
  if (s == sessions_.end()) return;
  if (!done.trim)
    return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT, "Reposition: " + done.trim.error().message);
  range::World& world = s->second->GetWorld();
  if (!world.Find(done.entity))
    return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_ENTITY,
                      "aircraft " + std::to_string(done.entity) + " left session " + std::to_string(done.session) +
                          " before its reposition was trimmed");
  if (auto placed = world.Reposition(done.entity, *done.trim); !placed)
    return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT, "Reposition: " + placed.error().message);
  v1::ServerMessage reply;
  reply.mutable_ack()->set_session_id(done.session);
  reply.mutable_ack()->set_tick(world.CurrentTick());
  Reply(from, request_id, std::move(reply));
}

void Simulation::OnPlaceTargets(ConnectionId from, std::uint32_t request_id, range::RangeSession& session,
                                const v1::InstructorCommand::PlaceTargets& command) {
  // Field types and sizes were checked on the network thread; ranges, the mesh and the
  // geometry of the placement are the World's to judge.
  if (!session.Accepting())
    return ReplyError(from, request_id, v1::ERROR_CODE_SESSION_CLOSED,
                      "session " + std::to_string(session.Id()) + " has ended");
  range::World& world = session.GetWorld();
  if (auto mesh = assets_.FindMesh(command.mesh()); !mesh)
    return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_MESH, "PlaceTargets: " + mesh.error().message);
  range::TargetPlacement p;
  p.mesh = command.mesh();
  if (command.has_at_geodetic()) {
    const v1::Geodetic& g = command.at_geodetic();
    p.position_ned_m = session.Origin().RangeFromGeodetic({g.latitude_deg(), g.longitude_deg(), g.altitude_m()});
  } else {
    p.position_ned_m = math::Vec3(command.at().north_m(), command.at().east_m(), -command.at().altitude_m());
  }
  p.count = command.count();
  p.radius_m = command.radius_m();
  p.heading_rad = units::DegToRad(command.heading_deg());
  p.health = command.health();
  for (const v1::RangePoint& w : command.path()) p.path_offsets_ned_m.emplace_back(w.north_m(), w.east_m(), -w.altitude_m());
  p.speed_mps = command.speed_mps();
  p.loop = command.loop();
  p.label = command.label();
  auto placed = world.PlaceTargets(p, command.seed());
  if (!placed) return ReplyError(from, request_id, v1::ERROR_CODE_INVALID_ARGUMENT, "PlaceTargets: " + placed.error().message);
  v1::ServerMessage reply;
  reply.mutable_ack()->set_session_id(session.Id());
  reply.mutable_ack()->set_tick(world.CurrentTick());
  for (range::EntityId id : *placed) {
    reply.mutable_ack()->add_entity_ids(id);
    log_.EntityAdded(TargetRecordOf(session, *world.FindTarget(id)));
  }
  Reply(from, request_id, std::move(reply));
}

void Simulation::OnScores(ConnectionId from, std::uint32_t request_id, const ScoresRequest& request) {
  const auto c = clients_.find(from);
  if (c == clients_.end()) return;
  const auto s = sessions_.find(request.session);
  if (s == sessions_.end())
    return ReplyError(from, request_id, v1::ERROR_CODE_UNKNOWN_SESSION, "no session " + std::to_string(request.session));
  if (c->second.role != v1::ROLE_INSTRUCTOR && c->second.session != request.session)
    return ReplyError(from, request_id, v1::ERROR_CODE_PERMISSION_DENIED,
                      "scores of session " + std::to_string(request.session) + " are for its members and instructors");
  const range::World& world = s->second->GetWorld();
  v1::ServerMessage reply;
  v1::Scores* scores = reply.mutable_scores();
  scores->set_session_id(request.session);
  scores->set_tick(world.CurrentTick());
  for (const range::ShooterScore& score : world.Scores().All()) {
    v1::ShooterScore* out = scores->add_shooters();
    out->set_entity_id(score.entity);
    out->set_callsign(score.callsign);
    out->set_rounds_fired(score.rounds_fired);
    out->set_hits(score.hits);
    out->set_targets_destroyed(score.targets_destroyed);
    out->set_first_round_tick(score.first_round_tick);
    for (const range::Kill& k : score.kills) {
      v1::ShooterScore::Kill* kill = out->add_kills();
      kill->set_target_id(k.target);
      kill->set_tick(k.tick);
    }
  }
  Reply(from, request_id, std::move(reply));
}

void Simulation::RecordScores(const range::RangeSession& session) {
  log_.ScoresFinal(session.Id(), ScoreRecordsOf(session));
}

void Simulation::OnClosed(ConnectionId from) {
  const auto c = clients_.find(from);
  if (c == clients_.end()) return;
  if (c->second.session != 0) Detach(from, c->second, /*orphan=*/c->second.entity != 0);
  clients_.erase(c);
}

void Simulation::OnRecorderFailure(const RecorderFailure& failure) {
  // Every running session's instructors hear about it: their session is not being
  // fully recorded until the recorder recovers.
  for (auto& [id, session] : sessions_)
    if (session->Accepting())
      session->GetWorld().AddEvent(range::EventType::kRecorderError, 0, "recorder: " + failure.message);
}

void Simulation::Tick(std::uint64_t loop_tick) {
  loop_tick_ = loop_tick;
  // The session list (Welcome, ListSessions, Pong's tick) is refreshed every 100 ms
  // while anything runs, and at once when membership or state changes.
  if (loop_tick % kSummaryRefreshTicks == 0 && !sessions_.empty()) summaries_dirty_ = true;
  for (auto& [id, session_ptr] : sessions_) {
    range::RangeSession& session = *session_ptr;
    if (session.Advance() && session.SampleDue()) RecordSamples(session);
    const bool snapshot_due = session.State() != range::SessionState::kEnded && session.SnapshotDue(loop_tick);
    if (snapshot_due || session.GetWorld().HasUrgentEvents()) PublishEvents(session);
    if (snapshot_due) PublishSnapshot(session);
  }
  for (auto it = orphans_.begin(); it != orphans_.end();) {
    if (loop_tick < it->second.deadline_loop_tick) {
      ++it;
      continue;
    }
    const auto s = sessions_.find(it->second.session);
    if (s != sessions_.end() &&
        s->second->GetWorld().RemoveAircraft(it->second.entity, it->second.client_name + " did not come back")) {
      log_.EntityRemoved(it->second.session, it->second.entity, s->second->GetWorld().CurrentTick());
      summaries_dirty_ = true;
    }
    it = orphans_.erase(it);
  }
}

void Simulation::PublishEvents(range::RangeSession& session) {
  std::vector<range::Event> events = session.GetWorld().TakeEvents();
  if (events.empty()) return;
  EventMessages messages = EncodeEvents(session, events);
  std::vector<db::EventRecord> records;
  records.reserve(events.size());
  for (range::Event& e : events) {
    if (e.type == range::EventType::kRemoved || e.type == range::EventType::kJoined ||
        e.type == range::EventType::kTargetPlaced)
      summaries_dirty_ = true;
    // A destroyed target has left the world: its record closes.
    if (e.type == range::EventType::kDestroyed && !session.GetWorld().Find(e.entity))
      log_.EntityRemoved(session.Id(), e.entity, e.tick);
    records.push_back(EventRecordOf(session.Id(), std::move(e)));
  }
  stats_.events += events.size();
  if (messages.all.events().events_size() > 0) {
    Frame frame = EncodeFrame(messages.all);
    stats_.event_bytes += frame->size();
    outbound_.broadcasts.push_back({session.Id(), std::move(frame), false, false});
  }
  if (messages.instructors.events().events_size() > 0)
    outbound_.broadcasts.push_back({session.Id(), EncodeFrame(messages.instructors), false, true});
  log_.Record({}, std::move(records));
}

void Simulation::PublishSnapshot(range::RangeSession& session) {
  Frame frame = snapshots_.Encode(session);
  ++stats_.snapshots_published;
  stats_.snapshot_bytes += frame->size();
  outbound_.broadcasts.push_back({session.Id(), std::move(frame), true, false});
  // Each trainee's own aircraft, exactly, for its station's prediction.
  const range::World& world = session.GetWorld();
  for (const auto& [connection, client] : clients_) {
    if (client.session != session.Id() || client.entity == 0) continue;
    if (const range::Aircraft* a = world.Find(client.entity))
      outbound_.own_states.push_back({connection, EncodeOwnState(world, *a, own_state_scratch_), false});
  }
}

void Simulation::RecordSamples(range::RangeSession& session) {
  std::vector<db::SampleRecord> samples = SampleRecordsOf(session);
  stats_.samples_recorded += samples.size();
  log_.Record(std::move(samples), {});
}

void Simulation::PublishSummaries() {
  auto list = std::make_shared<std::vector<v1::SessionSummary>>();
  for (const auto& [id, s] : sessions_) {
    v1::SessionSummary summary;
    summary.set_session_id(id);
    summary.set_name(s->Config().name);
    summary.set_state(ToProto(s->State()));
    summary.set_aircraft(static_cast<std::uint32_t>(s->GetWorld().AircraftList().size()));
    summary.set_tick(s->GetWorld().CurrentTick());
    list->push_back(std::move(summary));
  }
  outbound_.summaries = std::move(list);
  summaries_dirty_ = false;
}

void Simulation::EndAllSessions(const std::string& reason) {
  for (auto& [id, session] : sessions_) {
    if (!session->End()) continue;
    session->GetWorld().AddEvent(range::EventType::kSessionEnded, 0, reason);
    log_.SessionStateChanged(id, db::SessionState::kEnded, session->GetWorld().CurrentTick());
    RecordScores(*session);
    PublishEvents(*session);
  }
  summaries_dirty_ = true;
}

}  // namespace sortie::server
