#include "shared/geodesy/range_origin.h"

#include <cmath>
#include <string>
#include <vector>

namespace sortie::geodesy {
namespace {

const GeographicLib::Geocentric& Earth() { return GeographicLib::Geocentric::WGS84(); }

}  // namespace

std::expected<RangeOrigin, Error> RangeOrigin::Make(const Geodetic& origin,
                                                    double geoid_separation_m) {
  const auto bad = [](const std::string& what) {
    return std::unexpected(Error{"range origin: " + what});
  };
  if (!std::isfinite(origin.latitude_deg) || std::fabs(origin.latitude_deg) >= 90.0)
    return bad("latitude must be finite and within (-90, 90) deg, got " +
               std::to_string(origin.latitude_deg));
  if (!std::isfinite(origin.longitude_deg) || std::fabs(origin.longitude_deg) > 180.0)
    return bad("longitude must be finite and within [-180, 180] deg, got " +
               std::to_string(origin.longitude_deg));
  if (!std::isfinite(origin.altitude_m) || origin.altitude_m < -500.0 || origin.altitude_m > 20000.0)
    return bad("altitude must be finite and within [-500, 20000] m, got " +
               std::to_string(origin.altitude_m));
  if (!std::isfinite(geoid_separation_m) || std::fabs(geoid_separation_m) > 200.0)
    return bad("geoid separation must be finite and within +-200 m, got " +
               std::to_string(geoid_separation_m));
  return RangeOrigin(origin, geoid_separation_m);
}

RangeOrigin::RangeOrigin(const Geodetic& origin, double geoid_separation_m)
    : origin_(origin),
      geoid_separation_m_(geoid_separation_m),
      tangent_plane_(origin.latitude_deg, origin.longitude_deg,
                     origin.altitude_m + geoid_separation_m, Earth()),
      projection_(GeographicLib::Geodesic::WGS84()) {
  // GeographicLib's local frame is east-north-up: Geocentric::Forward returns the
  // row-major rotation taking ENU components at the point into ECEF; NED = (N, E, -U).
  std::vector<double> m(9);
  Earth().Forward(origin.latitude_deg, origin.longitude_deg, origin.altitude_m + geoid_separation_m,
                  origin_ecef_m_.x(), origin_ecef_m_.y(), origin_ecef_m_.z(), m);
  for (int row = 0; row < 3; ++row) {
    r_ecef_from_ned_(row, 0) = m[3 * row + 1];
    r_ecef_from_ned_(row, 1) = m[3 * row + 0];
    r_ecef_from_ned_(row, 2) = -m[3 * row + 2];
  }
}

math::Vec3 RangeOrigin::NedFromGeodetic(const Geodetic& p) const {
  double east, north, up;
  tangent_plane_.Forward(p.latitude_deg, p.longitude_deg, p.altitude_m + geoid_separation_m_,
                         east, north, up);
  return {north, east, -up};
}

Geodetic RangeOrigin::GeodeticFromNed(const math::Vec3& ned) const {
  Geodetic p;
  double h;
  tangent_plane_.Reverse(ned.y(), ned.x(), -ned.z(), p.latitude_deg, p.longitude_deg, h);
  p.altitude_m = h - geoid_separation_m_;
  return p;
}

math::Vec3 RangeOrigin::EcefFromGeodetic(const Geodetic& p) const {
  math::Vec3 ecef;
  Earth().Forward(p.latitude_deg, p.longitude_deg, p.altitude_m + geoid_separation_m_, ecef.x(),
                  ecef.y(), ecef.z());
  return ecef;
}

Geodetic RangeOrigin::GeodeticFromEcef(const math::Vec3& ecef) const {
  Geodetic p;
  double h;
  Earth().Reverse(ecef.x(), ecef.y(), ecef.z(), p.latitude_deg, p.longitude_deg, h);
  p.altitude_m = h - geoid_separation_m_;
  return p;
}

math::Vec3 RangeOrigin::EcefFromNed(const math::Vec3& ned) const {
  return origin_ecef_m_ + r_ecef_from_ned_ * ned;
}

math::Vec3 RangeOrigin::NedFromEcef(const math::Vec3& ecef) const {
  return r_ecef_from_ned_.transpose() * (ecef - origin_ecef_m_);
}

Geodetic RangeOrigin::GeodeticFromRange(const math::Vec3& range_ned) const {
  Geodetic p;
  double azimuth, scale;
  projection_.Reverse(origin_.latitude_deg, origin_.longitude_deg, range_ned.y(), range_ned.x(),
                      p.latitude_deg, p.longitude_deg, azimuth, scale);
  p.altitude_m = -range_ned.z();
  return p;
}

math::Vec3 RangeOrigin::RangeFromGeodetic(const Geodetic& p) const {
  double east, north, azimuth, scale;
  projection_.Forward(origin_.latitude_deg, origin_.longitude_deg, p.latitude_deg,
                      p.longitude_deg, east, north, azimuth, scale);
  return {north, east, -p.altitude_m};
}

}  // namespace sortie::geodesy
