// The range's geodesy: origin validation, round trips between tangent-plane NED,
// geodetic, ECEF and flat-earth range coordinates, WGS84 against published values, and
// the properties that make the two local frames differ.
#include "shared/geodesy/range_origin.h"

#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tests/support/published.h"

namespace sortie::geodesy {
namespace {

using math::Mat3;
using math::Vec3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kSeed = 0x5eed'0002;

// WGS84 defining constants (NIMA TR8350.2).
constexpr double kSemiMajorM = 6378137.0;
constexpr double kFlattening = 1.0 / 298.257223563;
constexpr double kEccentricitySquared = kFlattening * (2.0 - kFlattening);

// GeographicLib's conversions are accurate to a few nanometres; the brief for the range
// is sub-micrometre, which also leaves room for rounding of 6.4e6 m coordinates (1e-9 m).
constexpr double kRoundTripM = 1e-6;

struct OriginCase {
  const char* name;
  Geodetic origin;
  double geoid_separation_m;
};

// A desert range, a southern-hemisphere one, one that straddles the antimeridian and
// one in the high Arctic, each with its own geoid separation.
const OriginCase kOrigins[] = {
    {"nellis", {36.236, -115.034, 570.0}, -30.5},
    {"overberg", {-34.6, 20.3, 35.0}, 31.0},
    {"bering", {64.8, 179.95, 120.0}, 8.0},
    {"svalbard", {78.25, 15.5, 20.0}, 0.0},
};

RangeOrigin MakeOrigin(const OriginCase& c) {
  auto origin = RangeOrigin::Make(c.origin, c.geoid_separation_m);
  EXPECT_TRUE(origin.has_value()) << c.name << ": " << origin.error().message;
  return *origin;
}

// Upper bound on the horizontal distance between two nearby geodetic points: both radii
// of curvature of WGS84 are below 6.4e6 m.
double HorizontalSeparationM(const Geodetic& a, const Geodetic& b) {
  constexpr double kRadiusBoundM = 6.4e6;
  const double dlat = (a.latitude_deg - b.latitude_deg) * kRadPerDeg;
  const double dlon = std::remainder(a.longitude_deg - b.longitude_deg, 360.0) * kRadPerDeg;
  return kRadiusBoundM * std::hypot(dlat, dlon * std::cos(a.latitude_deg * kRadPerDeg));
}

// Radii of curvature of the ellipsoid in the meridian (M) and prime vertical (N).
double MeridianRadiusM(double latitude_deg) {
  const double s = std::sin(latitude_deg * kRadPerDeg);
  return kSemiMajorM * (1 - kEccentricitySquared) / std::pow(1 - kEccentricitySquared * s * s, 1.5);
}
double PrimeVerticalRadiusM(double latitude_deg) {
  const double s = std::sin(latitude_deg * kRadPerDeg);
  return kSemiMajorM / std::sqrt(1 - kEccentricitySquared * s * s);
}

// Points within 100 km horizontally and 15 km vertically of the origin.
std::vector<Vec3> RandomNearbyNed(std::uint64_t seed = kSeed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> horizontal(-100e3, 100e3);
  std::uniform_real_distribution<double> vertical(-15e3, 15e3);
  std::vector<Vec3> points;
  for (int i = 0; i < 500; ++i) {
    const double n = horizontal(rng), e = horizontal(rng), d = vertical(rng);
    points.emplace_back(n, e, d);
  }
  return points;
}

// --- Validation -----------------------------------------------------------------------

TEST(RangeOrigin, MakeRejectsBadOriginsNamingTheField) {
  const struct {
    Geodetic origin;
    double geoid_separation_m;
    const char* field;
  } kBad[] = {
      {{kNaN, 0, 0}, 0, "latitude"},         {{90.0, 0, 0}, 0, "latitude"},
      {{-90.0, 0, 0}, 0, "latitude"},        {{123.0, 0, 0}, 0, "latitude"},
      {{kInf, 0, 0}, 0, "latitude"},         {{0, kNaN, 0}, 0, "longitude"},
      {{0, 180.5, 0}, 0, "longitude"},       {{0, -181.0, 0}, 0, "longitude"},
      {{0, -kInf, 0}, 0, "longitude"},       {{0, 0, kNaN}, 0, "altitude"},
      {{0, 0, -600.0}, 0, "altitude"},       {{0, 0, 25000.0}, 0, "altitude"},
      {{0, 0, 6.4e6}, 0, "altitude"},        {{0, 0, kInf}, 0, "altitude"},
      {{0, 0, 0}, kNaN, "geoid separation"}, {{0, 0, 0}, 250.0, "geoid separation"},
  };
  for (const auto& c : kBad) {
    const auto made = RangeOrigin::Make(c.origin, c.geoid_separation_m);
    ASSERT_FALSE(made.has_value()) << c.field;
    EXPECT_NE(made.error().message.find(std::string("range origin: ") + c.field), std::string::npos)
        << made.error().message;
  }
}

TEST(RangeOrigin, MakeAcceptsTheEdgesOfTheValidRanges) {
  for (const Geodetic& origin :
       {Geodetic{89.999, 180.0, -500.0}, Geodetic{-89.999, -180.0, 20000.0}}) {
    const auto made = RangeOrigin::Make(origin, -200.0);
    ASSERT_TRUE(made.has_value()) << made.error().message;
    EXPECT_EQ(made->Origin().latitude_deg, origin.latitude_deg);
    EXPECT_EQ(made->Origin().longitude_deg, origin.longitude_deg);
    EXPECT_EQ(made->Origin().altitude_m, origin.altitude_m);
  }
}

// --- Tangent-plane NED, geodetic and ECEF ---------------------------------------------

TEST(RangeOrigin, NedGeodeticRoundTrip) {
  for (const OriginCase& c : kOrigins) {
    const RangeOrigin range = MakeOrigin(c);
    for (const Vec3& ned : RandomNearbyNed()) {
      const Geodetic p = range.GeodeticFromNed(ned);
      EXPECT_LT((range.NedFromGeodetic(p) - ned).norm(), kRoundTripM) << c.name;
    }
  }
}

TEST(RangeOrigin, EcefGeodeticRoundTrip) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> latitude(-89.9, 89.9), longitude(-180, 180),
      altitude(-500, 20000);
  const RangeOrigin range = MakeOrigin(kOrigins[0]);
  for (int i = 0; i < 1000; ++i) {
    Geodetic p;
    p.latitude_deg = latitude(rng);
    p.longitude_deg = longitude(rng);
    p.altitude_m = altitude(rng);
    const Vec3 ecef = range.EcefFromGeodetic(p);
    const Geodetic back = range.GeodeticFromEcef(ecef);
    EXPECT_LT(HorizontalSeparationM(back, p), kRoundTripM);
    EXPECT_NEAR(back.altitude_m, p.altitude_m, kRoundTripM);
    EXPECT_LT((range.EcefFromGeodetic(back) - ecef).norm(), kRoundTripM);
  }
}

TEST(RangeOrigin, EcefFromNedAgreesWithTheGeodeticPath) {
  for (const OriginCase& c : kOrigins) {
    const RangeOrigin range = MakeOrigin(c);
    for (const Vec3& ned : RandomNearbyNed()) {
      const Vec3 direct = range.EcefFromNed(ned);
      EXPECT_LT((direct - range.EcefFromGeodetic(range.GeodeticFromNed(ned))).norm(), kRoundTripM)
          << c.name;
      EXPECT_LT((range.NedFromEcef(direct) - ned).norm(), kRoundTripM) << c.name;
    }
  }
}

TEST(RangeOrigin, EcefFromNedRotationIsTheLocalNorthEastDownBasis) {
  for (const OriginCase& c : kOrigins) {
    const RangeOrigin range = MakeOrigin(c);
    const Mat3 r = range.EcefFromNedRotation();
    // Products of rounded sines and cosines: a few ulps.
    EXPECT_LT((r.transpose() * r - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15) << c.name;
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15) << c.name;

    // Columns are north, east and down at the origin's geodetic latitude and longitude.
    const double lat = c.origin.latitude_deg * kRadPerDeg,
                 lon = c.origin.longitude_deg * kRadPerDeg;
    const Vec3 up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
    const Vec3 north(-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat));
    const Vec3 east(-std::sin(lon), std::cos(lon), 0.0);
    EXPECT_LT((r.col(0) - north).norm(), 1e-15) << c.name;
    EXPECT_LT((r.col(1) - east).norm(), 1e-15) << c.name;
    EXPECT_LT((r.col(2) + up).norm(), 1e-15) << c.name;

    // Down points at the earth's centre, to within the angle between the geodetic and
    // geocentric verticals (at most 0.19 deg, at 45 deg latitude).
    const Vec3 to_centre = -range.EcefFromNed(Vec3::Zero()).normalized();
    EXPECT_GT(r.col(2).dot(to_centre), std::cos(0.2 * kRadPerDeg)) << c.name;

    // And it is the rotation EcefFromNed applies to displacements.
    const Vec3 displacement(1234.5, -678.25, 91.0);
    EXPECT_LT(
        ((range.EcefFromNed(displacement) - range.EcefFromNed(Vec3::Zero())) - r * displacement)
            .norm(),
        1e-8)  // differences of 6.4e6 m coordinates: ~1e-9 m rounding each
        << c.name;
  }
}

