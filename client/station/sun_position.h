// Where the sun is in the sky of a range at a moment: the NOAA solar position
// equations (after Meeus, "Astronomical Algorithms": declination from the apparent
// longitude, the equation of time, the hour angle), good to a small fraction of a
// degree for dates from 1901 to 2099, which is far more than a sky needs. No
// atmospheric refraction (half a degree at the horizon). Pure function.
#pragma once

#include <cstdint>

#include "shared/math/types.h"

namespace sortie::station {

struct SunPosition {
  double elevation_rad = 0.0;  // above the horizon
  double azimuth_rad = 0.0;    // true, clockwise from north
  double declination_rad = 0.0;
  // Unit vector towards the sun in range coordinates (north, east, down).
  math::Vec3 DirectionNed() const;
};

// The sun at `unix_time_s` (UTC) seen from latitude/longitude (degrees, east positive).
SunPosition SunAt(double latitude_deg, double longitude_deg, double unix_time_s);

}  // namespace sortie::station
