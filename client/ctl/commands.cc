#include "client/ctl/commands.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <ostream>

#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "shared/wire/entity_codec.h"

namespace sortie::ctl {

namespace {

// How long `session status` waits for its snapshot (sessions publish at 10 Hz or more).
constexpr std::chrono::milliseconds kSnapshotWait{3000};

std::string Format(const char* format, auto... values) {
  char text[256];
  std::snprintf(text, sizeof text, format, values...);
  return text;
}

std::string FlagNames(std::uint32_t flags) {
  std::string out;
  const auto add = [&out](const char* name) {
    out += (out.empty() ? "" : ",") + std::string(name);
  };
  if (flags & v1::ENTITY_FLAG_FROZEN) add("frozen");
  if (flags & v1::ENTITY_FLAG_OUTSIDE_TABLES) add("outside-tables");
  if (flags & v1::ENTITY_FLAG_SURFACE_SATURATED) add("saturated");
  if (flags & v1::ENTITY_FLAG_INPUT_STALE) add("input-stale");
  return out.empty() ? "-" : out;
}

const char* CrashPolicyName(v1::CrashPolicy policy) {
  return policy == v1::CRASH_POLICY_REMOVE ? "remove" : "respawn";
}

}  // namespace

const char* StateName(v1::SessionState state) {
  switch (state) {
    case v1::SESSION_STATE_CREATED:
      return "created";
    case v1::SESSION_STATE_RUNNING:
      return "running";
    case v1::SESSION_STATE_PAUSED:
      return "paused";
    case v1::SESSION_STATE_ENDED:
      return "ended";
    case v1::SESSION_STATE_ABORTED:
      return "aborted";
    default:
      return "unknown";
  }
}

Controller::Controller(boost::asio::io_context& io, link::Endpoint server, TokenSource token,
                       std::ostream& out, std::ostream& err, link::LinkOptions options)
    : io_(io),
      server_(std::move(server)),
      token_(std::move(token)),
      out_(out),
      err_(err),
      options_(options) {}

int Controller::Fail(const std::string& what, const Error& error) {
  err_ << "sortie-ctl: " << what << ": " << error.message << "\n";
  return 1;
}

std::unique_ptr<link::Link> Controller::Open(const std::string& what, bool observer_will_do) {
  std::expected<std::string, Error> token =
      token_ ? token_() : std::unexpected(Error{"no instructor token (pass --token or --db)"});
  if (!token && !observer_will_do) {
    Fail(what, token.error());
    return nullptr;
  }
  auto l = std::make_unique<link::Link>(io_, options_);
  if (auto c = l->Connect(server_.host, server_.port); !c) {
    Fail(what, c.error());
    return nullptr;
  }
  link::HelloRequest hello;
  hello.role = token ? v1::ROLE_INSTRUCTOR : v1::ROLE_OBSERVER;
  hello.credentials = token ? *token : std::string();
  hello.client_name = "sortie-ctl";
  if (auto h = l->Hello(hello); !h) {
    Fail(what, h.error());
    return nullptr;
  }
  return l;
}

int Controller::Send(const std::string& what, const v1::InstructorCommand& command,
                     const std::function<std::string(const v1::CommandAck&)>& done) {
  auto l = Open(what);
  if (!l) return 1;
  auto ack = l->Command(command);
  if (!ack) return Fail(what, ack.error());
  out_ << done(*ack) << "\n";
  l->Close();
  return 0;
}

int Controller::CreateSession(const v1::CreateSession& request) {
  const std::string what = "session create";
  auto l = Open(what);
  if (!l) return 1;
  auto info = l->CreateSession(request);
  if (!info) return Fail(what, info.error());
  out_ << "session " << info->session_id() << " created, join code " << info->join_code() << "\n";
  out_ << Format(
              "name '%s', snapshot rate %u Hz, sample rate %u Hz, crash policy %s, origin %.6f "
              "%.6f %.1f m",
              info->name().c_str(), info->snapshot_rate_hz(), info->sample_rate_hz(),
              CrashPolicyName(info->crash_policy()), info->range_origin().latitude_deg(),
              info->range_origin().longitude_deg(), info->range_origin().altitude_m())
       << "\n";
  l->Close();
  return 0;
}

int Controller::ListSessions() {
  const std::string what = "session list";
  auto l = Open(what, /*observer_will_do=*/true);
  if (!l) return 1;
  auto list = l->ListSessions();
  if (!list) return Fail(what, list.error());
  if (list->sessions().empty()) {
    out_ << "no sessions\n";
  } else {
    out_ << Format("%-6s %-8s %-8s %-12s %s", "ID", "STATE", "AIRCRAFT", "TICK", "NAME") << "\n";
    for (const v1::SessionSummary& s : list->sessions())
      out_ << Format("%-6u %-8s %-8u %-12llu %s", s.session_id(), StateName(s.state()),
                     s.aircraft(), static_cast<unsigned long long>(s.tick()), s.name().c_str())
           << "\n";
  }
  l->Close();
  return 0;
}

int Controller::ChangeSession(std::uint32_t session_id, SessionVerb verb) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  const char* name = "";
  const char* done = "";
  switch (verb) {
    case SessionVerb::kStart:
      command.mutable_start();
      name = "start";
      done = "started";
      break;
    case SessionVerb::kPause:
      command.mutable_pause();
      name = "pause";
      done = "paused";
      break;
    case SessionVerb::kResume:
      command.mutable_resume();
      name = "resume";
      done = "resumed";
      break;
    case SessionVerb::kEnd:
      command.mutable_end();
      name = "end";
      done = "ended";
      break;
  }
  return Send("session " + std::string(name) + " " + std::to_string(session_id), command,
              [&](const v1::CommandAck& ack) {
                return "session " + std::to_string(ack.session_id()) + " " + done + " at tick " +
                       std::to_string(ack.tick());
              });
}

