// Writing a flown manoeuvre to disk: the CSV of every state, command and surface, and
// the figures the F-16 paper shows (flight path, commanded vs actual rates, desired vs
// actual surfaces, air data), drawn by gnuplot from that CSV. Single-threaded tool code.
#pragma once

#include <expected>
#include <filesystem>
#include <ostream>
#include <string>

#include "shared/common/error.h"
#include "shared/tools/sim/maneuver.h"

namespace sortie::tools {

// Writes <dir>/<name>.csv with one row every `every` ticks (and the last).
std::expected<std::filesystem::path, Error> WriteManeuverCsv(const aircraft::F16Model& model,
                                                             const ManeuverRecord& record,
                                                             const std::filesystem::path& dir,
                                                             const std::string& name, std::uint32_t every);

// Writes <dir>/<name>.gp and runs gnuplot on it, producing <name>_path.png,
// <name>_rates.png, <name>_surfaces.png and <name>_air.png. Fails if gnuplot is not
// installed or reports an error.
// The flight-path figure shows north and east at one scale, so a path that hardly
// leaves a vertical plane reads as what it is.
std::expected<void, Error> PlotManeuver(const ManeuverRecord& record, const std::filesystem::path& csv,
                                        const std::filesystem::path& dir, const std::string& name,
                                        const std::string& title);

// Prints the figures of merit (ComputeMetrics) as "key value" lines.
void PrintMetrics(const ManeuverMetrics& metrics, std::ostream& out);

}  // namespace sortie::tools
