#include "server/net/range_server.h"

#include <pthread.h>
#include <sched.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <spdlog/spdlog.h>

#include "server/net/listen.h"
#include "server/net/session_messages.h"
#include "server/range/spawn.h"
#include "shared/control/pilot_controls.h"
#include "shared/math/units.h"
#include "shared/wire/pilot_input_codec.h"

namespace sortie::server {

namespace asio = boost::asio;
using asio::ip::tcp;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kMaxNameLength = 64;
constexpr std::size_t kMaxJoinCodeLength = 16;
constexpr double kMinSpawnAirspeedMps = 80.0;
constexpr double kMaxSpawnAirspeedMps = 400.0;

// Compares secrets in time independent of where they first differ.
bool SameSecret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string GeneratedJoinCode() {
  static thread_local std::mt19937 random{std::random_device{}()};
  return std::to_string(100000 + random() % 900000);
}

// A seed for a session's gusts the instructor left to the server (never 0, which asks).
std::uint64_t NewWeatherSeed() {
  std::random_device random;
  return (static_cast<std::uint64_t>(random()) << 32) | random() | 1u;
}

// A value for an error message: "%g" ("nan", "inf", "257.222").
std::string WeatherNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// A session's weather from the protocol's: validated and built, with a seed the server
// picks if the request left it 0. `where` is the request's path to the Weather
// ("CreateSession.weather", "SetWeather"); an error names the field under it with its
// value, unit and the range allowed, e.g. "SetWeather.wind_speed_mps 257.222 m/s
// (500 kt) is outside 0..51.4444 m/s (0..100 kt)". The wind model checks these limits
// too; they are checked here first to name the protocol's fields and units (degrees,
// not the model's radians).
std::expected<range::SessionWeather, Error> WeatherOf(const v1::Weather& weather, const std::string& where) {
  const auto bad = [&](const char* field, const std::string& what) {
    return std::unexpected(Error{where + "." + field + " " + what});
  };
  const double speed = weather.wind_speed_mps(), from = weather.wind_from_deg();
  if (!std::isfinite(speed)) return bad("wind_speed_mps", "is " + WeatherNumber(speed) + ", not a finite speed (m/s)");
  if (speed < 0.0 || speed > environment::kMaxWindSpeedMps)
    return bad("wind_speed_mps", WeatherNumber(speed) + " m/s (" + WeatherNumber(speed * 3600.0 / 1852.0) +
                                     " kt) is outside 0.." + WeatherNumber(environment::kMaxWindSpeedMps) +
                                     " m/s (0..100 kt; more is a units slip)");
  if (!std::isfinite(from)) return bad("wind_from_deg", "is " + WeatherNumber(from) + ", not a finite direction (deg)");
  if (from < 0.0 || from > 360.0) return bad("wind_from_deg", WeatherNumber(from) + " deg is outside 0..360 deg");
  // An enumerator this server does not know (a newer client's): refused, not taken as none.
  if (!v1::Turbulence_IsValid(weather.turbulence()))
    return bad("turbulence", std::to_string(weather.turbulence()) +
                                 " is not a Turbulence value (TURBULENCE_NONE, _LIGHT, _MODERATE or _SEVERE)");
  const std::uint32_t oktas = weather.cloud_coverage_oktas();
  if (oktas > 8)
    return bad("cloud_coverage_oktas",
               std::to_string(oktas) +
                   " oktas is outside 0..8 (eighths of the sky: 0 clear, FEW 1-2, SCT 3-4, "
                   "BKN 5-7, OVC 8)");
  const double base = weather.cloud_base_m(), tops = weather.cloud_tops_m();
  if (!std::isfinite(base))
    return bad("cloud_base_m", "is " + WeatherNumber(base) + ", not a finite height (m)");
  if (!std::isfinite(tops))
    return bad("cloud_tops_m", "is " + WeatherNumber(tops) + ", not a finite height (m)");
  if (oktas > 0 && (base < environment::kMinCloudBaseM || base > environment::kMaxCloudBaseM))
    return bad("cloud_base_m",
               WeatherNumber(base) + " m is outside " + WeatherNumber(environment::kMinCloudBaseM) +
                   ".." + WeatherNumber(environment::kMaxCloudBaseM) + " m above mean sea level");
  if (oktas > 0 &&
      (tops < base + environment::kMinCloudThicknessM || tops > environment::kMaxCloudTopsM))
    return bad("cloud_tops_m", WeatherNumber(tops) + " m is outside the base + " +
                                   WeatherNumber(environment::kMinCloudThicknessM) + " m (" +
                                   WeatherNumber(base + environment::kMinCloudThicknessM) + ").." +
                                   WeatherNumber(environment::kMaxCloudTopsM) +
                                   " m above mean sea level");
  auto wind = environment::WindModel::Make(WeatherFromProto(weather));
  if (!wind) return std::unexpected(wind.error().WithContext(where));
  return range::SessionWeather{std::move(*wind), weather.seed() != 0 ? weather.seed() : NewWeatherSeed()};
}

// The range's own origin: a session created there shares the range's terrain.
bool SameOrigin(const geodesy::Geodetic& a, const geodesy::Geodetic& b) {
  return a.latitude_deg == b.latitude_deg && a.longitude_deg == b.longitude_deg && a.altitude_m == b.altitude_m;
}

// What the network thread can judge of a PlaceTargets on its own: every number finite
// and the repeated fields bounded. Ranges, the mesh and the geometry are the World's.
std::optional<std::pair<v1::ErrorCode, std::string>> CheckPlaceTargets(const v1::InstructorCommand::PlaceTargets& p) {
  const auto invalid = [](std::string text) { return std::make_pair(v1::ERROR_CODE_INVALID_INPUT, "PlaceTargets: " + text); };
  if (p.mesh().empty() || p.mesh().size() > kMaxNameLength)
    return std::make_pair(v1::ERROR_CODE_INVALID_ARGUMENT, std::string("PlaceTargets.mesh must be 1..64 characters"));
  if (p.label().size() > kMaxNameLength)
    return std::make_pair(v1::ERROR_CODE_INVALID_ARGUMENT, std::string("PlaceTargets.label is longer than 64 characters"));
  if (p.where_case() == v1::InstructorCommand::PlaceTargets::WHERE_NOT_SET)
    return std::make_pair(v1::ERROR_CODE_INVALID_ARGUMENT, std::string("PlaceTargets needs a position (at or at_geodetic)"));
  if (p.has_at())
    for (double v : {p.at().north_m(), p.at().east_m(), p.at().altitude_m()})
      if (!std::isfinite(v)) return invalid("position (at) must be finite");
  if (p.has_at_geodetic()) {
    const v1::Geodetic& g = p.at_geodetic();
    for (double v : {g.latitude_deg(), g.longitude_deg(), g.altitude_m()})
      if (!std::isfinite(v)) return invalid("position (at_geodetic) must be finite");
    if (std::fabs(g.latitude_deg()) > 90.0 || std::fabs(g.longitude_deg()) > 180.0)
      return invalid("at_geodetic latitude must be within +-90 deg and longitude within +-180 deg");
  }
  for (double v : {p.radius_m(), p.heading_deg(), p.speed_mps()})
    if (!std::isfinite(v)) return invalid("radius_m, heading_deg and speed_mps must be finite");
  if (p.path_size() > static_cast<int>(range::kMaxPathWaypoints))
    return std::make_pair(v1::ERROR_CODE_INVALID_ARGUMENT,
                          "PlaceTargets.path has " + std::to_string(p.path_size()) + " waypoints, more than " +
                              std::to_string(range::kMaxPathWaypoints));
  for (const v1::RangePoint& w : p.path())
    for (double v : {w.north_m(), w.east_m(), w.altitude_m()})
      if (!std::isfinite(v)) return invalid("path waypoints must be finite");
  return std::nullopt;
}

}  // namespace

