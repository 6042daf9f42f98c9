// sortie-motion: drive a motion platform from a range session on a computer of its own
// (in real cockpits the motion PC is often not the image PC). Joins the session as an
// observer, follows one aircraft and runs the platform's loop (client/motion/README.md).
//
// Signals: SIGINT or SIGTERM ease the platform to neutral and stop; SIGUSR1 is the
// emergency stop (to neutral, latched), SIGUSR2 releases it.
// Exit codes: 0 stopped as asked, 1 the output could not be opened or the loop failed, 2
// bad usage or a bad platform file.
#include <signal.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <ctime>
#include <iostream>

#include "client/link/endpoint.h"
#include "client/link/session_link.h"
#include "client/motion/motion_feed.h"
#include "client/motion/motion_loop.h"
#include "client/motion/platform_config.h"
#include "shared/common/command_line.h"

int main(int argc, char** argv) {
  using namespace sortie;
  CLI::App app{"sortie-motion: drive a motion platform from a range session"};
  std::string server = "127.0.0.1:" + std::to_string(link::kDefaultPort), platform_file, follow;
  std::uint32_t session_id = 0;
  std::string join_code;
  double seconds = 0.0, status_every_s = 5.0;
  app.add_option("--server", server, "range server host:port (default 127.0.0.1:47800)");
  app.add_option("--session", session_id, "the session to join as an observer")->required();
  app.add_option("--join-code", join_code, "the session's join code (from the instructor)")
      ->required();
  app.add_option("--follow", follow,
                 "the callsign whose aircraft the platform follows (default: the first)");
  app.add_option("--platform", platform_file, "the platform's file (deploy/motion/*.toml)")
      ->required();
  app.add_option("--seconds", seconds, "stop after this long (0: until SIGINT or SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--status-every", status_every_s, "seconds between status lines in the log")
      ->check(CLI::PositiveNumber);
  if (auto exit_code = ParseCommandLine(app, argc, argv, "sortie-motion")) return *exit_code;
  auto endpoint = link::ParseEndpoint(server);
  if (!endpoint) {
    std::cerr << "sortie-motion: --server: " << endpoint.error().message << "\n";
    return 2;
  }
  auto config = motion::LoadMotionConfig(platform_file);
  if (!config) {
    std::cerr << "sortie-motion: " << config.error().message << "\n";
    return 2;
  }

  // The signals are taken by this thread alone (sigtimedwait below), so block them before
  // any other thread starts and inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaddset(&signals, s);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  motion::MotionFeed feed(motion::FollowTarget{.own = false, .callsign = follow});
  motion::MotionLoop loop(*config, feed, motion::MakeSink(config->output));
  if (auto started = loop.Start(); !started) {
    std::cerr << "sortie-motion: " << started.error().message << "\n";
    return 1;
  }
  spdlog::info("motion: {} ({}) at {} Hz to {}", config->file, platform_file, config->loop.rate_hz,
               loop.SinkName());
  link::SessionLinkOptions link_options;
  link_options.server = *endpoint;
  link_options.session_id = session_id;
  link_options.join_code = join_code;
  link_options.observer = true;
  link_options.client_name = "sortie-motion";
  link::SessionLink session_link(link_options, feed);

  const auto start = std::chrono::steady_clock::now();
  auto next_status = start + std::chrono::duration<double>(status_every_s);
  while (loop.Running()) {
    const timespec tick{0, 100'000'000};  // 100 ms: the --seconds limit and status lines
    const int s = sigtimedwait(&signals, nullptr, &tick);
    if (s == SIGINT || s == SIGTERM) {
      spdlog::info("motion: signal {}: easing to neutral and stopping", s);
      break;
    }
    if (s == SIGUSR1) {
      spdlog::warn("motion: emergency stop");
      loop.EmergencyStop(true);
    }
    if (s == SIGUSR2) {
      spdlog::info("motion: emergency stop released");
      loop.EmergencyStop(false);
    }
    const auto now = std::chrono::steady_clock::now();
    if (seconds > 0.0 && now - start >= std::chrono::duration<double>(seconds)) break;
    if (now >= next_status) {
      next_status += std::chrono::duration<double>(status_every_s);
      const auto stats = loop.Stats();
      spdlog::info(
          "motion: {} ({}), {} frames written, {} failed, arrival to written p50 {:.0f} us p99 "
          "{:.0f} us",
          ToString(loop.Mode()), ToString(loop.Reason()), stats.frames_written,
          stats.write_failures, stats.arrival_to_written_us.Percentile(0.5),
          stats.arrival_to_written_us.Percentile(0.99));
    }
  }
  // The loop ended without being asked: it failed (its log says why).
  const bool failed = !loop.Running();
  loop.Shutdown();
  const auto stats = loop.Stats();
  spdlog::info(
      "motion: stopped at neutral; {} updates, {} frames written, {} failed, {} scaled back, "
      "arrival to written "
      "p50 {:.0f} us p99 {:.0f} us",
      stats.updates, stats.frames_written, stats.write_failures, stats.scaled_back,
      stats.arrival_to_written_us.Percentile(0.5), stats.arrival_to_written_us.Percentile(0.99));
  return failed ? 1 : 0;
}
