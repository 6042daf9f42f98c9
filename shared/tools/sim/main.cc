// sortie-sim: trim, check and fly Sortie's aircraft models from the command line.
// Argument parsing only; the work is in commands.cc (the F-16), c172_commands.cc and
// c172_performance_command.cc (the Cessna 172).
#include <cmath>
#include <iostream>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "shared/common/command_line.h"
#include "shared/math/units.h"

#include "shared/tables/csv_table.h"
#include "shared/tools/sim/c172_commands.h"
#include "shared/tools/sim/c172_performance_command.h"
#include "shared/tools/sim/commands.h"
#include "shared/tools/sim/maneuver.h"
#include "shared/tools/sim/quantity.h"
#include "shared/vehicle/registry.h"

namespace {

using sortie::tools::Dimension;

constexpr std::string_view kF16 = sortie::vehicle::F16Vehicle::kInfo.name;
constexpr std::string_view kC172 = sortie::vehicle::C172Vehicle::kInfo.name;

// Adds an option whose value carries a unit suffix; it is parsed into SI during argument
// parsing, so a bad value is reported with the option's name like any other error.
CLI::Option* AddQuantity(CLI::App* app, const std::string& name, double& si_value, Dimension dimension,
                         const std::string& description) {
  // Errors name the option by its first name ("--gamma" of "--gamma,--flight-path-angle").
  return app->add_option_function<std::string>(
      name,
      [&si_value, dimension, shown = name.substr(0, name.find(','))](const std::string& text) {
        const auto value = sortie::tools::ParseQuantity(text, dimension);
        if (!value) throw CLI::ValidationError(shown, value.error());
        si_value = *value;
      },
      description + " (" + std::string(sortie::tools::UnitsOf(dimension)) + ")");
}

// Adds a comma-separated list of exactly `count` plain numbers.
template <size_t kCount>
CLI::Option* AddNumberList(CLI::App* app, const std::string& name, std::array<double, kCount>& values,
                           const std::string& description) {
  return app->add_option_function<std::string>(
      name,
      [&values, name](const std::string& text) {
        const auto lines = sortie::tables::SplitCsv(text);
        const std::vector<std::string_view> fields =
            lines.empty() ? std::vector<std::string_view>{} : lines.front().fields;
        if (fields.size() != kCount)
          throw CLI::ValidationError(name, "expected " + std::to_string(kCount) + " comma-separated numbers, got " +
                                               std::to_string(fields.size()));
        for (size_t i = 0; i < kCount; ++i) {
          const auto value = sortie::tools::ParseQuantity(fields[i], Dimension::kDimensionless);
          if (!value) throw CLI::ValidationError(name, "value " + std::to_string(i + 1) + ": " + value.error());
          values[i] = *value;
        }
      },
      description);
}

// --aircraft: one of the registered types (shared/vehicle/registry.h).
CLI::Option* AddAircraft(CLI::App* app, std::string& aircraft, std::string_view default_type) {
  return app
      ->add_option("--aircraft", aircraft, "aircraft type: " + sortie::vehicle::VehicleNames())
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            if (sortie::vehicle::FindVehicleByName(name)) return {};
            return "unknown type '" + name + "' (known: " + sortie::vehicle::VehicleNames() + ")";
          },
          "TYPE"))
      ->default_val(std::string(default_type));
}

// An option only some types take. Given with another type it is an error naming the
// option and the type, never ignored.
struct TypeOption {
  CLI::Option* option;
  std::string name;  // as typed, "--xcg"
  std::string_view type;
};

std::optional<std::string> OptionOfAnotherType(std::string_view command, std::span<const TypeOption> options,
                                               std::string_view aircraft) {
  for (const TypeOption& o : options)
    if (o.option->count() > 0 && o.type != aircraft)
      return fmt::format("{}: {} applies to the {} only, not to the {}", command, o.name, o.type, aircraft);
  return std::nullopt;
}

// The F-16's model options (constant convention, c.g., data), each marked as the F-16's.
void AddF16ModelOptions(CLI::App* app, sortie::tools::ModelChoice& model, std::vector<TypeOption>& typed) {
  auto* constants = app->add_option_function<std::string>(
                           "--constants",
                           [&model](const std::string& name) {
                             model.constants = name == "textbook" ? sortie::aircraft::F16Constants::kTextbook
                                                                  : sortie::aircraft::F16Constants::kExact;
                           },
                           "f16: exact: the exact mass properties (default, for flight); textbook: the rounded "
                           "constants of the reference program, which reproduce the published check numbers")
                        ->check(CLI::IsMember({"exact", "textbook"}));
  auto* xcg = app->add_option("--xcg", model.xcg, "f16: c.g. position, fraction of the mean chord, positive aft")
                  ->default_val(0.35);
  auto* data = app->add_option("--data", model.data_dir,
                               "f16: directory with the F-16 data files to use instead of the copy built into the "
                               "binary");
  typed.push_back({constants, "--constants", kF16});
  typed.push_back({xcg, "--xcg", kF16});
  typed.push_back({data, "--data", kF16});
}