RangeServer::RangeServer(asio::io_context& io, RangeServerOptions options, const range::RangeAssets& assets,
                         const environment::Terrain& range_terrain, SessionLog& log, std::uint32_t first_session_id)
    : io_(io),
      options_(std::move(options)),
      assets_(assets),
      range_terrain_(range_terrain),
      acceptor_(io),
      heartbeat_timer_(io),
      trims_(std::make_unique<TrimWorker>([this](Inbound request) { Deliver(std::move(request)); })),
      simulation_(assets, log, *trims_,
                  SimulationOptions{first_session_id,
                                    static_cast<std::uint64_t>(options_.reconnect_grace.count()),
                                    options_.server_version}) {}

RangeServer::~RangeServer() {
  stopping_ = true;
  if (simulation_thread_.joinable()) simulation_thread_.join();
  trims_.reset();
}

void RangeServer::Deliver(Inbound request) {
  std::lock_guard lock(inbound_mutex_);
  inbound_.push_back(std::move(request));
}

std::expected<range::SessionWeather, Error> RangeServer::DefaultWeather() const {
  auto wind = environment::WindModel::Make(options_.default_weather);
  if (!wind) return std::unexpected(wind.error().WithContext("the range's default weather"));
  return range::SessionWeather{std::move(*wind), NewWeatherSeed()};
}

