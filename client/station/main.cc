// sortie-station: fly an aircraft of a range session (or watch one) from a cockpit
// station. See station.h for the threads and client/README.md for the controls.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <iostream>

#include "client/station/station.h"
#include "shared/common/command_line.h"
#include "shared/vehicle/registry.h"

int main(int argc, char** argv) {
  using namespace sortie;
  CLI::App app{"sortie-station: the cockpit station (out-the-window view, HUD, instruments)"};
  station::StationOptions o;
  std::string server = "127.0.0.1:" + std::to_string(link::kDefaultPort), view = "cockpit";
  double unix_time = 0.0;
  app.add_option("--server", server, "range server host:port (default 127.0.0.1:47800)");
  app.add_option("--session", o.session_id, "the session to join")->required();
  app.add_option("--join-code", o.join_code, "the session's join code (from the instructor)")->required();
  app.add_option("--callsign", o.callsign, "your callsign (1..16 printable characters)");
  app.add_option("--aircraft", o.aircraft, "the type to fly: " + vehicle::VehicleNames() + " (default f16)");
  app.add_flag("--observer", o.observer, "watch the session instead of flying");
  app.add_option("--follow", o.follow, "observers: the callsign to follow (default: the first aircraft)");
  app.add_option("--view", view, "cockpit, chase or tower (V or the view button switches)")
      ->check(CLI::IsMember({"cockpit", "chase", "tower"}));
  app.add_option("--width", o.width, "window width in pixels")->check(CLI::Range(160, 7680));
  app.add_option("--height", o.height, "window height in pixels")->check(CLI::Range(120, 4320));
  app.add_option("--fov", o.vertical_fov_deg, "vertical field of view, degrees")->check(CLI::Range(20.0, 120.0));
  app.add_flag("--headless", o.headless, "render offscreen (SDL's offscreen driver): no display needed");
  app.add_option("--frames", o.frames, "stop after this many frames (0: until the window closes)");
  app.add_option("--screenshot", o.screenshot, "write the last frame as a PNG");
  app.add_option("--record", o.record_directory, "write every frame as a numbered PNG into this directory");
  app.add_option("--frame-rate", o.frame_rate_hz, "headless frames per second")->check(CLI::Range(1.0, 500.0));
  app.add_option("--input-rate", o.input_rate_hz, "pilot inputs sent per second (default 250)")
      ->check(CLI::Range(10.0, 1000.0));
  app.add_option("--motion", o.motion_file,
                 "drive a motion platform described by this file (deploy/motion/*.toml; F12: emergency stop)");
  app.add_option("--input-mapping", o.input_mapping, "a TOML file mapping the stick's axes and buttons");
  app.add_option("--range", o.range_file,
                 "the server's configuration file: its [range] terrain is loaded and drawn (else flat ground)");
  auto* time_opt = app.add_option("--unix-time", unix_time, "the moment the sun is placed for (default: now)");
  if (auto exit_code = ParseCommandLine(app, argc, argv, "sortie-station")) return *exit_code;
  auto endpoint = link::ParseEndpoint(server);
  if (!endpoint) {
    std::cerr << "sortie-station: --server: " << endpoint.error().message << "\n";
    return 2;
  }
  o.server = *endpoint;
  o.view = *station::ViewFromString(view);
  if (time_opt->count()) o.unix_time = unix_time;
  return station::RunStation(o);
}
