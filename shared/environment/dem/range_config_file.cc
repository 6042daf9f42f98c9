#include "shared/environment/dem/range_config_file.h"

#include <algorithm>
#include <cstdint>

#include "shared/common/toml_fields.h"
#include "shared/math/units.h"

namespace sortie::environment {
namespace {

using toml_fields::CheckKeys;
using toml_fields::Read;
using toml_fields::Required;
using toml_fields::Where;

std::expected<RunwaySpec, Error> ReadRunway(const toml::table& t,
                                                         const std::string& file) {
  constexpr const char* kSection = "[[range.runway]]";
  if (auto r = CheckKeys(
          t, file, kSection,
          {"name", "threshold_latitude_deg", "threshold_longitude_deg", "threshold_north_m",
           "threshold_east_m", "heading_deg", "length_m", "width_m", "elevation_m"});
      !r)
    return std::unexpected(r.error());
  RunwaySpec spec;
  if (auto r = Read(t, file, "name", spec.name); !r) return std::unexpected(r.error());
  const std::string here = file + ":" + std::to_string(t.source().begin.line);
  if (spec.name.empty()) return std::unexpected(Error{here + ": " + kSection + " needs a 'name'"});
  const bool geodetic = t.get("threshold_latitude_deg") || t.get("threshold_longitude_deg");
  const bool local = t.get("threshold_north_m") || t.get("threshold_east_m");
  if (geodetic == local)
    return std::unexpected(
        Error{here + ": runway " + spec.name +
              " needs its threshold as threshold_latitude_deg and threshold_longitude_deg, or as "
              "threshold_north_m and threshold_east_m (one pair)"});
  const auto number = [&](const char* key) { return Required(t, file, kSection, key); };
  if (geodetic) {
    auto lat = number("threshold_latitude_deg");
    if (!lat) return std::unexpected(lat.error());
    auto lon = number("threshold_longitude_deg");
    if (!lon) return std::unexpected(lon.error());
    spec.threshold = GeodeticPoint{*lat, *lon};
  } else {
    auto north = number("threshold_north_m");
    if (!north) return std::unexpected(north.error());
    auto east = number("threshold_east_m");
    if (!east) return std::unexpected(east.error());
    spec.threshold = RangePoint{*north, *east};
  }
  auto heading = number("heading_deg");
  if (!heading) return std::unexpected(heading.error());
  spec.heading_rad = units::DegToRad(*heading);
  auto length = number("length_m");
  if (!length) return std::unexpected(length.error());
  spec.length_m = *length;
  auto width = number("width_m");
  if (!width) return std::unexpected(width.error());
  spec.width_m = *width;
  if (t.get("elevation_m")) {
    auto elevation = number("elevation_m");
    if (!elevation) return std::unexpected(elevation.error());
    spec.elevation_m = *elevation;
  }
  return spec;
}

}  // namespace

std::expected<void, Error> ReadRangeTable(const toml::table& range, const std::string& file,
                                          RangeEnvironmentConfig& out) {
  const auto check = [](std::expected<void, Error> r) { return r; };
  if (auto r = CheckKeys(range, file, "[range]",
                         {"dem", "name", "grid_spacing_m", "radius_m", "no_data_height_m",
                          "allow_partial_coverage", "runway", "weather", "orthophoto"});
      !r)
    return r;
  RangeTerrainConfig& terrain = out.terrain;
  std::string dem, orthophoto;
  for (auto r :
       {check(Read(range, file, "dem", dem)), check(Read(range, file, "orthophoto", orthophoto)),
        check(Read(range, file, "name", terrain.name)),
        check(Read(range, file, "grid_spacing_m", terrain.dem_options.grid_spacing_m)),
        check(Read(range, file, "radius_m", terrain.dem_options.radius_m)),
        check(Read(range, file, "no_data_height_m", terrain.dem_options.no_data_height_m))})
    if (!r) return r;
  if (const toml::node* partial = range.get("allow_partial_coverage")) {
    const auto flag = partial->value<bool>();
    if (!flag)
      return std::unexpected(
          Error{Where(file, *partial) + ": key 'allow_partial_coverage' has the wrong type"});
    terrain.dem_options.allow_partial_coverage = *flag;
  }
  if (!dem.empty()) {
    // Relative to the configuration file, so a range's files travel together.
    const std::filesystem::path dem_path(dem);
    terrain.dem =
        dem_path.is_absolute() ? dem_path : std::filesystem::path(file).parent_path() / dem_path;
  }
  if (!orthophoto.empty()) {
    const std::filesystem::path path(orthophoto);
    terrain.orthophoto =
        path.is_absolute() ? path : std::filesystem::path(file).parent_path() / path;
  }
  if (const toml::node* runways = range.get("runway")) {
    const toml::array* list = runways->as_array();
    if (!list)
      return std::unexpected(
          Error{Where(file, *runways) + ": 'runway' must be a [[range.runway]] list"});
    for (const toml::node& item : *list) {
      const toml::table* runway = item.as_table();
      if (!runway)
        return std::unexpected(
            Error{Where(file, item) + ": a [[range.runway]] entry must be a table"});
      auto spec = ReadRunway(*runway, file);
      if (!spec) return std::unexpected(spec.error());
      terrain.runways.push_back(std::move(*spec));
    }
  }
  if (const toml::node* weather_node = range.get("weather")) {
    const toml::table* weather = weather_node->as_table();
    if (!weather)
      return std::unexpected(
          Error{Where(file, *weather_node) + ": 'weather' must be a [range.weather] table"});
    if (auto r = CheckKeys(
            *weather, file, "[range.weather]",
            {"wind_speed_kts", "wind_from_deg", "wind_reference_height_m", "roughness_length_m",
             "turbulence", "cloud_coverage_oktas", "cloud_base_m", "cloud_tops_m"});
        !r)
      return r;
    WeatherConfig& w = out.weather;
    double speed_kts = w.wind_speed_mps / units::kMetresPerSecondPerKnot;
    double from_deg = units::RadToDeg(w.wind_from_rad);
    std::string turbulence = ToString(w.turbulence);
    std::int64_t oktas = w.clouds.coverage_oktas;
    for (auto r : {check(Read(*weather, file, "wind_speed_kts", speed_kts)),
                   check(Read(*weather, file, "wind_from_deg", from_deg)),
                   check(Read(*weather, file, "wind_reference_height_m", w.reference_height_m)),
                   check(Read(*weather, file, "roughness_length_m", w.roughness_length_m)),
                   check(Read(*weather, file, "turbulence", turbulence)),
                   check(Read(*weather, file, "cloud_coverage_oktas", oktas)),
                   check(Read(*weather, file, "cloud_base_m", w.clouds.base_m)),
                   check(Read(*weather, file, "cloud_tops_m", w.clouds.tops_m))})
      if (!r) return r;
    w.wind_speed_mps = speed_kts * units::kMetresPerSecondPerKnot;
    w.wind_from_rad = units::DegToRad(from_deg);
    const auto severity = ParseTurbulenceSeverity(turbulence);
    if (!severity) return std::unexpected(severity.error().WithContext(Where(file, *weather_node)));
    w.turbulence = *severity;
    // Beyond int's range stays out of 0..8 (refused below), never wraps into it.
    w.clouds.coverage_oktas = static_cast<int>(std::min<std::int64_t>(oktas, 1000));
    // Checked now, at start-up, with the file named; the limits are WindModel's.
    if (auto model = WindModel::Make(w); !model)
      return std::unexpected(
          model.error().WithContext(Where(file, *weather_node) + ": [range.weather]"));
  }
  return {};
}


std::expected<RangeEnvironmentConfig, Error> LoadRangeConfigFile(const std::filesystem::path& file) {
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    return std::unexpected(Error{file.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                                 std::string(e.description())});
  }
  RangeEnvironmentConfig config;
  if (const toml::table* range = root["range"].as_table())
    if (auto r = ReadRangeTable(*range, file.string(), config); !r) return std::unexpected(r.error());
  return config;
}

}  // namespace sortie::environment