range::SessionTerrain RangeServer::TerrainFor(const geodesy::Geodetic& origin) const {
  if (SameOrigin(origin, options_.default_origin)) return {&range_terrain_, nullptr};
  // Elsewhere: flat ground at the session's origin (the range's DEM is resampled about
  // the range's own origin only).
  auto flat = environment::Terrain::Flat(origin.altitude_m);
  auto owned = std::make_unique<const environment::Terrain>(std::move(*flat));
  const environment::Terrain* terrain = owned.get();
  return {terrain, std::move(owned)};
}

std::expected<void, Error> RangeServer::Listen() {
  auto port = ListenOn(acceptor_, options_.listen_address, options_.port, "--listen");
  if (!port) return std::unexpected(port.error());
  port_ = *port;
  return {};
}

void RangeServer::Start() {
  Accept();
  SweepHeartbeats();
  simulation_thread_ = std::thread([this] { SimulationLoop(); });
}

void RangeServer::Stop() { stopping_ = true; }

void RangeServer::NotifyRecorderFailure(const std::string& message) { Deliver({0, 0, RecorderFailure{message}}); }

TickStats RangeServer::TickStatsCopy() const {
  std::lock_guard lock(stats_mutex_);
  return tick_stats_;
}

SimulationStats RangeServer::SimulationStatsCopy() const {
  std::lock_guard lock(stats_mutex_);
  return simulation_stats_;
}

void RangeServer::Accept() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, tcp::socket socket) {
    if (ec) {
      if (ec != asio::error::operation_aborted) spdlog::warn("accept failed: {}", ec.message());
      if (acceptor_.is_open()) Accept();
      return;
    }
    const ConnectionId id = next_connection_id_++;
    auto connection = std::make_shared<Connection>(id, std::move(socket), *this, options_.limits);
    connections_.emplace(id, connection);
    connection_count_ = connections_.size();
    spdlog::info("connection {} from {}", id, connection->Peer());
    connection->Start();
    if (connections_.size() > options_.max_connections)
      connection->Fail(v1::ERROR_CODE_SERVER_FULL,
                       "the server takes at most " + std::to_string(options_.max_connections) + " connections");
    Accept();
  });
}

void RangeServer::SweepHeartbeats() {
  heartbeat_timer_.expires_after(std::chrono::seconds(1));
  heartbeat_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    const auto now = Clock::now();
    std::vector<std::shared_ptr<Connection>> idle;
    for (auto& [id, c] : connections_)
      if (c->Open() && now - c->LastReceive() > options_.heartbeat_timeout) idle.push_back(c);
    for (auto& c : idle)
      c->Fail(v1::ERROR_CODE_TIMEOUT, "nothing received for " + std::to_string(options_.heartbeat_timeout.count()) +
                                          " ms (send a Ping at least every heartbeat interval)");
    SweepHeartbeats();
  });
}

void RangeServer::Forward(Connection& connection, std::uint32_t request_id, decltype(Inbound::body) body) {
  std::lock_guard lock(inbound_mutex_);
  inbound_.push_back({connection.Id(), request_id, std::move(body)});
}

void RangeServer::ReplyNow(Connection& connection, std::uint32_t request_id, v1::ServerMessage message) {
  message.set_request_id(request_id);
  connection.SendReliable(std::make_shared<const std::string>(wire::EncodeFrame(message)));
}

