#include "shared/tools/sim/maneuver.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "shared/aircraft/f16/f16_step.h"
#include "shared/dynamics/flight_path.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/units.h"
#include "shared/tables/csv_table.h"

namespace sortie::tools {
namespace {

using aircraft::F16Demand;
using units::DegToRad;

double Seconds(std::uint64_t tick) { return static_cast<double>(tick) * dynamics::kStepSeconds; }

// A pulse of `amplitude` from `start` to `end` whose edges are half-cosine ramps of
// `ramp` seconds (0: a step), so a command can start without an infinite acceleration.
double Pulse(double t, double start, double end, double amplitude, double ramp) {
  if (t < start || t >= end) return 0.0;
  if (ramp <= 0.0) return amplitude;
  const auto edge = [&](double x) { return 0.5 - 0.5 * std::cos(std::numbers::pi * std::clamp(x / ramp, 0.0, 1.0)); };
  return amplitude * std::min(edge(t - start), edge(end - t));
}

aircraft::F16TrimRequest Level(double airspeed_fps, double altitude_ft) {
  aircraft::F16TrimRequest r;
  r.airspeed_mps = units::FeetToMetres(airspeed_fps);
  r.altitude_m = units::FeetToMetres(altitude_ft);
  return r;
}

// The Cuban eight: a figure-eight in the vertical plane flown with roll and pitch
// rates only. Pull through five eighths of a loop, half-roll on the 45-degree down
// line, pull through three quarters of a loop, half-roll again, pull out level.
constexpr double kEightPitchRateDegS = 15.0;
constexpr double kEightRollRateDegS = 60.0;
constexpr double kEightRampS = 0.5;

struct EightPhase {
  double start, end;
  bool roll;  // else pull
};

std::array<EightPhase, 5> EightPhases() {
  // Each ramped pulse turns through its amplitude times (duration - ramp).
  const auto pull = [](double degrees) { return degrees / kEightPitchRateDegS + kEightRampS; };
  const double roll = 180.0 / kEightRollRateDegS + kEightRampS;
  std::array<EightPhase, 5> phases{};
  double t = 1.0;
  const double lengths[5] = {pull(225.0), roll, pull(270.0), roll, pull(45.0)};
  for (int i = 0; i < 5; ++i) {
    phases[i] = {t, t + lengths[i], i % 2 == 1};
    t += lengths[i];
  }
  return phases;
}

std::vector<ManeuverDefinition> MakePaperManeuvers() {
  std::vector<ManeuverDefinition> list;
  list.push_back({"roll",
                  "180 deg/s roll-rate command (p) from 1 s to 6 s, pitch and yaw rates zero; trimmed at 800 ft/s, "
                  "10000 ft, throttle held. Paper: the roll rate is tracked, with small oscillations from the "
                  "actuator dynamics.",
                  Level(800.0, 10000.0), 8.0, [](std::uint64_t tick, double throttle) {
                    F16Demand d;
                    d.rate_command_radps.x() = DegToRad(Pulse(Seconds(tick), 1.0, 6.0, 180.0, 0.0));
                    d.throttle = throttle;
                    return d;
                  }});
  list.push_back({"pitch",
                  "20 deg/s pitch-rate command (q) from 1 s, roll and yaw rates zero; trimmed at 800 ft/s, 10000 ft, "
                  "throttle held. Paper: tracked at first; around 10 s alpha grows very large and airspeed drops "
                  "sharply (the stall).",
                  Level(800.0, 10000.0), 15.0, [](std::uint64_t tick, double throttle) {
                    F16Demand d;
                    d.rate_command_radps.y() = DegToRad(Pulse(Seconds(tick), 1.0, 1e9, 20.0, 0.0));
                    d.throttle = throttle;
                    return d;
                  }});
  list.push_back({"yaw",
                  "3 deg/s yaw-rate command (r) from 1 s, roll and pitch rates zero; trimmed at 1000 ft/s, sea level, "
                  "throttle held. Paper: tracked with a small error; the rudder saturates for a stretch (about 15 to "
                  "30 s); positive yaw rate takes negative rudder and the controller adds positive aileron.",
                  Level(1000.0, 0.0), 30.0, [](std::uint64_t tick, double throttle) {
                    F16Demand d;
                    d.rate_command_radps.z() = DegToRad(Pulse(Seconds(tick), 1.0, 1e9, 3.0, 0.0));
                    d.throttle = throttle;
                    return d;
                  }});
  const std::array<EightPhase, 5> phases = EightPhases();
  list.push_back({"figure-eight",
                  "Roll- and pitch-rate commands that fly a figure-eight in the vertical plane (a Cuban eight: 15 deg/s "
                  "pulls, 60 deg/s half-rolls, half-cosine ramps of 0.5 s); trimmed at 800 ft/s, 10000 ft, full "
                  "afterburner. Paper: tracked well, no surface saturation.",
                  Level(800.0, 10000.0), phases.back().end + 1.0, [phases](std::uint64_t tick, double) {
                    F16Demand d;
                    const double t = Seconds(tick);
                    for (const EightPhase& phase : phases) {
                      const double rate = phase.roll ? kEightRollRateDegS : kEightPitchRateDegS;
                      const double value = Pulse(t, phase.start, phase.end, rate, kEightRampS);
                      (phase.roll ? d.rate_command_radps.x() : d.rate_command_radps.y()) += DegToRad(value);
                    }
                    d.throttle = 1.0;
                    return d;
                  }});
  return list;
}

}  // namespace

std::span<const ManeuverDefinition> PaperManeuvers() {
  static const std::vector<ManeuverDefinition> kManeuvers = MakePaperManeuvers();
  return kManeuvers;
}

const ManeuverDefinition* FindManeuver(std::string_view name) {
  for (const ManeuverDefinition& m : PaperManeuvers())
    if (m.name == name) return &m;
  return nullptr;
}

std::expected<CommandFile, Error> ParseCommandFile(std::string_view file, std::string_view text) {
  const auto at = [&](int line, const std::string& what) {
    return std::unexpected(Error{std::string(file) + ":" + std::to_string(line) + ": " + what});
  };
  const std::vector<tables::CsvLine> lines = tables::SplitCsv(text);
  constexpr std::array<std::string_view, 5> kRateHeader = {"time_s", "p_deg_s", "q_deg_s", "r_deg_s", "throttle"};
  constexpr std::array<std::string_view, 5> kStickHeader = {"time_s", "stick_roll", "stick_pitch", "stick_yaw",
                                                            "throttle"};
  const auto matches = [&](const std::array<std::string_view, 5>& header) {
    return !lines.empty() && lines.front().fields.size() == 5 &&
           std::equal(header.begin(), header.end(), lines.front().fields.begin());
  };
  CommandFile parsed;
  parsed.stick = matches(kStickHeader);
  if (!parsed.stick && !matches(kRateHeader))
    return at(1, "expected the header 'time_s,p_deg_s,q_deg_s,r_deg_s,throttle' or "
                 "'time_s,stick_roll,stick_pitch,stick_yaw,throttle'");
  std::vector<CommandFileRow>& rows = parsed.rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    const tables::CsvLine& line = lines[i];
    if (line.fields.size() != 5) return at(line.line_number, "expected 5 fields, found " + std::to_string(line.fields.size()));
    double values[4];
    for (int c = 0; c < 4; ++c) {
      const auto v = tables::ParseNumber(line.fields[c]);
      if (!v) return at(line.line_number, std::string(lines.front().fields[c]) + ": expected a finite number, found " + v.error());
      values[c] = *v;
    }
    const double steps = values[0] / dynamics::kStepSeconds;
    if (values[0] < 0.0 || std::fabs(steps - std::round(steps)) > 1e-6)
      return at(line.line_number, "time_s must be non-negative and on a 1 ms step boundary");
    CommandFileRow row{line.line_number, static_cast<std::uint64_t>(std::round(steps)),
                       math::Vec3(values[1], values[2], values[3]), std::nullopt};
    if (!rows.empty() && row.tick <= rows.back().tick) return at(line.line_number, "time_s must increase from row to row");
    if (!line.fields[4].empty()) {
      const auto throttle = tables::ParseNumber(line.fields[4]);
      if (!throttle || *throttle < 0.0 || *throttle > 1.0)
        return at(line.line_number, "throttle: expected a number within 0..1");
      row.throttle = *throttle;
    }
    rows.push_back(row);
  }
  if (rows.empty()) return at(lines.back().line_number + 1, "expected at least one command row");
  return parsed;
}

