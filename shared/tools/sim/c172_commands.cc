#include "shared/tools/sim/c172_commands.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_step.h"
#include "shared/dynamics/rk4.h"
#include "shared/environment/terrain.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "shared/tools/sim/control_schedule.h"
#include "shared/tools/sim/maneuver.h"
#include "shared/tools/sim/trajectory.h"
#include "shared/vehicle/c172/c172_vehicle.h"

namespace sortie::tools {
namespace {

using units::MetresToFeet;
using units::RadToDeg;
using V = vehicle::C172Vehicle;

constexpr double kKnot = units::kMetresPerSecondPerKnot;
constexpr double kPoundsPerKilogram = 1.0 / 0.45359237;
constexpr double kWattsPerHorsepower = 745.69987158227022;
constexpr double kRpmPerRadps = 30.0 / std::numbers::pi;

std::unexpected<CommandError> Fail(int code, std::string message) {
  return std::unexpected(CommandError{code, std::move(message)});
}

std::expected<aircraft::C172Model, CommandError> LoadC172(const std::optional<double>& mass_kg) {
  aircraft::C172Options options;
  if (mass_kg) options.mass_kg = *mass_kg;
  auto model = aircraft::MakeEmbeddedC172Model(options);
  if (!model) return Fail(kExitUsage, "--weight: " + model.error().message);
  return std::move(*model);
}

std::expected<environment::Terrain, CommandError> GroundUnder(double altitude_m) {
  auto terrain = environment::Terrain::Flat(std::min(altitude_m, 0.0) - kC172GroundDepthM);
  if (!terrain) return Fail(kExitUsage, "--altitude: " + terrain.error().message);
  return std::move(*terrain);
}

// "# Cessna 172 <what>, 2300 lb, flaps 0 deg"
void PrintHeading(std::ostream& out, std::string_view what, const aircraft::C172Model& model,
                  std::uint32_t flap_detent) {
  fmt::print(out, "# {} {}, {:.0f} lb ({:.1f} kg), flaps {} deg\n", V::kInfo.display_name, what,
             model.mass.mass_kg * kPoundsPerKilogram, model.mass.mass_kg, 10 * flap_detent);
}

void PrintTrimLine(std::ostream& out, const aircraft::C172Trim& trim) {
  fmt::print(out,
             "trim          {:.1f} kt at {:.0f} ft: alpha {:.3f} deg, elevator {:.3f} deg, "
             "throttle {:.4f}\n",
             trim.airspeed_mps / kKnot, MetresToFeet(-trim.state.body.position_ned_m.z()),
             RadToDeg(trim.alpha_rad), RadToDeg(trim.controls.elevator_rad),
             trim.controls.throttle);
}

// The state as the row shows it: with the controls about to drive the step from it in
// its last-controls fields, so the row's air data and load factors are under them.
aircraft::C172State Showing(const aircraft::C172State& state, const aircraft::C172Controls& u) {
  aircraft::C172State shown = state;
  shown.surface_rad = math::Vec3(u.elevator_rad, u.aileron_rad, u.rudder_rad);
  shown.throttle = u.throttle;
  shown.brake_left = u.brake_left;
  shown.brake_right = u.brake_right;
  shown.nose_steer_rad = u.nose_steer_rad;
  return shown;
}

void AddToSummary(FlightSummary& summary, const vehicle::Pose& pose,
                  const vehicle::Observation& o) {
  summary.Add(o.airspeed_mps, -pose.position_ned_m.z(), RadToDeg(o.alpha_rad),
              -o.specific_force_body_mps2.z() / units::kStandardGravityMps2);
}

ControlLimits C172ControlLimits(const aircraft::C172Model& m) {
  return {0.0,
          1.0,
          RadToDeg(m.elevator_min_rad),
          RadToDeg(m.elevator_max_rad),
          RadToDeg(m.aileron_min_rad),
          RadToDeg(m.aileron_max_rad),
          -RadToDeg(m.rudder_max_rad),
          RadToDeg(m.rudder_max_rad)};
}

}  // namespace

CommandResult RunC172Trim(const C172TrimCommand& command, std::ostream& out) {
  const auto model = LoadC172(command.mass_kg);
  if (!model) return std::unexpected(model.error());
  const auto terrain = GroundUnder(command.request.altitude_m);
  if (!terrain) return std::unexpected(terrain.error());
  const auto trim = aircraft::TrimC172(*model, command.request, *terrain);
  if (!trim) return Fail(kExitFailure, trim.error().message);

  const environment::Environment env{&*terrain, math::Vec3::Zero()};
  const aircraft::C172Evaluation e = aircraft::EvaluateC172(*model, trim->state, env);
  const bool climb = command.request.kind == aircraft::C172TrimKind::kSteadyClimb;
  PrintHeading(out,
               climb
                   ? fmt::format("trim (steady climb at throttle {:.3f})", command.request.throttle)
                   : std::string("trim (straight)"),
               *model, command.request.flap_detent);
  fmt::print(out, "airspeed      {:12.4f} kt     ({:.3f} m/s true, {:.1f} KCAS, Mach {:.4f})\n",
             trim->airspeed_mps / kKnot, trim->airspeed_mps, trim->calibrated_airspeed_mps / kKnot,
             e.air_data.mach);
  fmt::print(out, "altitude      {:12.4f} ft     ({:.3f} m)\n",
             MetresToFeet(command.request.altitude_m), command.request.altitude_m);
  fmt::print(out, "climb_angle   {:12.6f} deg    ({:.0f} fpm)\n",
             RadToDeg(trim->flight_path_angle_rad),
             MetresToFeet(trim->airspeed_mps * std::sin(trim->flight_path_angle_rad)) * 60.0);
  fmt::print(out, "alpha         {:12.6f} deg\n", RadToDeg(trim->alpha_rad));
  fmt::print(out, "beta          {:12.6f} deg\n", RadToDeg(e.air.beta_rad));
  fmt::print(out, "pitch         {:12.6f} deg\n", RadToDeg(trim->pitch_rad));
  fmt::print(out, "bank          {:12.6f} deg\n", RadToDeg(trim->roll_rad));
  fmt::print(out, "elevator      {:12.6f} deg    (pitch trim {:.4f} of the stick's travel)\n",
             RadToDeg(trim->controls.elevator_rad), trim->state.pitch_trim);
  fmt::print(out, "aileron       {:12.6f} deg    (the left one)\n",
             RadToDeg(trim->controls.aileron_rad));
  fmt::print(out, "rudder        {:12.6f} deg\n", RadToDeg(trim->controls.rudder_rad));
  fmt::print(out, "throttle      {:12.6f}\n", trim->controls.throttle);
  fmt::print(out, "propeller     {:12.3f} rpm\n", trim->propeller_speed_radps * kRpmPerRadps);
  fmt::print(out, "power         {:12.3f} hp     ({:.0f} W, {:.1f} % of rated)\n",
             trim->engine_power_w / kWattsPerHorsepower, trim->engine_power_w,
             100.0 * trim->engine_power_w / model->engine.rated_power_w);
  fmt::print(out, "thrust        {:12.3f} lbf    ({:.1f} N)\n",
             e.propeller.thrust_n / units::kNewtonsPerPoundForce, e.propeller.thrust_n);
  fmt::print(out, "load_factor   {:12.6f} g\n", e.load_factor_g.z());
  const auto& r = trim->residuals;
  fmt::print(out,
             "residuals     V' {:.2e} m/s^2, alpha' {:.2e} rad/s, beta' {:.2e} rad/s, "
             "p' {:.2e} q' {:.2e} r' {:.2e} rad/s^2, propeller' {:.2e} rad/s^2\n",
             r[0], r[1], r[2], r[3], r[4], r[5], r[6]);
  if (e.envelope_flags != 0) fmt::print(out, "warning       outside the tabulated envelope\n");
  return {};
}

CommandResult RunC172Fly(const C172FlyCommand& command, std::ostream& out) {
  const auto model = LoadC172(command.mass_kg);
  if (!model) return std::unexpected(model.error());
  if (!(command.seconds > 0.0) || command.seconds > 3600.0)
    return Fail(kExitUsage, "--seconds: must be within (0, 3600]");
  if (command.every == 0) return Fail(kExitUsage, "--every: must be at least 1");
  std::optional<ControlSchedule> schedule;
  if (!command.inputs_path.empty()) {
    const auto text = ReadTextFile(command.inputs_path);
    if (!text) return Fail(kExitUsage, "--inputs: " + text.error().message);
    auto parsed = ControlSchedule::Parse(command.inputs_path, *text, C172ControlLimits(*model));
    if (!parsed) return Fail(kExitUsage, "--inputs: " + parsed.error().message);
    schedule = std::move(*parsed);
  }
  const auto terrain = GroundUnder(command.trim.altitude_m);
  if (!terrain) return std::unexpected(terrain.error());
  const auto trim = aircraft::TrimC172(*model, command.trim, *terrain);
  if (!trim) return Fail(kExitFailure, trim.error().message);
  const environment::Environment env{&*terrain, math::Vec3::Zero()};

  std::ofstream csv(command.out_path);
  if (!csv) return Fail(kExitFailure, "--out: cannot write " + command.out_path);
  // The file's columns, prefixed: the state list has a throttle of its own (the last step's).
  constexpr std::array<std::string_view, 4> kControlColumns = {
      "input_throttle", "input_elevator_deg", "input_aileron_deg", "input_rudder_deg"};
  WriteTrajectoryHeader<V>(csv, kControlColumns);

  const auto steps =
      static_cast<std::uint64_t>(std::llround(command.seconds / dynamics::kStepSeconds));
  aircraft::C172State state = trim->state;
  FlightSummary summary;
  for (std::uint64_t tick = 0;; ++tick) {
    const aircraft::C172Controls controls =
        schedule ? schedule->At(tick, trim->controls) : trim->controls;
    const aircraft::C172State shown = Showing(state, controls);
    const vehicle::Pose pose = V::PoseOf(shown);
    AddToSummary(summary, pose, V::Observe(*model, shown, env));
    if (tick % command.every == 0 || tick == steps) {
      // Seconds come from the tick counter, never from accumulation.
      const std::array<double, 4> values = {controls.throttle, RadToDeg(controls.elevator_rad),
                                            RadToDeg(controls.aileron_rad),
                                            RadToDeg(controls.rudder_rad)};
      WriteTrajectoryRow<V>(csv, static_cast<double>(tick) * dynamics::kStepSeconds, *model, shown,
                            env, values);
      ++summary.rows;
    }
    if (tick == steps) break;
    if (auto stepped = aircraft::StepC172(*model, controls, env, dynamics::kStepSeconds, state);
        !stepped)
      return Fail(kExitFailure, fmt::format("step at t = {:.3f} s: {}",
                                            static_cast<double>(tick) * dynamics::kStepSeconds,
                                            Describe(stepped.error())));
    if (state.envelope_flags != 0) ++summary.outside_steps;
  }
  csv.close();
  if (!csv) return Fail(kExitFailure, "--out: writing " + command.out_path + " failed");

  PrintHeading(out, "flight", *model, command.trim.flap_detent);
  PrintTrimLine(out, *trim);
  summary.steps = steps;
  summary.inputs = schedule
                       ? fmt::format("{} rows from {}", schedule->RowCount(), command.inputs_path)
                       : std::string("trim controls held");
  summary.final_body = state.body;
  summary.out_path = command.out_path;
  PrintFlightSummary(summary, out);
  return {};
}

CommandResult RunC172Maneuver(const C172ManeuverCommand& command, std::ostream& out) {
  const auto model = LoadC172(command.mass_kg);
  if (!model) return std::unexpected(model.error());
  if (command.every == 0) return Fail(kExitUsage, "--every: must be at least 1");
  const auto text = ReadTextFile(command.commands_path);
  if (!text) return Fail(kExitUsage, "--commands: " + text.error().message);
  const auto file = ParseCommandFile(command.commands_path, *text);
  if (!file) return Fail(kExitUsage, "--commands: " + file.error().message);
  if (!file->stick)
    return Fail(
        kExitUsage,
        "--commands: " + command.commands_path +
            ": rate commands (p_deg_s, q_deg_s, r_deg_s) are for the f16's flight control; "
            "give the c172 stick inputs (time_s,stick_roll,stick_pitch,stick_yaw,throttle)");
  // Each row as the range would take it from a station: validated into a demand.
  const auto controls_of = [](const CommandFileRow& row, double trim_throttle) {
    control::PilotControls c;
    c.stick = {row.values.x(), row.values.y(), row.values.z(),
               row.throttle.value_or(trim_throttle)};
    return c;
  };
  for (const CommandFileRow& row : file->rows)
    if (auto demand = V::DemandFrom(*model, controls_of(row, 0.0), command.mode); !demand)
      return Fail(kExitUsage, fmt::format("--commands: {}:{}: {}", command.commands_path,
                                          row.line_number, Describe(demand.error())));

  const auto terrain = GroundUnder(command.trim.altitude_m);
  if (!terrain) return std::unexpected(terrain.error());
  const auto trim = aircraft::TrimC172(*model, command.trim, *terrain);
  if (!trim) return Fail(kExitFailure, trim.error().message);
  const environment::Environment env{&*terrain, math::Vec3::Zero()};
  std::vector<V::Demand> demands;
  for (const CommandFileRow& row : file->rows) {
    auto demand =
        V::DemandFrom(*model, controls_of(row, trim->demand.stick.throttle), command.mode);
    if (!demand)
      return Fail(kExitUsage, Describe(demand.error()));  // checked above; the throttle is in range
    demands.push_back(*demand);
  }
  V::Demand before = trim->demand;  // until the first row: the trim's own stick
  before.mode = command.mode;

  const std::filesystem::path stem = std::filesystem::path(command.commands_path).stem();
  std::error_code ec;
  std::filesystem::create_directories(command.out_dir, ec);
  if (ec)
    return Fail(kExitFailure, "--out: cannot create " + command.out_dir + ": " + ec.message());
  const std::filesystem::path csv_path =
      std::filesystem::path(command.out_dir) / (stem.string() + ".csv");
  std::ofstream csv(csv_path);
  if (!csv) return Fail(kExitFailure, "--out: cannot write " + csv_path.string());
  constexpr std::array<std::string_view, 4> kControlColumns = {"stick_roll", "stick_pitch",
                                                               "stick_yaw", "stick_throttle"};
  WriteTrajectoryHeader<V>(csv, kControlColumns);

  const std::uint64_t steps =
      file->rows.back().tick +
      static_cast<std::uint64_t>(std::llround(1.0 / dynamics::kStepSeconds));
  aircraft::C172State state = trim->state;
  FlightSummary summary;
  Extremes bank_deg;
  std::size_t next_row = 0;
  for (std::uint64_t tick = 0;; ++tick) {
    while (next_row < file->rows.size() && file->rows[next_row].tick <= tick) ++next_row;
    const V::Demand& demand = next_row == 0 ? before : demands[next_row - 1];
    const vehicle::Pose pose = V::PoseOf(state);
    AddToSummary(summary, pose, V::Observe(*model, state, env));
    bank_deg.Add(RadToDeg(math::EulerFromQuat(pose.q_ned_from_body).roll_rad));
    if (tick % command.every == 0 || tick == steps) {
      const control::StickInput& s = demand.stick;
      const std::array<double, 4> values = {s.roll, s.pitch, s.yaw, s.throttle};
      WriteTrajectoryRow<V>(csv, static_cast<double>(tick) * dynamics::kStepSeconds, *model, state,
                            env, values);
      ++summary.rows;
    }
    if (tick == steps) break;
    if (auto ticked = V::Tick(*model, demand, env, state); !ticked)
      return Fail(kExitFailure, fmt::format("tick at t = {:.3f} s: {}",
                                            static_cast<double>(tick) * dynamics::kStepSeconds,
                                            Describe(ticked.error())));
    if (state.envelope_flags != 0) ++summary.outside_steps;
  }
  csv.close();
  if (!csv) return Fail(kExitFailure, "--out: writing " + csv_path.string() + " failed");

  PrintHeading(out, fmt::format("manoeuvre '{}'", stem.string()), *model, command.trim.flap_detent);
  fmt::print(
      out, "stick inputs from {}, {} controls\n", command.commands_path,
      command.mode == control::ControlMode::kAssisted ? "assisted (rate command)" : "mechanical");
  PrintTrimLine(out, *trim);
  summary.steps = steps;
  summary.inputs = fmt::format("{} stick rows from {}", file->rows.size(), command.commands_path);
  summary.final_body = state.body;
  summary.out_path = csv_path.string();
  PrintFlightSummary(summary, out);
  fmt::print(out, "bank          {:.2f}..{:.2f} deg\n", bank_deg.min, bank_deg.max);
  return {};
}

}  // namespace sortie::tools
