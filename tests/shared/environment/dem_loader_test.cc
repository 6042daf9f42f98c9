// DEM loading through GDAL: the synthetic UTM DEM (tests/data/terrain/README.md) against
// its closed form, reached through GeographicLib's UTM (independent of GDAL and PROJ);
// a DEM in geographic coordinates; vertical units, scale and no data; runways given
// by latitude and longitude or range coordinates; and every named error.
#include "shared/environment/dem/dem_loader.h"

#include <gdal.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>

#include "tests/support/server_process.h"

namespace sortie::environment {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

// The synthetic DEM: UTM 11N, centred on (640000, 4000000), 50 m pixels.
constexpr int kZone = 11;
constexpr double kE0 = 640000.0, kN0 = 4000000.0;
const std::filesystem::path kSyntheticDem =
    std::filesystem::path(SORTIE_TERRAIN_DATA_DIR) / "synthetic-utm11.tif";

// deploy/make-synthetic-dem.sh's height at easting/northing X, Y from the centre; 0 is
// the sea (no data).
double Synthetic(double x, double y) {
  const double coast = 200.0 * std::clamp((5000.0 - x) / 2000.0, 0.0, 1.0);
  const double south = 0.2 * std::max(0.0, -2000.0 - y);
  double h = coast + south;
  const double r = std::hypot(x + 3000.0, y - 3000.0);
  if (r < 2000.0) h += 600.0 * std::pow(std::cos(kPi * r / 4000.0), 2);
  return h;
}

// Bounds of the bilinear resampling's error, twice over (the DEM's 50 m pixels, then the
// range's grid): (spacing^2 / 8) (|h_xx| + |h_yy|) on smooth ground, where the hill's
// curvature is at most 300 (pi / 2000)^2 = 7.4e-4 /m: 0.46 m + 0.12 m (25 m grid). At a
// crease with a change of slope ds, ds * spacing / 4 per stage: 0.2 * (50 + 25) / 4 =
// 3.75 m on the south slope's foot. Planes are reproduced exactly; what remains there is
// the 1 mm print and float rounding.
constexpr double kSmoothTolerance_m = 0.6;
constexpr double kCreaseTolerance_m = 3.8;
constexpr double kPlaneTolerance_m = 0.01;

geodesy::RangeOrigin SyntheticOrigin(double altitude_m = 200.0) {
  double lat = 0.0, lon = 0.0;
  GeographicLib::UTMUPS::Reverse(kZone, true, kE0, kN0, lat, lon);
  return *geodesy::RangeOrigin::Make({lat, lon, altitude_m});
}

// Range point -> (X, Y) from the DEM's centre, through GeographicLib.
std::pair<double, double> UtmOf(const geodesy::RangeOrigin& o, double north_m, double east_m) {
  const geodesy::Geodetic g = o.GeodeticFromRange({north_m, east_m, 0.0});
  int zone = 0;
  bool northp = true;
  double x = 0.0, y = 0.0, gamma = 0.0, k = 0.0;
  GeographicLib::UTMUPS::Forward(g.latitude_deg, g.longitude_deg, zone, northp, x, y, gamma, k,
                                 kZone);
  return {x - kE0, y - kN0};
}

GeodeticPoint GeodeticOfUtm(double x, double y) {
  GeodeticPoint p;
  GeographicLib::UTMUPS::Reverse(kZone, true, kE0 + x, kN0 + y, p.latitude_deg, p.longitude_deg);
  return p;
}

math::Vec3 RangeOfUtm(const geodesy::RangeOrigin& o, double x, double y) {
  const GeodeticPoint g = GeodeticOfUtm(x, y);
  return o.RangeFromGeodetic({g.latitude_deg, g.longitude_deg, 0.0});
}

DemOptions Options(double spacing_m = 25.0, double radius_m = 6000.0) {
  DemOptions o;
  o.grid_spacing_m = spacing_m;
  o.radius_m = radius_m;
  return o;
}

std::filesystem::path Scratch(const std::string& stem) {
  return testing::UniqueTestDirectory(::testing::TempDir(), stem);
}

TEST(DemLoader, LoadsTheSyntheticDemThroughItsUtmCrs) {
  const geodesy::RangeOrigin origin = SyntheticOrigin();
  const auto grid = LoadDemGrid(kSyntheticDem, origin, Options());
  ASSERT_TRUE(grid.has_value()) << grid.error().message;
  EXPECT_EQ(grid->rows, 481);
  EXPECT_EQ(grid->cols, 481);
  EXPECT_EQ(grid->north0_m, -6000.0);
  auto terrain = Terrain::FromGrid(*grid, {}, "synthetic");
  ASSERT_TRUE(terrain.has_value()) << terrain.error().message;
  const Terrain& t = *terrain;

  // The valley floor at the origin; the south slope (a plane); the hill's peak.
  EXPECT_NEAR(t.HeightAt(0.0, 0.0), 200.0, 2e-3);
  const math::Vec3 slope = RangeOfUtm(origin, 0.0, -4000.0);
  EXPECT_NEAR(t.HeightAt(slope.x(), slope.y()), 600.0, kPlaneTolerance_m);
  const math::Vec3 peak = RangeOfUtm(origin, -3000.0, 3000.0);
  EXPECT_LE(t.HeightAt(peak.x(), peak.y()), 800.0 + 2e-3);  // bilinear cuts a summit's top
  EXPECT_GE(t.HeightAt(peak.x(), peak.y()), 800.0 - kSmoothTolerance_m);
  // Had the loader taken UTM for the range's own axes, the peak would be 67 m off
  // (0.9 deg of grid convergence over 4.2 km, and the scale factor).
  EXPECT_GT(std::abs(peak.x() - 3000.0) + std::abs(peak.y() + 3000.0), 30.0);

  // Everywhere: the closed form, with the tolerance of the ground there.
  std::mt19937_64 random(20240611);
  std::uniform_real_distribution<double> coordinate(-5900.0, 5900.0);
  double worst_smooth = 0.0, worst_crease = 0.0;
  int sea = 0;
  for (int i = 0; i < 4000; ++i) {
    const double n = coordinate(random), e = coordinate(random);
    const auto [x, y] = UtmOf(origin, n, e);
    const TerrainPoint p = t.At(n, e);
    if (x > 5150.0 && y > -1850.0) {
      ASSERT_EQ(p.height_m, 0.0) << x << ", " << y;  // the sea: no data, at sea level
      ASSERT_EQ(p.surface, Surface::kWater);
      ++sea;
      continue;
    }
    if (x > 4850.0 && y > -2150.0) continue;  // the shore: land and no data mixed
    ASSERT_EQ(p.surface, Surface::kGrass) << x << ", " << y;
    const double error = std::abs(p.height_m - Synthetic(x, y));
    const bool crease = std::abs(y + 2000.0) < 125.0 || std::abs(x - 3000.0) < 125.0 ||
                        std::abs(x - 5000.0) < 125.0;
    (crease ? worst_crease : worst_smooth) = std::max(crease ? worst_crease : worst_smooth, error);
    ASSERT_LT(error, crease ? kCreaseTolerance_m : kSmoothTolerance_m)
        << "at UTM " << x << ", " << y;
  }
  RecordProperty("worst_smooth_error_m", std::to_string(worst_smooth));
  RecordProperty("worst_crease_error_m", std::to_string(worst_crease));
  EXPECT_GT(sea, 100);
}

TEST(DemLoader, NormalOnTheSouthSlopeFollowsTheGradientInRangeAxes) {
  const geodesy::RangeOrigin origin = SyntheticOrigin();
  const auto t = LoadDemTerrain(kSyntheticDem, origin, Options(), {}, "synthetic");
  ASSERT_TRUE(t.has_value()) << t.error().message;
  const math::Vec3 at = RangeOfUtm(origin, 1000.0, -4500.0);
  // The expected gradient: the closed form through the exact projections, by central
  // differences (exact on a plane).
  const auto height = [&](double n, double e) {
    const auto [x, y] = UtmOf(origin, n, e);
    return Synthetic(x, y);
  };
  const double d = 5.0;
  const double dh_dn = (height(at.x() + d, at.y()) - height(at.x() - d, at.y())) / (2 * d);
  const double dh_de = (height(at.x(), at.y() + d) - height(at.x(), at.y() - d)) / (2 * d);
  const math::Vec3 expected = math::Vec3(-dh_dn, -dh_de, -1.0).normalized();
  EXPECT_LT((t->At(at.x(), at.y()).normal_ned - expected).norm(), 1e-5);
  // The slope rises towards grid south, which is true south turned by UTM's grid
  // convergence (0.9 deg: an east component of 0.2 sin(0.9 deg)), at 0.2 per grid metre:
  // 0.2 k per true metre, with k UTM's scale factor there (0.99984).
  const geodesy::Geodetic g = origin.GeodeticFromRange(at);
  int zone = 0;
  bool northp = true;
  double x = 0.0, y = 0.0, gamma = 0.0, k = 0.0;
  GeographicLib::UTMUPS::Forward(g.latitude_deg, g.longitude_deg, zone, northp, x, y, gamma, k,
                                 kZone);
  EXPECT_NEAR(std::hypot(dh_dn, dh_de), 0.2 * k, 1e-6);
  EXPECT_GT(std::abs(dh_de), 2e-3);
}

TEST(DemLoader, RunwaysByLatitudeLongitudeOrRangeCoordinates) {
  const geodesy::RangeOrigin origin = SyntheticOrigin();
  // 09: 3000 m east (true) from 1.5 km west of the centre, elevation from the DEM.
  RunwaySpec r09{"09", GeodeticOfUtm(-1500.0, -500.0), 0.5 * kPi, 3000.0, 45.0, std::nullopt};
  // 36: in range coordinates, its elevation given.
  RunwaySpec r36{"36", RangePoint{-1200.0, 2000.0}, 0.0, 2000.0, 30.0, 200.0};
  const auto t = LoadDemTerrain(kSyntheticDem, origin, Options(), {r09, r36}, "synthetic");
  ASSERT_TRUE(t.has_value()) << t.error().message;
  ASSERT_EQ(t->Runways().size(), 2u);
  const Runway& placed = t->Runways()[0];
  EXPECT_NEAR(placed.elevation_m, 200.0, 2e-3);
  // Its far end is the geodesic's, 3000 m due east of the threshold.
  const GeodeticPoint start = std::get<GeodeticPoint>(r09.threshold);
  double end_lat = 0.0, end_lon = 0.0;
  GeographicLib::Geodesic::WGS84().Direct(start.latitude_deg, start.longitude_deg, 90.0, 3000.0,
                                          end_lat, end_lon);
  const math::Vec3 end = origin.RangeFromGeodetic({end_lat, end_lon, 0.0});
  const math::Vec3 threshold =
      origin.RangeFromGeodetic({start.latitude_deg, start.longitude_deg, 0.0});
  EXPECT_NEAR(placed.threshold_north_m, threshold.x(), 1e-9);
  EXPECT_NEAR(placed.threshold_east_m, threshold.y(), 1e-9);
  EXPECT_NEAR(placed.threshold_north_m + placed.length_m * std::cos(placed.heading_rad), end.x(),
              1e-6);
  EXPECT_NEAR(placed.threshold_east_m + placed.length_m * std::sin(placed.heading_rad), end.y(),
              1e-6);
  EXPECT_NEAR(placed.length_m, 3000.0, 1e-3);
  const double mid_n = 0.5 * (threshold.x() + end.x()), mid_e = 0.5 * (threshold.y() + end.y());
  EXPECT_EQ(t->RunwayAt(mid_n, mid_e), &placed);
  EXPECT_EQ(t->At(mid_n, mid_e).surface, Surface::kRunway);
  EXPECT_NEAR(t->HeightAt(mid_n, mid_e), 200.0, 2e-3);
  EXPECT_EQ(t->RunwayAt(-200.0, 2000.0)->name, "36");
}

TEST(DemLoader, RunwayOffTheDemIsNamed) {
  const geodesy::RangeOrigin origin = SyntheticOrigin();
  // 7 km east of the centre: beyond the 6 km range.
  RunwaySpec far{"18", GeodeticOfUtm(7000.0, 0.0), kPi, 2000.0, 45.0, 10.0};
  const auto t = LoadDemTerrain(kSyntheticDem, origin, Options(), {far}, "synthetic");
  ASSERT_FALSE(t.has_value());
  EXPECT_THAT(t.error().message,
              HasSubstr("synthetic-utm11.tif: runway 18 is off the terrain grid"));
  RunwaySpec no_latitude{"18", GeodeticPoint{95.0, 0.0}, kPi, 2000.0, 45.0, 10.0};
  EXPECT_THAT(LoadDemTerrain(kSyntheticDem, origin, Options(), {no_latitude}, "s").error().message,
              HasSubstr("runway 18: threshold latitude"));
}

TEST(DemLoader, ErrorsNameTheFileAndTheProblem) {
  const geodesy::RangeOrigin origin = SyntheticOrigin();
  const std::filesystem::path dir = Scratch("dem-errors");
  const auto error = [&](const std::filesystem::path& file, const DemOptions& options = Options()) {
    const auto g = LoadDemGrid(file, origin, options);
    return g.has_value() ? std::string("loaded") : g.error().message;
  };
  EXPECT_THAT(error(dir / "missing.tif"), HasSubstr("missing.tif: no such file"));
  std::ofstream(dir / "garbage.tif") << "this is not a GeoTIFF\n";
  EXPECT_THAT(error(dir / "garbage.tif"),
              HasSubstr("garbage.tif: GDAL cannot read it as a raster"));
  // An ESRI ASCII grid without its .prj: georeferenced, but in no known CRS.
  std::ofstream(dir / "no-crs.asc")
      << "ncols 3\nnrows 3\nxllcorner 0\nyllcorner 0\ncellsize 10\n1 2 3\n4 5 6\n7 8 9\n";
  EXPECT_THAT(error(dir / "no-crs.asc"),
              HasSubstr("no-crs.asc: has no coordinate reference system"));
  // The origin in Kansas: off the DEM.
  const auto kansas = geodesy::RangeOrigin::Make({38.5, -98.0, 500.0});
  EXPECT_THAT(LoadDemGrid(kSyntheticDem, *kansas, Options()).error().message,
              HasSubstr("the range origin (38.500000, -98.000000) is outside the DEM"));
  // A range wider than the DEM; and the same accepted, as no data.
  EXPECT_THAT(error(kSyntheticDem, Options(50.0, 9000.0)), HasSubstr("extends beyond the DEM"));
  DemOptions partial = Options(50.0, 9000.0);
  partial.allow_partial_coverage = true;
  const auto g = LoadDemGrid(kSyntheticDem, origin, partial);
  ASSERT_TRUE(g.has_value()) << g.error().message;
  EXPECT_EQ(g->height_m.front(), 0.0f);  // the south-west corner, 12.7 km out: off the DEM
  EXPECT_EQ(g->surface.front(), Surface::kWater);
  EXPECT_THAT(error(kSyntheticDem, Options(0.5)), HasSubstr("grid spacing 0.5"));
  EXPECT_THAT(error(kSyntheticDem, Options(25.0, 5.0)), HasSubstr("range radius 5.0"));
  EXPECT_THAT(error(kSyntheticDem, Options(1.0, 200000.0)), HasSubstr("too large"));
}

TEST(DemLoader, GeographicCrsDem) {
  // An ESRI ASCII grid in WGS84 latitude/longitude (with its .prj), 0.001 deg cells
  // about the origin, heights planar in degrees: 100 m + 1000 m per degree north +
  // 500 m per degree east. Bilinear on a plane is exact; the lat/lon-to-range map bends
  // it by 1e-9 /m^2, far under the 1e-4 m print rounding.
  const geodesy::RangeOrigin origin = *geodesy::RangeOrigin::Make({36.1, -115.2, 100.0});
  const double lat0 = 36.1, lon0 = -115.2, cell = 0.001;
  const int n = 200;
  const std::filesystem::path dir = Scratch("dem-geographic");
  {
    std::ofstream asc(dir / "ll.asc");
    asc.precision(10);
    asc << "ncols " << n << "\nnrows " << n << "\nxllcorner " << lon0 - 0.1 << "\nyllcorner "
        << lat0 - 0.1 << "\ncellsize " << cell << "\n";
    asc.precision(4);
    asc << std::fixed;
    for (int j = 0; j < n; ++j) {
      const double lat = lat0 + 0.1 - (j + 0.5) * cell;
      for (int i = 0; i < n; ++i) {
        const double lon = lon0 - 0.1 + (i + 0.5) * cell;
        asc << (i ? " " : "") << 100.0 + 1000.0 * (lat - lat0) + 500.0 * (lon - lon0);
      }
      asc << "\n";
    }
    std::ofstream(dir / "ll.prj")
        << "GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
           "PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]]";
  }
  const auto g = LoadDemGrid(dir / "ll.asc", origin, Options(50.0, 5000.0));
  ASSERT_TRUE(g.has_value()) << g.error().message;
  const Terrain t = *Terrain::FromGrid(*g, {}, "ll");
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> coordinate(-4900.0, 4900.0);
  for (int i = 0; i < 500; ++i) {
    const double north = coordinate(random), east = coordinate(random);
    const geodesy::Geodetic p = origin.GeodeticFromRange({north, east, 0.0});
    const double expected =
        100.0 + 1000.0 * (p.latitude_deg - lat0) + 500.0 * (p.longitude_deg - lon0);
    ASSERT_NEAR(t.HeightAt(north, east), expected, 1e-3) << north << ", " << east;
  }
}

// A one-band Float32 GeoTIFF in UTM 11N through GDAL's API, for what an ASCII grid
// cannot carry: a vertical unit, scale and offset, NaN pixels.
void WriteGeoTiff(const std::filesystem::path& file, const std::vector<float>& values, int size,
                  double cell, const char* unit, double scale, double offset) {
  GDALAllRegister();
  GDALDriverH driver = GDALGetDriverByName("GTiff");
  GDALDatasetH ds = GDALCreate(driver, file.string().c_str(), size, size, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6] = {kE0 - 0.5 * size * cell, cell, 0.0, kN0 + 0.5 * size * cell, 0.0, -cell};
  GDALSetGeoTransform(ds, gt);
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(srs, 32611);
  GDALSetSpatialRef(ds, srs);
  OSRDestroySpatialReference(srs);
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  GDALSetRasterUnitType(band, unit);
  GDALSetRasterScale(band, scale);
  GDALSetRasterOffset(band, offset);
  ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, size, size, const_cast<float*>(values.data()), size,
                         size, GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
}

TEST(DemLoader, VerticalUnitsScaleAndNanPixels) {
  const geodesy::RangeOrigin origin = SyntheticOrigin();
  const std::filesystem::path dir = Scratch("dem-units");
  const int size = 40;
  // 1000 raw, scale 0.5 and offset 100: 600 ft = 182.88 m; the west half NaN.
  std::vector<float> values(size * size, 1000.0f);
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size / 2; ++i) values[j * size + i] = std::nanf("");
  WriteGeoTiff(dir / "feet.tif", values, size, 100.0, "ft", 0.5, 100.0);
  DemOptions options = Options(50.0, 1500.0);
  options.no_data_height_m = -3.0;
  const auto g = LoadDemGrid(dir / "feet.tif", origin, options);
  ASSERT_TRUE(g.has_value()) << g.error().message;
  const Terrain t = *Terrain::FromGrid(*g, {}, "feet");
  EXPECT_NEAR(t.HeightAt(0.0, 1000.0), 600.0 * 0.3048, 1e-3);
  EXPECT_NEAR(t.HeightAt(0.0, -1000.0), -3.0, 1e-6);
  EXPECT_EQ(t.At(0.0, -1000.0).surface, Surface::kWater);