std::expected<ManeuverDefinition, Error> ManeuverFromCsv(const aircraft::F16Model& model, std::string_view file,
                                                        std::string_view text, const aircraft::F16TrimRequest& trim) {
  const auto parsed = ParseCommandFile(file, text);
  if (!parsed) return std::unexpected(parsed.error());
  const bool stick = parsed->stick;
  const auto at = [&](int line, const std::string& what) {
    return std::unexpected(Error{std::string(file) + ":" + std::to_string(line) + ": " + what});
  };

  struct Row {
    std::uint64_t tick;
    math::Vec3 rates;
    std::optional<double> throttle;
    bool coordinate_turns;
  };
  std::vector<Row> rows;
  for (const CommandFileRow& in : parsed->rows) {
    Row row{in.tick, math::Vec3::Zero(), in.throttle, stick};
    if (stick) {
      // As a station's input: validated, clamped, shaped.
      const auto demand = aircraft::F16DemandFromStick(
          model, {in.values.x(), in.values.y(), in.values.z(), row.throttle.value_or(0.0)});
      if (!demand) return at(in.line_number, Describe(demand.error()));
      row.rates = demand->rate_command_radps;
    } else {
      row.rates = math::Vec3(DegToRad(in.values.x()), DegToRad(in.values.y()), DegToRad(in.values.z()));
      if (row.rates.cwiseAbs().maxCoeff() > DegToRad(360.0))
        return at(in.line_number, "rate commands must be within +-360 deg/s");
    }
    rows.push_back(row);
  }

  ManeuverDefinition m;
  m.name = std::string(file);
  m.description = std::string(stick ? "stick" : "rate") + " commands from " + std::string(file);
  m.trim = trim;
  m.seconds = Seconds(rows.back().tick) + 1.0;
  m.command = [rows](std::uint64_t tick, double trim_throttle) {
    F16Demand d;
    d.throttle = trim_throttle;
    const auto after = std::upper_bound(rows.begin(), rows.end(), tick,
                                        [](std::uint64_t t, const Row& row) { return t < row.tick; });
    if (after == rows.begin()) return d;
    const Row& row = *(after - 1);
    d.rate_command_radps = row.rates;
    d.throttle = row.throttle.value_or(trim_throttle);
    d.coordinate_turns = row.coordinate_turns;
    return d;
  };
  return m;
}

