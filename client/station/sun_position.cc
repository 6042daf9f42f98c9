#include "client/station/sun_position.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sortie::station {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double Wrap360(double deg) {
  deg = std::fmod(deg, 360.0);
  return deg < 0.0 ? deg + 360.0 : deg;
}

}  // namespace

math::Vec3 SunPosition::DirectionNed() const {
  return math::Vec3(std::cos(elevation_rad) * std::cos(azimuth_rad), std::cos(elevation_rad) * std::sin(azimuth_rad),
                    -std::sin(elevation_rad));
}

SunPosition SunAt(double latitude_deg, double longitude_deg, double unix_time_s) {
  const double julian_day = unix_time_s / 86400.0 + 2440587.5;
  const double t = (julian_day - 2451545.0) / 36525.0;  // Julian centuries since J2000
  const double mean_longitude = Wrap360(280.46646 + t * (36000.76983 + t * 0.0003032));
  const double mean_anomaly = 357.52911 + t * (35999.05029 - 0.0001537 * t);
  const double eccentricity = 0.016708634 - t * (0.000042037 + 0.0000001267 * t);
  const double m = mean_anomaly * kDeg;
  const double centre = std::sin(m) * (1.914602 - t * (0.004817 + 0.000014 * t)) +
                        std::sin(2 * m) * (0.019993 - 0.000101 * t) + std::sin(3 * m) * 0.000289;
  const double omega = (125.04 - 1934.136 * t) * kDeg;
  const double apparent_longitude = (mean_longitude + centre - 0.00569 - 0.00478 * std::sin(omega)) * kDeg;
  const double mean_obliquity = 23.0 + (26.0 + (21.448 - t * (46.815 + t * (0.00059 - t * 0.001813))) / 60.0) / 60.0;
  const double obliquity = (mean_obliquity + 0.00256 * std::cos(omega)) * kDeg;
  const double declination = std::asin(std::sin(obliquity) * std::sin(apparent_longitude));

  // The equation of time, minutes.
  const double y = std::pow(std::tan(obliquity / 2.0), 2);
  const double l0 = mean_longitude * kDeg;
  const double equation_of_time =
      4.0 / kDeg *
      (y * std::sin(2 * l0) - 2 * eccentricity * std::sin(m) + 4 * eccentricity * y * std::sin(m) * std::cos(2 * l0) -
       0.5 * y * y * std::sin(4 * l0) - 1.25 * eccentricity * eccentricity * std::sin(2 * m));
  const double minutes_utc = std::fmod(unix_time_s, 86400.0) / 60.0;
  const double true_solar_minutes = std::fmod(minutes_utc + equation_of_time + 4.0 * longitude_deg + 1440.0, 1440.0);
  const double hour_angle = (true_solar_minutes / 4.0 - 180.0) * kDeg;

  const double lat = latitude_deg * kDeg;
  const double cos_zenith = std::sin(lat) * std::sin(declination) +
                            std::cos(lat) * std::cos(declination) * std::cos(hour_angle);
  SunPosition s;
  s.declination_rad = declination;
  s.elevation_rad = std::numbers::pi / 2 - std::acos(std::clamp(cos_zenith, -1.0, 1.0));
  s.azimuth_rad = std::fmod(std::atan2(std::sin(hour_angle), std::cos(hour_angle) * std::sin(lat) -
                                                                  std::tan(declination) * std::cos(lat)) +
                                std::numbers::pi,
                            2 * std::numbers::pi);
  return s;
}

}  // namespace sortie::station