int Controller::Status(std::uint32_t session_id) {
  const std::string what = "session status " + std::to_string(session_id);
  auto l = Open(what);
  if (!l) return 1;
  v1::JoinSession join;
  join.set_session_id(session_id);
  auto joined = l->JoinSession(join);
  if (!joined) {
    // An ended session takes no members; the session list still knows its last state.
    if (joined.error().code != v1::ERROR_CODE_SESSION_CLOSED) return Fail(what, joined.error());
    auto list = l->ListSessions();
    if (!list) return Fail(what, list.error());
    for (const v1::SessionSummary& s : list->sessions())
      if (s.session_id() == session_id) {
        out_ << Format("session %u '%s': %s, tick %llu, aircraft %u", s.session_id(),
                       s.name().c_str(), StateName(s.state()),
                       static_cast<unsigned long long>(s.tick()), s.aircraft())
             << "\n";
        return 0;
      }
    return Fail(what, joined.error());
  }
  const v1::SessionInfo& info = joined->session();
  auto snapshot = l->WaitForSnapshot(kSnapshotWait);
  if (!snapshot) return Fail(what, snapshot.error());
  std::map<std::uint32_t, std::string> callsigns;
  for (const v1::EntityInfo& e : info.entities()) callsigns[e.entity_id()] = e.callsign();

  out_ << Format("session %u '%s': %s, tick %llu (%.1f s)", info.session_id(), info.name().c_str(),
                 StateName(snapshot->state()), static_cast<unsigned long long>(snapshot->tick()),
                 static_cast<double>(snapshot->tick()) / 1000.0)
       << "\n";
  out_ << Format("snapshot rate %u Hz, sample rate %u Hz, crash policy %s, join code %s",
                 info.snapshot_rate_hz(), info.sample_rate_hz(),
                 CrashPolicyName(info.crash_policy()), info.join_code().c_str())
       << "\n";
  // Aircraft have flight dynamics; targets do not (and are listed after them).
  std::vector<wire::EntitySample> aircraft, targets;
  for (const v1::EntityState& e : snapshot->entities()) {
    auto sample = wire::DecodeEntity(e);
    if (!sample)
      return Fail(what, Error{"entity " + std::to_string(e.entity_id()) + ": " + sample.error().message});
    (sample->has_dynamics ? aircraft : targets).push_back(*sample);
  }
  const auto heading_deg = [](const wire::EntitySample& s) {
    const double heading = units::RadToDeg(math::EulerFromQuat(s.q_ned_from_body).yaw_rad);
    return heading < 0.0 ? heading + 360.0 : heading;
  };
  const auto name_of = [&](std::uint32_t id) {
    const auto it = callsigns.find(id);
    return it != callsigns.end() ? it->second : std::string("?");
  };
  out_ << "aircraft: " << aircraft.size() << "\n";
  if (!aircraft.empty()) {
    out_ << Format("  %-6s %-16s %10s %10s %10s %8s %9s %6s %5s  %s", "ENTITY", "CALLSIGN", "NORTH_M", "EAST_M",
                   "ALTITUDE_M", "HDG_DEG", "SPEED_MPS", "AMMO", "HITS", "FLAGS")
         << "\n";
    for (const wire::EntitySample& s : aircraft)
      out_ << Format("  %-6u %-16s %10.1f %10.1f %10.1f %8.1f %9.1f %6u %5u  %s", s.entity_id,
                     name_of(s.entity_id).c_str(), s.position_ned_m.x(), s.position_ned_m.y(), -s.position_ned_m.z(),
                     heading_deg(s), s.velocity_ned_mps.norm(), s.rounds_left, s.hits, FlagNames(s.flags).c_str())
           << "\n";
  }
  out_ << "targets: " << targets.size() << "\n";
  if (!targets.empty()) {
    out_ << Format("  %-6s %-16s %10s %10s %10s %8s %9s %6s", "ENTITY", "LABEL", "NORTH_M", "EAST_M", "ALTITUDE_M",
                   "HDG_DEG", "SPEED_MPS", "HEALTH")
         << "\n";
    for (const wire::EntitySample& s : targets)
      out_ << Format("  %-6u %-16s %10.1f %10.1f %10.1f %8.1f %9.1f %6u", s.entity_id, name_of(s.entity_id).c_str(),
                     s.position_ned_m.x(), s.position_ned_m.y(), -s.position_ned_m.z(), heading_deg(s),
                     s.velocity_ned_mps.norm(), s.health)
           << "\n";
  }
  (void)l->LeaveSession(session_id);  // closing leaves as well; this is only tidier
  l->Close();
  return 0;
}

