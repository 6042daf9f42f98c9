// A flight's trajectory as CSV for any vehicle type, through the vehicle seam
// (shared/vehicle/vehicle.h): the time, the type's state list (V::VisitState: every
// field under its own name, a vector by component), the controls that drove it (named
// by the caller), and air data from V::PoseOf and V::Observe. Also the summary lines
// `sortie-sim fly` prints for every type. Single-threaded tool code; the functions
// borrow the stream they write.
#pragma once

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cstdint>
#include <iterator>
#include <limits>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "shared/dynamics/field_role.h"
#include "shared/dynamics/rigid_body.h"
#include "shared/environment/environment.h"
#include "shared/math/types.h"
#include "shared/vehicle/vehicle.h"

namespace sortie::tools {

namespace detail {

// One state field's columns: a scalar under its name, a Vec3 as name.x, name.y, name.z,
// a quaternion as name.w, name.x, name.y, name.z.
template <class T>
void AppendFieldNames(std::string& line, std::string_view name, const T&) {
  if constexpr (std::is_same_v<T, math::Vec3>) {
    for (const char* axis : {".x", ".y", ".z"})
      fmt::format_to(std::back_inserter(line), ",{}{}", name, axis);
  } else if constexpr (std::is_same_v<T, math::Quat>) {
    for (const char* axis : {".w", ".x", ".y", ".z"})
      fmt::format_to(std::back_inserter(line), ",{}{}", name, axis);
  } else {
    static_assert(std::is_arithmetic_v<T>, "a state field the trajectory cannot print");
    fmt::format_to(std::back_inserter(line), ",{}", name);
  }
}

template <class T>
void AppendFieldValues(std::string& line, const T& v) {
  if constexpr (std::is_same_v<T, math::Vec3>) {
    fmt::format_to(std::back_inserter(line), ",{:.10g},{:.10g},{:.10g}", v.x(), v.y(), v.z());
  } else if constexpr (std::is_same_v<T, math::Quat>) {
    fmt::format_to(std::back_inserter(line), ",{:.12g},{:.12g},{:.12g},{:.12g}", v.w(), v.x(),
                   v.y(), v.z());
  } else if constexpr (std::is_floating_point_v<T>) {
    fmt::format_to(std::back_inserter(line), ",{:.10g}", v);
  } else {
    fmt::format_to(std::back_inserter(line), ",{}", v);
  }
}

// The air-data columns every type has (AirDataNames, then the values of one row).
std::string_view AirDataNames();
void AppendAirData(std::string& line, const vehicle::Pose& pose,
                   const vehicle::Observation& observation);

}  // namespace detail

// The header: time_s, the state list, the controls, the air data.
template <class V>
void WriteTrajectoryHeader(std::ostream& csv, std::span<const std::string_view> control_columns) {
  std::string line = "time_s";
  const typename V::State state{};
  V::VisitState(state, [&](std::string_view name, const auto& field, dynamics::FieldRole) {
    detail::AppendFieldNames(line, name, field);
  });
  for (std::string_view name : control_columns)
    fmt::format_to(std::back_inserter(line), ",{}", name);
  fmt::format_to(std::back_inserter(line), ",{}\n", detail::AirDataNames());
  csv << line;
}

// One row: `state` at `time_s`, with the `controls` that drive the step from it (as many
// as the header's control columns). Pre: the state is one the type's Observe accepts
// (trimmed or ticked), env.terrain non-null.
template <class V>
void WriteTrajectoryRow(std::ostream& csv, double time_s, const typename V::Model& model,
                        const typename V::State& state, const environment::Environment& env,
                        std::span<const double> controls) {
  std::string line = fmt::format("{:.3f}", time_s);
  V::VisitState(state, [&](std::string_view, const auto& field, dynamics::FieldRole) {
    detail::AppendFieldValues(line, field);
  });
  for (double value : controls) fmt::format_to(std::back_inserter(line), ",{:.6g}", value);
  detail::AppendAirData(line, V::PoseOf(state), V::Observe(model, state, env));
  line += '\n';
  csv << line;
}

// Running extremes of one quantity.
struct Extremes {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    min = v < min ? v : min;
    max = v > max ? v : max;
  }
};

// What a flight's summary reports.
struct FlightSummary {
  std::uint64_t steps = 0;  // of 1 ms
  std::string inputs;       // "2 rows from in.csv", "trim controls held", ...
  dynamics::RigidBodyState final_body;
  Extremes airspeed_mps, altitude_m, alpha_deg, nz_g;
  std::uint64_t outside_steps = 0;  // steps that left the model's tables
  std::uint64_t rows = 0;
  std::string out_path;

  void Add(double airspeed, double altitude, double alpha, double nz) {
    airspeed_mps.Add(airspeed);
    altitude_m.Add(altitude);
    alpha_deg.Add(alpha);
    nz_g.Add(nz);
  }
};

// Prints the flew, final, range, envelope and wrote lines.
void PrintFlightSummary(const FlightSummary& summary, std::ostream& out);

}  // namespace sortie::tools
