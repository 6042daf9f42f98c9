// sortie-server: the authoritative range server. Parses the configuration, opens the
// session store (marking sessions a dead server left unfinished as aborted), starts the
// recorder, the simulation and the network, and runs until SIGINT or SIGTERM, then
// ends every session, flushes the recorder and exits 0. Exit codes: 0 clean, 1 could
// not start (database, port, data), 2 bad configuration.
#include <sys/resource.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>

#include <spdlog/spdlog.h>

#include "db/recorder.h"
#include "db/store.h"
#include "server/net/instructor_token.h"
#include "server/net/port_file.h"
#include "server/net/range_server.h"
#include "server/net/recorder_log.h"
#include "server/net/server_config.h"
#include "shared/environment/dem/dem_loader.h"
#include "shared/environment/terrain.h"

namespace {

using namespace sortie;

double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  auto config = server::ParseServerConfig(argc, argv);
  if (!config) {
    std::cerr << "sortie-server: " << config.error().message << "\n";
    return 2;
  }
  if (config->help) {
    std::cout << config->help_text;
    return 0;
  }
  spdlog::set_level(spdlog::level::from_str(config->log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ %v");
  // One line per event that matters, written when it happens: a log read while the
  // server runs (or after it was killed) must not miss what sat in a buffer.
  spdlog::flush_on(spdlog::level::trace);

  // The store: a clear error at start for a locked, read-only, corrupt or full file.
  auto store = db::SessionStore::Open(config->database);
  if (!store) {
    spdlog::error("cannot open the session store: {}", store.error().message);
    return 1;
  }
  const std::string now = db::UtcNow();
  if (auto aborted = store->MarkUnfinishedSessionsAborted(now); !aborted) {
    spdlog::error("cannot update the session store: {}", aborted.error().message);
    return 1;
  } else if (*aborted > 0) {
    spdlog::warn("{} session(s) left unfinished by a previous server marked aborted", *aborted);
  }
  auto sessions = store->ListSessions();
  if (!sessions) {
    spdlog::error("cannot read the session store: {}", sessions.error().message);
    return 1;
  }
  std::uint32_t first_session_id = 1;
  for (const db::SessionRecord& s : *sessions) first_session_id = std::max(first_session_id, s.id + 1);

  server::RangeServerOptions& options = config->server;
  if (options.instructor_token.empty()) {
    const auto token_file = server::TokenPathFor(config->database);
    auto token = server::LoadOrCreateToken(token_file);
    if (!token) {
      spdlog::error("{}", token.error().message);
      return 1;
    }
    options.instructor_token = token->token;
    if (token->created)
      std::cout << "instructor token: " << token->token << " (stored in " << token_file.string() << ", mode 0600)\n";
  }

  // The model, guns and meshes: a bad mesh file is a configuration error.
  auto assets = range::RangeAssets::Load(config->mesh_directory);
  if (!assets) {
    spdlog::error("{}", assets.error().message);
    return 2;
  }
  spdlog::info("{} target meshes loaded", (*assets)->MeshNames().size());
  // The range's ground at its origin (a DEM resampled about it, or flat) with its
  // runways: a file that does not load is a configuration error naming it.
  const auto range_origin = geodesy::RangeOrigin::Make(options.default_origin);
  if (!range_origin) {
    spdlog::error("range origin: {}", range_origin.error().message);
    return 2;
  }
  auto terrain = environment::LoadRangeTerrain(config->range.terrain, *range_origin);
  if (!terrain) {
    spdlog::error("range terrain: {}", terrain.error().message);
    return 2;
  }
  spdlog::info("range terrain '{}': {}, {} runway(s), heights {:.0f}..{:.0f} m", terrain->Name(),
               terrain->IsFlat() ? std::string("flat")
                                 : std::to_string(terrain->Grid().rows) + " x " + std::to_string(terrain->Grid().cols) +
                                       " samples every " + std::to_string(terrain->Grid().spacing_m) + " m",
               terrain->Runways().size(), terrain->MinHeight(), terrain->MaxHeight());
  options.default_weather = config->range.weather;

  boost::asio::io_context io;
  server::RangeServer* server_for_errors = nullptr;
  db::RecorderOptions recorder_options;
  recorder_options.on_error = [&server_for_errors](const std::string& message) {
    spdlog::error("recorder: {}", message);
    if (server_for_errors) server_for_errors->NotifyRecorderFailure(message);
  };
  db::Recorder recorder(std::move(*store), recorder_options);
  server::RecorderLog recorder_log(recorder);
  // With Tacview telemetry on, the simulation's records go to the recorder and, while
  // observers watch, to the telemetry host as well.
  std::optional<server::TacviewHost> tacview;
  std::optional<server::TelemetryTee> tee;
  if (config->tacview_enabled) {
    tacview.emplace(io, config->tacview);
    if (auto listening = tacview->Listen(); !listening) {
      spdlog::error("{}", listening.error().message);
      return 1;
    }
    tee.emplace(recorder_log, *tacview);
  }
  server::SessionLog& log = tee ? static_cast<server::SessionLog&>(*tee) : recorder_log;
  {
    server::RangeServer server(io, options, **assets, *terrain, log, first_session_id);
    if (auto listening = server.Listen(); !listening) {
      spdlog::error("{}", listening.error().message);
      return 1;
    }
    server_for_errors = &server;
    // Signals first: whoever reads the "listening" line may send SIGTERM at once.
    boost::asio::signal_set signals(io, SIGINT, SIGTERM);
    signals.async_wait([&server, &tacview](const boost::system::error_code& ec, int signal) {
      if (ec) return;
      spdlog::info("signal {}: shutting down", signal);
      server.Stop();
      if (tacview) tacview->Stop();
    });
    server.Start();
    if (tacview) {
      tacview->Start();
      std::cout << "tacview real-time telemetry on " << config->tacview.listen_address << ":" << tacview->Port()
                << (config->tacview.password.empty() ? " (no password)" : " (password required)") << std::endl;
    }
    std::cout << "sortie-server listening on " << options.listen_address << ":" << server.Port() << ", database "
              << config->database.string() << std::endl;
    if (!config->port_file.empty()) {
      std::vector<std::pair<std::string, std::string>> entries = {
          {"address", options.listen_address + ":" + std::to_string(server.Port())}};
      if (tacview) entries.emplace_back("tacview", config->tacview.listen_address + ":" + std::to_string(tacview->Port()));
      if (auto written = server::WritePortFile(config->port_file, entries); !written) {
        spdlog::error("{}", written.error().message);
        signals.cancel();
        server.Stop();
        if (tacview) tacview->Stop();
        io.run();  // lets the server end cleanly before the exit code says it could not start
        return 1;
      }
    }
    io.run();
    if (!config->port_file.empty()) server::RemovePortFile(config->port_file);
    server_for_errors = nullptr;
    // The simulation thread has ended the sessions; print the loop's figures.
    const server::TickStats t = server.TickStatsCopy();
    const server::SimulationStats s = server.SimulationStatsCopy();
    std::printf(
        "tick stats: ticks %llu, late %llu (%.4f %%), skipped %llu, compute p50 %.3f ms p99 %.3f ms max %.3f ms; "
        "snapshots %llu (%.0f bytes each on average); events %llu in %llu bytes of batches; inputs %llu applied, "
        "%llu stale; samples %llu; cpu %.2f s\n",
        static_cast<unsigned long long>(t.ticks), static_cast<unsigned long long>(t.late_ticks),
        t.ticks ? 100.0 * static_cast<double>(t.late_ticks) / static_cast<double>(t.ticks) : 0.0,
        static_cast<unsigned long long>(t.skipped_ticks), t.ComputePercentileNs(0.5) / 1e6,
        t.ComputePercentileNs(0.99) / 1e6, t.max_compute_ns / 1e6,
        static_cast<unsigned long long>(s.snapshots_published),
        s.snapshots_published ? static_cast<double>(s.snapshot_bytes) / static_cast<double>(s.snapshots_published) : 0.0,
        static_cast<unsigned long long>(s.events), static_cast<unsigned long long>(s.event_bytes),
        static_cast<unsigned long long>(s.inputs_applied), static_cast<unsigned long long>(s.inputs_stale),
        static_cast<unsigned long long>(s.samples_recorded), CpuSeconds());
  }
  recorder.Flush();
  const db::RecorderStatus status = recorder.Status();
  std::printf("recorder: %llu samples and %llu events written in %llu commits, %llu failed, %llu samples dropped\n",
              static_cast<unsigned long long>(status.samples_written),
              static_cast<unsigned long long>(status.events_written), static_cast<unsigned long long>(status.commits),
              static_cast<unsigned long long>(status.failed_commits),
              static_cast<unsigned long long>(status.samples_dropped));
  return 0;
}
