#include "shared/tools/sim/c172_performance_command.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "shared/aircraft/c172/c172_model.h"
#include "shared/aircraft/c172/c172_performance.h"
#include "shared/math/units.h"

namespace sortie::tools {
namespace {

constexpr double kKnot = units::kMetresPerSecondPerKnot;
constexpr double kPoundsPerKilogram = 1.0 / 0.45359237;
// The handbook's conditions for each figure (172N POH, performance specifications):
// take-off and climb at sea level, cruise at 8,000 ft; the stall speed (calibrated,
// nearly independent of height) is flown at 1,000 m, clear of ground effect.
constexpr double kStallAltitudeM = 1000.0;
constexpr double kCruiseAltitudeFt = 8000.0;
constexpr double kCruisePowerFraction = 0.75;
// Rotation at 55 KIAS (the 172N checklist's normal take-off), flown as calibrated.
constexpr double kRotationKcas = 55.0;

std::unexpected<CommandError> Fail(int code, std::string message) {
  return std::unexpected(CommandError{code, std::move(message)});
}

}  // namespace

CommandResult RunPerformance(const PerformanceCommand& command, std::ostream& out) {
  aircraft::C172Options options;
  if (command.mass_kg) options.mass_kg = *command.mass_kg;
  const auto model = aircraft::MakeEmbeddedC172Model(options);
  if (!model) return Fail(kExitUsage, "--weight: " + model.error().message);
  const bool all = command.figure == "all";
  const double flaps_deg = 10.0 * command.flap_detent;
  fmt::print(
      out,
      "# Cessna 172 performance, {:.0f} lb ({:.1f} kg), flaps {:.0f} deg, standard day, no wind\n",
      model->mass.mass_kg * kPoundsPerKilogram, model->mass.mass_kg, flaps_deg);

  if (all || command.figure == "stall") {
    const double altitude = command.altitude_m.value_or(kStallAltitudeM);
    const auto stall = aircraft::C172StallSpeed(*model, command.flap_detent, altitude);
    if (!stall) return Fail(kExitFailure, "stall: " + stall.error().message);
    fmt::print(out,
               "stall speed        {:6.1f} KCAS  ({:.1f} KTAS at {:.0f} ft; 1 kt/s holding "
               "altitude; alpha {:.1f} deg, "
               "elevator {:.1f} deg{})\n",
               stall->calibrated_airspeed_mps / kKnot, stall->true_airspeed_mps / kKnot,
               units::MetresToFeet(altitude), units::RadToDeg(stall->alpha_rad),
               units::RadToDeg(stall->elevator_rad),
               stall->elevator_rad <= model->elevator_min_rad ? ", at its stop" : "");
  }
  if (all || command.figure == "climb") {
    const double altitude = command.altitude_m.value_or(0.0);
    const auto climb = aircraft::C172BestRateOfClimb(*model, altitude, command.flap_detent);
    if (!climb) return Fail(kExitFailure, "climb: " + climb.error().message);
    fmt::print(out,
               "best rate of climb {:6.0f} fpm   at {:.1f} KCAS ({:.1f} KTAS), {:.0f} ft, full "
               "throttle, {:.0f} rpm\n",
               units::MetresToFeet(climb->rate_of_climb_mps) * 60.0,
               climb->best_rate_calibrated_airspeed_mps / kKnot,
               climb->best_rate_true_airspeed_mps / kKnot, units::MetresToFeet(altitude),
               climb->propeller_speed_radps * 30.0 / std::numbers::pi);
  }
  if (all || command.figure == "cruise") {
    const double altitude = command.altitude_m.value_or(units::FeetToMetres(kCruiseAltitudeFt));
    const auto cruise = aircraft::C172CruiseSpeed(*model, kCruisePowerFraction, altitude);
    if (!cruise) return Fail(kExitFailure, "cruise: " + cruise.error().message);
    fmt::print(out,
               "cruise, 75 % power {:6.1f} KTAS  at {:.0f} ft, {:.0f} rpm, throttle {:.3f}{}; full "
               "throttle: {:.1f} %, "
               "{:.1f} KTAS\n",
               cruise->true_airspeed_mps / kKnot, units::MetresToFeet(altitude),
               cruise->propeller_speed_radps * 30.0 / std::numbers::pi, cruise->throttle,
               cruise->beyond_full_throttle ? " (past full: the engine cannot make 75 % here)" : "",
               100.0 * cruise->full_throttle_power_fraction,
               cruise->full_throttle_true_airspeed_mps / kKnot);
  }
  if (all || command.figure == "takeoff") {
    const double elevation = command.altitude_m.value_or(0.0);
    const auto run =
        aircraft::C172TakeoffRoll(*model, command.flap_detent, elevation, kRotationKcas * kKnot);
    if (!run) return Fail(kExitFailure, "take-off: " + run.error().message);
    fmt::print(out,
               "take-off roll      {:6.0f} ft    ({:.0f} m) at {:.0f} ft, paved, rotating at "
               "{:.0f} KCAS, lift-off "
               "{:.1f} KCAS after {:.1f} s\n",
               units::MetresToFeet(run->ground_roll_m), run->ground_roll_m,
               units::MetresToFeet(elevation), kRotationKcas,
               run->lift_off_calibrated_airspeed_mps / kKnot, run->seconds);
  }
  return {};
}

}  // namespace sortie::tools
