#include "server/net/server_config.h"

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string_view>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include "shared/math/units.h"

namespace sortie::server {
namespace {

// Reads `key` of `table` into `out` if present; fails if present with the wrong type.
template <class T>
std::expected<void, Error> Read(const toml::table& table, const std::string& file, const char* key, T& out) {
  const toml::node* node = table.get(key);
  if (!node) return {};
  if constexpr (std::is_same_v<T, std::string>) {
    if (auto v = node->value<std::string>()) {
      out = *v;
      return {};
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (auto v = node->value<double>()) {
      out = *v;
      return {};
    }
  } else {
    if (auto v = node->value<std::int64_t>(); v && *v >= 0) {
      out = static_cast<T>(*v);
      return {};
    }
  }
  const auto& where = node->source().begin;
  return std::unexpected(Error{file + ":" + std::to_string(where.line) + ": key '" + key + "' has the wrong type"});
}

std::string Where(const std::string& file, const toml::node& node) {
  return file + ":" + std::to_string(node.source().begin.line);
}

// Fails naming the first key of `table` that is not in `known`.
std::expected<void, Error> CheckKeys(const toml::table& table, const std::string& file,
                                     const char* section,
                                     std::initializer_list<std::string_view> known) {
  for (auto&& [key, node] : table)
    if (std::find(known.begin(), known.end(), key.str()) == known.end())
      return std::unexpected(Error{Where(file, node) + ": unknown key '" + std::string(key.str()) +
                                   "' in " + section});
  return {};
}

// Reads a number that must be there.
std::expected<double, Error> Required(const toml::table& table, const std::string& file,
                                      const char* section, const char* key) {
  double value = std::numeric_limits<double>::quiet_NaN();
  if (auto r = Read(table, file, key, value); !r) return std::unexpected(r.error());
  if (!table.get(key)) {
    const auto& where = table.source().begin;
    return std::unexpected(
        Error{file + ":" + std::to_string(where.line) + ": " + section + " needs '" + key + "'"});
  }
  return value;
}

std::expected<environment::RunwaySpec, Error> ReadRunway(const toml::table& t,
                                                         const std::string& file) {
  constexpr const char* kSection = "[[range.runway]]";
  if (auto r = CheckKeys(
          t, file, kSection,
          {"name", "threshold_latitude_deg", "threshold_longitude_deg", "threshold_north_m",
           "threshold_east_m", "heading_deg", "length_m", "width_m", "elevation_m"});
      !r)
    return std::unexpected(r.error());
  environment::RunwaySpec spec;
  if (auto r = Read(t, file, "name", spec.name); !r) return std::unexpected(r.error());
  const std::string here = file + ":" + std::to_string(t.source().begin.line);
  if (spec.name.empty()) return std::unexpected(Error{here + ": " + kSection + " needs a 'name'"});
  const bool geodetic = t.get("threshold_latitude_deg") || t.get("threshold_longitude_deg");
  const bool local = t.get("threshold_north_m") || t.get("threshold_east_m");
  if (geodetic == local)
    return std::unexpected(
        Error{here + ": runway " + spec.name +
              " needs its threshold as threshold_latitude_deg and threshold_longitude_deg, or as "
              "threshold_north_m and threshold_east_m (one pair)"});
  const auto number = [&](const char* key) { return Required(t, file, kSection, key); };
  if (geodetic) {
    auto lat = number("threshold_latitude_deg");
    if (!lat) return std::unexpected(lat.error());
    auto lon = number("threshold_longitude_deg");
    if (!lon) return std::unexpected(lon.error());
    spec.threshold = environment::GeodeticPoint{*lat, *lon};
  } else {
    auto north = number("threshold_north_m");
    if (!north) return std::unexpected(north.error());
    auto east = number("threshold_east_m");
    if (!east) return std::unexpected(east.error());
    spec.threshold = environment::RangePoint{*north, *east};
  }
  auto heading = number("heading_deg");
  if (!heading) return std::unexpected(heading.error());
  spec.heading_rad = units::DegToRad(*heading);
  auto length = number("length_m");
  if (!length) return std::unexpected(length.error());
  spec.length_m = *length;
  auto width = number("width_m");
  if (!width) return std::unexpected(width.error());
  spec.width_m = *width;
  if (t.get("elevation_m")) {
    auto elevation = number("elevation_m");
    if (!elevation) return std::unexpected(elevation.error());
    spec.elevation_m = *elevation;
  }
  return spec;
}

// [range]: the terrain source, the runways and the default weather.
std::expected<void, Error> ReadRange(const toml::table& range, const std::string& file,
                                     environment::RangeEnvironmentConfig& out) {
  const auto check = [](std::expected<void, Error> r) { return r; };
  if (auto r = CheckKeys(range, file, "[range]",
                         {"dem", "name", "grid_spacing_m", "radius_m", "no_data_height_m",
                          "allow_partial_coverage", "runway", "weather"});
      !r)
    return r;
  environment::RangeTerrainConfig& terrain = out.terrain;
  std::string dem;
  for (auto r :
       {check(Read(range, file, "dem", dem)), check(Read(range, file, "name", terrain.name)),
        check(Read(range, file, "grid_spacing_m", terrain.dem_options.grid_spacing_m)),
        check(Read(range, file, "radius_m", terrain.dem_options.radius_m)),
        check(Read(range, file, "no_data_height_m", terrain.dem_options.no_data_height_m))})
    if (!r) return r;
  if (const toml::node* partial = range.get("allow_partial_coverage")) {
    const auto flag = partial->value<bool>();
    if (!flag)
      return std::unexpected(
          Error{Where(file, *partial) + ": key 'allow_partial_coverage' has the wrong type"});
    terrain.dem_options.allow_partial_coverage = *flag;
  }
  if (!dem.empty()) {
    // Relative to the configuration file, so a range's files travel together.
    const std::filesystem::path dem_path(dem);
    terrain.dem =
        dem_path.is_absolute() ? dem_path : std::filesystem::path(file).parent_path() / dem_path;
  }
  if (const toml::node* runways = range.get("runway")) {
    const toml::array* list = runways->as_array();
    if (!list)
      return std::unexpected(
          Error{Where(file, *runways) + ": 'runway' must be a [[range.runway]] list"});
    for (const toml::node& item : *list) {
      const toml::table* runway = item.as_table();
      if (!runway)
        return std::unexpected(
            Error{Where(file, item) + ": a [[range.runway]] entry must be a table"});
      auto spec = ReadRunway(*runway, file);
      if (!spec) return std::unexpected(spec.error());
      terrain.runways.push_back(std::move(*spec));
    }
  }
  if (const toml::node* weather_node = range.get("weather")) {
    const toml::table* weather = weather_node->as_table();
    if (!weather)
      return std::unexpected(
          Error{Where(file, *weather_node) + ": 'weather' must be a [range.weather] table"});
    if (auto r = CheckKeys(*weather, file, "[range.weather]",
                           {"wind_speed_kts", "wind_from_deg", "wind_reference_height_m",
                            "roughness_length_m", "turbulence"});
        !r)
      return r;
    environment::WeatherConfig& w = out.weather;
    double speed_kts = w.wind_speed_mps / units::kMetresPerSecondPerKnot;
    double from_deg = units::RadToDeg(w.wind_from_rad);
    std::string turbulence = environment::ToString(w.turbulence);
    for (auto r : {check(Read(*weather, file, "wind_speed_kts", speed_kts)),
                   check(Read(*weather, file, "wind_from_deg", from_deg)),
                   check(Read(*weather, file, "wind_reference_height_m", w.reference_height_m)),
                   check(Read(*weather, file, "roughness_length_m", w.roughness_length_m)),
                   check(Read(*weather, file, "turbulence", turbulence))})
      if (!r) return r;
    w.wind_speed_mps = speed_kts * units::kMetresPerSecondPerKnot;
    w.wind_from_rad = units::DegToRad(from_deg);
    const auto severity = environment::ParseTurbulenceSeverity(turbulence);
    if (!severity) return std::unexpected(severity.error().WithContext(Where(file, *weather_node)));
    w.turbulence = *severity;
    // Checked now, at start-up, with the file named; the limits are WindModel's.
    if (auto model = environment::WindModel::Make(w); !model)
      return std::unexpected(
          model.error().WithContext(Where(file, *weather_node) + ": [range.weather]"));
  }
  return {};
}

}  // namespace

std::expected<ServerConfig, Error> ParseServerConfig(int argc, const char* const* argv) {
  ServerConfig config;
  RangeServerOptions& s = config.server;
  config.tacview.listen_address.clear();  // unless [tacview] listen says: the server's address
  CLI::App app{"sortie-server: the authoritative range server (1 kHz simulation, SQLite recording)"};
  std::string config_file, listen, database, token, log_level;
  std::uint16_t port = 0;
  std::size_t max_frame = 0, max_connections = 0;
  std::uint32_t heartbeat_ms = 0, grace_ms = 0;
  app.add_option("--config", config_file, "TOML file with any of the settings below (flags override it)");
  auto* listen_opt = app.add_option("--listen", listen, "address to listen on (default 127.0.0.1)");
  auto* port_opt = app.add_option("--port", port, "TCP port (default 47800; 0 = any free port, printed)");
  auto* db_opt = app.add_option("--db", database, "SQLite database file (default ./sortie.db)");
  auto* token_opt = app.add_option("--token", token,
                                   "instructor token (default: read from, or generated into, <db>.token, mode 0600)");
  auto* frame_opt = app.add_option("--max-frame-bytes", max_frame, "largest frame accepted (default 65536)");
  auto* conn_opt = app.add_option("--max-connections", max_connections, "most connections at once (default 512)");
  std::size_t max_queued = 0;
  auto* queued_opt = app.add_option("--max-queued-bytes", max_queued,
                                    "disconnect a client with more than this queued unsent (default 4194304)");
  auto* hb_opt = app.add_option("--heartbeat-timeout-ms", heartbeat_ms, "close a client silent this long (default 10000)");
  auto* grace_opt = app.add_option("--reconnect-grace-ms", grace_ms,
                                   "keep a dropped trainee's aircraft this long (default 30000)");
  std::string port_file;
  app.add_option("--port-file", port_file,
                 "once listening, write address=HOST:PORT (and tacview=HOST:PORT) to this file, atomically");
  std::string meshes;
  auto* meshes_opt = app.add_option("--meshes", meshes,
                                    "directory of extra target meshes (*.obj, loaded at start; a bad one stops the server)");
  std::uint16_t tacview_port = 0;
  std::string tacview_password;
  std::uint32_t tacview_session = 0;
  auto* tacview_port_opt = app.add_option("--tacview-port", tacview_port,
                                          "serve Tacview real-time telemetry on this TCP port (standard 42674; off if not given)");
  auto* tacview_password_opt =
      app.add_option("--tacview-password", tacview_password, "password Tacview observers must give (default: none)");
  auto* tacview_session_opt = app.add_option("--tacview-session", tacview_session,
                                             "session to stream to Tacview (default: the latest started)");
  bool no_realtime = false;
  app.add_flag("--no-realtime", no_realtime, "keep the simulation thread at normal priority (default: SCHED_FIFO if allowed)");
  auto* log_opt = app.add_option("--log-level", log_level, "trace, debug, info, warn, error (default info)")
                      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    config.help = true;
    config.help_text = app.help();
    return config;
  } catch (const CLI::ParseError& e) {
    return std::unexpected(Error{e.what()});
  }