void RangeServer::ReplyError(Connection& connection, std::uint32_t request_id, v1::ErrorCode code,
                             const std::string& text) {
  spdlog::info("connection {} ({}): {} {}", connection.Id(), connection.client_name, v1::ErrorCode_Name(code), text);
  v1::ServerMessage m;
  m.mutable_error()->set_code(code);
  m.mutable_error()->set_message(text);
  ReplyNow(connection, request_id, std::move(m));
}

void RangeServer::OnHello(Connection& c, const v1::ClientMessage& message) {
  const v1::Hello& hello = message.hello();
  const std::uint32_t rid = message.request_id();
  // Every refusal of a Hello is fatal: the connection has no role to continue with.
  if (hello.protocol_version() != 1)
    return c.Fail(v1::ERROR_CODE_UNSUPPORTED_VERSION,
                  "protocol version " + std::to_string(hello.protocol_version()) + " is not supported (this server speaks 1)",
                  rid);
  if (hello.role() != v1::ROLE_INSTRUCTOR && hello.role() != v1::ROLE_TRAINEE && hello.role() != v1::ROLE_OBSERVER)
    return c.Fail(v1::ERROR_CODE_NOT_AUTHENTICATED, "Hello.role must be instructor, trainee or observer", rid);
  if (hello.role() == v1::ROLE_INSTRUCTOR && !SameSecret(hello.credentials(), options_.instructor_token))
    return c.Fail(v1::ERROR_CODE_NOT_AUTHENTICATED, "wrong instructor token", rid);
  if (hello.client_name().size() > kMaxNameLength)
    return c.Fail(v1::ERROR_CODE_INVALID_ARGUMENT, "Hello.client_name is longer than 64 characters", rid);
  c.authenticated = true;
  c.role = hello.role();
  c.client_name = hello.client_name().empty() ? "client-" + std::to_string(c.Id()) : hello.client_name();
  spdlog::info("connection {} is {} '{}'", c.Id(), v1::Role_Name(c.role), c.client_name);
  v1::ServerMessage reply;
  v1::Welcome* welcome = reply.mutable_welcome();
  welcome->set_server_version(options_.server_version);
  welcome->set_protocol_version(1);
  welcome->set_tick_rate_hz(1000);
  welcome->set_client_id(static_cast<std::uint32_t>(c.Id()));
  welcome->set_heartbeat_timeout_ms(static_cast<std::uint32_t>(options_.heartbeat_timeout.count()));
  if (summaries_)
    for (const auto& s : *summaries_) *welcome->add_sessions() = s;
  ReplyNow(c, message.request_id(), std::move(reply));
  Forward(c, 0, ConnectionOpened{c.role, c.client_name});
  if (!hello.resume_token().empty()) {
    if (c.role != v1::ROLE_TRAINEE)
      return ReplyError(c, message.request_id(), v1::ERROR_CODE_INVALID_ARGUMENT, "only a trainee resumes an aircraft");
    Forward(c, message.request_id(), ResumeRequest{hello.resume_token()});
  }
}

