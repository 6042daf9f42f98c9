#include "shared/tools/sim/commands.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "shared/aircraft/f16/f16_flight_control.h"
#include "shared/aircraft/f16/f16_step.h"
#include "shared/dynamics/flight_path.h"
#include "shared/dynamics/rk4.h"
#include "shared/math/rotation.h"
#include "shared/math/units.h"
#include "shared/tools/sim/control_schedule.h"
#include "shared/tools/sim/maneuver.h"
#include "shared/tools/sim/maneuver_report.h"
#include "shared/tools/sim/trajectory.h"
#include "shared/vehicle/registry.h"

namespace sortie::tools {
namespace {

using aircraft::F16Constants;
using aircraft::F16Model;
using units::MetresToFeet;
using units::RadToDeg;

std::unexpected<CommandError> Fail(int code, std::string message) {
  return std::unexpected(CommandError{code, std::move(message)});
}

std::string_view ConstantsName(F16Constants c) { return c == F16Constants::kTextbook ? "textbook" : "exact"; }

}  // namespace

std::expected<std::string, Error> ReadTextFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected(Error{"cannot open " + path.string()});
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::unexpected(Error{"cannot read " + path.string()});
  return text.str();
}

std::expected<F16Model, CommandError> LoadModel(const ModelChoice& choice) {
  std::expected<aircraft::F16Data, Error> data =
      choice.data_dir.empty()
          ? aircraft::LoadEmbeddedF16Data()
          : aircraft::LoadF16Data([&](std::string_view name) { return ReadTextFile(std::filesystem::path(choice.data_dir) / name); });
  if (!data) return Fail(kExitUsage, "F-16 data: " + data.error().message);
  auto model = aircraft::MakeF16Model(*data, {choice.xcg, choice.constants});
  if (!model) return Fail(kExitUsage, "--xcg: " + model.error().message);
  return std::move(*model);
}

CommandResult RunTrim(const TrimCommand& command, std::ostream& out) {
  auto model = LoadModel(command.model);
  if (!model) return std::unexpected(model.error());
  const auto trim = aircraft::TrimF16(*model, command.request);
  if (!trim) return Fail(kExitFailure, trim.error().message);

  const aircraft::F16Evaluation e = aircraft::EvaluateF16(*model, trim->state, trim->controls);
  const char* kind = command.request.kind == aircraft::F16TrimKind::kStraight       ? "straight"
                     : command.request.kind == aircraft::F16TrimKind::kPullUp       ? "pull-up"
                                                                                      : "coordinated turn";
  const bool sideslip_matters = command.request.kind != aircraft::F16TrimKind::kStraight;
  fmt::print(out, "# F-16 trim ({}{}), {} constants, xcg {:.3f}\n", kind,
             !sideslip_matters                                                      ? ""
             : command.request.sideslip == aircraft::F16TrimSideslip::kFree ? ", sideslip free"
                                                                              : ", sideslip zero",
             ConstantsName(command.model.constants), command.model.xcg);
  fmt::print(out, "airspeed      {:12.4f} ft/s   ({:.3f} m/s, Mach {:.4f})\n",
             MetresToFeet(command.request.airspeed_mps), command.request.airspeed_mps, e.air_data.mach);
  fmt::print(out, "altitude      {:12.4f} ft     ({:.3f} m)\n", MetresToFeet(command.request.altitude_m),
             command.request.altitude_m);
  fmt::print(out, "alpha         {:12.6f} deg\n", RadToDeg(trim->alpha_rad));
  fmt::print(out, "beta          {:12.6f} deg\n", RadToDeg(trim->beta_rad));
  fmt::print(out, "pitch         {:12.6f} deg\n", RadToDeg(trim->pitch_rad));
  fmt::print(out, "bank          {:12.6f} deg\n", RadToDeg(trim->roll_rad));
  fmt::print(out, "elevator      {:12.6f} deg\n", RadToDeg(trim->controls.elevator_rad));
  fmt::print(out, "aileron       {:12.6f} deg\n", RadToDeg(trim->controls.aileron_rad));
  fmt::print(out, "rudder        {:12.6f} deg\n", RadToDeg(trim->controls.rudder_rad));
  fmt::print(out, "throttle      {:12.6f}\n", trim->controls.throttle);
  fmt::print(out, "power         {:12.6f} percent\n", trim->state.power_percent);
  fmt::print(out, "thrust        {:12.3f} lbf    ({:.1f} N)\n", e.thrust_n / units::kNewtonsPerPoundForce,
             e.thrust_n);
  fmt::print(out, "load_factor   {:12.6f} g\n", e.load_factor_g.z());
  const auto& r = trim->residuals;
  fmt::print(out,
             "residuals     VT' {:.2e} m/s^2, alpha' {:.2e} rad/s, beta' {:.2e} rad/s, "
             "p' {:.2e} q' {:.2e} r' {:.2e} rad/s^2, power' {:.2e} percent/s\n",
             r[0], r[1], r[2], r[3], r[4], r[5], trim->power_rate_percent_per_s);
  if (e.envelope_flags != 0) fmt::print(out, "warning       outside the tabulated envelope\n");
  return {};
}

