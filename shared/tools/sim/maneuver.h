// Closed-loop manoeuvres of the F-16 paper (roll, pitch, yaw, figure-eight) and
// manoeuvres read from a file, flown through the flight-control chain from a stated
// trimmed initial condition and recorded every step. Used by `sortie-sim maneuver` and
// by the manoeuvre tests. Single-threaded; results are plain values.
#pragma once

#include <array>
#include <cstdint>
#include <expected>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/aircraft/f16/f16_model.h"
#include "shared/aircraft/f16/f16_trim.h"
#include "shared/common/error.h"
#include "shared/math/types.h"

namespace sortie::tools {

// A command history: what the pilot demands at each tick.
using CommandFunction = std::function<aircraft::F16Demand(std::uint64_t tick, double trim_throttle)>;

struct ManeuverDefinition {
  std::string name;
  std::string description;        // what is commanded and what the paper reports
  aircraft::F16TrimRequest trim;  // initial condition: straight and level, heading north
  double seconds = 0.0;
  CommandFunction command;
};

// The four manoeuvres of the paper, with the initial conditions Sortie flies them from.
// They are body-rate commands to the F-16's flight control, so only the F-16 flies them
// (the types, as registry names, that each serves).
inline constexpr std::string_view kPaperManeuverTypes = "f16";
std::span<const ManeuverDefinition> PaperManeuvers();
const ManeuverDefinition* FindManeuver(std::string_view name);

// A command file's rows, checked for form only (header, field count, numbers, times on
// 1 ms boundaries and increasing, throttle within 0..1): what the F-16's rate and stick
// files and any type's stick file share. The type then checks the values as its own
// inputs. Errors read "<file>:<line>: ...".
struct CommandFileRow {
  int line_number = 0;
  std::uint64_t tick = 0;                  // the row applies from tick * 1 ms until the next row
  math::Vec3 values = math::Vec3::Zero();  // p, q, r in deg/s, or stick roll, pitch, yaw
  std::optional<double> throttle;          // empty cell: the trim throttle
};
struct CommandFile {
  bool stick = false;  // else rate commands
  std::vector<CommandFileRow> rows;  // at least one
};
std::expected<CommandFile, Error> ParseCommandFile(std::string_view file_name, std::string_view text);

// A manoeuvre from a CSV of rate commands (time_s,p_deg_s,q_deg_s,r_deg_s,throttle) or
// of stick inputs (time_s,stick_roll,stick_pitch,stick_yaw,throttle); rows hold from
// their time until the next (on 1 ms boundaries); an empty throttle cell holds the trim
// throttle. Stick rows go through the F-16's stick shaping and turn coordination and
// are validated as a station's input would be.
std::expected<ManeuverDefinition, Error> ManeuverFromCsv(const aircraft::F16Model& model, std::string_view file_name,
                                                        std::string_view text, const aircraft::F16TrimRequest& trim);

// One recorded step.
struct ManeuverSample {
  double time_s = 0.0;
  aircraft::F16State state;  // at the start of the tick
  aircraft::F16Demand demand;
};

struct ManeuverRecord {
  aircraft::F16Trim trim;
  std::vector<ManeuverSample> samples;  // every tick, t = 0 .. seconds
};

// Figures of merit of a flown manoeuvre, as the tests and the summary report them.
struct SaturationSpan {
  double first_s = -1.0, last_s = -1.0;  // first and last time the surface was at its limit (-1: never)
  double total_s = 0.0;                  // time at the limit
};
struct ManeuverMetrics {
  math::Vec3 rms_error_radps = math::Vec3::Zero();  // actual minus commanded rate, over the whole run
  math::Vec3 max_command_radps = math::Vec3::Zero();
  std::array<SaturationSpan, 3> surface_saturation{};  // elevator, aileron, rudder commands at a limit
  double airspeed_start_mps = 0.0, airspeed_min_mps = 0.0, airspeed_min_time_s = 0.0;
  double alpha_max_deg = 0.0;
  double alpha_passes_30_deg_s = -1.0;  // first time alpha exceeds 30 deg (-1: never)
};
ManeuverMetrics ComputeMetrics(const aircraft::F16Model& model, const ManeuverRecord& record);

// Trims, then flies the manoeuvre tick by tick. Fails if no trim exists or a tick
// faults (the message names the time and the field).
std::expected<ManeuverRecord, Error> FlyManeuver(const aircraft::F16Model& model, const ManeuverDefinition& definition);

}  // namespace sortie::tools
