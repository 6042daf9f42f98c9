// The server's configuration: defaults, a TOML file, flags over the file, and errors
// that name the flag or the file's line.
#include "server/net/server_config.h"

#include <fstream>
#include <numbers>
#include <variant>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/server_process.h"

namespace sortie::server {
namespace {

using ::testing::HasSubstr;

std::expected<ServerConfig, Error> Parse(std::vector<std::string> args) {
  args.insert(args.begin(), "sortie-server");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  return ParseServerConfig(static_cast<int>(argv.size()), argv.data());
}

TEST(ServerConfig, DefaultsAreSafe) {
  const auto config = Parse({});
  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_EQ(config->server.listen_address, "127.0.0.1");  // loopback unless asked
  EXPECT_EQ(config->server.port, 47800);
  EXPECT_EQ(config->database, "sortie.db");
  EXPECT_EQ(config->server.limits.max_frame_bytes, 65536u);
  EXPECT_TRUE(config->server.instructor_token.empty());  // read from or generated into <db>.token
}

TEST(ServerConfig, FileValuesAndFlagsOverThem) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-config");
  const auto file = dir / "range.toml";
  std::ofstream(file) << "listen = \"0.0.0.0\"\nport = 5000\ndatabase = \"range.db\"\nmax_frame_bytes = 4096\n"
                         "heartbeat_timeout_ms = 2500\nlog_level = \"debug\"\n[origin]\nlatitude_deg = 36.2\n"
                         "longitude_deg = -115.0\naltitude_m = 570.0\n";
  const auto config = Parse({"--config", file.string(), "--port", "6000"});
  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_EQ(config->server.listen_address, "0.0.0.0");
  EXPECT_EQ(config->server.port, 6000);  // the flag wins
  EXPECT_EQ(config->database, "range.db");
  EXPECT_EQ(config->server.limits.max_frame_bytes, 4096u);
  EXPECT_EQ(config->server.heartbeat_timeout.count(), 2500);
  EXPECT_EQ(config->log_level, "debug");
  EXPECT_DOUBLE_EQ(config->server.default_origin.latitude_deg, 36.2);
  EXPECT_DOUBLE_EQ(config->server.default_origin.altitude_m, 570.0);
}

TEST(ServerConfig, BadInputIsNamed) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-config-bad");
  const auto broken = dir / "broken.toml";
  std::ofstream(broken) << "port = 5000\nlisten = \n";
  EXPECT_THAT(Parse({"--config", broken.string()}).error().message, HasSubstr("broken.toml:2"));
  const auto wrong_type = dir / "wrong.toml";
  std::ofstream(wrong_type) << "port = \"high\"\n";
  EXPECT_THAT(Parse({"--config", wrong_type.string()}).error().message, HasSubstr("wrong.toml:1: key 'port'"));
  EXPECT_THAT(Parse({"--config", (dir / "missing.toml").string()}).error().message, HasSubstr("missing.toml"));
  EXPECT_THAT(Parse({"--max-frame-bytes", "10"}).error().message, HasSubstr("--max-frame-bytes"));
  EXPECT_THAT(Parse({"--port", "70000"}).error().message, HasSubstr("--port"));
  EXPECT_THAT(Parse({"--log-level", "loud"}).error().message, HasSubstr("--log-level"));
  EXPECT_THAT(Parse({"--bogus"}).error().message, HasSubstr("--bogus"));
  const auto origin = dir / "origin.toml";
  std::ofstream(origin) << "[origin]\nlatitude_deg = 95.0\n";
  EXPECT_THAT(Parse({"--config", origin.string()}).error().message, HasSubstr("origin"));
}

TEST(ServerConfig, WithoutARangeTheGroundIsFlatAndTheAirCalm) {
  const auto config = Parse({});
  ASSERT_TRUE(config.has_value()) << config.error().message;
  EXPECT_TRUE(config->range.terrain.dem.empty());
  EXPECT_TRUE(config->range.terrain.runways.empty());
  EXPECT_EQ(config->range.weather.wind_speed_mps, 0.0);
  EXPECT_EQ(config->range.weather.turbulence, environment::TurbulenceSeverity::kNone);
}

