#include "shared/environment/dem/dem_loader.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string_view>
#include <system_error>

#include "shared/environment/dem/detail/gdal_handles.h"

namespace sortie::environment {
namespace {

constexpr int kLatticeStep = 16;  // samples between exactly transformed lattice nodes
constexpr double kMaxSamples = 64.0 * 1024 * 1024;

using detail::Dataset;
using detail::LastGdalMessage;
using detail::OpenGeoRaster;
using detail::QuietGdalErrors;
using detail::Srs;
using detail::Transform;

// Metres per vertical unit of the band, or 0 if the unit is not one we know.
double MetresPerUnit(std::string_view unit) {
  if (unit.empty() || unit == "m" || unit == "metre" || unit == "meter" || unit == "metres" ||
      unit == "meters")
    return 1.0;
  if (unit == "ft" || unit == "foot" || unit == "feet" || unit == "international foot")
    return 0.3048;
  if (unit == "US survey foot" || unit == "us-ft" || unit == "ftUS") return 1200.0 / 3937.0;
  return 0.0;
}

// The band's window we read, in pixels, and its samples (as float, after scale and
// offset; NaN for no data).
struct Window {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<float> value;
};

// Bilinear between pixel centres at pixel coordinates (fx, fy) of the whole raster
// (centre of pixel i at i + 0.5), reweighting over valid pixels. Returns NaN when at
// least half of the weight is no data. Pre: the point is inside the raster's extent and
// the window holds the pixels around it.
double SampleDem(const Window& w, int raster_width, int raster_height, double fx, double fy) {
  const double cx = std::clamp(fx - 0.5, 0.0, raster_width - 1.0);
  const double cy = std::clamp(fy - 0.5, 0.0, raster_height - 1.0);
  const int i0 = static_cast<int>(cx), j0 = static_cast<int>(cy);
  const int i1 = std::min(i0 + 1, raster_width - 1), j1 = std::min(j0 + 1, raster_height - 1);
  const double tx = cx - i0, ty = cy - j0;
  const auto at = [&](int i, int j) {
    const int wi = std::clamp(i - w.x0, 0, w.width - 1), wj = std::clamp(j - w.y0, 0, w.height - 1);
    return static_cast<double>(w.value[static_cast<std::size_t>(wj) * w.width + wi]);
  };
  const double v[4] = {at(i0, j0), at(i1, j0), at(i0, j1), at(i1, j1)};
  const double weight[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
  double sum = 0.0, valid = 0.0;
  for (int k = 0; k < 4; ++k)
    if (!std::isnan(v[k])) {
      sum += weight[k] * v[k];
      valid += weight[k];
    }
  if (valid <= 0.5) return std::nan("");
  return sum / valid;
}

}  // namespace

std::expected<HeightGrid, Error> LoadDemGrid(const std::filesystem::path& file,
                                             const geodesy::RangeOrigin& origin,
                                             const DemOptions& options) {
  const std::string name = file.string();
  const auto fail = [&](const std::string& what) {
    return std::unexpected(Error{name + ": " + what});
  };
  if (!std::isfinite(options.grid_spacing_m) || options.grid_spacing_m < 1.0 ||
      options.grid_spacing_m > 1000.0)
    return fail("grid spacing " + std::to_string(options.grid_spacing_m) +
                " m is outside 1..1000 m");
  if (!std::isfinite(options.radius_m) || options.radius_m < options.grid_spacing_m ||
      options.radius_m > 200000.0)
    return fail("range radius " + std::to_string(options.radius_m) + " m is outside " +
                std::to_string(options.grid_spacing_m) + "..200000 m");
  if (!std::isfinite(options.no_data_height_m) || options.no_data_height_m < -500.0 ||
      options.no_data_height_m > 9000.0)
    return fail("no-data height " + std::to_string(options.no_data_height_m) +
                " m is outside -500..9000 m");
  const int half = static_cast<int>(std::ceil(options.radius_m / options.grid_spacing_m - 1e-9));
  const int n = 2 * half + 1;
  if (static_cast<double>(n) * n > kMaxSamples)
    return fail("a " + std::to_string(n) + " x " + std::to_string(n) +
                " grid is too large (at most 64 M samples): raise the spacing or lower the radius");

  const QuietGdalErrors quiet;
  auto raster = OpenGeoRaster(name);  // GDAL's virtual file systems (/vsizip/, ...) too
  if (!raster) return fail(raster.error());
  const Dataset& ds = raster->dataset;
  if (GDALGetRasterCount(ds.get()) < 1) return fail("has no raster band");
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  const int raster_width = raster->width, raster_height = raster->height;
  if (raster_width < 2 || raster_height < 2) return fail("the raster is smaller than 2 x 2 pixels");
  const double* gt = raster->geotransform;
  const double* inverse = raster->inverse;
  const Srs& dem_srs = raster->srs;
  const Transform& to_dem = raster->from_wgs84;
  const char* crs_name = OSRGetName(dem_srs.get());
  const std::string crs = crs_name != nullptr ? crs_name : "its CRS";

  // Pixel coordinates (corner-based: pixel i spans i..i+1) of geodetic points.
  const auto to_pixels = [&](std::vector<double>& x, std::vector<double>& y, std::vector<int>& ok) {
    std::vector<double> z(x.size(), 0.0);
    OCTTransformEx(to_dem.get(), static_cast<int>(x.size()), x.data(), y.data(), z.data(),
                   ok.data());
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!ok[i] || !std::isfinite(x[i]) || !std::isfinite(y[i])) {
        ok[i] = 0;
        continue;
      }
      const double px = inverse[0] + inverse[1] * x[i] + inverse[2] * y[i];
      const double py = inverse[3] + inverse[4] * x[i] + inverse[5] * y[i];
      x[i] = px;
      y[i] = py;
    }
  };
  const auto inside_raster = [&](double px, double py) {
    return px >= 0.0 && px <= raster_width && py >= 0.0 && py <= raster_height;
  };