  if (!config_file.empty()) {
    // Debian's toml++ is built with exceptions: catch them here, at the boundary.
    toml::table t;
    try {
      t = toml::parse_file(config_file);
    } catch (const toml::parse_error& e) {
      return std::unexpected(Error{config_file + ":" + std::to_string(e.source().begin.line) + ": " +
                                   std::string(e.description())});
    }
    std::string db_text, meshes_text;
    std::int64_t port_value = -1;
    const auto check = [](std::expected<void, Error> r) { return r; };
    for (auto r : {check(Read(t, config_file, "listen", s.listen_address)), check(Read(t, config_file, "database", db_text)),
                   check(Read(t, config_file, "instructor_token", s.instructor_token)),
                   check(Read(t, config_file, "max_frame_bytes", s.limits.max_frame_bytes)),
                   check(Read(t, config_file, "max_queued_bytes", s.limits.max_queued_bytes)),
                   check(Read(t, config_file, "max_connections", s.max_connections)),
                   check(Read(t, config_file, "log_level", config.log_level)),
                   check(Read(t, config_file, "meshes", meshes_text)),
                   check(Read(t, config_file, "port", port_value))}) {
      if (!r) return std::unexpected(r.error());
    }
    if (port_value > 65535) return std::unexpected(Error{config_file + ": port must be within 0..65535"});
    if (port_value >= 0) s.port = static_cast<std::uint16_t>(port_value);
    if (!db_text.empty()) config.database = db_text;
    if (!meshes_text.empty()) config.mesh_directory = meshes_text;
    std::int64_t hb = -1, grace = -1;
    if (auto r = Read(t, config_file, "heartbeat_timeout_ms", hb); !r) return std::unexpected(r.error());
    if (auto r = Read(t, config_file, "reconnect_grace_ms", grace); !r) return std::unexpected(r.error());
    if (hb >= 0) s.heartbeat_timeout = std::chrono::milliseconds(hb);
    if (grace >= 0) s.reconnect_grace = std::chrono::milliseconds(grace);
    if (const toml::table* tacview = t["tacview"].as_table()) {
      std::int64_t tv_port = -1;
      for (auto r : {check(Read(*tacview, config_file, "port", tv_port)),
                     check(Read(*tacview, config_file, "listen", config.tacview.listen_address)),
                     check(Read(*tacview, config_file, "password", config.tacview.password)),
                     check(Read(*tacview, config_file, "session", config.tacview.session))})
        if (!r) return std::unexpected(r.error());
      if (tv_port > 65535) return std::unexpected(Error{config_file + ": tacview.port must be within 0..65535"});
      if (tv_port >= 0) {
        config.tacview_enabled = true;
        config.tacview.port = static_cast<std::uint16_t>(tv_port);
      }
    }
    if (const toml::table* range = t["range"].as_table()) {
      if (auto r = ReadRange(*range, config_file, config.range); !r) return std::unexpected(r.error());
    }
    if (const toml::table* origin = t["origin"].as_table()) {
      for (auto r : {check(Read(*origin, config_file, "latitude_deg", s.default_origin.latitude_deg)),
                     check(Read(*origin, config_file, "longitude_deg", s.default_origin.longitude_deg)),
                     check(Read(*origin, config_file, "altitude_m", s.default_origin.altitude_m))})
        if (!r) return std::unexpected(r.error());
    }
  }