TEST(ServerConfig, RangeTerrainRunwaysAndWeather) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-config-range");
  const auto file = dir / "range.toml";
  std::ofstream(file) << "[range]\n"
                         "dem = \"terrain/range.tif\"\n"
                         "name = \"Tainan\"\n"
                         "grid_spacing_m = 25\n"
                         "radius_m = 15000.0\n"
                         "allow_partial_coverage = true\n"
                         "[[range.runway]]\n"
                         "name = \"36\"\n"
                         "threshold_latitude_deg = 22.95\n"
                         "threshold_longitude_deg = 120.2\n"
                         "heading_deg = 0.5\n"
                         "length_m = 3050\n"
                         "width_m = 45\n"
                         "[[range.runway]]\n"
                         "name = \"09\"\n"
                         "threshold_north_m = -1200.0\n"
                         "threshold_east_m = 300.0\n"
                         "heading_deg = 90\n"
                         "length_m = 1800\n"
                         "width_m = 30\n"
                         "elevation_m = 12.5\n"
                         "[range.weather]\n"
                         "wind_speed_kts = 12\n"
                         "wind_from_deg = 270\n"
                         "wind_reference_height_m = 6.1\n"
                         "turbulence = \"moderate\"\n"
                         "cloud_coverage_oktas = 6\n"
                         "cloud_base_m = 1200\n"
                         "cloud_tops_m = 2400.5\n";
  const auto config = Parse({"--config", file.string()});
  ASSERT_TRUE(config.has_value()) << config.error().message;
  const environment::RangeTerrainConfig& t = config->range.terrain;
  EXPECT_EQ(t.dem, dir / "terrain/range.tif");  // relative to the file
  EXPECT_EQ(t.name, "Tainan");
  EXPECT_EQ(t.dem_options.grid_spacing_m, 25.0);
  EXPECT_EQ(t.dem_options.radius_m, 15000.0);
  EXPECT_TRUE(t.dem_options.allow_partial_coverage);
  ASSERT_EQ(t.runways.size(), 2u);
  const auto* geodetic = std::get_if<environment::GeodeticPoint>(&t.runways[0].threshold);
  ASSERT_NE(geodetic, nullptr);
  EXPECT_DOUBLE_EQ(geodetic->latitude_deg, 22.95);
  EXPECT_DOUBLE_EQ(t.runways[0].heading_rad, 0.5 * std::numbers::pi / 180.0);
  EXPECT_EQ(t.runways[0].length_m, 3050.0);
  EXPECT_FALSE(t.runways[0].elevation_m.has_value());  // from the DEM at load
  const auto* local = std::get_if<environment::RangePoint>(&t.runways[1].threshold);
  ASSERT_NE(local, nullptr);
  EXPECT_EQ(local->north_m, -1200.0);
  EXPECT_EQ(t.runways[1].elevation_m, 12.5);
  const environment::WeatherConfig& w = config->range.weather;
  EXPECT_NEAR(w.wind_speed_mps, 12.0 * 1852.0 / 3600.0, 1e-12);
  EXPECT_NEAR(w.wind_from_rad, 1.5 * std::numbers::pi, 1e-12);
  EXPECT_EQ(w.reference_height_m, 6.1);
  EXPECT_EQ(w.turbulence, environment::TurbulenceSeverity::kModerate);
  EXPECT_EQ(w.clouds.coverage_oktas, 6);
  EXPECT_EQ(w.clouds.base_m, 1200.0);
  EXPECT_EQ(w.clouds.tops_m, 2400.5);
  EXPECT_TRUE(environment::WindModel::Make(w).has_value());
}

TEST(ServerConfig, RangeErrorsNameTheLineAndKey) {
  const auto dir = testing::UniqueTestDirectory(::testing::TempDir(), "server-config-range-bad");
  const auto error = [&](const std::string& name, const std::string& text) {
    const auto file = dir / name;
    std::ofstream(file) << text;
    const auto config = Parse({"--config", file.string()});
    return config.has_value() ? std::string("accepted") : config.error().message;
  };
  EXPECT_THAT(error("typo.toml", "[range]\nradius = 5000\n"), HasSubstr("typo.toml:2: unknown key 'radius' in [range]"));
  EXPECT_THAT(error("type.toml", "[range]\ngrid_spacing_m = \"fine\"\n"),
              HasSubstr("type.toml:2: key 'grid_spacing_m' has the wrong type"));
  const std::string runway = "[range]\n[[range.runway]]\nname = \"27\"\nheading_deg = 270\nlength_m = 2000\n";
  EXPECT_THAT(error("width.toml", runway + "threshold_north_m = 0\nthreshold_east_m = 0\n"),
              HasSubstr("width.toml:2: [[range.runway]] needs 'width_m'"));
  EXPECT_THAT(error("both.toml", runway + "width_m = 45\nthreshold_north_m = 0\nthreshold_latitude_deg = 1\n"),
              HasSubstr("runway 27 needs its threshold"));
  EXPECT_THAT(error("half.toml", runway + "width_m = 45\nthreshold_north_m = 0\n"),
              HasSubstr("needs 'threshold_east_m'"));
  EXPECT_THAT(error("rwkey.toml", runway + "width_m = 45\nthreshold_north_m = 0\nthreshold_east_m = 0\nlen = 3\n"),
              HasSubstr("rwkey.toml:9: unknown key 'len' in [[range.runway]]"));
  EXPECT_THAT(error("severity.toml", "[range.weather]\nturbulence = \"strong\"\n"),
              HasSubstr("severity.toml:1: turbulence 'strong' is not one of none, light, moderate, severe"));
  EXPECT_THAT(error("gale.toml", "[range.weather]\nwind_speed_kts = 500\n"),
              HasSubstr("gale.toml:1: [range.weather]: weather: wind_speed_mps 257.2"));
  EXPECT_THAT(error("nan.toml", "[range.weather]\nwind_from_deg = nan\n"), HasSubstr("wind_from_rad"));
  EXPECT_THAT(
      error("oktas.toml", "[range.weather]\ncloud_coverage_oktas = 9\n"),
      HasSubstr("oktas.toml:1: [range.weather]: weather: clouds.coverage_oktas 9 is outside 0..8"));
  EXPECT_THAT(
      error(
          "tops.toml",
          "[range.weather]\ncloud_coverage_oktas = 8\ncloud_base_m = 3000\ncloud_tops_m = 2000\n"),
      HasSubstr("tops.toml:1: [range.weather]: weather: clouds.tops_m 2000"));
  EXPECT_THAT(error("okneg.toml", "[range.weather]\ncloud_coverage_oktas = -2\n"),
              HasSubstr("key 'cloud_coverage_oktas' has the wrong type"));
  EXPECT_THAT(error("wkey.toml", "[range.weather]\ngusts = true\n"), HasSubstr("unknown key 'gusts' in [range.weather]"));
}

}  // namespace
}  // namespace sortie::server
