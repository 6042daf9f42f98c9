// The session's cloud layer as the station draws it: a deck between a base and tops
// (m above mean sea level) whose coverage (oktas) is a procedural pattern over the
// range, the same on the CPU (is the camera inside a cloud?) and in the shaders (the
// deck's planes), so that flying into a drawn cloud is flying into its fog. Pure
// functions and constants; any thread.
#pragma once

#include <cstdint>
#include <vector>

#include "shared/math/types.h"

namespace sortie::station {

struct CloudDeck {
  int coverage_oktas = 0;  // 0 clear .. 8 overcast (a METAR's eighths)
  double base_m = 1500.0;  // above mean sea level
  double tops_m = 2500.0;
  bool Present() const { return coverage_oktas > 0 && tops_m > base_m; }
};

// The cells' size (m): cumulus a kilometre or two across. The pattern repeats every
// kCloudTileCells cells (28.8 km) north and east, so the shaders read it from one
// texture (CloudPatternTile) instead of computing it per pixel.
inline constexpr double kCloudCellM = 1800.0;
inline constexpr int kCloudTileCells = 16;
inline constexpr double kCloudTileM = kCloudCellM * kCloudTileCells;
// Visibility inside a cloud (m): the ICAO's "in cloud" is under 200 m.
inline constexpr double kInCloudVisibilityM = 150.0;

// The pattern's value at a point (0..1, about normal around 0.5: four octaves of value
// noise), and how much of the point is cloud under this coverage (0 clear .. 1 cloud;
// OVC is 1 everywhere). The thresholds are the pattern's quantiles, so that n oktas
// cover n/8 of the sky.
double CloudPattern(double north_m, double east_m);
double CloudCoverOf(int coverage_oktas, double pattern);
double CloudCoverAt(const CloudDeck& deck, double north_m, double east_m);
// How deep in cloud a point is: its cover, faded over the layer's lowest and highest
// 40 m (or third, for thin layers), 0 outside the layer.
double InCloud(const CloudDeck& deck, const math::Vec3& position_ned_m);

// The pattern over one tile, `size` x `size` texels (row r north, column c east of the
// tile's corner, sampled at texel centres), 0..255.
std::vector<std::uint8_t> CloudPatternTile(int size);

// The pattern in GLSL, from the tile: `float CloudPattern(vec2 north_east_m)`,
// `float CloudCover(vec2 north_east_m)` and `float CloudCoverOf(float pattern)`, reading
// `uniform int cloud_oktas`, `uniform sampler2D cloud_tile` and `uniform float
// cloud_tile_m`.
extern const char* const kCloudPatternGlsl;

}  // namespace sortie::station