int Controller::Freeze(std::uint32_t session_id, std::uint32_t entity_id, bool frozen) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  command.mutable_freeze()->set_entity_id(entity_id);
  command.mutable_freeze()->set_frozen(frozen);
  return Send(std::string("aircraft ") + (frozen ? "freeze " : "unfreeze ") +
                  std::to_string(session_id) + " " + std::to_string(entity_id),
              command, [&](const v1::CommandAck& ack) {
                return "aircraft " + std::to_string(entity_id) + " in session " +
                       std::to_string(ack.session_id()) + (frozen ? " frozen" : " released") +
                       " at tick " + std::to_string(ack.tick());
              });
}

int Controller::Reposition(std::uint32_t session_id,
                           const v1::InstructorCommand::Reposition& where) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  *command.mutable_reposition() = where;
  return Send(
      "aircraft reposition " + std::to_string(session_id) + " " + std::to_string(where.entity_id()),
      command, [&](const v1::CommandAck& ack) {
        return "aircraft " + std::to_string(where.entity_id()) + " in session " +
               std::to_string(ack.session_id()) + " repositioned at tick " +
               std::to_string(ack.tick()) +
               Format(" (north %.1f m, east %.1f m, altitude %.1f m, heading %.1f deg, %.1f m/s)",
                      where.north_m(), where.east_m(), where.altitude_m(), where.heading_deg(),
                      where.airspeed_mps());
      });
}

int Controller::Remove(std::uint32_t session_id, std::uint32_t entity_id) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  command.mutable_remove()->set_entity_id(entity_id);
  return Send("aircraft remove " + std::to_string(session_id) + " " + std::to_string(entity_id),
              command, [&](const v1::CommandAck& ack) {
                return "aircraft " + std::to_string(entity_id) + " removed from session " +
                       std::to_string(ack.session_id()) + " at tick " + std::to_string(ack.tick());
              });
}

