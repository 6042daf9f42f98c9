// Geodesy of a range: conversions between the range's local frames and the earth's,
// all through GeographicLib on the WGS84 ellipsoid. A RangeOrigin is immutable after
// construction; its const methods may be called from any thread.
//
// Two local frames are offered, on purpose:
//  * Tangent-plane NED (exact): the straight-line north-east-down coordinates of a point
//    about the origin; ECEF, DIS and anything that needs true 3-D geometry use this.
//  * Range coordinates (flat earth): the coordinates the flight dynamics integrate in.
//    North and east map to latitude and longitude by the azimuthal equidistant
//    projection about the origin (distances and bearings from the origin are true), and
//    down is measured from mean sea level: altitude = -down, whatever the origin's own
//    altitude, so the atmosphere needs no offset. A level flight path thus stays
//    at constant altitude above sea level, as it would over the real, curved earth;
//    the tangent plane would instead climb away from the surface (about 200 m at 50 km).
// Altitudes are above mean sea level. Without a geoid model, the ellipsoidal height is
// MSL altitude + the origin's geoid separation (taken constant over the range).
#pragma once

#include <expected>

#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include "shared/common/error.h"
#include "shared/math/types.h"

namespace sortie::geodesy {

struct Geodetic {
  double latitude_deg = 0.0;   // WGS84, north positive
  double longitude_deg = 0.0;  // WGS84, east positive
  double altitude_m = 0.0;     // above mean sea level
};

class RangeOrigin {
 public:
  // Validates the origin: finite, latitude within [-90, 90] (poles excluded, where
  // north is undefined), longitude within [-180, 180], altitude within [-500, 20000] m.
  static std::expected<RangeOrigin, Error> Make(const Geodetic& origin,
                                                double geoid_separation_m = 0.0);

  const Geodetic& Origin() const { return origin_; }

  // Tangent-plane NED about the origin <-> geodetic.
  math::Vec3 NedFromGeodetic(const Geodetic& point) const;
  Geodetic GeodeticFromNed(const math::Vec3& ned_m) const;

  // Geodetic <-> earth-centred, earth-fixed (metres).
  math::Vec3 EcefFromGeodetic(const Geodetic& point) const;
  Geodetic GeodeticFromEcef(const math::Vec3& ecef_m) const;

  // Tangent-plane NED <-> ECEF, and the rotation taking NED vectors at the origin into
  // ECEF (for orientations and velocities).
  math::Vec3 EcefFromNed(const math::Vec3& ned_m) const;
  math::Vec3 NedFromEcef(const math::Vec3& ecef_m) const;
  math::Mat3 EcefFromNedRotation() const { return r_ecef_from_ned_; }

  // Flat-earth range coordinates (see the file comment) <-> geodetic.
  Geodetic GeodeticFromRange(const math::Vec3& range_ned_m) const;
  math::Vec3 RangeFromGeodetic(const Geodetic& point) const;

 private:
  RangeOrigin(const Geodetic& origin, double geoid_separation_m);

  Geodetic origin_;
  double geoid_separation_m_ = 0.0;
  GeographicLib::LocalCartesian tangent_plane_;
  GeographicLib::AzimuthalEquidistant projection_;
  math::Mat3 r_ecef_from_ned_;
  math::Vec3 origin_ecef_m_;
};

}  // namespace sortie::geodesy