// --flaps: a detent of the C172's flap lever, given as an angle.
CLI::Option* AddFlapDetent(CLI::App* app, std::uint32_t& detent, const std::string& description) {
  return app->add_option_function<std::string>(
      "--flaps",
      [&detent](const std::string& text) {
        const auto value = sortie::tools::ParseQuantity(text, Dimension::kAngle);
        if (!value) throw CLI::ValidationError("--flaps", value.error());
        const double steps = *value / (10.0 * sortie::units::kRadiansPerDegree);
        if (std::fabs(steps - std::round(steps)) > 1e-6 || steps < -0.5 || steps > 3.5)
          throw CLI::ValidationError("--flaps", "'" + text + "' is not a detent (0, 10, 20 or 30deg)");
        detent = static_cast<std::uint32_t>(std::lround(steps));
      },
      description + " (deg, rad)");
}

// The C172's model and flap options, each marked as the C172's.
struct C172Options {
  double weight_kg = 0.0;
  CLI::Option* weight = nullptr;
  std::uint32_t flap_detent = 0;

  void Add(CLI::App* app, std::vector<TypeOption>& typed) {
    weight = AddQuantity(app, "--weight", weight_kg, Dimension::kMass, "c172: take-off weight (default 2300lb)");
    auto* flaps = AddFlapDetent(app, flap_detent, "c172: flap setting 0, 10, 20 or 30deg (default 0deg)");
    typed.push_back({weight, "--weight", kC172});
    typed.push_back({flaps, "--flaps", kC172});
  }
  std::optional<double> Mass() const { return weight->count() > 0 ? std::optional(weight_kg) : std::nullopt; }
};

}  // namespace

