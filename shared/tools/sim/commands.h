// The subcommands of sortie-sim, separate from argument parsing so tests can run them
// directly. Each writes its report to `out` and returns an error with the exit code the
// process should end with. Single-threaded command-line use.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_textbook.h"
#include "shared/aircraft/f16/f16_trim.h"
#include "shared/common/error.h"

namespace sortie::tools {

// Exit codes: 0 success, 1 the command could not do its work (no trim, a write failed,
// the model faulted), 2 bad usage or bad input (flag, value, input file).
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

struct CommandError {
  int exit_code = kExitFailure;
  std::string message;  // one line, naming what was wrong
};

using CommandResult = std::expected<void, CommandError>;

struct ModelChoice {
  double xcg = 0.35;
  aircraft::F16Constants constants = aircraft::F16Constants::kExact;
  std::string data_dir;  // empty: the data compiled into the binary
};

// The whole text of an input file; the error names the path.
std::expected<std::string, Error> ReadTextFile(const std::filesystem::path& path);

// Loads the model: from the embedded data, or from the CSV files in `data_dir`.
std::expected<aircraft::F16Model, CommandError> LoadModel(const ModelChoice& choice);

struct TrimCommand {
  ModelChoice model;
  aircraft::F16TrimRequest request;
};
CommandResult RunTrim(const TrimCommand& command, std::ostream& out);

struct DerivativesCommand {
  ModelChoice model;
  bool textbook_units = false;  // else SI: m, m/s, rad, rad/s, percent; surfaces in rad
  aircraft::TextbookVector state{};
  std::array<double, 4> controls{};  // throttle, elevator, aileron, rudder
};
CommandResult RunDerivatives(const DerivativesCommand& command, std::ostream& out);

struct FlyCommand {
  ModelChoice model;
  aircraft::F16TrimRequest trim;  // straight and level, heading north, at the origin
  std::string inputs_path;        // empty: hold the trim controls
  double seconds = 10.0;
  std::uint32_t every = 10;       // write a row every N steps (and at t = 0)
  std::string out_path;
  bool textbook_units = false;
  bool actuators = false;  // the file's surfaces are actuator commands, not positions
};
CommandResult RunFly(const FlyCommand& command, std::ostream& out);

struct ManeuverCommand {
  ModelChoice model;
  bool list = false;
  std::string name;               // one of the paper's manoeuvres, or
  std::string commands_path;      // a CSV of rate or stick commands, flown from `trim`
  aircraft::F16TrimRequest trim;  // for commands_path
  std::string out_dir;
  std::uint32_t every = 10;       // CSV row every N steps
  bool plots = true;
};
CommandResult RunManeuver(const ManeuverCommand& command, std::ostream& out);

}  // namespace sortie::tools