  WriteGeoTiff(dir / "furlongs.tif", values, size, 100.0, "furlong", 1.0, 0.0);
  EXPECT_THAT(LoadDemGrid(dir / "furlongs.tif", origin, options).error().message,
              HasSubstr("unknown vertical unit 'furlong'"));
}

TEST(DemLoader, RangeTerrainFromConfiguration) {
  const geodesy::RangeOrigin origin = SyntheticOrigin(180.0);
  RangeTerrainConfig flat;
  flat.runways.push_back({"27", RangePoint{0.0, 1000.0}, 1.5 * kPi, 2000.0, 45.0, std::nullopt});
  const auto f = LoadRangeTerrain(flat, origin);
  ASSERT_TRUE(f.has_value()) << f.error().message;
  EXPECT_TRUE(f->IsFlat());
  EXPECT_EQ(f->HeightAt(5.0, 5.0), 180.0);
  EXPECT_EQ(f->Runways()[0].elevation_m, 180.0);
  EXPECT_EQ(f->Name(), "flat");
  flat.runways[0].elevation_m = 250.0;
  EXPECT_THAT(LoadRangeTerrain(flat, origin).error().message, HasSubstr("runway 27"));

  RangeTerrainConfig dem;
  dem.dem = kSyntheticDem;
  dem.dem_options = Options(50.0, 5000.0);
  const auto d = LoadRangeTerrain(dem, origin);
  ASSERT_TRUE(d.has_value()) << d.error().message;
  EXPECT_FALSE(d->IsFlat());
  EXPECT_EQ(d->Name(), "synthetic-utm11.tif");
  EXPECT_NEAR(d->HeightAt(0.0, 0.0), 200.0, 2e-3);
  // Loading the same file again gives the same terrain, to the checksum.
  EXPECT_EQ(LoadRangeTerrain(dem, origin)->Checksum(), d->Checksum());
}

}  // namespace
}  // namespace sortie::environment
