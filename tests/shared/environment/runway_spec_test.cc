// Runways from configuration: range thresholds pass through, geodetic ones are placed
// with the range's projection (far end included, so the axis is exact however far from
// the origin), omitted elevations come from the ground, and bad input is named.
#include "shared/environment/runway_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <numbers>

namespace sortie::environment {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

geodesy::RangeOrigin Origin() { return *geodesy::RangeOrigin::Make({45.0, 7.0, 300.0}); }

TEST(RunwaySpec, RangeThresholdsPassThrough) {
  const Runway r{"18", -400.0, 250.0, 301.0, kPi, 2500.0, 45.0};
  const auto placed = ResolveRunway(SpecFromRunway(r), Origin(), {});
  ASSERT_TRUE(placed.has_value()) << placed.error().message;
  EXPECT_EQ(placed->threshold_north_m, -400.0);
  EXPECT_EQ(placed->heading_rad, kPi);
  EXPECT_EQ(placed->elevation_m, 301.0);
  EXPECT_EQ(placed->length_m, 2500.0);
}

TEST(RunwaySpec, GeodeticThresholdsFollowTheProjection) {
  const geodesy::RangeOrigin origin = Origin();
  // 30 km east of the origin, due north (true): in range coordinates the runway leans by
  // the projection's convergence there, about (30 km / R) tan 45 deg = 0.27 deg.
  const geodesy::Geodetic east = origin.GeodeticFromRange({0.0, 30000.0, 0.0});
  const RunwaySpec spec{
      "36", GeodeticPoint{east.latitude_deg, east.longitude_deg}, 0.0, 3000.0, 45.0, std::nullopt};
  const auto placed =
      ResolveRunway(spec, origin, [](double north, double) { return 300.0 + 0.001 * north; });
  ASSERT_TRUE(placed.has_value()) << placed.error().message;
  EXPECT_NEAR(placed->threshold_north_m, 0.0, 1e-6);
  EXPECT_NEAR(placed->threshold_east_m, 30000.0, 1e-6);
  const double lean_deg = (2.0 * kPi - placed->heading_rad) * 180.0 / kPi;
  EXPECT_GT(lean_deg, 0.2);
  EXPECT_LT(lean_deg, 0.35);
  // The far end is the geodesic's end; the projection stretches the length by 1.1 cm.
  double lat = 0.0, lon = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(east.latitude_deg, east.longitude_deg, 0.0, 3000.0, lat,
                                          lon);
  const math::Vec3 end = origin.RangeFromGeodetic({lat, lon, 0.0});
  EXPECT_NEAR(placed->threshold_north_m + placed->length_m * std::cos(placed->heading_rad), end.x(),
              1e-6);
  EXPECT_NEAR(placed->threshold_east_m + placed->length_m * std::sin(placed->heading_rad), end.y(),
              1e-6);
  EXPECT_NEAR(placed->length_m - 3000.0, 3000.0 * std::pow(30000.0 / 6371000.0, 2) / 6.0, 1e-3);
  // The elevation from the ground at the threshold.
  EXPECT_NEAR(placed->elevation_m, 300.0, 1e-6);
}

TEST(RunwaySpec, BadInputIsNamed) {
  const geodesy::RangeOrigin origin = Origin();
  RunwaySpec spec{"09", GeodeticPoint{95.0, 7.0}, 0.5 * kPi, 2000.0, 45.0, 300.0};
  EXPECT_THAT(ResolveRunway(spec, origin, {}).error().message,
              HasSubstr("runway 09: threshold latitude 95"));
  spec.threshold = GeodeticPoint{45.0, 190.0};
  EXPECT_THAT(ResolveRunway(spec, origin, {}).error().message,
              HasSubstr("runway 09: threshold longitude 190"));
  spec.threshold = GeodeticPoint{45.0, 7.0};
  spec.length_m = -5.0;
  EXPECT_THAT(ResolveRunway(spec, origin, {}).error().message, HasSubstr("runway 09: length"));
  spec.length_m = 2000.0;
  spec.heading_rad = std::nan("");
  EXPECT_THAT(ResolveRunway(spec, origin, {}).error().message, HasSubstr("runway 09: heading"));
  spec.heading_rad = 0.0;
  spec.elevation_m.reset();
  EXPECT_THAT(ResolveRunway(spec, origin, {}).error().message,
              HasSubstr("runway 09: no elevation given"));
}

}  // namespace
}  // namespace sortie::environment
