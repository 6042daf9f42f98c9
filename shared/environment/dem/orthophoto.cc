#include "shared/environment/dem/orthophoto.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>

#include "shared/environment/dem/detail/gdal_handles.h"

namespace sortie::environment {
namespace {

constexpr int kLatticeStep = 16;  // texels between exactly transformed lattice nodes

}  // namespace

std::expected<Orthophoto, Error> LoadOrthophoto(const std::filesystem::path& file,
                                                const geodesy::RangeOrigin& origin,
                                                double radius_m) {
  using namespace detail;
  const std::string name = file.string();
  const auto fail = [&](const std::string& what) {
    return std::unexpected(Error{name + ": orthophoto: " + what});
  };
  if (!std::isfinite(radius_m) || radius_m < 10.0 || radius_m > 200000.0)
    return fail("range radius " + std::to_string(radius_m) + " m is outside 10..200000 m");
  const int n = std::clamp(static_cast<int>(2.0 * radius_m) + 1, 2, kMaxOrthophotoTexels);
  const double spacing = 2.0 * radius_m / (n - 1);

  const QuietGdalErrors quiet;
  auto raster = OpenGeoRaster(name);
  if (!raster) return fail(raster.error());
  const Dataset& ds = raster->dataset;
  const int bands = GDALGetRasterCount(ds.get());
  if (bands != 1 && bands < 3)
    return fail("has " + std::to_string(bands) +
                " bands (1, grey, or 3 and more, red, green and blue, expected)");
  const int raster_width = raster->width, raster_height = raster->height;
  const double* inverse = raster->inverse;
  const Transform& to_image = raster->from_wgs84;

  // The lattice's pixel coordinates (corner-based), exact every kLatticeStep texels.
  std::vector<int> nodes;
  for (int i = 0; i < n - 1; i += kLatticeStep) nodes.push_back(i);
  nodes.push_back(n - 1);
  const std::size_t m = nodes.size();
  const double north0 = -radius_m, east0 = -radius_m;
  std::vector<double> node_x(m * m), node_y(m * m), node_z(m * m, 0.0);
  std::vector<int> node_ok(m * m, 0);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < m; ++b) {
      const geodesy::Geodetic g =
          origin.GeodeticFromRange({north0 + nodes[a] * spacing, east0 + nodes[b] * spacing, 0.0});
      node_x[a * m + b] = g.longitude_deg;
      node_y[a * m + b] = g.latitude_deg;
    }
  OCTTransformEx(to_image.get(), static_cast<int>(m * m), node_x.data(), node_y.data(),
                 node_z.data(), node_ok.data());
  double px_lo = raster_width, px_hi = 0.0, py_lo = raster_height, py_hi = 0.0;
  for (std::size_t k = 0; k < m * m; ++k) {
    if (!node_ok[k] || !std::isfinite(node_x[k]) || !std::isfinite(node_y[k])) {
      node_ok[k] = 0;
      continue;
    }
    const double px = inverse[0] + inverse[1] * node_x[k] + inverse[2] * node_y[k];
    const double py = inverse[3] + inverse[4] * node_x[k] + inverse[5] * node_y[k];
    node_x[k] = px;
    node_y[k] = py;
    px_lo = std::min(px_lo, px);
    px_hi = std::max(px_hi, px);
    py_lo = std::min(py_lo, py);
    py_hi = std::max(py_hi, py);
  }

