#include "client/station/cloud_deck.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sortie::station {
namespace {

// The pattern's quantiles: the value above which 1/8, 2/8, ... 7/8 of the range lies
// (measured over 200,000 random points of the pattern below).
constexpr double kThreshold[8] = {2.0, 0.6498, 0.5853, 0.5331, 0.4853, 0.4373, 0.3873, 0.3289};
constexpr double kEdge = 0.03;  // the soft edge of a cloud, in pattern units

// A lattice value in 0..1 from an integer hash of the cell, wrapped to the tile (the
// octave's kCloudTileCells << octave cells).
double Lattice(std::int64_t x, std::int64_t y, int octave) {
  const std::int64_t period = static_cast<std::int64_t>(kCloudTileCells) << octave;
  const auto wrap = [period](std::int64_t v) {
    return static_cast<std::uint32_t>(((v % period) + period) % period);
  };
  std::uint32_t h = wrap(x) * 0x8da6b343u + wrap(y) * 0xd8163841u +
                    static_cast<std::uint32_t>(octave) * 0x52b1f1a7u;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return static_cast<double>(h >> 8) / 16777216.0;
}

double ValueNoise(double x, double y, int octave) {
  const double ix = std::floor(x), iy = std::floor(y);
  const double fx = x - ix, fy = y - iy;
  const double ux = fx * fx * (3.0 - 2.0 * fx), uy = fy * fy * (3.0 - 2.0 * fy);
  const auto i = static_cast<std::int64_t>(ix), j = static_cast<std::int64_t>(iy);
  const double a = Lattice(i, j, octave), b = Lattice(i + 1, j, octave),
               c = Lattice(i, j + 1, octave), d = Lattice(i + 1, j + 1, octave);
  return (a + (b - a) * ux) * (1.0 - uy) + (c + (d - c) * ux) * uy;
}

double SmoothStep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

double CloudPattern(double north_m, double east_m) {
  const double x = north_m / kCloudCellM, y = east_m / kCloudCellM;
  double sum = 0.0, amplitude = 0.5, frequency = 1.0;
  for (int octave = 0; octave < 4; ++octave) {
    sum += amplitude * ValueNoise(x * frequency, y * frequency, octave);
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum / 0.9375;
}

double CloudCoverOf(int coverage_oktas, double pattern) {
  if (coverage_oktas <= 0) return 0.0;
  if (coverage_oktas >= 8) return 1.0;
  const double t = kThreshold[coverage_oktas];
  return SmoothStep(t - kEdge, t + kEdge, pattern);
}

double CloudCoverAt(const CloudDeck& deck, double north_m, double east_m) {
  if (deck.coverage_oktas <= 0) return 0.0;
  if (deck.coverage_oktas >= 8) return 1.0;
  return CloudCoverOf(deck.coverage_oktas, CloudPattern(north_m, east_m));
}

double InCloud(const CloudDeck& deck, const math::Vec3& p) {
  if (!deck.Present()) return 0.0;
  const double altitude = -p.z();
  if (altitude <= deck.base_m || altitude >= deck.tops_m) return 0.0;
  const double fade = std::min(40.0, (deck.tops_m - deck.base_m) / 3.0);
  const double depth = std::min(SmoothStep(deck.base_m, deck.base_m + fade, altitude),
                                1.0 - SmoothStep(deck.tops_m - fade, deck.tops_m, altitude));
  return depth * CloudCoverAt(deck, p.x(), p.y());
}

std::vector<std::uint8_t> CloudPatternTile(int size) {
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size) * size);
  const double texel_m = kCloudTileM / size;
  for (int r = 0; r < size; ++r)
    for (int c = 0; c < size; ++c)
      out[static_cast<std::size_t>(r) * size + c] = static_cast<std::uint8_t>(std::lround(
          255.0 * std::clamp(CloudPattern((r + 0.5) * texel_m, (c + 0.5) * texel_m), 0.0, 1.0)));
  return out;
}

const char* const kCloudPatternGlsl = R"(
uniform int cloud_oktas;
uniform sampler2D cloud_tile;  // CloudPatternTile: s east, t north, repeating
uniform float cloud_tile_m;
const float kThreshold[8] = float[8](2.0, 0.6498, 0.5853, 0.5331, 0.4853, 0.4373, 0.3873, 0.3289);
float CloudPattern(vec2 north_east_m) { return texture(cloud_tile, north_east_m.yx / cloud_tile_m).r; }
float CloudCoverOf(float pattern) {
  if (cloud_oktas <= 0) return 0.0;
  if (cloud_oktas >= 8) return 1.0;
  float t = kThreshold[cloud_oktas];
  return smoothstep(t - 0.03, t + 0.03, pattern);
}
float CloudCover(vec2 north_east_m) { return CloudCoverOf(CloudPattern(north_east_m)); }
)";

}  // namespace sortie::station