void RangeServer::OnFrame(Connection& c, std::string_view payload) {
  v1::ClientMessage m;
  if (!m.ParseFromArray(payload.data(), static_cast<int>(payload.size())))
    return c.Fail(v1::ERROR_CODE_MALFORMED_FRAME, "frame of " + std::to_string(payload.size()) +
                                                      " bytes does not parse as a ClientMessage");
  if (!c.authenticated) {
    if (m.body_case() == v1::ClientMessage::kHello) return OnHello(c, m);
    return c.Fail(v1::ERROR_CODE_NOT_AUTHENTICATED, "the first message must be Hello");
  }
  const std::uint32_t rid = m.request_id();
  switch (m.body_case()) {
    case v1::ClientMessage::kHello:
      return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "Hello was already received on this connection");
    case v1::ClientMessage::kPing: {
      v1::ServerMessage reply;
      reply.mutable_pong()->set_client_time_us(m.ping().client_time_us());
      if (summaries_)
        for (const auto& s : *summaries_)
          if (s.session_id() == c.session) reply.mutable_pong()->set_server_tick(s.tick());
      return ReplyNow(c, rid, std::move(reply));
    }
    case v1::ClientMessage::kListSessions: {
      v1::ServerMessage reply;
      auto* list = reply.mutable_session_list();
      if (summaries_)
        for (const auto& s : *summaries_) *list->add_sessions() = s;
      return ReplyNow(c, rid, std::move(reply));
    }
    case v1::ClientMessage::kCreateSession: {
      if (c.role != v1::ROLE_INSTRUCTOR)
        return ReplyError(c, rid, v1::ERROR_CODE_PERMISSION_DENIED, "only an instructor may create a session");
      const v1::CreateSession& r = m.create_session();
      CreateSessionRequest request;
      range::SessionConfig& config = request.config;
      config.name = r.name().empty() ? "session" : r.name();
      if (config.name.size() > kMaxNameLength)
        return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "CreateSession.name is longer than 64 characters");
      config.origin = r.has_range_origin() ? geodesy::Geodetic{r.range_origin().latitude_deg(),
                                                                r.range_origin().longitude_deg(),
                                                                r.range_origin().altitude_m()}
                                           : options_.default_origin;
      auto origin = geodesy::RangeOrigin::Make(config.origin);
      if (!origin) return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "CreateSession." + origin.error().message);
      config.join_code = r.join_code().empty() ? GeneratedJoinCode() : r.join_code();
      if (config.join_code.size() > kMaxJoinCodeLength)
        return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "CreateSession.join_code is longer than 16 characters");
      config.snapshot_rate_hz = r.snapshot_rate_hz() == 0 ? range::kDefaultSnapshotRateHz : r.snapshot_rate_hz();
      if (config.snapshot_rate_hz < range::kMinSnapshotRateHz || config.snapshot_rate_hz > range::kMaxSnapshotRateHz)
        return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "CreateSession.snapshot_rate_hz must be within 10..250");
      config.sample_rate_hz = r.sample_rate_hz() == 0 ? range::kDefaultSampleRateHz : r.sample_rate_hz();
      if (config.sample_rate_hz > 250)
        return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "CreateSession.sample_rate_hz must be within 1..250");
      config.crash_policy = r.crash_policy() == v1::CRASH_POLICY_REMOVE ? range::CrashPolicy::kRemove
                                                                         : range::CrashPolicy::kRespawn;
      config.spawn_airspeed_mps = r.spawn_airspeed_mps() == 0.0 ? 160.0 : r.spawn_airspeed_mps();
      config.spawn_altitude_m = r.spawn_altitude_m() == 0.0 ? 3000.0 : r.spawn_altitude_m();
      if (!std::isfinite(config.spawn_airspeed_mps) || config.spawn_airspeed_mps < kMinSpawnAirspeedMps ||
          config.spawn_airspeed_mps > kMaxSpawnAirspeedMps)
        return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "CreateSession.spawn_airspeed_mps must be within 80..400");
      if (!std::isfinite(config.spawn_altitude_m) || config.spawn_altitude_m < config.origin.altitude_m + 300.0 ||
          config.spawn_altitude_m > 15000.0)
        return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT,
                          "CreateSession.spawn_altitude_m must be 300 m above the range origin and below 15000 m");
      config.spawn_in_air = r.spawn_in_air();
      config.control_mode =
          r.control_mode() == v1::CONTROL_MODE_ASSISTED ? control::ControlMode::kAssisted : control::ControlMode::kNormal;
      request.origin = std::move(*origin);
      // The session's ground, its weather and every type's spawn trim, on the trim
      // worker; it forwards the request when they are ready.
      trims_->Post([this, request = std::make_shared<CreateSessionRequest>(std::move(request)), id = c.Id(), rid,
                    weather = r.has_weather() ? std::optional<v1::Weather>(r.weather()) : std::nullopt]() mutable -> Inbound {
        auto built = weather ? WeatherOf(*weather, "CreateSession.weather") : DefaultWeather();
        if (!built) return Inbound{id, rid, Refused{v1::ERROR_CODE_INVALID_ARGUMENT, built.error().message}};
        request->weather = std::move(*built);
        request->terrain = TerrainFor(request->config.origin);
        request->spawn = range::PlanSpawn(assets_.Vehicles(), range::SpawnRequestFor(request->config),
                                          *request->terrain.terrain, request->weather.wind);
        return Inbound{id, rid, std::move(*request)};
      });
      return;
    }
    case v1::ClientMessage::kJoinSession: {
      const v1::JoinSession& r = m.join_session();
      // A trainee's type: the range's default, or one it has registered.
      vehicle::VehicleTypeIndex type = 0;
      if (c.role == v1::ROLE_TRAINEE && r.aircraft_type() != v1::AIRCRAFT_TYPE_UNSPECIFIED) {
        const auto found = vehicle::FindVehicleByWireType(r.aircraft_type());
        if (!found)
          return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT,
                            v1::AircraftType_Name(r.aircraft_type()) + " is not flown on this range (it flies " +
                                vehicle::VehicleNames() + ")");
        type = *found;
      }
      return Forward(c, rid, JoinSessionRequest{r.session_id(), r.join_code(), r.callsign(), r.station_id(), type});
    }
    case v1::ClientMessage::kLeaveSession:
      return Forward(c, rid, LeaveSessionRequest{m.leave_session().session_id()});
    case v1::ClientMessage::kPilotInput: {
      if (c.role != v1::ROLE_TRAINEE)
        return ReplyError(c, rid, v1::ERROR_CODE_PERMISSION_DENIED, "only a trainee flies an aircraft");
      if (c.entity == 0)
        return ReplyError(c, rid, v1::ERROR_CODE_NOT_IN_SESSION,
                          "no aircraft to fly: join a session first (or the aircraft was removed)");
      const v1::PilotInput& p = m.pilot_input();
      const auto controls = control::ValidatePilotControls(wire::DecodePilotControls(p));
      if (!controls) return ReplyError(c, rid, v1::ERROR_CODE_INVALID_INPUT, Describe(controls.error()));
      return Forward(c, rid, InputRequest{range::PilotInput{p.sequence(), *controls, p.trigger()}});
    }
    case v1::ClientMessage::kInstructorCommand: {
      if (c.role != v1::ROLE_INSTRUCTOR)
        return ReplyError(c, rid, v1::ERROR_CODE_PERMISSION_DENIED,
                          "instructor commands need the instructor role (this connection is " +
                              v1::Role_Name(c.role) + ")");
      const v1::InstructorCommand& command = m.instructor_command();
      CommandRequest request{command.session_id(), command};
      if (command.has_reposition()) {
        const auto& r = command.reposition();
        for (double v : {r.north_m(), r.east_m(), r.altitude_m(), r.heading_deg(), r.airspeed_mps()})
          if (!std::isfinite(v))
            return ReplyError(c, rid, v1::ERROR_CODE_INVALID_INPUT, "Reposition fields must be finite");
        if (std::fabs(r.north_m()) > 500e3 || std::fabs(r.east_m()) > 500e3)
          return ReplyError(c, rid, v1::ERROR_CODE_INVALID_ARGUMENT, "Reposition: more than 500 km from the origin");
      }
      if (command.has_place_targets())
        if (auto bad = CheckPlaceTargets(command.place_targets()))
          return ReplyError(c, rid, bad->first, bad->second);
      if (command.has_set_weather()) {
        // The wind model (tables of gust filters) is built on the trim worker too.
        trims_->Post([request = std::make_shared<CommandRequest>(std::move(request)), id = c.Id(), rid]() mutable {
          auto built = WeatherOf(request->command.set_weather(), "SetWeather");
          // Refused as it stands: the message already names the command and the field.
          if (!built) return Inbound{id, rid, Refused{v1::ERROR_CODE_INVALID_ARGUMENT, built.error().message}};
          request->weather = std::move(built);
          return Inbound{id, rid, std::move(*request)};
        });
        return;
      }
      return Forward(c, rid, std::move(request));
    }
    case v1::ClientMessage::kGetScores:
      return Forward(c, rid, ScoresRequest{m.get_scores().session_id()});
    case v1::ClientMessage::BODY_NOT_SET:
      return c.Fail(v1::ERROR_CODE_UNKNOWN_MESSAGE, "message without a known body (a newer protocol?)");
  }
}

