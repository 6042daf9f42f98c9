#include "shared/atmosphere/us_standard_1976.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sortie::atmosphere {
namespace {

// Constants of the standard (Part 1, Table 2 and Section 1.2).
constexpr double kG0 = 9.80665;                  // m/s^2
constexpr double kUniversalGas = 8.31432;        // N m / (mol K), as the standard fixes it
constexpr double kMolarMass = 28.9644e-3;        // kg/mol, sea-level mean molecular weight
constexpr double kEarthRadius = 6356766.0;       // m, effective radius for geopotential
constexpr double kGamma = 1.4;
constexpr double kSeaLevelPressure = 101325.0;   // Pa
constexpr double kSeaLevelTemperature = 288.15;  // K
constexpr double kGasConstant = kUniversalGas / kMolarMass;

struct Layer {
  double base_geopotential_m;
  double lapse_k_per_m;
};

// Table 4 of the standard: base geopotential height and molecular-temperature gradient.
constexpr std::array<Layer, 7> kLayers = {{
    {0.0, -6.5e-3},
    {11000.0, 0.0},
    {20000.0, 1.0e-3},
    {32000.0, 2.8e-3},
    {47000.0, 0.0},
    {51000.0, -2.8e-3},
    {71000.0, -2.0e-3},
}};

struct LayerBase {
  double temperature_k;
  double pressure_pa;
};

// Pressure and temperature at altitude `dh` above a layer base, by the hydrostatic
// equation integrated for a linear (or constant) temperature.
LayerBase Climb(const LayerBase& base, double lapse, double dh) {
  const double temperature = base.temperature_k + lapse * dh;
  if (lapse == 0.0) {
    return {temperature, base.pressure_pa * std::exp(-kG0 * dh / (kGasConstant * base.temperature_k))};
  }
  return {temperature,
          base.pressure_pa * std::pow(base.temperature_k / temperature, kG0 / (kGasConstant * lapse))};
}

}  // namespace

double GeopotentialFromGeometric(double z) { return kEarthRadius * z / (kEarthRadius + z); }

AirData UsStandard1976(double altitude_m, double airspeed_mps) {
  const double z = std::clamp(altitude_m, kUs1976MinAltitudeM, kUs1976MaxAltitudeM);
  const double h = GeopotentialFromGeometric(z);

  // Walk up through the layers below h; bases follow from sea level, so the published
  // base pressures (22632.06 Pa at 11 km, ...) are reproduced rather than copied.
  LayerBase base{kSeaLevelTemperature, kSeaLevelPressure};
  size_t i = 0;
  while (i + 1 < kLayers.size() && h >= kLayers[i + 1].base_geopotential_m) {
    base = Climb(base, kLayers[i].lapse_k_per_m,
                 kLayers[i + 1].base_geopotential_m - kLayers[i].base_geopotential_m);
    ++i;
  }
  const LayerBase here = Climb(base, kLayers[i].lapse_k_per_m, h - kLayers[i].base_geopotential_m);

  AirData out;
  out.temperature_k = here.temperature_k;
  out.static_pressure_pa = here.pressure_pa;
  out.density_kg_m3 = here.pressure_pa / (kGasConstant * here.temperature_k);
  out.speed_of_sound_mps = std::sqrt(kGamma * kGasConstant * here.temperature_k);
  out.mach = airspeed_mps / out.speed_of_sound_mps;
  out.dynamic_pressure_pa = 0.5 * out.density_kg_m3 * airspeed_mps * airspeed_mps;
  return out;
}

}  // namespace sortie::atmosphere
