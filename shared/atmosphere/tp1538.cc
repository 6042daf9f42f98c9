#include "shared/atmosphere/tp1538.h"

#include <algorithm>
#include <cmath>

#include "shared/math/units.h"

namespace sortie::atmosphere {

AirData Tp1538AirData(const Tp1538Constants& c, double airspeed_mps, double altitude_m) {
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