  // The window the range covers, read at no more than twice the texture's resolution
  // (GDAL averages finer imagery down).
  const int x0 =
      std::clamp(static_cast<int>(std::floor(std::max(px_lo, 0.0))) - 1, 0, raster_width - 1);
  const int y0 =
      std::clamp(static_cast<int>(std::floor(std::max(py_lo, 0.0))) - 1, 0, raster_height - 1);
  const int x1 = std::clamp(static_cast<int>(std::ceil(std::min(px_hi, 1.0 * raster_width))) + 1,
                            x0 + 1, raster_width);
  const int y1 = std::clamp(static_cast<int>(std::ceil(std::min(py_hi, 1.0 * raster_height))) + 1,
                            y0 + 1, raster_height);
  const int window_w = x1 - x0, window_h = y1 - y0;
  const int buffer_w = std::min(window_w, 2 * n), buffer_h = std::min(window_h, 2 * n);
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(buffer_w) * buffer_h * 3);
  GDALRasterIOExtraArg extra;
  INIT_RASTERIO_EXTRA_ARG(extra);
  extra.eResampleAlg = GRIORA_Average;
  int band_map[3] = {1, 2, 3};
  const int read_bands = bands >= 3 ? 3 : 1;
  if (GDALDatasetRasterIOEx(ds.get(), GF_Read, x0, y0, window_w, window_h, buffer.data(), buffer_w,
                            buffer_h, GDT_Byte, read_bands, band_map, 3, 3 * buffer_w, 1,
                            &extra) != CE_None)
    return fail("reading the image failed (" + LastGdalMessage() + ")");
  if (read_bands == 1)
    for (std::size_t i = 0; i < buffer.size(); i += 3) buffer[i + 1] = buffer[i + 2] = buffer[i];

  Orthophoto out;
  out.north0_m = north0;
  out.east0_m = east0;
  out.spacing_m = spacing;
  out.rows = out.cols = n;
  out.rgb.resize(static_cast<std::size_t>(n) * n * 3);
  const double scale_x = static_cast<double>(buffer_w) / window_w;
  const double scale_y = static_cast<double>(buffer_h) / window_h;
  std::size_t outside = 0;
  for (int r = 0; r < n; ++r) {
    const std::size_t a = std::min<std::size_t>(static_cast<std::size_t>(r / kLatticeStep), m - 2);
    const double fa = static_cast<double>(r - nodes[a]) / (nodes[a + 1] - nodes[a]);
    for (int c = 0; c < n; ++c) {
      const std::size_t b =
          std::min<std::size_t>(static_cast<std::size_t>(c / kLatticeStep), m - 2);
      const double fb = static_cast<double>(c - nodes[b]) / (nodes[b + 1] - nodes[b]);
      const std::size_t k00 = a * m + b, k01 = k00 + 1, k10 = k00 + m, k11 = k10 + 1;
      std::uint8_t* texel = out.rgb.data() + (static_cast<std::size_t>(r) * n + c) * 3;
      if (!(node_ok[k00] && node_ok[k01] && node_ok[k10] && node_ok[k11])) {
        ++outside;
        continue;
      }
      const auto lerp2 = [&](const std::vector<double>& v) {
        const double lo = v[k00] + (v[k01] - v[k00]) * fb;
        const double hi = v[k10] + (v[k11] - v[k10]) * fb;
        return lo + (hi - lo) * fa;
      };
      const double px = lerp2(node_x), py = lerp2(node_y);
      if (!(px >= 0.0 && px <= raster_width && py >= 0.0 && py <= raster_height)) {
        ++outside;
        continue;
      }
      // Bilinear between the buffer's pixel centres.
      const double bx = std::clamp((px - x0) * scale_x - 0.5, 0.0, buffer_w - 1.0);
      const double by = std::clamp((py - y0) * scale_y - 0.5, 0.0, buffer_h - 1.0);
      const int i0 = static_cast<int>(bx), j0 = static_cast<int>(by);
      const int i1 = std::min(i0 + 1, buffer_w - 1), j1 = std::min(j0 + 1, buffer_h - 1);
      const double tx = bx - i0, ty = by - j0;
      for (int ch = 0; ch < 3; ++ch) {
        const auto at = [&](int i, int j) {
          return static_cast<double>(buffer[(static_cast<std::size_t>(j) * buffer_w + i) * 3 + ch]);
        };
        const double v = (at(i0, j0) * (1 - tx) + at(i1, j0) * tx) * (1 - ty) +
                         (at(i0, j1) * (1 - tx) + at(i1, j1) * tx) * ty;
        texel[ch] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  }
  if (outside > 0)
    return fail("does not cover the range (radius " + std::to_string(radius_m) +
                " m): " + std::to_string(outside) + " of " + std::to_string(out.rgb.size() / 3) +
                " texels fall outside it");
  return out;
}

}  // namespace sortie::environment
