// The U.S. Standard Atmosphere, 1976 (NOAA/NASA/USAF, NOAA-S/T 76-1562), lower seven
// layers (0 to 84.852 km geopotential, 86 km geometric), for the aircraft types that do
// not carry their own air-data model. Pure functions; any thread may call them.
#pragma once

#include "shared/atmosphere/tp1538.h"

namespace sortie::atmosphere {

// Range of geometric altitude over which the model is defined here. The first layer's
// lapse rate is extended down to -5 km, as the standard's tables do; outside the range
// the altitude is clamped, so the result is always finite and positive.
inline constexpr double kUs1976MinAltitudeM = -5000.0;
inline constexpr double kUs1976MaxAltitudeM = 86000.0;

// Geopotential altitude (m') of a geometric altitude (m) on the standard's earth radius.
double GeopotentialFromGeometric(double geometric_altitude_m);

// Air data at geometric altitude `altitude_m` above sea level and true airspeed.
AirData UsStandard1976(double altitude_m, double airspeed_mps);

}  // namespace sortie::atmosphere
