#include "client/bot/fleet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "client/bot/circuit.h"
#include "client/bot/strafe.h"
#include "shared/math/units.h"
#include "shared/weapons/ballistics.h"
#include "shared/weapons/gun.h"
#include "shared/wire/entity_codec.h"

namespace sortie::bot {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kPingInterval = std::chrono::seconds(1);

double SecondsBetween(Clock::time_point from, Clock::time_point to) {
  return std::max(0.0, std::chrono::duration<double>(to - from).count());
}

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string Ms(double microseconds) { return Fixed(microseconds / 1000.0, 2) + " ms"; }

}  // namespace

// ---- Finding the session

std::expected<Target, Error> ResolveTarget(asio::io_context& io, const TargetRequest& request) {
  Target target;
  if (request.session_id && request.join_code) {
    target.session_id = *request.session_id;
    target.join_code = *request.join_code;
    return target;
  }
  // An instructor may do everything needed; without the token an observer can still
  // list the sessions, which is enough when the join code was given.
  std::expected<std::string, Error> token =
      request.token ? request.token() : std::unexpected(Error{"no instructor token given"});
  link::Link setup(io, request.link);
  const std::string where = request.server.ToString();
  if (auto c = setup.Connect(request.server.host, request.server.port); !c)
    return std::unexpected(Error(c.error()));
  link::HelloRequest hello;
  hello.role = token ? v1::ROLE_INSTRUCTOR : v1::ROLE_OBSERVER;
  hello.credentials = token ? *token : std::string();
  hello.client_name = request.client_name;
  if (auto h = setup.Hello(hello); !h)
    return std::unexpected(Error(h.error()).WithContext("Hello"));

  if (request.session_id) {
    target.session_id = *request.session_id;
  } else {
    auto list = setup.ListSessions();
    if (!list) return std::unexpected(Error(list.error()).WithContext("ListSessions"));
    for (const v1::SessionSummary& s : list->sessions())
      if (s.state() == v1::SESSION_STATE_RUNNING)
        target.session_id = std::max(target.session_id, s.session_id());
    if (target.session_id == 0) {
      if (!token)
        return std::unexpected(Error{
            "no running session on " + where +
            ", and none can be created without the instructor token: " + token.error().message});
      v1::CreateSession create;
      create.set_name("sortie-bot");
      if (request.join_code) create.set_join_code(*request.join_code);
      auto info = setup.CreateSession(create);
      if (!info) return std::unexpected(Error(info.error()).WithContext("CreateSession"));
      v1::InstructorCommand start;
      start.set_session_id(info->session_id());
      start.mutable_start();
      if (auto ack = setup.Command(start); !ack)
        return std::unexpected(
            Error(ack.error())
                .WithContext("starting session " + std::to_string(info->session_id())));
      target.session_id = info->session_id();
      target.join_code = info->join_code();
      target.created = true;
    }
  }

  if (request.join_code) {
    target.join_code = *request.join_code;
  } else if (!target.created) {
    if (!token)
      return std::unexpected(
          Error{"the join code of session " + std::to_string(target.session_id) +
                " is needed (--join-code), or the instructor token to look it up: " +
                token.error().message});
    // Instructors see the join code in the SessionInfo of their Joined.
    v1::JoinSession join;
    join.set_session_id(target.session_id);
    auto joined = setup.JoinSession(join);
    if (!joined)
      return std::unexpected(
          Error(joined.error())
              .WithContext("joining session " + std::to_string(target.session_id)));
    target.join_code = joined->session().join_code();
    (void)setup.LeaveSession(target.session_id);  // best effort: closing leaves too
  }
  setup.Close();
  return target;
}

// ---- The fleet

namespace {

control::ControlMode StickModeOf(const v1::SessionInfo& session) {
  return session.control_mode() == v1::CONTROL_MODE_ASSISTED ? control::ControlMode::kAssisted
                                                             : control::ControlMode::kNormal;
}

struct Pilot {
  Pilot(asio::io_context& io, int pilot_index, std::string pilot_callsign, Pattern pattern,
        std::uint32_t seed, const link::LinkOptions& options)
      : index(pilot_index),
        callsign(std::move(pilot_callsign)),
        link(io, options),
        pattern_kind(pattern),
        seed(seed),
        strafing(pattern == Pattern::kStrafe),
        input_timer(io),
        ping_timer(io) {}

