// sortie-sim's trim, fly and maneuver subcommands for the Cessna 172, beside the F-16's
// in commands.h: the C172's trim (shared/aircraft/c172/c172_trim.h) printed as the
// F-16's is, an open-loop flight of its mechanical control positions, and a closed-loop
// flight of stick inputs through its vehicle tick (shared/vehicle/c172/). Every flight
// is in still air over flat ground kC172GroundDepthM below sea level (or below the trim
// altitude if that is lower), clear of ground effect as the F-16 is. Single-threaded
// command-line use; each writes its report to `out`.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "shared/aircraft/c172/c172_trim.h"
#include "shared/control/pilot_controls.h"
#include "shared/tools/sim/commands.h"

namespace sortie::tools {

inline constexpr double kC172GroundDepthM = 400.0;

struct C172TrimCommand {
  std::optional<double> mass_kg;      // --weight; default the data's 2,300 lb
  aircraft::C172TrimRequest request;  // kStraight, or kSteadyClimb at a throttle
};
// Fails with kExitUsage for a mass the model refuses, kExitFailure when there is no trim.
CommandResult RunC172Trim(const C172TrimCommand& command, std::ostream& out);

struct C172FlyCommand {
  std::optional<double> mass_kg;
  aircraft::C172TrimRequest trim;  // straight and level, heading north, at the origin
  std::string inputs_path;         // ControlSchedule's CSV; empty: hold the trim controls
  double seconds = 10.0;
  std::uint32_t every = 10;  // a row every N steps (and at t = 0 and the end)
  std::string out_path;
};
// Trims, then steps the bare airframe (StepC172) with the file's throttle and surface
// positions for `seconds`; the flaps stay at the trim's detent, brakes off, the nose
// wheel where the trim put it. Writes the trajectory (trajectory.h) to out_path.
CommandResult RunC172Fly(const C172FlyCommand& command, std::ostream& out);

struct C172ManeuverCommand {
  std::optional<double> mass_kg;
  aircraft::C172TrimRequest trim;  // straight and level, heading north, at the origin
  std::string commands_path;       // a stick file (ParseCommandFile's stick form)
  std::string out_dir;
  std::uint32_t every = 10;
  control::ControlMode mode = control::ControlMode::kNormal;
};
// Trims, then ticks the C172 vehicle (DemandFrom and Tick, as the range does) with the
// file's stick rows, each held until the next, until 1 s after the last row. Writes
// <out_dir>/<file stem>.csv (trajectory.h, with the stick as its controls). A rate
// command file is bad usage: rate commands are the F-16's.
CommandResult RunC172Maneuver(const C172ManeuverCommand& command, std::ostream& out);

}  // namespace sortie::tools