void RangeServer::OnClosed(Connection& c, const std::string& reason) {
  spdlog::info("connection {} ({}) closed: {}", c.Id(), c.client_name, reason);
  if (c.session != 0) members_[c.session].erase(c.Id());
  if (c.authenticated) Forward(c, 0, ConnectionClosed{});
  // Keep the object alive until this handler returns: post the erase.
  asio::post(io_, [this, id = c.Id()] {
    connections_.erase(id);
    connection_count_ = connections_.size();
  });
}

void RangeServer::Apply(Outbound out) {
  for (Outbound::Reply& r : out.replies) {
    const auto it = connections_.find(r.connection);
    if (it == connections_.end()) continue;
    it->second->SendReliable(std::move(r.frame));
    if (r.close_after) it->second->CloseAfterFlush("closed by the server");
  }
  for (const Outbound::Membership& m : out.memberships) {
    const auto it = connections_.find(m.connection);
    if (it == connections_.end()) continue;
    Connection& c = *it->second;
    if (c.session != 0) members_[c.session].erase(c.Id());
    c.session = m.session;
    c.entity = m.entity;
    if (m.session != 0) members_[m.session].insert(c.Id());
  }
  for (Outbound::Broadcast& b : out.broadcasts) {
    const auto members = members_.find(b.session);
    if (members == members_.end()) continue;
    for (ConnectionId id : members->second) {
      const auto it = connections_.find(id);
      if (it == connections_.end()) continue;
      if (b.instructors_only && it->second->role != v1::ROLE_INSTRUCTOR) continue;
      if (b.snapshot)
        it->second->SendSnapshot(b.frame);
      else
        it->second->SendReliable(b.frame);
    }
  }
  for (Outbound::Reply& r : out.own_states) {
    const auto it = connections_.find(r.connection);
    if (it != connections_.end()) it->second->SendOwnState(std::move(r.frame));
  }
  if (out.summaries) summaries_ = std::move(out.summaries);
}

