#include "server/net/server_config.h"

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string_view>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include "shared/common/toml_fields.h"
#include "shared/environment/dem/range_config_file.h"
#include "shared/math/units.h"

namespace sortie::server {
namespace {

using toml_fields::Read;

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
      if (auto r = environment::ReadRangeTable(*range, config_file, config.range); !r) return std::unexpected(r.error());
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