CommandResult RunDerivatives(const DerivativesCommand& command, std::ostream& out) {
  auto model = LoadModel(command.model);
  if (!model) return std::unexpected(model.error());
  aircraft::TextbookVector x = command.state;
  aircraft::TextbookControls u{command.controls[0], command.controls[1], command.controls[2], command.controls[3]};
  if (!command.textbook_units) {
    // SI in: lengths and speeds in metres, surfaces in radians.
    for (int i : {0, 9, 10, 11}) x[i] = MetresToFeet(x[i]);
    u = {u.throttle, RadToDeg(u.elevator_deg), RadToDeg(u.aileron_deg), RadToDeg(u.rudder_deg)};
  }
  if (x[0] <= 0.0) return Fail(kExitUsage, "--state: VT must be positive");
  if (std::fabs(x[4]) >= std::numbers::pi / 2) return Fail(kExitUsage, "--state: |theta| must be below 90 deg");
  const aircraft::F16State state = aircraft::StateFromTextbook(x);
  const aircraft::F16Controls controls = aircraft::ControlsFromTextbook(u);
  if (auto ok = aircraft::ValidateF16State(state); !ok) return Fail(kExitUsage, "--state: " + Describe(ok.error()));
  if (auto ok = aircraft::ValidateF16Controls(*model, controls); !ok)
    return Fail(kExitUsage, "--controls: " + Describe(ok.error()));

  aircraft::TextbookVector xd = aircraft::TextbookDerivatives(*model, state, controls);
  if (!command.textbook_units)
    for (int i : {0, 9, 10, 11}) xd[i] = units::FeetToMetres(xd[i]);
  fmt::print(out, "# F-16 state derivatives, {} constants, xcg {:.3f}, {} units\n",
             ConstantsName(command.model.constants), command.model.xcg, command.textbook_units ? "textbook" : "SI");
  for (int i = 0; i < 13; ++i) {
    std::string_view unit = aircraft::kTextbookRateUnits[i];
    if (!command.textbook_units && (i == 0 || i >= 9) && i != 12) unit = i == 0 ? "m/s^2" : "m/s";
    fmt::print(out, "{:<6} {:>16.7g}  {}\n", fmt::format("{}'", aircraft::kTextbookStateNames[i]), xd[i], unit);
  }
  return {};
}

