#include "client/station/cloud_deck.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace sortie::station {
namespace {

// The pattern's quantiles: the value above which 1/8, 2/8, ... 7/8 of the range lies
// (measured over 200,000 random points of the pattern below).
constexpr double kThreshold[8] = {2.0, 0.6588, 0.5967, 0.5477, 0.5016, 0.4559, 0.4062, 0.3441};
constexpr double kEdge = 0.03;  // the soft edge of a cloud, in pattern units

// A lattice value in 0..1 from an integer hash (the same bits as the shader's uint
// arithmetic: negative cells convert with their bit pattern).
double Lattice(std::int32_t x, std::int32_t y) {
  std::uint32_t h =
      static_cast<std::uint32_t>(x) * 0x8da6b343u + static_cast<std::uint32_t>(y) * 0xd8163841u;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return static_cast<double>(h >> 8) / 16777216.0;
}

double ValueNoise(double x, double y) {
  const double ix = std::floor(x), iy = std::floor(y);
  const double fx = x - ix, fy = y - iy;
  const double ux = fx * fx * (3.0 - 2.0 * fx), uy = fy * fy * (3.0 - 2.0 * fy);
  const auto i = static_cast<std::int32_t>(ix), j = static_cast<std::int32_t>(iy);
  const double a = Lattice(i, j), b = Lattice(i + 1, j), c = Lattice(i, j + 1),
               d = Lattice(i + 1, j + 1);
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
    sum += amplitude * ValueNoise(x * frequency + octave * 17.31, y * frequency - octave * 9.17);
    amplitude *= 0.5;
    frequency *= 2.03;
  }
  return sum / 0.9375;
}

double CloudCoverAt(const CloudDeck& deck, double north_m, double east_m) {
  if (deck.coverage_oktas <= 0) return 0.0;
  if (deck.coverage_oktas >= 8) return 1.0;
  const double t = kThreshold[deck.coverage_oktas];
  return SmoothStep(t - kEdge, t + kEdge, CloudPattern(north_m, east_m));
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

const char* const kCloudPatternGlsl = R"(
uniform int cloud_oktas;
const float kThreshold[8] = float[8](2.0, 0.6588, 0.5967, 0.5477, 0.5016, 0.4559, 0.4062, 0.3441);
float Lattice(int x, int y) {
  uint h = uint(x) * 0x8da6b343u + uint(y) * 0xd8163841u;
  h ^= h >> 15u;
  h *= 0x2c1b3c6du;
  h ^= h >> 12u;
  h *= 0x297a2d39u;
  h ^= h >> 15u;
  return float(h >> 8u) / 16777216.0;
}
float ValueNoise(vec2 p) {
  vec2 i = floor(p);
  vec2 f = p - i;
  vec2 u = f * f * (3.0 - 2.0 * f);
  int x = int(i.x), y = int(i.y);
  float a = Lattice(x, y), b = Lattice(x + 1, y), c = Lattice(x, y + 1), d = Lattice(x + 1, y + 1);
  return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}
float CloudPattern(vec2 north_east_m) {
  vec2 p = north_east_m / 1800.0;
  float sum = 0.0, amplitude = 0.5, frequency = 1.0;
  for (int octave = 0; octave < 4; ++octave) {
    sum += amplitude * ValueNoise(p * frequency + vec2(float(octave) * 17.31, -float(octave) * 9.17));
    amplitude *= 0.5;
    frequency *= 2.03;
  }
  return sum / 0.9375;
}
float CloudCoverOf(float pattern) {
  if (cloud_oktas <= 0) return 0.0;
  if (cloud_oktas >= 8) return 1.0;
  float t = kThreshold[cloud_oktas];
  return smoothstep(t - 0.03, t + 0.03, pattern);
}
float CloudCover(vec2 north_east_m) { return CloudCoverOf(CloudPattern(north_east_m)); }
)";

}  // namespace sortie::station