int Controller::SetWeather(std::uint32_t session_id, const v1::Weather& weather) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  *command.mutable_set_weather() = weather;
  return Send("weather " + std::to_string(session_id), command, [&](const v1::CommandAck& ack) {
    return "weather of session " + std::to_string(ack.session_id()) + " set at tick " + std::to_string(ack.tick()) +
           Format(" (wind from %03.0f deg at %.1f m/s, turbulence ", weather.wind_from_deg(), weather.wind_speed_mps()) +
           v1::Turbulence_Name(weather.turbulence()) + ")";
  });
}

int Controller::SetSnapshotRate(std::uint32_t session_id, std::uint32_t hz) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  command.mutable_set_snapshot_rate()->set_hz(hz);
  return Send("session snapshot-rate " + std::to_string(session_id), command,
              [&](const v1::CommandAck& ack) {
                return "session " + std::to_string(ack.session_id()) + " snapshot rate " +
                       std::to_string(hz) + " Hz from tick " + std::to_string(ack.tick());
              });
}

int Controller::PlaceTargets(std::uint32_t session_id, const v1::InstructorCommand::PlaceTargets& placement) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  *command.mutable_place_targets() = placement;
  return Send("target place " + std::to_string(session_id), command, [&](const v1::CommandAck& ack) {
    std::string ids;
    for (const std::uint32_t id : ack.entity_ids()) ids += (ids.empty() ? "" : " ") + std::to_string(id);
    return "placed " + std::to_string(ack.entity_ids_size()) + " " + placement.mesh() + " target(s) in session " +
           std::to_string(ack.session_id()) + " at tick " + std::to_string(ack.tick()) + ": " + ids;
  });
}

int Controller::RemoveTarget(std::uint32_t session_id, std::uint32_t entity_id) {
  v1::InstructorCommand command;
  command.set_session_id(session_id);
  command.mutable_remove_target()->set_entity_id(entity_id);
  return Send("target remove " + std::to_string(session_id) + " " + std::to_string(entity_id), command,
              [&](const v1::CommandAck& ack) {
                return "target " + std::to_string(entity_id) + " removed from session " +
                       std::to_string(ack.session_id()) + " at tick " + std::to_string(ack.tick());
              });
}

int Controller::Scores(std::uint32_t session_id) {
  const std::string what = "score " + std::to_string(session_id);
  auto l = Open(what);
  if (!l) return 1;
  auto scores = l->GetScores(session_id);
  if (!scores) return Fail(what, scores.error());
  out_ << Format("session %u scores at tick %llu (%.1f s): %d shooter(s)", scores->session_id(),
                 static_cast<unsigned long long>(scores->tick()), static_cast<double>(scores->tick()) / 1000.0,
                 scores->shooters_size())
       << "\n";
  if (scores->shooters_size() > 0) {
    out_ << Format("  %-6s %-16s %7s %6s %9s %6s  %s", "ENTITY", "CALLSIGN", "ROUNDS", "HITS", "ACCURACY", "KILLS",
                   "TIME_TO_KILL_S")
         << "\n";
    for (const v1::ShooterScore& s : scores->shooters()) {
      std::string times;
      for (const v1::ShooterScore::Kill& k : s.kills())
        times += (times.empty() ? "" : " ") +
                 Format("%.2f", static_cast<double>(k.tick() - s.first_round_tick()) / 1000.0);
      const double accuracy = s.rounds_fired() == 0 ? 0.0 : 100.0 * s.hits() / s.rounds_fired();
      out_ << Format("  %-6u %-16s %7u %6u %8.1f%% %6u  %s", s.entity_id(), s.callsign().c_str(), s.rounds_fired(),
                     s.hits(), accuracy, s.targets_destroyed(), times.empty() ? "-" : times.c_str())
           << "\n";
    }
  }
  l->Close();
  return 0;
}

}  // namespace sortie::ctl