  int index;
  std::string callsign;
  link::Link link;
  Pattern pattern_kind;
  std::uint32_t seed;
  // Made when the session's control mode is known (at the join): it decides how the
  // pilot's stick flies its type.
  std::optional<PatternPilot> pattern;
  bool strafing;
  std::optional<StrafePilot> strafe;      // made at the first state seen
  std::vector<StrafeTarget> targets;      // in the latest snapshot
  std::optional<CircuitPilot> circuit;    // made at the join, from the session's runway
  asio::steady_timer input_timer;
  asio::steady_timer ping_timer;

  bool connected = false;
  bool joined = false;
  bool stopped = false;  // no more inputs; leaving
  bool closing = false;  // we are closing the link: what fails now is our doing
  bool inputs_started = false;
  bool removed = false;  // its aircraft left the world while it flew
  std::optional<wire::EntitySample> own;
  Clock::time_point connected_at{};
  Clock::time_point joined_at{};
  Clock::time_point stopped_at{};
  Clock::time_point next_input{};
  std::uint64_t snapshots = 0;  // received while flying
  std::uint32_t snapshot_rate_hz = 0;
  control::ControlMode stick_mode = control::ControlMode::kNormal;
};

class Fleet {
 public:
  Fleet(asio::io_context& io, const FleetOptions& options, const vehicle::VehicleModels& models)
      : io_(io),
        options_(options),
        stop_timer_(io),
        models_(models),
        gun_(vehicle::WithVehicle(options.aircraft,
                                  [&]<class V>() { return V::Gun(models.template Get<V>()); })) {
    if (gun_ != nullptr) ballistics_.emplace(*gun_, units::kStandardGravityMps2);
  }

  FleetReport Run();

 private:
  void Start(Pilot& p);
  void OnJoined(Pilot& p, const v1::Joined& joined);
  void OnSnapshot(Pilot& p, const v1::Snapshot& snapshot);
  void ScheduleInput(Pilot& p);
  void SendInput(Pilot& p);
  void SchedulePing(Pilot& p);
  void Stop(Pilot& p);
  void Finish(Pilot& p);
  void Failed(Pilot& p, const std::string& message);
  // Once every pilot's link is closing nothing is left to wait for: end the run early.
  void EndIfAllDone();
  // The circuit pilot for the session's first runway (where the server spawns types
  // with landing gear), in its reported wind; fails naming what is missing.
  std::expected<CircuitPilot, std::string> CircuitFor(const v1::SessionInfo& session) const;

  asio::io_context& io_;
  const FleetOptions& options_;
  asio::steady_timer stop_timer_;
  // How the pilots' stick flies their type in the session's control mode.
  RateStick StickFor(control::ControlMode mode) const {
    return RateStick(vehicle::WithVehicle(options_.aircraft, [&]<class V>() {
      return V::RateShaping(models_.template Get<V>(), mode);
    }));
  }

