#include "server/range/ground_ceiling.h"

#include <algorithm>
#include <cmath>

#include "server/range/round_sieve.h"

namespace sortie::range {
namespace {

// Above the bilinear query's rounding (a few ulps of a height) and the float rounding
// of the value itself: the sieve only needs to be conservative, Collide is exact.
constexpr double kMarginM = 0.05;

float DownOf(double highest_m) {
  const double down = -(highest_m + kMarginM);
  auto f = static_cast<float>(down);
  if (static_cast<double>(f) > down) f = std::nextafter(f, -INFINITY);
  return f;
}

GroundCeiling OneCell(double highest_m) {
  GroundCeiling c;
  c.down_m.assign(1, DownOf(highest_m));
  return c;
}

}  // namespace

float GroundCeiling::DownAt(std::int64_t north_cell, std::int64_t east_cell) const {
  const std::int64_t r = std::clamp<std::int64_t>(north_cell - north0, 0, rows - 1);
  const std::int64_t c = std::clamp<std::int64_t>(east_cell - east0, 0, cols - 1);
  return down_m[static_cast<std::size_t>(r * cols + c)];
}

GroundCeiling CeilingOf(const environment::Terrain& terrain) {
  if (terrain.IsFlat()) return OneCell(terrain.MaxHeight());
  const environment::HeightGrid& g = terrain.Grid();
  const double north_end = g.north0_m + (g.rows - 1) * g.spacing_m;
  const double east_end = g.east0_m + (g.cols - 1) * g.spacing_m;
  const std::int64_t n0 = CellIndex(g.north0_m), n1 = CellIndex(north_end);
  const std::int64_t e0 = CellIndex(g.east0_m), e1 = CellIndex(east_end);
  const std::int64_t rows = n1 - n0 + 1, cols = e1 - e0 + 1;
  // (Also a grid beyond 2^29 cells of the origin, so that the AVX2 sieve's 32-bit cell
  // arithmetic cannot overflow: 68,000 km, no range.)
  constexpr std::int64_t kFar = std::int64_t{1} << 29;
  if (rows * cols > kMaxCeilingCells || std::max({-n0, n1, -e0, e1}) > kFar) return OneCell(terrain.MaxHeight());

  GroundCeiling c;
  c.north0 = static_cast<std::int32_t>(n0);
  c.east0 = static_cast<std::int32_t>(e0);
  c.rows = static_cast<std::int32_t>(rows);
  c.cols = static_cast<std::int32_t>(cols);
  c.down_m.assign(static_cast<std::size_t>(rows * cols), 0.0f);
  // The samples whose grid cells overlap a sieve cell span it: the bilinear surface
  // over a grid cell never rises above its corners.
  const auto samples = [&](std::int64_t cell, double origin, int count) {
    const double lo = (static_cast<double>(cell) * kCellSizeM - origin) / g.spacing_m;
    const double hi = (static_cast<double>(cell + 1) * kCellSizeM - origin) / g.spacing_m;
    const int first = std::clamp(static_cast<int>(std::floor(lo)), 0, count - 1);
    const int last = std::clamp(static_cast<int>(std::ceil(hi)), 0, count - 1);
    return std::pair{first, last};
  };
  for (std::int64_t r = 0; r < rows; ++r) {
    const auto [row_first, row_last] = samples(n0 + r, g.north0_m, g.rows);
    for (std::int64_t k = 0; k < cols; ++k) {
      const auto [col_first, col_last] = samples(e0 + k, g.east0_m, g.cols);
      float highest = -INFINITY;
      for (int i = row_first; i <= row_last; ++i)
        for (int j = col_first; j <= col_last; ++j)
          highest = std::max(highest, g.height_m[static_cast<std::size_t>(i) * g.cols + j]);
      c.down_m[static_cast<std::size_t>(r * cols + k)] = DownOf(highest);
    }
  }
  return c;
}

}  // namespace sortie::range
