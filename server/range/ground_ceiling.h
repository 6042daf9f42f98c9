// The ground's highest point per sieve cell: what lets the weapons sieve pass a round
// for the ground only where the ground it is over could reach it. Without it every
// round below the terrain's single highest point would need a terrain query, and on a
// hilly range that is most of a strafing stream.
#pragma once

#include <cstdint>
#include <vector>

#include "shared/environment/terrain.h"

namespace sortie::range {

// A grid of the sieve's cells (round_sieve.h, kCellSizeM) covering the terrain's height
// grid; off it, a cell is read as the nearest one on it, which holds because the
// terrain extends its border outwards. Flat terrain is one cell.
struct GroundCeiling {
  std::int32_t north0 = 0, east0 = 0;  // cell indices of the first cell
  std::int32_t rows = 1, cols = 1;
  // Per cell, row-major: the highest ground anywhere in the cell, as NED down (so a
  // round whose z is below this value is above all of the cell's ground), rounded
  // towards up and with a margin for the bilinear query's rounding.
  std::vector<float> down_m = std::vector<float>(1, 0.0f);

  // The ceiling of the cell (north, east), clamped onto the grid.
  float DownAt(std::int64_t north_cell, std::int64_t east_cell) const;
};

// The ceiling of `terrain`. Grids larger than kMaxCeilingCells cells use the terrain's
// highest point in every cell (correct, only slower for the sieve).
GroundCeiling CeilingOf(const environment::Terrain& terrain);

inline constexpr std::int64_t kMaxCeilingCells = std::int64_t{1} << 22;  // 16 MB of floats, 262 km square

}  // namespace sortie::range
