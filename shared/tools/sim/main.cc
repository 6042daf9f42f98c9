// sortie-sim: trim, check and fly Sortie's aircraft models from the command line.
// Argument parsing only; the work is in commands.cc.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "shared/common/command_line.h"

#include "shared/tables/csv_table.h"
#include "shared/tools/sim/commands.h"
#include "shared/tools/sim/quantity.h"

namespace {

using sortie::tools::Dimension;

// Adds an option whose value carries a unit suffix; it is parsed into SI during argument
// parsing, so a bad value is reported with the option's name like any other error.
CLI::Option* AddQuantity(CLI::App* app, const std::string& name, double& si_value, Dimension dimension,
                         const std::string& description) {
  return app->add_option_function<std::string>(
      name,
      [&si_value, dimension, name](const std::string& text) {
        const auto value = sortie::tools::ParseQuantity(text, dimension);
        if (!value) throw CLI::ValidationError(name, value.error());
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

// Options every subcommand shares: aircraft type, constant convention, c.g., data.
void AddModelOptions(CLI::App* app, sortie::tools::ModelChoice& model) {
  app->add_option("--aircraft", "aircraft type")->check(CLI::IsMember({"f16"}))->default_val("f16");
  app->add_option_function<std::string>(
         "--constants",
         [&model](const std::string& name) {
           model.constants = name == "textbook" ? sortie::aircraft::F16Constants::kTextbook
                                                : sortie::aircraft::F16Constants::kExact;
         },
         "exact: the exact mass properties (default, for flight); textbook: the rounded constants of "
         "the reference program, which reproduce the published check numbers")
      ->check(CLI::IsMember({"exact", "textbook"}));
  app->add_option("--xcg", model.xcg, "c.g. position, fraction of the mean chord, positive aft")
      ->default_val(0.35);
  app->add_option("--data", model.data_dir,
                  "directory with the F-16 data files to use instead of the copy built into the binary");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sortie-sim: trim, check and fly Sortie's aircraft models.\n"
               "Values with units take a suffix, e.g. 502ft/s, 1000ft, 20deg, 5deg/s."};
  app.require_subcommand(1);

  // trim
  sortie::tools::TrimCommand trim;
  double turn_rate = 0.0, pitch_rate = 0.0;
  CLI::App* trim_app = app.add_subcommand("trim", "solve a steady flight condition and print it");
  AddModelOptions(trim_app, trim.model);
  AddQuantity(trim_app, "--airspeed", trim.request.airspeed_mps, Dimension::kSpeed, "true airspeed")->required();
  AddQuantity(trim_app, "--altitude", trim.request.altitude_m, Dimension::kLength, "altitude above sea level")
      ->required();
  AddQuantity(trim_app, "--gamma", trim.request.flight_path_angle_rad, Dimension::kAngle,
              "flight-path angle of straight flight (default 0: level)");
  auto* turn = AddQuantity(trim_app, "--turn-rate", turn_rate, Dimension::kAngularRate,
                           "trim a level coordinated turn at this heading rate (positive right)");
  auto* pull = AddQuantity(trim_app, "--pitch-rate", pitch_rate, Dimension::kAngularRate,
                           "trim the bottom of a steady pull-up at this pitch rate");
  turn->excludes(pull);

  // derivatives
  sortie::tools::DerivativesCommand derivatives;
  CLI::App* derivatives_app =
      app.add_subcommand("derivatives", "print the 13 state derivatives of the textbook form, for checking");
  AddModelOptions(derivatives_app, derivatives.model);
  derivatives_app->add_flag("--textbook-units", derivatives.textbook_units,
                            "state in ft, rad, percent and controls in degrees (else SI: m, rad, rad)");
  AddNumberList(derivatives_app, "--state", derivatives.state,
                "VT,alpha,beta,phi,theta,psi,p,q,r,north,east,alt,power")
      ->required();
  AddNumberList(derivatives_app, "--controls", derivatives.controls, "throttle,elevator,aileron,rudder")
      ->required();

  // fly
  sortie::tools::FlyCommand fly;
  CLI::App* fly_app = app.add_subcommand(
      "fly", "trim straight and level (heading north, at the origin), then fly open-loop control histories");
  AddModelOptions(fly_app, fly.model);
  AddQuantity(fly_app, "--trim-airspeed", fly.trim.airspeed_mps, Dimension::kSpeed, "trim true airspeed")
      ->required();
  AddQuantity(fly_app, "--trim-altitude", fly.trim.altitude_m, Dimension::kLength, "trim altitude")->required();
  fly_app->add_option("--inputs", fly.inputs_path,
                      "CSV time_s,throttle,elevator_deg,aileron_deg,rudder_deg; each row applies from its time "
                      "until the next; an empty cell means the trim value (default: hold the trim)");
  fly_app->add_option("--seconds", fly.seconds, "flight time")->default_val(10.0);
  fly_app->add_option("--every", fly.every, "write a row every N steps of 1 ms (and at t = 0)")->default_val(10);
  fly_app->add_option("--out", fly.out_path, "trajectory CSV to write")->required();
  fly_app->add_flag("--textbook-units", fly.textbook_units,
                    "state columns VT,alpha,beta,phi,theta,psi,p,q,r,north,east,alt,power in textbook units");
  fly_app->add_flag("--actuators", fly.actuators,
                    "pass the file's surface values through the actuator models (20.2 rad/s lag, rate and position "
                    "limits) as commands; the trajectory then shows commands and actual positions");

  // maneuver
  sortie::tools::ManeuverCommand maneuver;
  maneuver.trim.airspeed_mps = 800.0 * 0.3048;
  maneuver.trim.altitude_m = 10000.0 * 0.3048;
  CLI::App* maneuver_app = app.add_subcommand(
      "maneuver", "fly one of the F-16 paper's closed-loop manoeuvres (or a command file) and plot it");
  AddModelOptions(maneuver_app, maneuver.model);
  maneuver_app->add_option("name", maneuver.name, "roll, pitch, yaw or figure-eight");
  maneuver_app->add_flag("--list", maneuver.list, "list the manoeuvres and what each shows");
  auto* commands_option = maneuver_app->add_option(
      "--commands", maneuver.commands_path,
      "CSV of rate commands (time_s,p_deg_s,q_deg_s,r_deg_s,throttle) or stick inputs "
      "(time_s,stick_roll,stick_pitch,stick_yaw,throttle), each row held until the next");
  AddQuantity(maneuver_app, "--trim-airspeed", maneuver.trim.airspeed_mps, Dimension::kSpeed,
              "initial trim airspeed for --commands (default 800ft/s)");
  AddQuantity(maneuver_app, "--trim-altitude", maneuver.trim.altitude_m, Dimension::kLength,
              "initial trim altitude for --commands (default 10000ft)");
  maneuver_app->add_option("--out", maneuver.out_dir, "directory for the CSV and the figures")->default_val("out");
  maneuver_app->add_option("--every", maneuver.every, "write a CSV row every N steps of 1 ms")->default_val(10);
  maneuver_app->add_flag("!--no-plots", maneuver.plots, "write the CSV only, no figures");
  commands_option->excludes(maneuver_app->get_option("name"));

  if (auto exit_code = sortie::ParseCommandLine(app, argc, argv, "sortie-sim")) return *exit_code;

  sortie::tools::CommandResult result;
  if (trim_app->parsed()) {
    using sortie::aircraft::F16TrimKind;
    if (turn->count() > 0) {
      trim.request.kind = F16TrimKind::kCoordinatedTurn;
      trim.request.turn_rate_radps = turn_rate;
    } else if (pull->count() > 0) {
      trim.request.kind = F16TrimKind::kPullUp;
      trim.request.pitch_rate_radps = pitch_rate;
    }
    result = sortie::tools::RunTrim(trim, std::cout);
  } else if (derivatives_app->parsed()) {
    result = sortie::tools::RunDerivatives(derivatives, std::cout);
  } else if (fly_app->parsed()) {
    result = sortie::tools::RunFly(fly, std::cout);
  } else if (maneuver_app->parsed()) {
    if (!maneuver.list && maneuver.name.empty() && maneuver.commands_path.empty()) {
      std::cerr << "sortie-sim: maneuver: give a name (roll, pitch, yaw, figure-eight), --commands FILE or --list\n";
      return sortie::tools::kExitUsage;
    }
    result = sortie::tools::RunManeuver(maneuver, std::cout);
  }
  if (!result) {
    std::cerr << "sortie-sim: " << result.error().message << "\n";
    return result.error().exit_code;
  }
  return 0;
}