int main(int argc, char** argv) {
  using sortie::tools::kExitUsage;
  CLI::App app{"sortie-sim: trim, check and fly Sortie's aircraft models (" + sortie::vehicle::VehicleNames() +
               ").\nValues with units take a suffix, e.g. 502ft/s, 90kt, 1000ft, 20deg, 5deg/s, 2000lb.\n"
               "Options marked f16: or c172: apply to that type only; given with another they are an error."};
  app.require_subcommand(1);
  const std::string_view default_type = sortie::vehicle::InfoOf(0).name;

  // trim
  sortie::tools::TrimCommand trim;
  std::string trim_aircraft;
  std::vector<TypeOption> trim_typed;
  C172Options trim_c172;
  double turn_rate = 0.0, pitch_rate = 0.0, climb_throttle = 0.0;
  CLI::App* trim_app = app.add_subcommand("trim", "solve a steady flight condition and print it");
  AddAircraft(trim_app, trim_aircraft, default_type);
  AddF16ModelOptions(trim_app, trim.model, trim_typed);
  trim_c172.Add(trim_app, trim_typed);
  AddQuantity(trim_app, "--airspeed", trim.request.airspeed_mps, Dimension::kSpeed, "true airspeed")->required();
  AddQuantity(trim_app, "--altitude", trim.request.altitude_m, Dimension::kLength, "altitude above sea level")
      ->required();
  AddQuantity(trim_app, "--gamma,--flight-path-angle", trim.request.flight_path_angle_rad, Dimension::kAngle,
              "flight-path angle of straight flight (default 0: level)");
  auto* turn = AddQuantity(trim_app, "--turn-rate", turn_rate, Dimension::kAngularRate,
                           "f16: trim a level coordinated turn at this heading rate (positive right)");
  auto* pull = AddQuantity(trim_app, "--pitch-rate", pitch_rate, Dimension::kAngularRate,
                           "f16: trim the bottom of a steady pull-up at this pitch rate");
  turn->excludes(pull);
  auto* sideslip =
      trim_app
          ->add_option_function<std::string>(
              "--sideslip",
              [&trim](const std::string& mode) {
                trim.request.sideslip = mode == "zero" ? sortie::aircraft::F16TrimSideslip::kZero
                                                       : sortie::aircraft::F16TrimSideslip::kFree;
              },
              "f16: turn and pull-up: free (default) solves the sideslip as the reference does (a turn's bank from "
              "its turn-coordination constraint, a pull-up balanced on all axes); zero holds it at zero (a turn "
              "solves its bank, a pull-up balances only the longitudinal axes)")
          ->check(CLI::IsMember({"free", "zero"}));
  auto* unbounded = trim_app->add_flag(
      "--unbounded-throttle", trim.request.unbounded_throttle,
      "f16: let the throttle exceed its 0..1 travel, as the reference's trim does (its 0.3 rad/s pull-up at 502 ft/s "
      "needs 1.023); such a trim can be printed but not flown");
  auto* throttle = trim_app
                       ->add_option("--throttle", climb_throttle,
                                    "c172: trim a steady climb (or descent) at this throttle, 0..1, solving the "
                                    "flight-path angle (1: the best climb at --airspeed)")
                       ->check(CLI::Range(0.0, 1.0));
  trim_typed.push_back({turn, "--turn-rate", kF16});
  trim_typed.push_back({pull, "--pitch-rate", kF16});
  trim_typed.push_back({sideslip, "--sideslip", kF16});
  trim_typed.push_back({unbounded, "--unbounded-throttle", kF16});
  trim_typed.push_back({throttle, "--throttle", kC172});
  CLI::Option* trim_gamma = trim_app->get_option("--gamma");

  // derivatives
  sortie::tools::DerivativesCommand derivatives;
  std::string derivatives_aircraft;
  std::vector<TypeOption> derivatives_typed;
  CLI::App* derivatives_app = app.add_subcommand(
      "derivatives", "print the 13 state derivatives of the textbook form, for checking (f16 only)");
  AddAircraft(derivatives_app, derivatives_aircraft, default_type);
  AddF16ModelOptions(derivatives_app, derivatives.model, derivatives_typed);
  derivatives_app->add_flag("--textbook-units", derivatives.textbook_units,
                            "state in ft, rad, percent and controls in degrees (else SI: m, rad, rad)");
  AddNumberList(derivatives_app, "--state", derivatives.state,
                "VT,alpha,beta,phi,theta,psi,p,q,r,north,east,alt,power")
      ->required();
  AddNumberList(derivatives_app, "--controls", derivatives.controls, "throttle,elevator,aileron,rudder")
      ->required();

  // fly
  sortie::tools::FlyCommand fly;
  std::string fly_aircraft;
  std::vector<TypeOption> fly_typed;
  C172Options fly_c172;
  CLI::App* fly_app = app.add_subcommand(
      "fly", "trim straight and level (heading north, at the origin), then fly open-loop control histories");
  AddAircraft(fly_app, fly_aircraft, default_type);
  AddF16ModelOptions(fly_app, fly.model, fly_typed);
  fly_c172.Add(fly_app, fly_typed);
  AddQuantity(fly_app, "--trim-airspeed", fly.trim.airspeed_mps, Dimension::kSpeed, "trim true airspeed")
      ->required();
  AddQuantity(fly_app, "--trim-altitude", fly.trim.altitude_m, Dimension::kLength, "trim altitude")->required();
  fly_app->add_option(
      "--inputs", fly.inputs_path,
      "CSV time_s,throttle,elevator_deg,aileron_deg,rudder_deg; each row applies from its time until the next; an "
      "empty cell means the trim value (default: hold the trim). The surfaces are positions (positive trailing edge "
      "down, the rudder's left), within the type's travel; for the c172 the elevator -28..23 deg, the left aileron "
      "-20..15 deg, the rudder +-16 deg, the bare airframe flown with its flaps at the trim's setting");
  fly_app->add_option("--seconds", fly.seconds, "flight time")->default_val(10.0);
  fly_app->add_option("--every", fly.every, "write a row every N steps of 1 ms (and at t = 0)")->default_val(10);
  fly_app->add_option("--out", fly.out_path,
                      "trajectory CSV to write: time, state, controls, air data (the c172's: time_s, its state list "
                      "with vectors as name.x,.y,.z, the inputs as input_throttle,..., then airspeed_mps,alpha_deg,...,nz_g,status)")
      ->required();
  auto* textbook = fly_app->add_flag(
      "--textbook-units", fly.textbook_units,
      "f16: state columns VT,alpha,beta,phi,theta,psi,p,q,r,north,east,alt,power in textbook units");
  auto* actuators = fly_app->add_flag(
      "--actuators", fly.actuators,
      "f16: pass the file's surface values through the actuator models (20.2 rad/s lag, rate and position limits) as "
      "commands; the trajectory then shows commands and actual positions");
  fly_typed.push_back({textbook, "--textbook-units", kF16});
  fly_typed.push_back({actuators, "--actuators", kF16});

  // maneuver
  sortie::tools::ManeuverCommand maneuver;
  std::string maneuver_aircraft;
  std::vector<TypeOption> maneuver_typed;
  C172Options maneuver_c172;
  std::string control_mode = "normal";
  maneuver.trim.airspeed_mps = 800.0 * 0.3048;
  maneuver.trim.altitude_m = 10000.0 * 0.3048;
  CLI::App* maneuver_app = app.add_subcommand(
      "maneuver", "fly one of the F-16 paper's closed-loop manoeuvres, or a command file through a type's tick");
  AddAircraft(maneuver_app, maneuver_aircraft, default_type);
  AddF16ModelOptions(maneuver_app, maneuver.model, maneuver_typed);
  maneuver_c172.Add(maneuver_app, maneuver_typed);
  maneuver_app->add_option("name", maneuver.name, "f16: roll, pitch, yaw or figure-eight");
  maneuver_app->add_flag("--list", maneuver.list, "list the manoeuvres, the types each serves and what each shows");
  auto* commands_option = maneuver_app->add_option(
      "--commands", maneuver.commands_path,
      "CSV of stick inputs (time_s,stick_roll,stick_pitch,stick_yaw,throttle; -1..1, throttle 0..1, empty: the "
      "trim's) for any type, or of rate commands (time_s,p_deg_s,q_deg_s,r_deg_s,throttle) for the f16; each row "
      "held until the next, the flight ending 1 s after the last");
  auto* maneuver_airspeed =
      AddQuantity(maneuver_app, "--trim-airspeed", maneuver.trim.airspeed_mps, Dimension::kSpeed,
                  "initial trim airspeed for --commands (default 800ft/s for the f16, 90kt for the c172)");
  auto* maneuver_altitude =
      AddQuantity(maneuver_app, "--trim-altitude", maneuver.trim.altitude_m, Dimension::kLength,
                  "initial trim altitude for --commands (default 10000ft for the f16, 3000ft for the c172)");
  auto* mode = maneuver_app
                   ->add_option("--control-mode", control_mode,
                                "c172: normal (mechanical controls, default) or assisted (the beginner's rate "
                                "command)")
                   ->check(CLI::IsMember({"normal", "assisted"}));
  maneuver_app->add_option("--out", maneuver.out_dir, "directory for the CSV and the figures")->default_val("out");
  maneuver_app->add_option("--every", maneuver.every, "write a CSV row every N steps of 1 ms")->default_val(10);
  maneuver_app->add_flag("!--no-plots", maneuver.plots, "write the CSV only, no figures (the c172 draws none)");
  commands_option->excludes(maneuver_app->get_option("name"));
  maneuver_typed.push_back({mode, "--control-mode", kC172});

  // performance (the C172's handbook figures)
  sortie::tools::PerformanceCommand performance;
  CLI::App* performance_app = app.add_subcommand(
      "performance",
      "compute a type's handbook figures from its model: stall, best climb, cruise, take-off roll (c172 only)");
  AddAircraft(performance_app, performance.aircraft, kC172);
  double weight_kg = 0.0, performance_altitude_m = 0.0;
  auto* weight = AddQuantity(performance_app, "--weight", weight_kg, Dimension::kMass,
                             "take-off weight (default the data's 2300lb)");
  AddFlapDetent(performance_app, performance.flap_detent,
                "flap setting for the stall, climb and take-off: 0, 10, 20 or 30deg (default 0deg)");
  auto* performance_altitude = AddQuantity(performance_app, "--altitude", performance_altitude_m, Dimension::kLength,
                                           "fly every figure at this altitude (default: each figure's handbook "
                                           "condition: take-off and climb at sea level, cruise at 8000ft, the stall "
                                           "at 1000m)");
  performance_app->add_option("--figure", performance.figure, "which figure (default all)")
      ->check(CLI::IsMember({"all", "stall", "climb", "cruise", "takeoff"}))
      ->default_val("all");

  if (auto exit_code = sortie::ParseCommandLine(app, argc, argv, "sortie-sim")) return *exit_code;

  // Bad usage found after parsing: one line, exit 2.
  const auto usage = [](const std::string& message) {
    std::cerr << "sortie-sim: " << message << "\n";
    return kExitUsage;
  };
  sortie::tools::CommandResult result;
  if (trim_app->parsed()) {
    if (auto misplaced = OptionOfAnotherType("trim", trim_typed, trim_aircraft)) return usage(*misplaced);
    if (trim_aircraft == kC172) {
      sortie::tools::C172TrimCommand c172;
      c172.mass_kg = trim_c172.Mass();
      c172.request.airspeed_mps = trim.request.airspeed_mps;
      c172.request.altitude_m = trim.request.altitude_m;
      c172.request.flap_detent = trim_c172.flap_detent;
      if (throttle->count() > 0) {
        if (trim_gamma->count() > 0)
          return usage("trim: --throttle solves the flight-path angle; give --throttle or --gamma, not both");
        c172.request.kind = sortie::aircraft::C172TrimKind::kSteadyClimb;
        c172.request.throttle = climb_throttle;
      } else {
        c172.request.flight_path_angle_rad = trim.request.flight_path_angle_rad;
      }
      result = sortie::tools::RunC172Trim(c172, std::cout);
    } else {
      using sortie::aircraft::F16TrimKind;
      if (turn->count() > 0) {
        trim.request.kind = F16TrimKind::kCoordinatedTurn;
        trim.request.turn_rate_radps = turn_rate;
      } else if (pull->count() > 0) {
        trim.request.kind = F16TrimKind::kPullUp;
        trim.request.pitch_rate_radps = pitch_rate;
      }
      result = sortie::tools::RunTrim(trim, std::cout);
    }
  } else if (derivatives_app->parsed()) {
    if (derivatives_aircraft != kF16)
      return usage("derivatives: the 13-state textbook derivatives are the f16's; there are none for the " +
                   derivatives_aircraft);
    result = sortie::tools::RunDerivatives(derivatives, std::cout);
  } else if (fly_app->parsed()) {
    if (auto misplaced = OptionOfAnotherType("fly", fly_typed, fly_aircraft)) return usage(*misplaced);
    if (fly_aircraft == kC172) {
      sortie::tools::C172FlyCommand c172;
      c172.mass_kg = fly_c172.Mass();
      c172.trim.airspeed_mps = fly.trim.airspeed_mps;
      c172.trim.altitude_m = fly.trim.altitude_m;
      c172.trim.flap_detent = fly_c172.flap_detent;
      c172.inputs_path = fly.inputs_path;
      c172.seconds = fly.seconds;
      c172.every = fly.every;
      c172.out_path = fly.out_path;
      result = sortie::tools::RunC172Fly(c172, std::cout);
    } else {
      result = sortie::tools::RunFly(fly, std::cout);
    }
  } else if (performance_app->parsed()) {
    if (performance.aircraft != kC172)
      return usage("performance: the handbook figures are computed for the c172 only, not the " +
                   performance.aircraft);
    if (weight->count() > 0) performance.mass_kg = weight_kg;
    if (performance_altitude->count() > 0) performance.altitude_m = performance_altitude_m;
    result = sortie::tools::RunPerformance(performance, std::cout);
  } else if (maneuver_app->parsed()) {
    if (auto misplaced = OptionOfAnotherType("maneuver", maneuver_typed, maneuver_aircraft)) return usage(*misplaced);
    if (!maneuver.list && maneuver.name.empty() && maneuver.commands_path.empty())
      return usage("maneuver: give a name (roll, pitch, yaw, figure-eight), --commands FILE or --list");
    if (maneuver_aircraft == kC172 && !maneuver.list) {
      if (!maneuver.name.empty())
        return usage("maneuver: '" + maneuver.name + "' is a rate-command manoeuvre for the " +
                     std::string(sortie::tools::kPaperManeuverTypes) +
                     " only; fly the c172 with --commands FILE of stick inputs");
      sortie::tools::C172ManeuverCommand c172;
      c172.mass_kg = maneuver_c172.Mass();
      c172.trim.airspeed_mps = maneuver_airspeed->count() > 0 ? maneuver.trim.airspeed_mps
                                                              : 90.0 * sortie::units::kMetresPerSecondPerKnot;
      c172.trim.altitude_m =
          maneuver_altitude->count() > 0 ? maneuver.trim.altitude_m : sortie::units::FeetToMetres(3000.0);
      c172.trim.flap_detent = maneuver_c172.flap_detent;
      c172.commands_path = maneuver.commands_path;
      c172.out_dir = maneuver.out_dir;
      c172.every = maneuver.every;
      c172.mode = control_mode == "assisted" ? sortie::control::ControlMode::kAssisted
                                             : sortie::control::ControlMode::kNormal;
      result = sortie::tools::RunC172Maneuver(c172, std::cout);
    } else {
      result = sortie::tools::RunManeuver(maneuver, std::cout);
    }
  }
  if (!result) {
    std::cerr << "sortie-sim: " << result.error().message << "\n";
    return result.error().exit_code;
  }
  return 0;
}