  const vehicle::VehicleModels& models_;
  // The strafing pilots' gunsight flies their type's gun with the server's ballistics
  // (standard gravity); null for an unarmed type.
  const weapons::GunType* gun_;
  std::optional<weapons::Ballistics> ballistics_;
  std::vector<std::unique_ptr<Pilot>> pilots_;
  FleetReport report_;
};

std::expected<CircuitPilot, std::string> Fleet::CircuitFor(const v1::SessionInfo& session) const {
  const vehicle::VehicleInfo& info = vehicle::InfoOf(options_.aircraft);
  if (session.terrain().runways().empty())
    return std::unexpected("circuit: session " + std::to_string(session.session_id()) + "'s terrain '" +
                           session.terrain().name() + "' has no runway");
  const v1::Runway& rw = session.terrain().runways(0);
  CircuitRunway runway;
  runway.threshold_ned_m = math::Vec3(rw.threshold_north_m(), rw.threshold_east_m(), -rw.elevation_m());
  runway.heading_rad = units::DegToRad(rw.heading_deg());
  runway.length_m = rw.length_m();
  CircuitOptions circuit;
  // The reported wind blows from wind_from_deg.
  const double from = units::DegToRad(session.weather().wind_from_deg());
  circuit.wind_ned_mps = -session.weather().wind_speed_mps() * math::Vec3(std::cos(from), std::sin(from), 0.0);
  return CircuitPilot(runway, info.circuit, StickFor(StickModeOf(session)), circuit);
}

void Fleet::Failed(Pilot& p, const std::string& message) {
  ++report_.errors;
  if (report_.first_errors.size() < kMaxReportedErrors)
    report_.first_errors.push_back(p.callsign + ": " + message);
  // A pilot that failed stops flying; the others fly on.
  if (!p.stopped) {
    p.stopped = true;
    p.stopped_at = Clock::now();
    p.input_timer.cancel();
    p.ping_timer.cancel();
  }
  if (!p.closing) {
    p.closing = true;
    p.link.Close();  // no-op if the failure already closed it
  }
  EndIfAllDone();
}

void Fleet::EndIfAllDone() {
  for (const auto& p : pilots_)
    if (!p->closing) return;
  stop_timer_.cancel();
}

void Fleet::Start(Pilot& p) {
  p.connected_at = Clock::now();
  p.link.SetErrorHandler([this, &p](const link::LinkError& e) {
    if (!p.closing) Failed(p, e.message);
  });
  p.link.SetSnapshotHandler([this, &p](const v1::Snapshot& s) { OnSnapshot(p, s); });
  p.link.AsyncConnect(
      options_.server.host, options_.server.port, [this, &p](link::Result<void> connected) {
        if (!connected) return Failed(p, connected.error().message);
        link::HelloRequest hello;
        hello.role = v1::ROLE_TRAINEE;
        hello.client_name = "sortie-bot " + p.callsign;
        p.link.AsyncHello(hello, [this, &p](link::Result<link::HelloResult> welcomed) {
          if (!welcomed) return Failed(p, "Hello: " + welcomed.error().message);
          if (p.stopped) return Finish(p);
          p.connected = true;
          v1::JoinSession join;
          join.set_session_id(options_.target.session_id);
          join.set_join_code(options_.target.join_code);
          join.set_callsign(p.callsign);
          join.set_aircraft_type(static_cast<v1::AircraftType>(vehicle::InfoOf(options_.aircraft).wire_type));
          join.set_station_id("sortie-bot");
          p.link.AsyncJoinSession(join, [this, &p](link::Result<v1::Joined> joined) {
            if (!joined) return Failed(p, "JoinSession: " + joined.error().message);
            OnJoined(p, *joined);
          });
        });
      });
}

void Fleet::OnJoined(Pilot& p, const v1::Joined& joined) {
  p.joined = true;
  p.joined_at = Clock::now();
  p.snapshot_rate_hz = joined.session().snapshot_rate_hz();
  const control::ControlMode mode = StickModeOf(joined.session());
  p.pattern.emplace(p.pattern_kind, p.seed, StickFor(mode));
  p.stick_mode = mode;
  if (p.pattern_kind == Pattern::kCircuit) {
    auto circuit = CircuitFor(joined.session());
    if (!circuit) return Failed(p, circuit.error());
    p.circuit.emplace(std::move(*circuit));
  }
  if (p.stopped) return Stop(p);  // joined after the end: leave again at once
  SchedulePing(p);
}

void Fleet::OnSnapshot(Pilot& p, const v1::Snapshot& snapshot) {
  if (!p.joined || p.stopped) return;
  ++p.snapshots;
  const v1::EntityState* own = link::FindEntity(snapshot, p.link.OwnEntityId());
  if (!own) return;
  auto sample = wire::DecodeEntity(*own);
  if (!sample) return Failed(p, "malformed snapshot: " + sample.error().message);
  p.own = *sample;
  if (p.strafing) {
    // Targets are the entities without flight dynamics.
    p.targets.clear();
    for (const v1::EntityState& e : snapshot.entities()) {
      if (e.entity_id() == p.link.OwnEntityId()) continue;
      auto other = wire::DecodeEntity(e);
      if (!other) return Failed(p, "malformed snapshot: " + other.error().message);
      if (!other->has_dynamics) p.targets.push_back({other->entity_id, other->position_ned_m, other->velocity_ned_mps});
    }
    if (!p.strafe && gun_ != nullptr) {
      StrafeOptions strafing;
      strafing.pilot_index = p.index;
      p.strafe.emplace(*gun_, *ballistics_, StickFor(p.stick_mode), strafing);
    }
  }
  // Fly from the first state seen: the pattern takes its altitude and throttle from it.
  if (!p.inputs_started) {
    p.inputs_started = true;
    p.next_input = Clock::now();
    SendInput(p);
    ScheduleInput(p);
  }
}

void Fleet::ScheduleInput(Pilot& p) {
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate_hz));
  p.next_input += period;
  // Absolute deadlines keep the rate exact; a loop that fell far behind restarts from
  // now instead of sending a burst.
  const auto now = Clock::now();
  if (p.next_input + period < now) p.next_input = now;
  p.input_timer.expires_at(p.next_input);
  p.input_timer.async_wait([this, &p](const boost::system::error_code& ec) {
    if (ec || p.stopped) return;
    SendInput(p);
    if (!p.stopped && !p.removed) ScheduleInput(p);
  });
}