TEST(RangeOrigin, NorthAndEastInTheTangentPlaneMoveTheRightWay) {
  for (const OriginCase& c : kOrigins) {
    const RangeOrigin range = MakeOrigin(c);
    const Geodetic o = c.origin;

    // The origin's ellipsoidal height adds to the surface's radii of curvature.
    const double height_m = o.altitude_m + c.geoid_separation_m;
    const double meridian_m = MeridianRadiusM(o.latitude_deg) + height_m;
    const double parallel_m =
        (PrimeVerticalRadiusM(o.latitude_deg) + height_m) * std::cos(o.latitude_deg * kRadPerDeg);

    const Geodetic north = range.GeodeticFromNed(Vec3(1000, 0, 0));
    EXPECT_GT(north.latitude_deg, o.latitude_deg) << c.name;
    // A straight line north stays in the meridian plane: longitude unchanged to rounding.
    EXPECT_NEAR(std::remainder(north.longitude_deg - o.longitude_deg, 360.0), 0.0, 1e-12) << c.name;
    // 1000 m north subtends 1000 / M radians; the chord differs from the arc by a relative
    // (1000 m / 6.4e6 m)^2 / 24 ~ 1e-9, and M varies by ~1e-6 over the 1000 m.
    const double dlat_rad = (north.latitude_deg - o.latitude_deg) * kRadPerDeg;
    EXPECT_NEAR(dlat_rad, 1000.0 / meridian_m, 1e-5 * dlat_rad) << c.name;

    const Geodetic east = range.GeodeticFromNed(Vec3(0, 1000, 0));
    const double dlon_rad =
        std::remainder(east.longitude_deg - o.longitude_deg, 360.0) * kRadPerDeg;
    EXPECT_NEAR(dlon_rad, 1000.0 / parallel_m, 1e-5 * dlon_rad) << c.name;

    const Geodetic below = range.GeodeticFromNed(Vec3(0, 0, 100));
    EXPECT_NEAR(below.altitude_m, o.altitude_m - 100.0, kRoundTripM) << c.name;
    EXPECT_LT(HorizontalSeparationM(below, o), kRoundTripM) << c.name;
  }
}

