// An open-loop control time history read from a CSV file for `sortie-sim fly`:
//   time_s,throttle,elevator_deg,aileron_deg,rudder_deg
// Each row applies from its time (on a 1 ms step boundary) until the next row's time;
// an empty cell means the trim value; before the first row the trim controls apply.
// Immutable after parsing; any thread may read it.
#pragma once

#include <cstdint>
#include <expected>
#include <optional>
#include <string_view>
#include <vector>

#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_state.h"
#include "shared/common/error.h"

namespace sortie::tools {

class ControlSchedule {
 public:
  // Parses and validates the file text: exact header, times on 1 ms boundaries and
  // strictly increasing, values finite and within the model's control limits. Errors
  // read "<file>:<line>: ...".
  static std::expected<ControlSchedule, Error> Parse(std::string_view file_name, std::string_view text,
                                                     const aircraft::F16Model& model);

  // The controls held during the step that starts at `tick` (tick * 1 ms).
  aircraft::F16Controls At(std::uint64_t tick, const aircraft::F16Controls& trim) const;

  size_t RowCount() const { return rows_.size(); }

 private:
  struct Row {
    std::uint64_t tick = 0;
    std::optional<double> throttle, elevator_rad, aileron_rad, rudder_rad;
  };
  std::vector<Row> rows_;
};

}  // namespace sortie::tools
