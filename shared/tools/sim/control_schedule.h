// An open-loop control time history read from a CSV file for `sortie-sim fly`:
//   time_s,throttle,elevator_deg,aileron_deg,rudder_deg
// Each row applies from its time (on a 1 ms step boundary) until the next row's time;
// an empty cell means the trim value; before the first row the trim controls apply.
// The same file drives every type whose controls are a throttle and three surfaces (the
// F-16's and the C172's controls name them alike); each type gives its own limits.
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

// The values a file may hold, as written in it: throttle 0..1, surfaces in degrees.
struct ControlLimits {
  double throttle_min = 0.0, throttle_max = 1.0;
  double elevator_min_deg = 0.0, elevator_max_deg = 0.0;
  double aileron_min_deg = 0.0, aileron_max_deg = 0.0;
  double rudder_min_deg = 0.0, rudder_max_deg = 0.0;
};

// The F-16's: its data's throttle range and symmetric surface travel.
ControlLimits F16ControlLimits(const aircraft::F16Model& model);

class ControlSchedule {
 public:
  // Parses and validates the file text: exact header, times on 1 ms boundaries and
  // strictly increasing, values finite and within `limits`. Errors read
  // "<file>:<line>: ...".
  static std::expected<ControlSchedule, Error> Parse(std::string_view file_name, std::string_view text,
                                                     const ControlLimits& limits);
  static std::expected<ControlSchedule, Error> Parse(std::string_view file_name, std::string_view text,
                                                     const aircraft::F16Model& model) {
    return Parse(file_name, text, F16ControlLimits(model));
  }

  // The controls held during the step that starts at `tick` (tick * 1 ms): `trim` with
  // the file's throttle and surfaces where the row has them. Controls is any type with
  // throttle, elevator_rad, aileron_rad and rudder_rad members (F16Controls,
  // C172Controls); its other members keep the trim's values.
  template <class Controls>
  Controls At(std::uint64_t tick, const Controls& trim) const {
    const Row* row = RowAt(tick);
    if (!row) return trim;
    Controls c = trim;
    c.throttle = row->throttle.value_or(trim.throttle);
    c.elevator_rad = row->elevator_rad.value_or(trim.elevator_rad);
    c.aileron_rad = row->aileron_rad.value_or(trim.aileron_rad);
    c.rudder_rad = row->rudder_rad.value_or(trim.rudder_rad);
    return c;
  }

  size_t RowCount() const { return rows_.size(); }

 private:
  struct Row {
    std::uint64_t tick = 0;
    std::optional<double> throttle, elevator_rad, aileron_rad, rudder_rad;
  };
  // The last row whose time has come, or null before the first.
  const Row* RowAt(std::uint64_t tick) const;
  std::vector<Row> rows_;
};

}  // namespace sortie::tools