// --- WGS84 against published values ---------------------------------------------------

TEST(RangeOrigin, EcefMatchesPublishedWgs84Values) {
  const auto made = RangeOrigin::Make(Geodetic{0, 0, 0});
  ASSERT_TRUE(made.has_value());
  const RangeOrigin& range = *made;
  // On the equator and at the pole the conversion is a handful of exact operations;
  // 1e-9 m is a few ulps of 6.4e6 m.
  constexpr double kExactM = 1e-9;
  const Vec3 equator = range.EcefFromGeodetic(Geodetic{0, 0, 0});
  EXPECT_NEAR(equator.x(), kSemiMajorM, kExactM);
  EXPECT_NEAR(equator.y(), 0.0, kExactM);
  EXPECT_NEAR(equator.z(), 0.0, kExactM);
  EXPECT_LT((range.EcefFromGeodetic(Geodetic{0, 90, 0}) - Vec3(0, kSemiMajorM, 0)).norm(), kExactM);
  EXPECT_LT((range.EcefFromGeodetic(Geodetic{0, 0, 1000}) - Vec3(kSemiMajorM + 1000, 0, 0)).norm(),
            kExactM);

  // The semi-minor axis b as NIMA TR8350.2 prints it (derived geometric constants), to its printed
  // precision.
  const char* kPublishedSemiMinor = "6356752.3142";
  const Vec3 pole = range.EcefFromGeodetic(Geodetic{90, 0, 0});
  EXPECT_NEAR(pole.z(), testing::ParsePrinted(kPublishedSemiMinor),
              testing::HalfUnitInLastPlace(kPublishedSemiMinor));
  EXPECT_NEAR(pole.z(), 6356752.314245, testing::HalfUnitInLastPlace("6356752.314245"));
  EXPECT_NEAR(std::hypot(pole.x(), pole.y()), 0.0, kExactM);

  // Mid-latitudes against the closed form ((N + h) cos(lat) cos(lon), ...,
  // (N (1 - e^2) + h) sin(lat)), evaluated here independently.
  for (const Geodetic& p :
       {Geodetic{45, 0, 0}, Geodetic{-33.5, 151.2, 250}, Geodetic{71.3, -156.8, 12000}}) {
    const double lat = p.latitude_deg * kRadPerDeg, lon = p.longitude_deg * kRadPerDeg;
    const double n = PrimeVerticalRadiusM(p.latitude_deg);
    const Vec3 expected((n + p.altitude_m) * std::cos(lat) * std::cos(lon),
                        (n + p.altitude_m) * std::cos(lat) * std::sin(lon),
                        (n * (1 - kEccentricitySquared) + p.altitude_m) * std::sin(lat));
    EXPECT_LT((range.EcefFromGeodetic(p) - expected).norm(), 1e-8);  // rounding of 6.4e6 m sums
  }
}

