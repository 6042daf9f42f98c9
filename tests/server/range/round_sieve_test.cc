// The weapons phase's sieve: the AVX2 kernel passes exactly the rounds the portable one
// does, and the portable one exactly those the definition names (an occupied cell by
// std::floor, the ground ceiling of that cell, the age).
#include "server/range/round_sieve.h"

#include "server/range/ground_ceiling.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace sortie::range {
namespace {

using weapons::Ballistics;

struct Scene {
  std::vector<Ballistics::RoundState> end;
  std::vector<std::uint64_t> born;
  std::vector<std::uint64_t> occupied = std::vector<std::uint64_t>(kFilterWords, 0);
  GroundCeiling ground;
};

void Occupy(Scene& s, std::int64_t north, std::int64_t east) {
  const std::size_t bit = FilterBit(CellKey(north, east));
  s.occupied[bit >> 6] |= std::uint64_t{1} << (bit & 63);
}

// Rounds on and beside cell edges (both signs), far away, at and under the ground,
// of every age; a few cells occupied.
Scene MakeScene(std::size_t count, std::uint64_t seed) {
  Scene s;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> cell(-40, 40), kind(0, 5), age(0, 10);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 600; ++k) Occupy(s, cell(rng), cell(rng));
  // A ceiling grid smaller than the rounds' spread, off the origin, so that rounds
  // fall on it and off every side of it: ground between 0 and 60 m up.
  s.ground.north0 = -15;
  s.ground.east0 = -25;
  s.ground.rows = 30;
  s.ground.cols = 41;
  s.ground.down_m.resize(30 * 41);
  for (float& down : s.ground.down_m) down = static_cast<float>(-60.0 * unit(rng));
  const auto coordinate = [&]() {
    switch (kind(rng)) {
      case 0:  // exactly on an edge
        return cell(rng) * kCellSizeM;
      case 1:  // a hair either side of one
        return std::nextafter(cell(rng) * kCellSizeM, unit(rng) < 0.5 ? -1e300 : 1e300);
      case 2:  // beyond the clamp
        return (unit(rng) < 0.5 ? -1.0 : 1.0) * 1e12 * (1.0 + unit(rng));
      default:
        return (unit(rng) - 0.5) * 80.0 * kCellSizeM;
    }
  };
  for (std::size_t i = 0; i < count; ++i) {
    // Most rounds low enough that the cell's ceiling decides.
    const double down = unit(rng) < 0.1 ? (unit(rng) < 0.5 ? 0.0 : 3.0) : -100.0 * unit(rng);
    s.end.push_back({coordinate(), coordinate(), down, 900.0, 0.0, 10.0});
    s.born.push_back(static_cast<std::uint64_t>(age(rng)));
  }
  return s;
}

SieveQuery QueryOf(const Scene& s, std::int64_t expired_if_born_by) {
  SieveQuery q;
  q.end = s.end.data();
  q.born = s.born.data();
  q.count = s.end.size();
  q.occupied = s.occupied.data();
  q.ground = &s.ground;
  q.expired_if_born_by = expired_if_born_by;
  return q;
}

TEST(RoundSieve, PortableKernelPassesWhatTheDefinitionNames) {
  const Scene s = MakeScene(5003, 1);
  std::vector<std::uint32_t> sieved;
  SieveRounds(QueryOf(s, 2), sieved, SieveKernel::kPortable);
  std::vector<std::uint32_t> expected;
  std::size_t by_cell = 0, by_ground = 0, by_age = 0;
  for (std::size_t i = 0; i < s.end.size(); ++i) {
    const auto cell_of = [](double m) {
      return static_cast<std::int64_t>(std::floor(std::clamp(m / kCellSizeM, -kMaxCellIndex, kMaxCellIndex)));
    };
    const std::size_t bit = FilterBit(CellKey(cell_of(s.end[i].x), cell_of(s.end[i].y)));
    const bool in_cell = (s.occupied[bit >> 6] >> (bit & 63) & 1u) != 0;
    // The ceiling cell by std::floor and an explicit clamp onto its grid.
    const std::int64_t north = cell_of(s.end[i].x), east = cell_of(s.end[i].y);
    const std::int64_t row = std::clamp<std::int64_t>(north - s.ground.north0, 0, s.ground.rows - 1);
    const std::int64_t col = std::clamp<std::int64_t>(east - s.ground.east0, 0, s.ground.cols - 1);
    const double ceiling = s.ground.down_m[static_cast<std::size_t>(row * s.ground.cols + col)];
    const bool at_ground = s.end[i].z >= ceiling, old = s.born[i] <= 2;
    by_cell += in_cell;
    by_ground += at_ground;
    by_age += old;
    if (in_cell || at_ground || old) expected.push_back(static_cast<std::uint32_t>(i));
  }
  // The scene exercises every reason, and not every round passes.
  EXPECT_GT(by_cell, 200u);
  EXPECT_GT(by_ground, 1000u);
  EXPECT_GT(by_age, 50u);
  EXPECT_LT(expected.size(), s.end.size());
  EXPECT_EQ(sieved, expected);
}

TEST(RoundSieve, Avx2KernelEqualsThePortableOne) {
  if (!SieveKernelAvailable(SieveKernel::kAvx2)) GTEST_SKIP() << "this processor has no AVX2";
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    // Counts that are not a multiple of four leave a tail for the portable code.
    Scene s = MakeScene(4000 + seed, seed);
    // Over the ceiling grid, and over flat ground (one cell, which both kernels take
    // apart from the grid).
    for (const bool flat : {false, true}) {
      if (flat) s.ground = GroundCeiling{};
      for (const std::int64_t born_by : {std::int64_t{-1}, std::int64_t{0}, std::int64_t{5}}) {
        std::vector<std::uint32_t> portable, avx2;
        SieveRounds(QueryOf(s, born_by), portable, SieveKernel::kPortable);
        SieveRounds(QueryOf(s, born_by), avx2, SieveKernel::kAvx2);
        ASSERT_EQ(avx2, portable) << "seed " << seed << " born by " << born_by << (flat ? " flat" : "");
      }
    }
  }
}

TEST(RoundSieve, NoRoundNoLook) {
  const Scene s;
  std::vector<std::uint32_t> sieved{7};
  SieveRounds(QueryOf(s, 100), sieved);
  EXPECT_TRUE(sieved.empty());
}

}  // namespace
}  // namespace sortie::range