  // Flags win over the file.
  if (listen_opt->count()) s.listen_address = listen;
  if (port_opt->count()) s.port = port;
  if (db_opt->count()) config.database = database;
  if (token_opt->count()) s.instructor_token = token;
  if (frame_opt->count()) s.limits.max_frame_bytes = max_frame;
  if (conn_opt->count()) s.max_connections = max_connections;
  if (queued_opt->count()) s.limits.max_queued_bytes = max_queued;
  if (hb_opt->count()) s.heartbeat_timeout = std::chrono::milliseconds(heartbeat_ms);
  if (grace_opt->count()) s.reconnect_grace = std::chrono::milliseconds(grace_ms);
  if (log_opt->count()) config.log_level = log_level;
  if (meshes_opt->count()) config.mesh_directory = meshes;
  if (no_realtime) s.realtime_priority = false;
  config.port_file = port_file;
  if (tacview_port_opt->count()) {
    config.tacview_enabled = true;
    config.tacview.port = tacview_port;
  }
  if (tacview_password_opt->count()) config.tacview.password = tacview_password;
  if (tacview_session_opt->count()) config.tacview.session = tacview_session;
  if (config.tacview.listen_address.empty()) config.tacview.listen_address = s.listen_address;
  if ((tacview_password_opt->count() || tacview_session_opt->count()) && !config.tacview_enabled)
    return std::unexpected(Error{"--tacview-password and --tacview-session need --tacview-port"});

  if (s.limits.max_frame_bytes < 256 || s.limits.max_frame_bytes > 16 * 1024 * 1024)
    return std::unexpected(Error{"--max-frame-bytes: must be within 256..16777216"});
  if (s.max_connections == 0) return std::unexpected(Error{"--max-connections: must be at least 1"});
  if (s.limits.max_queued_bytes < 4096) return std::unexpected(Error{"--max-queued-bytes: must be at least 4096"});
  if (s.heartbeat_timeout < std::chrono::milliseconds(100))
    return std::unexpected(Error{"--heartbeat-timeout-ms: must be at least 100"});
  if (!geodesy::RangeOrigin::Make(s.default_origin)) return std::unexpected(Error{"origin: invalid range origin"});
  return config;
}

}  // namespace sortie::server