namespace {

// One trajectory row's columns, in either unit system.
void WriteHeader(std::ostream& csv, bool textbook, bool actuators) {
  const char* commands = actuators ? ",elevator_cmd_deg,aileron_cmd_deg,rudder_cmd_deg\n" : "\n";
  if (textbook) {
    csv << "time_s,VT,alpha,beta,phi,theta,psi,p,q,r,north,east,alt,power,"
           "throttle,elevator_deg,aileron_deg,rudder_deg,mach,qbar_psf,nz_g,thrust_lbf,envelope_flags"
        << commands;
  } else {
    csv << "time_s,north_m,east_m,down_m,u_mps,v_mps,w_mps,qw,qx,qy,qz,p_radps,q_radps,r_radps,power_percent,"
           "throttle,elevator_deg,aileron_deg,rudder_deg,"
           "airspeed_mps,alpha_deg,beta_deg,roll_deg,pitch_deg,yaw_deg,"
           "heading_deg,flight_path_deg,velocity_roll_deg,altitude_m,mach,qbar_pa,nx_g,ny_g,nz_g,thrust_n,"
           "envelope_flags"
        << commands;
  }
}

// `u` is what drives the model; `commanded` (with --actuators) what the actuators were told.
void WriteRow(std::ostream& csv, bool textbook, double t, const F16Model& model, const aircraft::F16State& s,
              const aircraft::F16Controls& u, const aircraft::F16Controls* commanded) {
  std::string tail = "\n";
  if (commanded)
    tail = fmt::format(",{:.6g},{:.6g},{:.6g}\n", RadToDeg(commanded->elevator_rad), RadToDeg(commanded->aileron_rad),
                       RadToDeg(commanded->rudder_rad));
  const aircraft::F16Evaluation e = aircraft::EvaluateF16(model, s, u);
  const aircraft::TextbookControls tu = aircraft::TextbookFromControls(u);
  if (textbook) {
    const aircraft::TextbookVector x = aircraft::TextbookFromState(s);
    fmt::print(csv, "{:.3f}", t);
    for (double v : x) fmt::print(csv, ",{:.10g}", v);
    fmt::print(csv, ",{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}{}", tu.throttle, tu.elevator_deg,
               tu.aileron_deg, tu.rudder_deg, e.air_data.mach, e.air_data.dynamic_pressure_pa / units::kPascalsPerPsf,
               e.load_factor_g.z(), e.thrust_n / units::kNewtonsPerPoundForce, e.envelope_flags, tail);
    return;
  }
  const auto& b = s.body;
  const dynamics::FlightPath f = dynamics::FlightPathOf(b);
  const math::EulerZyx euler = math::EulerFromQuat(b.q_ned_from_body);
  fmt::print(csv, "{:.3f},{:.6f},{:.6f},{:.6f},{:.9g},{:.9g},{:.9g},{:.12g},{:.12g},{:.12g},{:.12g},{:.9g},{:.9g},{:.9g},{:.9g},",
             t, b.position_ned_m.x(), b.position_ned_m.y(), b.position_ned_m.z(), b.velocity_body_mps.x(),
             b.velocity_body_mps.y(), b.velocity_body_mps.z(), b.q_ned_from_body.w(), b.q_ned_from_body.x(),
             b.q_ned_from_body.y(), b.q_ned_from_body.z(), b.omega_body_radps.x(), b.omega_body_radps.y(),
             b.omega_body_radps.z(), s.power_percent);
  fmt::print(csv, "{:.6g},{:.6g},{:.6g},{:.6g},", tu.throttle, tu.elevator_deg, tu.aileron_deg, tu.rudder_deg);
  fmt::print(csv, "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}",
             f.air.airspeed_mps, RadToDeg(f.air.alpha_rad), RadToDeg(f.air.beta_rad), RadToDeg(euler.roll_rad),
             RadToDeg(euler.pitch_rad), RadToDeg(euler.yaw_rad), RadToDeg(f.heading_rad),
             RadToDeg(f.flight_path_angle_rad), RadToDeg(f.velocity_roll_rad), e.altitude_m, e.air_data.mach,
             e.air_data.dynamic_pressure_pa, e.load_factor_g.x(), e.load_factor_g.y(), e.load_factor_g.z(), e.thrust_n,
             e.envelope_flags);
  csv << tail;
}

}  // namespace

CommandResult RunFly(const FlyCommand& command, std::ostream& out) {
  auto model = LoadModel(command.model);
  if (!model) return std::unexpected(model.error());
  if (!(command.seconds > 0.0) || command.seconds > 3600.0)
    return Fail(kExitUsage, "--seconds: must be within (0, 3600]");
  if (command.every == 0) return Fail(kExitUsage, "--every: must be at least 1");

  std::optional<ControlSchedule> schedule;
  if (!command.inputs_path.empty()) {
    const auto text = ReadTextFile(command.inputs_path);
    if (!text) return Fail(kExitUsage, "--inputs: " + text.error().message);
    auto parsed = ControlSchedule::Parse(command.inputs_path, *text, *model);
    if (!parsed) return Fail(kExitUsage, "--inputs: " + parsed.error().message);
    schedule = std::move(*parsed);
  }
  const auto trim = aircraft::TrimF16(*model, command.trim);
  if (!trim) return Fail(kExitFailure, trim.error().message);

  std::ofstream csv(command.out_path);
  if (!csv) return Fail(kExitFailure, "--out: cannot write " + command.out_path);
  WriteHeader(csv, command.textbook_units, command.actuators);

  const auto steps = static_cast<std::uint64_t>(std::llround(command.seconds / dynamics::kStepSeconds));
  aircraft::F16State state = trim->state;
  FlightSummary summary;
  if (command.actuators) aircraft::InitialiseF16FlightControl(*model, trim->controls, state);
  for (std::uint64_t tick = 0;; ++tick) {
    // Without actuators the file's surfaces drive the model directly; with them they are
    // the actuators' commands, and the actuators' present positions drive the model.
    const aircraft::F16Controls commanded = schedule ? schedule->At(tick, trim->controls) : trim->controls;
    aircraft::F16Controls controls = commanded;
    if (command.actuators)
      controls = {commanded.throttle, state.surface_rad.x(), state.surface_rad.y(), state.surface_rad.z()};
    const aircraft::F16Evaluation e = aircraft::EvaluateF16(*model, state, controls);
    summary.Add(e.air.airspeed_mps, e.altitude_m, RadToDeg(e.air.alpha_rad), e.load_factor_g.z());
    if (tick % command.every == 0 || tick == steps) {
      // Seconds come from the tick counter, never from accumulation.
      WriteRow(csv, command.textbook_units, static_cast<double>(tick) * dynamics::kStepSeconds, *model, state,
               controls, command.actuators ? &commanded : nullptr);
      ++summary.rows;
    }
    if (tick == steps) break;
    if (auto stepped = aircraft::StepF16(*model, controls, dynamics::kStepSeconds, state); !stepped)
      return Fail(kExitFailure, fmt::format("step at t = {:.3f} s: {}", tick * dynamics::kStepSeconds,
                                            Describe(stepped.error())));
    if (command.actuators)
      aircraft::StepF16Actuators(*model, math::Vec3(commanded.elevator_rad, commanded.aileron_rad, commanded.rudder_rad),
                                 state);
    if (state.envelope_flags != 0) ++summary.outside_steps;
  }
  csv.close();
  if (!csv) return Fail(kExitFailure, "--out: writing " + command.out_path + " failed");

  fmt::print(out, "# F-16 flight, {} constants, xcg {:.3f}\n", ConstantsName(command.model.constants), command.model.xcg);
  fmt::print(out, "trim          {:.1f} ft/s at {:.0f} ft: alpha {:.3f} deg, elevator {:.3f} deg, throttle {:.4f}\n",
             MetresToFeet(command.trim.airspeed_mps), MetresToFeet(command.trim.altitude_m), RadToDeg(trim->alpha_rad),
             RadToDeg(trim->controls.elevator_rad), trim->controls.throttle);
  summary.steps = steps;
  summary.inputs = (schedule ? fmt::format("{} rows from {}", schedule->RowCount(), command.inputs_path)
                             : std::string("trim controls held")) +
                   (command.actuators ? ", through the actuators" : "");
  summary.final_body = state.body;
  summary.out_path = command.out_path;
  PrintFlightSummary(summary, out);
  return {};
}