  // The origin must be on the DEM.
  {
    std::vector<double> x{origin.Origin().longitude_deg}, y{origin.Origin().latitude_deg};
    std::vector<int> ok(1, 0);
    to_pixels(x, y, ok);
    if (!ok[0] || !inside_raster(x[0], y[0])) {
      const double x_lo = std::min(gt[0], gt[0] + gt[1] * raster_width + gt[2] * raster_height);
      const double x_hi = std::max(gt[0], gt[0] + gt[1] * raster_width + gt[2] * raster_height);
      const double y_lo = std::min(gt[3], gt[3] + gt[4] * raster_width + gt[5] * raster_height);
      const double y_hi = std::max(gt[3], gt[3] + gt[4] * raster_width + gt[5] * raster_height);
      return fail("the range origin (" + std::to_string(origin.Origin().latitude_deg) + ", " +
                  std::to_string(origin.Origin().longitude_deg) +
                  ") is outside the DEM, which covers x " + std::to_string(x_lo) + ".." +
                  std::to_string(x_hi) + ", y " + std::to_string(y_lo) + ".." +
                  std::to_string(y_hi) + " in " + crs);
    }
  }

  // The lattice: exact pixel coordinates every kLatticeStep samples and at the last.
  std::vector<int> nodes;
  for (int i = 0; i < n - 1; i += kLatticeStep) nodes.push_back(i);
  nodes.push_back(n - 1);
  const std::size_t m = nodes.size();
  const double north0 = -half * options.grid_spacing_m, east0 = north0;
  std::vector<double> node_x(m * m), node_y(m * m);
  std::vector<int> node_ok(m * m, 0);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) {
      const geodesy::Geodetic g =
          origin.GeodeticFromRange({north0 + nodes[a] * options.grid_spacing_m,
                                    east0 + nodes[b] * options.grid_spacing_m, 0.0});
      node_x[a * m + b] = g.longitude_deg;
      node_y[a * m + b] = g.latitude_deg;
    }
  to_pixels(node_x, node_y, node_ok);

  // Read the part of the band the grid covers (and a pixel around it).
  double px_lo = raster_width, px_hi = 0.0, py_lo = raster_height, py_hi = 0.0;
  for (std::size_t k = 0; k < m * m; ++k)
    if (node_ok[k]) {
      px_lo = std::min(px_lo, node_x[k]);
      px_hi = std::max(px_hi, node_x[k]);
      py_lo = std::min(py_lo, node_y[k]);
      py_hi = std::max(py_hi, node_y[k]);
    }
  Window w;
  w.x0 = std::clamp(static_cast<int>(std::floor(std::max(px_lo, 0.0))) - 2, 0, raster_width - 1);
  w.y0 = std::clamp(static_cast<int>(std::floor(std::max(py_lo, 0.0))) - 2, 0, raster_height - 1);
  const int x1 = std::clamp(static_cast<int>(std::ceil(std::min(px_hi, 1.0 * raster_width))) + 2,
                            w.x0 + 1, raster_width);
  const int y1 = std::clamp(static_cast<int>(std::ceil(std::min(py_hi, 1.0 * raster_height))) + 2,
                            w.y0 + 1, raster_height);
  w.width = x1 - w.x0;
  w.height = y1 - w.y0;
  w.value.resize(static_cast<std::size_t>(w.width) * w.height);
  if (GDALRasterIO(band, GF_Read, w.x0, w.y0, w.width, w.height, w.value.data(), w.width, w.height,
                   GDT_Float32, 0, 0) != CE_None)
    return fail("reading the elevation band failed (" + LastGdalMessage() + ")");
  int has_no_data = 0, has_scale = 0, has_offset = 0;
  const double no_data = GDALGetRasterNoDataValue(band, &has_no_data);
  const double scale = GDALGetRasterScale(band, &has_scale);
  const double offset = GDALGetRasterOffset(band, &has_offset);
  const char* unit_raw = GDALGetRasterUnitType(band);
  const std::string unit = unit_raw != nullptr ? unit_raw : "";
  const double metres_per_unit = MetresPerUnit(unit);
  if (metres_per_unit == 0.0)
    return fail("unknown vertical unit '" + unit + "' (metres or feet expected)");
  const float no_data_f = static_cast<float>(no_data);
  for (float& v : w.value) {
    if ((has_no_data && v == no_data_f) || std::isnan(v)) {
      v = std::nanf("");
      continue;
    }
    double h = v;
    if (has_scale) h *= scale;
    if (has_offset) h += offset;
    v = static_cast<float>(h * metres_per_unit);
  }

  // Every grid sample: its pixel coordinates from the lattice, then the DEM there.
  HeightGrid grid;
  grid.north0_m = north0;
  grid.east0_m = east0;
  grid.spacing_m = options.grid_spacing_m;
  grid.rows = grid.cols = n;
  grid.height_m.resize(static_cast<std::size_t>(n) * n);
  grid.surface.assign(grid.height_m.size(), Surface::kGrass);
  std::size_t outside = 0;
  for (int r = 0; r < n; ++r) {
    const std::size_t a = std::min<std::size_t>(static_cast<std::size_t>(r / kLatticeStep), m - 2);
    const double fa = static_cast<double>(r - nodes[a]) / (nodes[a + 1] - nodes[a]);
    for (int c = 0; c < n; ++c) {
      const std::size_t b =
          std::min<std::size_t>(static_cast<std::size_t>(c / kLatticeStep), m - 2);
      const double fb = static_cast<double>(c - nodes[b]) / (nodes[b + 1] - nodes[b]);
      const std::size_t k00 = a * m + b, k01 = k00 + 1, k10 = k00 + m, k11 = k10 + 1;
      const std::size_t i = static_cast<std::size_t>(r) * n + c;
      bool on_dem = node_ok[k00] && node_ok[k01] && node_ok[k10] && node_ok[k11];
      double px = 0.0, py = 0.0;
      if (on_dem) {
        const auto lerp2 = [&](const std::vector<double>& v) {
          const double lo = v[k00] + (v[k01] - v[k00]) * fb;
          const double hi = v[k10] + (v[k11] - v[k10]) * fb;
          return lo + (hi - lo) * fa;
        };
        px = lerp2(node_x);
        py = lerp2(node_y);
        on_dem = inside_raster(px, py);
      }
      double h = std::nan("");
      if (on_dem) {
        h = SampleDem(w, raster_width, raster_height, px, py);
      } else {
        ++outside;
      }
      if (std::isnan(h)) {
        grid.height_m[i] = static_cast<float>(options.no_data_height_m);
        grid.surface[i] = options.no_data_surface;
      } else {
        grid.height_m[i] = static_cast<float>(h);
      }
    }
  }
  if (outside > 0 && !options.allow_partial_coverage)
    return fail("the range (radius " + std::to_string(options.radius_m) +
                " m) extends beyond the DEM: " + std::to_string(outside) + " of " +
                std::to_string(grid.height_m.size()) +
                " grid samples fall outside it; lower the radius, mosaic more tiles "
                "(gdalbuildvrt), or allow "
                "partial coverage");
  return grid;
}