std::expected<ManeuverRecord, Error> FlyManeuver(const aircraft::F16Model& model, const ManeuverDefinition& m) {
  auto trim = aircraft::TrimF16(model, m.trim);
  if (!trim) return std::unexpected(trim.error());
  ManeuverRecord record;
  record.trim = *trim;
  aircraft::F16State state = trim->state;
  aircraft::InitialiseF16FlightControl(model, trim->controls, state);
  const auto steps = static_cast<std::uint64_t>(std::llround(m.seconds / dynamics::kStepSeconds));
  record.samples.reserve(steps + 1);
  for (std::uint64_t tick = 0; tick <= steps; ++tick) {
    const F16Demand demand = m.command(tick, trim->controls.throttle);
    record.samples.push_back({Seconds(tick), state, demand});
    if (tick == steps) break;
    if (auto ok = aircraft::TickF16(model, demand, state); !ok) {
      char when[48];
      std::snprintf(when, sizeof when, "at t = %.3f s: ", Seconds(tick));
      return std::unexpected(Error{m.name + " " + when + Describe(ok.error())});
    }
  }
  return record;
}

ManeuverMetrics ComputeMetrics(const aircraft::F16Model& model, const ManeuverRecord& record) {
  ManeuverMetrics m;
  if (record.samples.empty()) return m;
  const double limits[3] = {model.elevator_max_rad, model.aileron_max_rad, model.rudder_max_rad};
  math::Vec3 sum_sq = math::Vec3::Zero();
  m.airspeed_start_mps = record.samples.front().state.body.velocity_body_mps.norm();
  m.airspeed_min_mps = m.airspeed_start_mps;
  for (const ManeuverSample& s : record.samples) {
    const math::Vec3 error = s.state.body.omega_body_radps - s.demand.rate_command_radps;
    sum_sq += error.cwiseProduct(error);
    m.max_command_radps = m.max_command_radps.cwiseMax(s.demand.rate_command_radps.cwiseAbs());
    for (int i = 0; i < 3; ++i) {
      // The allocation clips exactly to the limit, so "at the limit" is equality to rounding.
      if (std::fabs(s.state.surface_command_rad[i]) >= limits[i] * (1.0 - 1e-12)) {
        SaturationSpan& span = m.surface_saturation[i];
        if (span.first_s < 0.0) span.first_s = s.time_s;
        span.last_s = s.time_s;
        span.total_s += dynamics::kStepSeconds;
      }
    }
    const dynamics::AirAngles air = dynamics::AirAnglesOf(s.state.body.velocity_body_mps);
    if (air.airspeed_mps < m.airspeed_min_mps) {
      m.airspeed_min_mps = air.airspeed_mps;
      m.airspeed_min_time_s = s.time_s;
    }
    const double alpha_deg = units::RadToDeg(air.alpha_rad);
    m.alpha_max_deg = std::max(m.alpha_max_deg, alpha_deg);
    if (alpha_deg > 30.0 && m.alpha_passes_30_deg_s < 0.0) m.alpha_passes_30_deg_s = s.time_s;
  }
  m.rms_error_radps = (sum_sq / static_cast<double>(record.samples.size())).cwiseSqrt();
  return m;
}

}  // namespace sortie::tools