void Fleet::SendInput(Pilot& p) {
  if (!p.own) return;
  if (p.link.OwnEntityId() == 0) {
    // The aircraft was removed (by the instructor, or a crash under the remove policy):
    // the pilot watches on without inputs, which the server would refuse now.
    if (!p.removed) {
      p.removed = true;
      p.input_timer.cancel();
    }
    return;
  }
  control::PilotControls controls;
  bool trigger = false;
  if (p.strafe) {
    const StrafeCommand command = p.strafe->Next(*p.own, p.targets, 1.0 / options_.rate_hz);
    controls.stick = command.stick;
    trigger = command.trigger;
  } else if (p.circuit) {
    controls = p.circuit->Next(*p.own, 1.0 / options_.rate_hz);
  } else if (p.pattern) {
    controls.stick = p.pattern->Next(*p.own, 1.0 / options_.rate_hz);
  }
  link::Input input;
  input.trigger = trigger;
  input.stick_roll = controls.stick.roll;
  input.stick_pitch = controls.stick.pitch;
  input.stick_yaw = controls.stick.yaw;
  input.throttle = controls.stick.throttle;
  input.buttons = controls.buttons;
  input.brake_left = controls.brake_left;
  input.brake_right = controls.brake_right;
  if (auto sent = p.link.SendInput(input); !sent && !p.closing)
    Failed(p, "input: " + sent.error().message);
}

void Fleet::SchedulePing(Pilot& p) {
  p.ping_timer.expires_after(kPingInterval);
  p.ping_timer.async_wait([this, &p](const boost::system::error_code& ec) {
    if (ec || p.stopped) return;
    p.link.SendPing();
    SchedulePing(p);
  });
}

void Fleet::Stop(Pilot& p) {
  if (!p.stopped) {
    p.stopped = true;
    p.stopped_at = Clock::now();
    p.input_timer.cancel();
    p.ping_timer.cancel();
  }
  if (!p.joined || !p.link.IsOpen()) return Finish(p);
  p.link.AsyncLeaveSession(options_.target.session_id,
                           [this, &p](link::Result<v1::CommandAck> left) {
                             if (!left && !p.closing)
                               Failed(p, "LeaveSession: " + left.error().message);
                             Finish(p);
                           });
}

void Fleet::Finish(Pilot& p) {
  if (p.closing) return;
  p.closing = true;
  p.link.Close();
  EndIfAllDone();
}