CommandResult RunManeuver(const ManeuverCommand& command, std::ostream& out) {
  if (command.list) {
    for (const ManeuverDefinition& m : PaperManeuvers())
      fmt::print(out, "{:<13} [{}] {}\n", m.name, kPaperManeuverTypes, m.description);
    fmt::print(out, "{:<13} [{}] stick inputs from a file (time_s,stick_roll,stick_pitch,stick_yaw,throttle); "
                    "rate commands (time_s,p_deg_s,q_deg_s,r_deg_s,throttle) [{}] only\n",
               "--commands", vehicle::VehicleNames(), kPaperManeuverTypes);
    return {};
  }
  auto model = LoadModel(command.model);
  if (!model) return std::unexpected(model.error());
  if (command.every == 0) return Fail(kExitUsage, "--every: must be at least 1");
  std::optional<ManeuverDefinition> from_file;
  const ManeuverDefinition* definition = nullptr;
  if (!command.commands_path.empty()) {
    const auto text = ReadTextFile(command.commands_path);
    if (!text) return Fail(kExitUsage, "--commands: " + text.error().message);
    auto parsed = ManeuverFromCsv(*model, command.commands_path, *text, command.trim);
    if (!parsed) return Fail(kExitUsage, "--commands: " + parsed.error().message);
    from_file = std::move(*parsed);
    definition = &*from_file;
  } else {
    definition = FindManeuver(command.name);
    if (!definition)
      return Fail(kExitUsage, "maneuver: unknown name '" + command.name + "' (--list shows roll, pitch, yaw, figure-eight)");
  }
  const auto record = FlyManeuver(*model, *definition);
  if (!record) return Fail(kExitFailure, record.error().message);

  const std::string name = command.commands_path.empty()
                               ? definition->name
                               : std::filesystem::path(command.commands_path).stem().string();
  const auto csv = WriteManeuverCsv(*model, *record, command.out_dir, name, command.every);
  if (!csv) return Fail(kExitFailure, "--out: " + csv.error().message);
  fmt::print(out, "# F-16 manoeuvre '{}', {} constants, xcg {:.3f}\n", name, ConstantsName(command.model.constants),
             command.model.xcg);
  fmt::print(out, "{}\n", definition->description);
  fmt::print(out, "trim             {:.1f} ft/s at {:.0f} ft: alpha {:.3f} deg, elevator {:.3f} deg, throttle {:.4f}\n",
             MetresToFeet(definition->trim.airspeed_mps), MetresToFeet(definition->trim.altitude_m),
             RadToDeg(record->trim.alpha_rad), RadToDeg(record->trim.controls.elevator_rad),
             record->trim.controls.throttle);
  PrintMetrics(ComputeMetrics(*model, *record), out);
  fmt::print(out, "wrote            {}\n", csv->string());
  if (command.plots) {
    if (auto plotted = PlotManeuver(*record, *csv, command.out_dir, name, "F-16 " + name); !plotted)
      return Fail(kExitFailure, plotted.error().message);
    fmt::print(out, "figures          {0}_path.png {0}_rates.png {0}_surfaces.png {0}_air.png in {1}\n", name,
               command.out_dir);
  }
  return {};
}

}  // namespace sortie::tools
