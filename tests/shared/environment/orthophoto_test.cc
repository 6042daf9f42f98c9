// The range's orthophoto through GDAL: an RGB GeoTIFF in UTM 11N written by the test
// (a green field with a red patch 450 m north and 250 m east of the origin) resampled
// onto the range's square, the patch where it belongs; a grey one-band image; and the
// named errors: no file, a file GDAL cannot read, an image that does not cover the
// range, two bands, no CRS. And the range file's `orthophoto` key, relative to it.
#include "shared/environment/dem/orthophoto.h"

#include <gdal.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ogr_srs_api.h>

#include <GeographicLib/UTMUPS.hpp>
#include <fstream>

#include "shared/environment/dem/range_config_file.h"
#include "tests/support/server_process.h"

namespace sortie::environment {
namespace {

using ::testing::HasSubstr;

constexpr int kZone = 11;
constexpr double kE0 = 640000.0, kN0 = 4000000.0;  // the origin, in UTM 11N

geodesy::RangeOrigin Origin() {
  double lat = 0.0, lon = 0.0;
  GeographicLib::UTMUPS::Reverse(kZone, true, kE0, kN0, lat, lon);
  return *geodesy::RangeOrigin::Make({lat, lon, 200.0});
}

std::filesystem::path Scratch(const std::string& stem) {
  return testing::UniqueTestDirectory(::testing::TempDir(), stem);
}

// A `size` x `size` image of `cell` m pixels centred on the origin, `bands` bands of
// 8 bits: green with a red square of easting 200..300 m and northing 400..500 m from the
// origin (bands beyond 3 are 255). srs false: no CRS.
void WriteImage(const std::filesystem::path& file, int size, double cell, int bands,
                bool srs = true) {
  GDALAllRegister();
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), file.string().c_str(), size, size,
                               bands, GDT_Byte, nullptr);
  ASSERT_NE(ds, nullptr);
  double gt[6] = {kE0 - 0.5 * size * cell, cell, 0.0, kN0 + 0.5 * size * cell, 0.0, -cell};
  GDALSetGeoTransform(ds, gt);
  if (srs) {
    OGRSpatialReferenceH s = OSRNewSpatialReference(nullptr);
    OSRImportFromEPSG(s, 32611);
    GDALSetSpatialRef(ds, s);
    OSRDestroySpatialReference(s);
  }
  const std::uint8_t field[3] = {60, 120, 50}, patch[3] = {255, 0, 0};
  std::vector<std::uint8_t> values(static_cast<std::size_t>(size) * size);
  for (int b = 0; b < bands; ++b) {
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const double x = (i + 0.5) * cell - 0.5 * size * cell,
                     y = 0.5 * size * cell - (j + 0.5) * cell;
        const bool red = x >= 200.0 && x <= 300.0 && y >= 400.0 && y <= 500.0;
        values[static_cast<std::size_t>(j) * size + i] = b < 3 ? (red ? patch : field)[b] : 255;
      }
    ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, b + 1), GF_Write, 0, 0, size, size, values.data(),
                           size, size, GDT_Byte, 0, 0),
              CE_None);
  }
  GDALClose(ds);
}

const std::uint8_t* Texel(const Orthophoto& o, double north_m, double east_m) {
  const int r = static_cast<int>(std::lround((north_m - o.north0_m) / o.spacing_m));
  const int c = static_cast<int>(std::lround((east_m - o.east0_m) / o.spacing_m));
  return o.rgb.data() + (static_cast<std::size_t>(r) * o.cols + c) * 3;
}

