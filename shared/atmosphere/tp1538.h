// The air-data model the F-16 tables were built with (subroutine ADC of the Stevens &
// Lewis program, from NASA TP-1538): a simplified standard atmosphere in which density
// follows one power law at every altitude and temperature is frozen above 35,000 ft.
// Pure functions over an immutable constant set; any thread may call them.
#pragma once

#include <algorithm>
#include <cmath>

#include "shared/math/units.h"

namespace sortie::atmosphere {

// The model's constants in the reference's own units (loaded from the F-16 data file
// model_constants.csv, group "atmosphere").
struct Tp1538Constants {
  double sea_level_density_slug_ft3 = 0.0;  // rho0
  double temperature_slope_per_ft = 0.0;    // tfac = 1 - slope * h
  double sea_level_temperature_r = 0.0;     // T0
  double stratosphere_temperature_r = 0.0;  // used for h >= stratosphere_altitude_ft
  double stratosphere_altitude_ft = 0.0;
  double density_exponent = 0.0;            // rho = rho0 * tfac^exponent
  double gamma = 0.0;                       // ratio of specific heats
  double gas_constant_ft_lbf_slug_r = 0.0;  // for the speed of sound
  double static_pressure_constant = 0.0;    // ps = constant * rho * T (output only)
};

// Air data at one flight condition, SI.
struct AirData {
  double density_kg_m3 = 0.0;
  double temperature_k = 0.0;
  double static_pressure_pa = 0.0;
  double speed_of_sound_mps = 0.0;
  double mach = 0.0;
  double dynamic_pressure_pa = 0.0;  // qbar = rho V^2 / 2
};

// Air data at true airspeed `airspeed_mps` and altitude `altitude_m` (above sea level,
// positive up). Valid for altitudes below 1/slope (about 142,000 ft); above that the
// reference formula has no meaning and density would turn negative, so tfac is held at
// a small positive floor there (the F-16 cannot reach it). Inline: it runs four times
// per aircraft per step and once more in the flight control.
inline AirData Tp1538AirData(const Tp1538Constants& c, double airspeed_mps, double altitude_m) {
  using namespace sortie::units;
  // The reference computes in ft, slug and deg R; do the same so its rounding is kept.
  const double h_ft = MetresToFeet(altitude_m);
  const double v_fps = MetresToFeet(airspeed_mps);
  constexpr double kTfacFloor = 1e-3;
  const double tfac = std::max(1.0 - c.temperature_slope_per_ft * h_ft, kTfacFloor);
  const double t_r =
      h_ft >= c.stratosphere_altitude_ft ? c.stratosphere_temperature_r : c.sea_level_temperature_r * tfac;
  // tfac^exponent as exp(exponent log tfac): equal to pow within an ulp or two (far
  // below the printed precision of anything the model is checked against) and about
  // half its cost, which matters four times per aircraft per millisecond.
  const double rho = c.sea_level_density_slug_ft3 * std::exp(c.density_exponent * std::log(tfac));
  const double a_fps = std::sqrt(c.gamma * c.gas_constant_ft_lbf_slug_r * t_r);

  AirData out;
  out.density_kg_m3 = rho * kKgPerM3PerSlugPerFt3;
  out.temperature_k = t_r * kKelvinPerRankine;
  out.static_pressure_pa = c.static_pressure_constant * rho * t_r * kPascalsPerPsf;
  out.speed_of_sound_mps = FeetToMetres(a_fps);
  out.mach = v_fps / a_fps;
  out.dynamic_pressure_pa = 0.5 * rho * v_fps * v_fps * kPascalsPerPsf;
  return out;
}


}  // namespace sortie::atmosphere