TEST(RangeOrigin, GeoidSeparationTurnsSeaLevelIntoEllipsoidalHeight) {
  const auto made = RangeOrigin::Make(Geodetic{0, 0, 0}, 30.0);
  ASSERT_TRUE(made.has_value());
  // Mean sea level lies 30 m above the ellipsoid here.
  EXPECT_NEAR(made->EcefFromGeodetic(Geodetic{0, 0, 0}).x(), kSemiMajorM + 30.0, 1e-9);
  EXPECT_NEAR(made->GeodeticFromEcef(Vec3(kSemiMajorM + 30.0, 0, 0)).altitude_m, 0.0, 1e-9);
  // The origin itself sits at NED zero and keeps its MSL altitude.
  EXPECT_LT(made->NedFromGeodetic(Geodetic{0, 0, 0}).norm(), kRoundTripM);
  EXPECT_NEAR(made->GeodeticFromNed(Vec3::Zero()).altitude_m, 0.0, kRoundTripM);
}

// --- Flat-earth range coordinates -----------------------------------------------------

TEST(RangeOrigin, RangeGeodeticRoundTripWithAltitudeExactlyMinusDown) {
  for (const OriginCase& c : kOrigins) {
    const RangeOrigin range = MakeOrigin(c);
    for (const Vec3& range_ned : RandomNearbyNed()) {
      const Geodetic p = range.GeodeticFromRange(range_ned);
      EXPECT_EQ(p.altitude_m, -range_ned.z()) << c.name;
      const Vec3 back = range.RangeFromGeodetic(p);
      EXPECT_LT((back - range_ned).norm(), kRoundTripM) << c.name;
      EXPECT_EQ(back.z(), range_ned.z()) << c.name;
    }
  }
}