FleetReport Fleet::Run() {
  const auto t0 = Clock::now();
  const auto stop_at = t0 + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(options_.seconds));
  const auto hard_stop = stop_at + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(options_.grace_seconds));
  report_.pilots = options_.count;
  report_.session_id = options_.target.session_id;
  for (int k = 1; k <= options_.count; ++k) {
    const Pattern pattern =
        options_.pattern ? *options_.pattern : kAllPatterns[(k - 1) % std::size(kAllPatterns)];
    pilots_.push_back(
        std::make_unique<Pilot>(io_, k, options_.callsign_prefix + "-" + std::to_string(k), pattern,
                                options_.seed + static_cast<std::uint32_t>(k), options_.link));
  }
  for (auto& p : pilots_) Start(*p);
  stop_timer_.expires_at(stop_at);
  stop_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    for (auto& p : pilots_) Stop(*p);
  });
  // Returns once every link has closed and every timer ended, or at the hard stop.
  if (io_.stopped()) io_.restart();
  io_.run_until(hard_stop);

  // Whatever is still open past the grace is closed now; its failures are ours.
  const auto end = Clock::now();
  for (auto& p : pilots_) {
    if (!p->stopped) {
      p->stopped = true;
      p->stopped_at = std::min(end, stop_at);
    }
    p->input_timer.cancel();
    p->ping_timer.cancel();
    if (!p->closing) {
      p->closing = true;
      p->link.Close();
    }
  }
  stop_timer_.cancel();
  io_.restart();
  io_.poll();  // the cancelled handlers and posted completions, none of which waits

  report_.seconds = options_.seconds;
  double bytes_rate_sum = 0.0;
  for (auto& p : pilots_) {
    const link::LinkStats& s = p->link.Stats();
    if (p->connected) {
      ++report_.connected;
      bytes_rate_sum += static_cast<double>(s.bytes_received) /
                        std::max(1e-3, SecondsBetween(p->connected_at, p->stopped_at));
    }
    report_.inputs_sent += s.inputs_sent;
    report_.inputs_acknowledged += s.inputs_acknowledged;
    report_.bytes_received += s.bytes_received;
    report_.event_batches_received += s.event_batches_received;
    if (p->own) {
      report_.rounds_fired += p->own->rounds_fired;
      report_.hits += p->own->hits;
      report_.targets_destroyed += p->own->targets_destroyed;
    }
    if (p->circuit) {
      const CircuitLeg leg = p->circuit->Leg();
      ++report_.circuit_legs_at_end[static_cast<std::size_t>(leg)];
      if (leg == CircuitLeg::kStopped) ++report_.circuits_landed;
    }
    report_.snapshot_interval_us.Merge(s.snapshot_interval_us);
    report_.input_ack_us.Merge(s.input_ack_us);
    report_.round_trip_us.Merge(s.round_trip_us);
    if (!p->joined) continue;
    ++report_.joined;
    if (p->removed) ++report_.removed;
    report_.snapshot_rate_hz = std::max(report_.snapshot_rate_hz, p->snapshot_rate_hz);
    const auto expected = static_cast<std::uint64_t>(std::floor(
        static_cast<double>(p->snapshot_rate_hz) * SecondsBetween(p->joined_at, p->stopped_at)));
    report_.snapshots_received += p->snapshots;
    report_.snapshots_expected += expected;
    report_.snapshots_missed += expected > p->snapshots ? expected - p->snapshots : 0;
    if (expected > 0)
      report_.worst_pilot_snapshot_fraction =
          std::min(report_.worst_pilot_snapshot_fraction, static_cast<double>(p->snapshots) / static_cast<double>(expected));
  }
  if (report_.connected > 0)
    report_.bytes_per_second_per_client = bytes_rate_sum / report_.connected;
  // The links go before the io_context runs again: nothing of theirs may call back.
  pilots_.clear();
  return report_;
}

}  // namespace

