#include "shared/tools/sim/control_schedule.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"
#include "shared/tables/csv_table.h"

namespace sortie::tools {

ControlLimits F16ControlLimits(const aircraft::F16Model& model) {
  const aircraft::F16Limits& l = model.data.limits;
  return {l.throttle_min,      l.throttle_max,     -l.elevator_max_deg, l.elevator_max_deg,
          -l.aileron_max_deg, l.aileron_max_deg, -l.rudder_max_deg,   l.rudder_max_deg};
}

std::expected<ControlSchedule, Error> ControlSchedule::Parse(std::string_view file, std::string_view text,
                                                             const ControlLimits& limits) {
  const auto at = [&](int line, const std::string& what) {
    return std::unexpected(Error{std::string(file) + ":" + std::to_string(line) + ": " + what});
  };
  const std::vector<tables::CsvLine> lines = tables::SplitCsv(text);
  constexpr std::string_view kHeader[] = {"time_s", "throttle", "elevator_deg", "aileron_deg", "rudder_deg"};
  if (lines.empty()) return at(1, "expected the header 'time_s,throttle,elevator_deg,aileron_deg,rudder_deg'");
  const auto& header = lines.front().fields;
  if (header.size() != 5 || !std::equal(header.begin(), header.end(), std::begin(kHeader)))
    return at(lines.front().line_number,
              "expected the header 'time_s,throttle,elevator_deg,aileron_deg,rudder_deg'");

  struct Column {
    std::string_view name;
    double lo, hi;  // as written in the file (throttle 0..1, surfaces in degrees)
  };
  const Column columns[4] = {{"throttle", limits.throttle_min, limits.throttle_max},
                             {"elevator_deg", limits.elevator_min_deg, limits.elevator_max_deg},
                             {"aileron_deg", limits.aileron_min_deg, limits.aileron_max_deg},
                             {"rudder_deg", limits.rudder_min_deg, limits.rudder_max_deg}};

  ControlSchedule schedule;
  for (size_t i = 1; i < lines.size(); ++i) {
    const tables::CsvLine& line = lines[i];
    if (line.fields.size() != 5)
      return at(line.line_number, "expected 5 fields, found " + std::to_string(line.fields.size()));
    const auto time = tables::ParseNumber(line.fields[0]);
    if (!time) return at(line.line_number, "time_s: expected a finite number, found " + time.error());
    if (*time < 0.0) return at(line.line_number, "time_s must not be negative");
    const double steps = *time / dynamics::kStepSeconds;
    const double rounded = std::round(steps);
    // A time written with a few decimals lands within rounding of a step boundary.
    if (std::fabs(steps - rounded) > 1e-6)
      return at(line.line_number, "time_s " + std::string(line.fields[0]) + " is not on a 1 ms step boundary");
    Row row;
    row.tick = static_cast<std::uint64_t>(rounded);
    if (!schedule.rows_.empty() && row.tick <= schedule.rows_.back().tick)
      return at(line.line_number, "time_s must increase from row to row");
    std::optional<double>* destinations[4] = {&row.throttle, &row.elevator_rad, &row.aileron_rad, &row.rudder_rad};
    for (int c = 0; c < 4; ++c) {
      const std::string_view cell = line.fields[c + 1];
      if (cell.empty()) continue;  // trim value
      const auto value = tables::ParseNumber(cell);
      if (!value)
        return at(line.line_number, std::string(columns[c].name) + ": expected a finite number, found " + value.error());
      if (*value < columns[c].lo || *value > columns[c].hi)
        return at(line.line_number, std::string(columns[c].name) + " " + std::string(cell) + " is outside " +
                                        std::to_string(columns[c].lo) + ".." + std::to_string(columns[c].hi));
      *destinations[c] = c == 0 ? *value : units::DegToRad(*value);
    }
    schedule.rows_.push_back(row);
  }
  return schedule;
}

const ControlSchedule::Row* ControlSchedule::RowAt(std::uint64_t tick) const {
  const auto after = std::upper_bound(rows_.begin(), rows_.end(), tick,
                                      [](std::uint64_t t, const Row& row) { return t < row.tick; });
  return after == rows_.begin() ? nullptr : &*(after - 1);
}

}  // namespace sortie::tools
