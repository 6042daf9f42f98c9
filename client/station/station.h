// sortie-station: a trainee's cockpit (or an observer's screen). Three threads, none
// waiting on another: the render loop (SDL window, input devices, the world view's
// Poll, the scene and instruments), the network thread (the Link and its io_context:
// connect, hello, join, snapshots and events into the world view, reconnection with
// back-off and the resume token), and on the network thread a steady input timer that
// sends the newest controls at the input rate (250 Hz by default) whatever the frame
// rate. The render loop hands its controls to the timer under a mutex (a copy).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "client/link/endpoint.h"
#include "client/station/camera.h"

namespace sortie::station {

struct StationOptions {
  link::Endpoint server;
  std::uint32_t session_id = 0;
  std::string join_code;
  std::string callsign = "TRAINEE";
  std::string aircraft = "f16";  // a registered type's name
  bool observer = false;         // watch instead of fly
  std::string follow;            // observers: the callsign to follow (default: the first aircraft)
  std::string motion_file;       // a motion platform's file (deploy/motion/): drive it from this station
  // Window and frames.
  int width = 1280, height = 720;
  bool headless = false;
  std::uint64_t frames = 0;      // stop after this many frames (0: until the window closes)
  std::string screenshot;        // PNG of the last frame
  std::string record_directory;  // a numbered PNG per frame
  View view = View::kCockpit;
  double vertical_fov_deg = 60.0;
  double frame_rate_hz = 60.0;   // headless pacing (windows follow the display)
  double input_rate_hz = 250.0;
  std::string input_mapping;     // TOML file (axis_shaping.h)
  // The range's description (the server's configuration file with its [range] table):
  // the station loads the same terrain, and uses it when its checksum is the session's.
  std::string range_file;
  std::optional<double> unix_time;  // the moment the sun is placed for (default: now)
};

// Runs the station until the window closes or the frames are done. Returns the process
// exit code: 0 done, 1 a failure it states (no window, no GL context), 3 headless and
// never joined a session (the server was unreachable or refused the join).
int RunStation(const StationOptions& options);

}  // namespace sortie::station