FleetReport RunFleet(asio::io_context& io, const FleetOptions& options) {
  // The pilots fly their type's own stick shaping and gun, from the models every
  // client shares with the server.
  auto models = vehicle::VehicleModels::Load();
  if (!models) {
    FleetReport failed;
    failed.pilots = options.count;
    failed.errors = 1;
    failed.first_errors.push_back(models.error().message);
    return failed;
  }
  Fleet fleet(io, options, *models);
  return fleet.Run();
}

std::string FormatReport(const FleetReport& r, const FleetOptions& options) {
  std::string out;
  const auto line = [&out](const std::string& text) { out += text + "\n"; };
  std::string pattern = options.pattern ? ToString(*options.pattern) : "mixed";
  line("sortie-bot: session " + std::to_string(r.session_id) + ", " + std::to_string(r.pilots) +
       " pilot(s), pattern " + pattern + ", " + Fixed(r.seconds, 1) + " s, inputs at " +
       Fixed(options.rate_hz, 0) + " Hz");
  line("connections: " + std::to_string(r.connected) + " of " + std::to_string(r.pilots) +
       " connected, " + std::to_string(r.joined) + " joined" +
       (r.removed > 0 ? ", " + std::to_string(r.removed) + " aircraft removed during the flight"
                      : ""));
  line("inputs sent: " + std::to_string(r.inputs_sent) + ", acknowledged " +
       std::to_string(r.inputs_acknowledged));
  line("snapshots: received " + std::to_string(r.snapshots_received) + ", expected " +
       std::to_string(r.snapshots_expected) + ", missed " + std::to_string(r.snapshots_missed) +
       " (session rate " + std::to_string(r.snapshot_rate_hz) + " Hz); worst pilot " +
       Fixed(100.0 * r.worst_pilot_snapshot_fraction, 1) + " % of its expected");
  line("snapshot interval: p50 " + Ms(r.snapshot_interval_us.Percentile(0.5)) + ", p99 " +
       Ms(r.snapshot_interval_us.Percentile(0.99)) + " (" +
       std::to_string(r.snapshot_interval_us.Count()) + " intervals)");
  line("input-to-ack latency: p50 " + Ms(r.input_ack_us.Percentile(0.5)) + ", p99 " +
       Ms(r.input_ack_us.Percentile(0.99)) + ", max " +
       Ms(static_cast<double>(r.input_ack_us.Max())));
  line("round trip: p50 " + Ms(r.round_trip_us.Percentile(0.5)) + ", p99 " +
       Ms(r.round_trip_us.Percentile(0.99)) + " (" + std::to_string(r.round_trip_us.Count()) +
       " pings)");
  line("bytes received: " + Fixed(r.bytes_per_second_per_client, 0) + " B/s per client (" +
       std::to_string(r.bytes_received) + " B in all)");
  if (options.pattern == Pattern::kStrafe)
    line("gunnery: " + std::to_string(r.rounds_fired) + " rounds fired, " + std::to_string(r.hits) + " hits (" +
         Fixed(r.rounds_fired == 0 ? 0.0 : 100.0 * static_cast<double>(r.hits) / static_cast<double>(r.rounds_fired), 1) +
         " %), " + std::to_string(r.targets_destroyed) + " targets destroyed; " +
         std::to_string(r.event_batches_received) + " event batches received");
  if (options.pattern == Pattern::kCircuit) {
    std::string legs;
    for (std::size_t leg = 0; leg < r.circuit_legs_at_end.size(); ++leg)
      if (r.circuit_legs_at_end[leg] > 0)
        legs += (legs.empty() ? "" : ", ") + std::to_string(r.circuit_legs_at_end[leg]) + " " +
                ToString(static_cast<CircuitLeg>(leg));
    line("circuits: " + std::to_string(r.circuits_landed) + " of " + std::to_string(r.joined) +
         " landed and stopped" + (legs.empty() ? "" : "; at the end: " + legs));
  }
  line("errors: " + std::to_string(r.errors));
  for (const std::string& e : r.first_errors) line("  " + e);
  if (r.errors > r.first_errors.size())
    line("  ... and " + std::to_string(r.errors - r.first_errors.size()) + " more");
  return out;
}

}  // namespace sortie::bot
