// sortie-sim's `performance` subcommand: the C172's handbook figures computed from the
// model (shared/aircraft/c172/c172_performance.h) and printed as a table, for
// comparison with the Pilot's Operating Handbook (docs/VALIDATION.md, "Cessna 172").
// Single-threaded command-line use.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "shared/tools/sim/commands.h"

namespace sortie::tools {

struct PerformanceCommand {
  std::string aircraft = "c172";
  std::optional<double> mass_kg;  // --weight; default the data's 2,300 lb
  std::uint32_t flap_detent = 0;  // --flaps 0/10/20/30 deg: stall, climb and take-off
  std::optional<double>
      altitude_m;  // --altitude: every figure there; default each figure's handbook condition
  std::string figure = "all";  // all, stall, climb, cruise, takeoff
};

// Computes and prints the figures. Fails with kExitUsage for a mass the model does not
// accept, kExitFailure when a figure cannot be computed (no trim, a crash on the run).
CommandResult RunPerformance(const PerformanceCommand& command, std::ostream& out);

}  // namespace sortie::tools
