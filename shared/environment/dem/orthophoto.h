// A range's orthophoto: an aerial or satellite image (any raster GDAL reads, GeoTIFF
// foremost, in any CRS GDAL knows) resampled onto a square of texels about the range's
// origin in range coordinates, the way LoadDemGrid resamples a DEM (dem_loader.h says
// how), for the stations to drape over the terrain. Does file I/O: call it off the
// render thread, at start-up or when a range is loaded. Any thread; the image returned
// is the caller's.
#pragma once

#include <cstdint>
#include <expected>
#include <filesystem>
#include <vector>

#include "shared/common/error.h"
#include "shared/geodesy/range_origin.h"

namespace sortie::environment {

struct Orthophoto {
  // Texel (r, c) is centred at north0_m + r * spacing_m, east0_m + c * spacing_m.
  double north0_m = 0.0, east0_m = 0.0;
  double spacing_m = 0.0;
  int rows = 0, cols = 0;
  std::vector<std::uint8_t> rgb;  // rows * cols * 3, row r = north0 + r spacing first
};

inline constexpr int kMaxOrthophotoTexels = 2048;  // a side: a texture every GPU takes

// The image over the square of side 2 * radius_m about the origin, at most
// kMaxOrthophotoTexels a side (and no finer than 1 m), bilinear between pixel centres.
// Bands: 1 (grey) or 3 and more (red, green, blue: the first three), 8-bit values (or
// GDAL's conversion of others, clamped). Errors name the file and the problem: no such
// file, not a raster GDAL reads (with GDAL's message; a corrupt file), not
// georeferenced or without a CRS, two bands, a radius out of 10..200,000 m, and an image
// that does not cover the whole range (how many texels fall outside it).
std::expected<Orthophoto, Error> LoadOrthophoto(const std::filesystem::path& file,
                                                const geodesy::RangeOrigin& origin,
                                                double radius_m);

}  // namespace sortie::environment