std::expected<Terrain, Error> LoadDemTerrain(const std::filesystem::path& file,
                                             const geodesy::RangeOrigin& origin,
                                             const DemOptions& options,
                                             std::vector<RunwaySpec> specs, std::string name) {
  auto grid = LoadDemGrid(file, origin, options);
  if (!grid) return std::unexpected(grid.error());
  const HeightGrid& g = *grid;
  std::vector<Runway> runways;
  for (const RunwaySpec& spec : specs) {
    auto r = ResolveRunway(spec, origin, [&](double north_m, double east_m) {
      return GridHeightAt(g, north_m, east_m);
    });
    if (!r) return std::unexpected(r.error().WithContext(file.string()));
    runways.push_back(std::move(*r));
  }
  auto terrain = Terrain::FromGrid(std::move(*grid), std::move(runways), std::move(name));
  if (!terrain) return std::unexpected(terrain.error().WithContext(file.string()));
  return terrain;
}

std::expected<Terrain, Error> LoadRangeTerrain(const RangeTerrainConfig& config,
                                               const geodesy::RangeOrigin& origin) {
  if (!config.dem.empty()) {
    std::string name = config.name.empty() ? config.dem.filename().string() : config.name;
    return LoadDemTerrain(config.dem, origin, config.dem_options, config.runways, std::move(name));
  }
  const double elevation_m = origin.Origin().altitude_m;
  std::vector<Runway> runways;
  for (const RunwaySpec& spec : config.runways) {
    auto r = ResolveRunway(spec, origin, [&](double, double) { return elevation_m; });
    if (!r) return std::unexpected(r.error());
    runways.push_back(std::move(*r));
  }
  return Terrain::Flat(elevation_m, std::move(runways), config.name.empty() ? "flat" : config.name);
}

}  // namespace sortie::environment