TEST(RangeOrigin, RangeAltitudeIsAboveSeaLevelNotAboveTheOrigin) {
  const RangeOrigin range = MakeOrigin(kOrigins[0]);  // origin at 570 m
  EXPECT_EQ(range.GeodeticFromRange(Vec3::Zero()).altitude_m, 0.0);
  EXPECT_EQ(range.GeodeticFromRange(Vec3(0, 0, -570.0)).altitude_m, 570.0);
  EXPECT_EQ(range.RangeFromGeodetic(range.Origin()).z(), -570.0);
  // In contrast, tangent-plane NED zero is the origin itself.
  EXPECT_NEAR(range.GeodeticFromNed(Vec3::Zero()).altitude_m, 570.0, kRoundTripM);
}

TEST(RangeOrigin, RangeCoordinatesAreAzimuthalEquidistant) {
  const GeographicLib::Geodesic& geodesic = GeographicLib::Geodesic::WGS84();
  for (const OriginCase& c : kOrigins) {
    const RangeOrigin range = MakeOrigin(c);
    for (const double distance_m : {50e3, 100e3}) {
      for (int bearing_deg = -180; bearing_deg < 180; bearing_deg += 15) {
        const double bearing = bearing_deg * kRadPerDeg;
        const Vec3 range_ned(distance_m * std::cos(bearing), distance_m * std::sin(bearing),
                             -3000.0);
        const Geodetic p = range.GeodeticFromRange(range_ned);
        double s12 = 0, azi1 = 0, azi2 = 0;
        geodesic.Inverse(c.origin.latitude_deg, c.origin.longitude_deg, p.latitude_deg,
                         p.longitude_deg, s12, azi1, azi2);
        // True distance and bearing from the origin; 1 mm is the brief, GeographicLib's
        // geodesics are good to 15 nm. 1e-8 deg of bearing is 1.7 mm at 100 km.
        EXPECT_NEAR(s12, std::hypot(range_ned.x(), range_ned.y()), 1e-3)
            << c.name << " " << bearing_deg;
        EXPECT_NEAR(std::remainder(azi1 - bearing_deg, 360.0), 0.0, 1e-8)
            << c.name << " " << bearing_deg;
      }
    }
  }
}

TEST(RangeOrigin, TangentPlaneClimbsAwayFromTheSurfaceWhileRangeCoordinatesDoNot) {
  // This is why both frames exist: 50 km along the tangent plane is d^2 / (2 R) above
  // the surface (about 196 m), while range coordinates keep the altitude.
  const OriginCase& c = kOrigins[0];
  const RangeOrigin range = MakeOrigin(c);
  constexpr double kDistanceM = 50e3;
  const double o_alt = c.origin.altitude_m;

  const Geodetic tangent_north = range.GeodeticFromNed(Vec3(kDistanceM, 0, 0));
  const Geodetic tangent_east = range.GeodeticFromNed(Vec3(0, kDistanceM, 0));
  // Sphere of the local radius of curvature in each direction; the next term of the
  // expansion and the variation of the radius over 50 km are below 0.1 m.
  const double climb_north = kDistanceM * kDistanceM / (2 * MeridianRadiusM(c.origin.latitude_deg));
  const double climb_east =
      kDistanceM * kDistanceM / (2 * PrimeVerticalRadiusM(c.origin.latitude_deg));
  EXPECT_NEAR(tangent_north.altitude_m - o_alt, climb_north, 0.1);
  EXPECT_NEAR(tangent_east.altitude_m - o_alt, climb_east, 0.1);
  EXPECT_NEAR(tangent_north.altitude_m - o_alt, 196.0, 1.5);

  for (const Vec3& level :
       {Vec3(kDistanceM, 0, -o_alt), Vec3(0, kDistanceM, -o_alt), Vec3(-35e3, 35e3, -o_alt)})
    EXPECT_EQ(range.GeodeticFromRange(level).altitude_m, o_alt);
}

}  // namespace
}  // namespace sortie::geodesy