TEST(Orthophoto, AnRgbGeoTiffIsResampledOntoTheRangeWithItsPatchInPlace) {
  const auto dir = Scratch("orthophoto");
  WriteImage(dir / "photo.tif", 600, 5.0, 4);  // 3 km of 5 m pixels, with an alpha band
  const auto photo = LoadOrthophoto(dir / "photo.tif", Origin(), 1000.0);
  ASSERT_TRUE(photo) << photo.error().message;
  EXPECT_EQ(photo->rows, 2001);
  EXPECT_EQ(photo->cols, 2001);
  EXPECT_DOUBLE_EQ(photo->spacing_m, 1.0);
  EXPECT_DOUBLE_EQ(photo->north0_m, -1000.0);
  ASSERT_EQ(photo->rgb.size(), 2001u * 2001u * 3u);
  // The patch's centre (UTM's grid north is 0.9 deg off true north there: 8 m at 515 m).
  const std::uint8_t* red = Texel(*photo, 450.0, 250.0);
  EXPECT_EQ(red[0], 255);
  EXPECT_EQ(red[1], 0);
  EXPECT_EQ(red[2], 0);
  for (const auto& [north, east] :
       {std::pair{0.0, 0.0}, {-450.0, -250.0}, {450.0, -250.0}, {900.0, 900.0}}) {
    const std::uint8_t* green = Texel(*photo, north, east);
    EXPECT_EQ(green[0], 60) << north << ", " << east;
    EXPECT_EQ(green[1], 120) << north << ", " << east;
  }
  // A larger range is drawn coarser: at most kMaxOrthophotoTexels a side.
  const auto coarse = LoadOrthophoto(dir / "photo.tif", Origin(), 1400.0);
  ASSERT_TRUE(coarse) << coarse.error().message;
  EXPECT_EQ(coarse->rows, kMaxOrthophotoTexels);
  EXPECT_EQ(Texel(*coarse, 450.0, 250.0)[0], 255);
}

TEST(Orthophoto, AGreyImageIsGreyInEveryChannel) {
  const auto dir = Scratch("orthophoto-grey");
  WriteImage(dir / "grey.tif", 200, 10.0, 1);
  const auto photo = LoadOrthophoto(dir / "grey.tif", Origin(), 500.0);
  ASSERT_TRUE(photo) << photo.error().message;
  const std::uint8_t* t = Texel(*photo, 0.0, 0.0);
  EXPECT_EQ(t[0], 60);
  EXPECT_EQ(t[1], 60);
  EXPECT_EQ(t[2], 60);
}

TEST(Orthophoto, ErrorsNameTheFileAndTheProblem) {
  const auto dir = Scratch("orthophoto-bad");
  const auto error = [&](const std::filesystem::path& file, double radius_m = 1000.0) {
    const auto photo = LoadOrthophoto(file, Origin(), radius_m);
    return photo ? std::string("accepted") : photo.error().message;
  };
  EXPECT_THAT(error(dir / "missing.tif"), HasSubstr("missing.tif: orthophoto: no such file"));
  std::ofstream(dir / "corrupt.tif") << "II*\0 this is not a TIFF";
  EXPECT_THAT(error(dir / "corrupt.tif"),
              HasSubstr("corrupt.tif: orthophoto: GDAL cannot read it as a raster"));
  WriteImage(dir / "small.tif", 100, 5.0, 3);  // 500 m across
  EXPECT_THAT(error(dir / "small.tif"),
              HasSubstr("small.tif: orthophoto: does not cover the range (radius 1000"));
  EXPECT_THAT(error(dir / "small.tif"), HasSubstr("texels fall outside it"));
  WriteImage(dir / "two.tif", 600, 5.0, 2);
  EXPECT_THAT(error(dir / "two.tif"), HasSubstr("has 2 bands"));
  WriteImage(dir / "nocrs.tif", 600, 5.0, 3, false);
  EXPECT_THAT(error(dir / "nocrs.tif"), HasSubstr("no coordinate reference system"));
  EXPECT_THAT(error(dir / "small.tif", 1.0), HasSubstr("radius"));
}

TEST(Orthophoto, TheRangeFileNamesItRelativeToItself) {
  const auto dir = Scratch("orthophoto-config");
  std::ofstream(dir / "range.toml") << "[range]\northophoto = \"images/photo.tif\"\n";
  const auto config = LoadRangeConfigFile(dir / "range.toml");
  ASSERT_TRUE(config) << config.error().message;
  EXPECT_EQ(config->terrain.orthophoto, dir / "images/photo.tif");
  std::ofstream(dir / "bad.toml") << "[range]\northophoto = 3\n";
  const auto bad = LoadRangeConfigFile(dir / "bad.toml");
  ASSERT_FALSE(bad);
  EXPECT_THAT(bad.error().message, HasSubstr("bad.toml:2: key 'orthophoto' has the wrong type"));
}

}  // namespace
}  // namespace sortie::environment
