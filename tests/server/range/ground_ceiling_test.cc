// The weapons sieve's ground ceiling: never below the ground anywhere (on the grid, off
// every side of it, on cell edges), and low enough in a valley to spare its rounds.
#include "server/range/ground_ceiling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "server/range/round_sieve.h"

namespace sortie::range {
namespace {

using environment::HeightGrid;
using environment::Terrain;

// Rolling hills over a valley floor, 4 km by 5 km at 30 m, off the range origin (the
// grid's corners fall inside sieve cells, not on their edges).
Terrain Hills() {
  HeightGrid g;
  g.rows = 134;
  g.cols = 167;
  g.spacing_m = 30.0;
  g.north0_m = -2017.0;
  g.east0_m = -2489.0;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const double n = g.north0_m + r * g.spacing_m, e = g.east0_m + c * g.spacing_m;
      g.height_m.push_back(static_cast<float>(300.0 + 400.0 * std::pow(std::sin(n / 700.0) * std::cos(e / 900.0), 2)));
    }
  auto t = Terrain::FromGrid(std::move(g), {}, "hills");
  EXPECT_TRUE(t.has_value());
  return std::move(*t);
}

TEST(GroundCeiling, IsNeverBelowTheGround) {
  const Terrain t = Hills();
  const GroundCeiling c = CeilingOf(t);
  EXPECT_GT(c.rows * c.cols, 1000);
  std::mt19937_64 rng(7);
  // From 1 km beyond every side of the grid, so that the clamp onto it is exercised.
  std::uniform_real_distribution<double> north(-3100.0, 3100.0), east(-3600.0, 3600.0);
  for (int k = 0; k < 200000; ++k) {
    double n = north(rng), e = east(rng);
    if (k % 4 == 0) n = std::round(n / kCellSizeM) * kCellSizeM;  // on a cell's edge
    if (k % 8 == 0) e = std::nextafter(std::round(e / kCellSizeM) * kCellSizeM, -1e9);
    ASSERT_LE(t.HeightAt(n, e), -static_cast<double>(c.DownAt(CellIndex(n), CellIndex(e)))) << n << ", " << e;
  }
}

TEST(GroundCeiling, SparesTheValleys) {
  const Terrain t = Hills();
  const GroundCeiling c = CeilingOf(t);
  // The valley floor (300 m) and the crests (700 m): cells along the floor sit far
  // below the terrain's highest point, which was the sieve's only ceiling before.
  int low = 0;
  for (const float down : c.down_m) low += -down < t.MaxHeight() - 200.0;
  EXPECT_GT(low, static_cast<int>(c.down_m.size()) / 4);
  // And each is tight: no higher than the highest ground within one grid spacing of
  // the cell (the samples it takes its maximum over), plus the 5 cm margin.
  for (const std::int64_t n : {CellIndex(0.0), CellIndex(-1500.0), CellIndex(1700.0)})
    for (const std::int64_t e : {CellIndex(0.0), CellIndex(-2000.0), CellIndex(2100.0)}) {
      const HeightGrid& g = t.Grid();
      const auto near_cell = [&](double at, std::int64_t cell) {
        return at >= cell * kCellSizeM - g.spacing_m && at <= (cell + 1) * kCellSizeM + g.spacing_m;
      };
      double highest = -1e9;
      for (int r = 0; r < g.rows; ++r)
        for (int k = 0; k < g.cols; ++k)
          if (near_cell(g.north0_m + r * g.spacing_m, n) && near_cell(g.east0_m + k * g.spacing_m, e))
            highest = std::max<double>(highest, g.height_m[static_cast<std::size_t>(r * g.cols + k)]);
      EXPECT_LE(-c.DownAt(n, e), highest + 0.06) << n << ", " << e;
    }
}

TEST(GroundCeiling, FlatTerrainIsOneCellAtItsElevation) {
  const Terrain t = *Terrain::Flat(512.3);
  const GroundCeiling c = CeilingOf(t);
  ASSERT_EQ(c.down_m.size(), 1u);
  EXPECT_LE(t.HeightAt(1e6, -1e6), -static_cast<double>(c.DownAt(CellIndex(1e6), CellIndex(-1e6))));
  EXPECT_NEAR(-c.DownAt(0, 0), 512.3, 0.1);
}

}  // namespace
}  // namespace sortie::range
