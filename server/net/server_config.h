// The server's configuration: CLI11 flags over an optional TOML file over safe
// defaults (listen on 127.0.0.1, database ./sortie.db). Parsed once at start-up on
// the main thread; immutable afterwards.
#pragma once

#include <expected>
#include <filesystem>
#include <string>

#include "server/net/range_server.h"
#include "server/net/tacview_host.h"
#include "shared/common/error.h"
#include "shared/environment/range_config.h"

namespace sortie::server {

struct ServerConfig {
  RangeServerOptions server;
  std::filesystem::path database = "sortie.db";
  std::filesystem::path mesh_directory;  // extra target meshes (*.obj); empty: built-in only
  std::string log_level = "info";
  // Written atomically once the server listens (and removed at a clean exit): lines
  // "address=HOST:PORT" and, with telemetry on, "tacview=HOST:PORT". Scripts and tests
  // read the address from it instead of parsing the log. Empty: no file.
  std::filesystem::path port_file;
  bool tacview_enabled = false;  // Tacview real-time telemetry (--tacview-port, [tacview] port)
  TacviewHostOptions tacview;
  // The range's terrain (a DEM path already resolved against the file's folder, or
  // flat), runways and default weather ([range]); the weather is validated here, the
  // terrain is loaded by environment::LoadRangeTerrain (shared/environment/dem/).
  environment::RangeEnvironmentConfig range;
  bool help = false;       // --help was asked for; `help_text` holds it
  std::string help_text;
};

// Parses argv. Errors (exit code 2) name the flag, or the TOML file, line and key.
// TOML keys: listen, port, database, instructor_token, max_frame_bytes,
// max_connections, max_queued_bytes, heartbeat_timeout_ms, reconnect_grace_ms,
// log_level, meshes, a table [origin] with latitude_deg, longitude_deg, altitude_m, a
// table [tacview] with port (enables it), listen, password, session, and a table [range]:
//   dem (a raster GDAL reads; relative to the configuration file; absent: flat ground at
//   the origin's altitude), name, grid_spacing_m, radius_m, no_data_height_m,
//   allow_partial_coverage;
//   [[range.runway]] tables: name, threshold_latitude_deg + threshold_longitude_deg or
//   threshold_north_m + threshold_east_m, heading_deg (true), length_m, width_m,
//   elevation_m (optional: the ground's at the threshold);
//   [range.weather]: wind_speed_kts, wind_from_deg, wind_reference_height_m,
//   roughness_length_m, turbulence (none, light, moderate, severe).
// In [range] and below, an unknown key is an error (a misspelt one would be ignored).
std::expected<ServerConfig, Error> ParseServerConfig(int argc, const char* const* argv);

}  // namespace sortie::server