void RangeServer::SimulationLoop() {
  if (options_.realtime_priority) {
    // A modest real-time priority: above every ordinary thread (the network thread and
    // other processes), far below the kernel's own. The loop sleeps every tick, so it
    // cannot starve the machine.
    sched_param param{};
    param.sched_priority = 20;
    if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param); rc != 0)
      spdlog::info("simulation thread at normal priority (real-time priority refused: {})", std::strerror(rc));
    else
      spdlog::info("simulation thread at real-time priority (SCHED_FIFO {})", param.sched_priority);
  }
  constexpr auto kTick = std::chrono::milliseconds(1);
  auto next = Clock::now();
  std::uint64_t loop_tick = 0;
  std::vector<Inbound> requests;
  TickStats local;
  for (;;) {
    auto now = Clock::now();
    if (now < next) {
      std::this_thread::sleep_until(next);
      now = Clock::now();
    }
    // Behind by more than the loop may catch up: skip ticks, count them.
    const auto behind = (now - next) / kTick;
    if (behind > options_.max_catchup_ticks) {
      const auto skipped = behind - options_.max_catchup_ticks;
      next += skipped * kTick;
      local.skipped_ticks += static_cast<std::uint64_t>(skipped);
    }
    if (now - next > kTick) ++local.late_ticks;
    const auto started = Clock::now();

    {
      std::lock_guard lock(inbound_mutex_);
      requests.swap(inbound_);
    }
    for (Inbound& r : requests) simulation_.Handle(std::move(r));
    requests.clear();
    const bool stopping = stopping_.load();
    if (stopping) simulation_.EndAllSessions("server shutting down");
    simulation_.Tick(loop_tick++);
    Outbound out = simulation_.TakeOutbound();
    if (!out.Empty()) asio::post(io_, [this, out = std::move(out)]() mutable { Apply(std::move(out)); });

    const auto compute = Clock::now() - started;
    ++local.ticks;
    local.AddCompute(static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(compute).count()));
    if (local.ticks % 1000 == 0 || stopping) {
      std::lock_guard lock(stats_mutex_);
      tick_stats_ = local;
      simulation_stats_ = simulation_.Stats();
    }
    if (stopping) break;
    next += kTick;
  }
  // The last batch is queued; now tell every client and close the listener.
  asio::post(io_, [this] {
    boost::system::error_code ignored;
    acceptor_.close(ignored);
    heartbeat_timer_.cancel();
    std::vector<std::shared_ptr<Connection>> all;
    for (auto& [id, c] : connections_) all.push_back(c);
    for (auto& c : all) c->Fail(v1::ERROR_CODE_SERVER_SHUTTING_DOWN, "the server is shutting down");
  });
  simulation_done_ = true;
}

}  // namespace sortie::server
