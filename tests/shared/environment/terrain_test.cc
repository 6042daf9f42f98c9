// The terrain: heights and normals of a grid against closed forms, runway flattening
// and its errors, the segment test against planes and a ridge the old sampling missed,
// and queries that must stay inside the grid whatever they are given.
#include "shared/environment/terrain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace sortie::environment {
namespace {

using ::testing::HasSubstr;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Heights are stored as float: a few hundred metres carry about 3e-5 m of rounding.
constexpr double kFloatHeight_m = 1e-4;

// A rows x cols grid with corner (north0, east0) whose heights are f(north, east).
template <class F>
HeightGrid MakeGrid(int rows, int cols, double spacing_m, double north0_m, double east0_m, F f) {
  HeightGrid g;
  g.rows = rows;
  g.cols = cols;
  g.spacing_m = spacing_m;
  g.north0_m = north0_m;
  g.east0_m = east0_m;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      g.height_m.push_back(
          static_cast<float>(f(north0_m + r * spacing_m, east0_m + c * spacing_m)));
  return g;
}

Terrain MakeTerrain(HeightGrid grid, std::vector<Runway> runways = {}) {
  auto t = Terrain::FromGrid(std::move(grid), std::move(runways), "test");
  EXPECT_TRUE(t.has_value()) << t.error().message;
  return std::move(*t);
}

// A plane (bilinear reproduces it exactly): 100 m at the corner, rising 0.1 per metre
// north and 0.05 per metre east.
double Plane(double north_m, double east_m) { return 100.0 + 0.1 * north_m + 0.05 * east_m; }

TEST(Terrain, GridHeightsAreBilinearBetweenSamples) {
  const Terrain t = MakeTerrain(MakeGrid(11, 21, 30.0, -150.0, -300.0, Plane));
  // At samples, between them and at arbitrary points, a plane is reproduced exactly.
  for (const auto& [n, e] :
       {std::pair{-150.0, -300.0}, {0.0, 0.0}, {15.0, 7.5}, {123.4, -211.1}, {150.0, 300.0}})
    EXPECT_NEAR(t.HeightAt(n, e), Plane(n, e), kFloatHeight_m) << n << ", " << e;
  EXPECT_NEAR(t.MinHeight(), Plane(-150.0, -300.0), kFloatHeight_m);
  EXPECT_NEAR(t.MaxHeight(), Plane(150.0, 300.0), kFloatHeight_m);

  // A single cell with four different corners: the textbook bilinear form.
  HeightGrid cell = MakeGrid(2, 2, 10.0, 0.0, 0.0, [](double, double) { return 0.0; });
  cell.height_m = {10.0f, 20.0f, 30.0f, 70.0f};  // (0,0), (0,1), (1,0), (1,1)
  const Terrain saddle = MakeTerrain(std::move(cell));
  const double tn = 0.25, te = 0.6;
  const double expected =
      10.0 * (1 - tn) * (1 - te) + 20.0 * (1 - tn) * te + 30.0 * tn * (1 - te) + 70.0 * tn * te;
  EXPECT_NEAR(saddle.HeightAt(10.0 * tn, 10.0 * te), expected, 1e-12);
  // Outside the grid: its border, extended.
  EXPECT_NEAR(saddle.HeightAt(-50.0, 5.0), 15.0, 1e-12);
  EXPECT_NEAR(saddle.HeightAt(500.0, 500.0), 70.0, 1e-12);
}

TEST(Terrain, NormalsOnAKnownSlope) {
  const Terrain t = MakeTerrain(MakeGrid(11, 11, 50.0, 0.0, 0.0, Plane));
  const TerrainPoint p = t.At(212.0, 263.0);
  // Rising 0.1 north and 0.05 east: the up normal leans south and west.
  const math::Vec3 expected = math::Vec3(-0.1, -0.05, -1.0).normalized();
  EXPECT_LT((p.normal_ned - expected).norm(), 1e-7);
  EXPECT_NEAR(p.normal_ned.norm(), 1.0, 1e-12);
  EXPECT_NEAR(p.height_m, Plane(212.0, 263.0), kFloatHeight_m);
  EXPECT_EQ(p.surface, Surface::kGrass);
  // North of the grid the border is extended: flat along north, still sloping east.
  EXPECT_LT((t.At(900.0, 263.0).normal_ned - math::Vec3(0.0, -0.05, -1.0).normalized()).norm(),
            1e-7);
  // Flat terrain: straight up.
  const auto flat = Terrain::Flat(12.0);
  ASSERT_TRUE(flat.has_value());
  EXPECT_EQ(flat->At(1e4, -3e3).normal_ned, math::Vec3(0.0, 0.0, -1.0));
  EXPECT_EQ(flat->At(1e4, -3e3).height_m, 12.0);
}

TEST(Terrain, SurfaceTypesComeFromTheNearestSample) {
  HeightGrid g = MakeGrid(3, 3, 100.0, 0.0, 0.0, [](double, double) { return 0.0; });
  g.surface.assign(9, Surface::kGrass);
  g.surface[2 * 3 + 2] = Surface::kWater;  // the north-east corner
  const Terrain t = MakeTerrain(std::move(g));
  EXPECT_EQ(t.At(190.0, 160.0).surface, Surface::kWater);
  EXPECT_EQ(t.At(140.0, 160.0).surface, Surface::kGrass);
  EXPECT_STREQ(ToString(Surface::kWater), "water");
}

Runway Runway05(double elevation_m) {
  // Threshold at (200, 300), 1200 m long towards 050 deg true, 45 m wide.
  return Runway{"05", 200.0, 300.0, elevation_m, 50.0 * std::numbers::pi / 180.0, 1200.0, 45.0};
}

TEST(Terrain, RunwaysAreFlattenedAndReported) {
  // A 4 % slope under the runway; 30 m samples.
  const auto slope = [](double n, double e) { return 300.0 + 0.04 * n + 0.02 * e; };
  const Terrain t = MakeTerrain(MakeGrid(61, 61, 30.0, 0.0, 0.0, slope), {Runway05(321.5)});
  const Runway& r = t.Runways().front();
  const double c = std::cos(r.heading_rad), s = std::sin(r.heading_rad);
  const auto at = [&](double along, double across) {
    return std::pair{r.threshold_north_m + along * c - across * s,
                     r.threshold_east_m + along * s + across * c};
  };
  // Level at the runway's elevation over the whole rectangle, to its corners.
  for (double along = 0.0; along <= 1200.0; along += 37.5)
    for (double across = -22.5; across <= 22.5; across += 7.5) {
      const auto [n, e] = at(along, across);
      ASSERT_NEAR(t.HeightAt(n, e), 321.5, kFloatHeight_m) << along << ", " << across;
      const TerrainPoint p = t.At(n, e);
      ASSERT_LT((p.normal_ned - math::Vec3(0.0, 0.0, -1.0)).norm(), 1e-9);
      // The surface type, a centimetre inside the edges (on an edge, rounding decides).
      const auto [n_in, e_in] =
          at(std::clamp(along, 0.01, 1199.99), std::clamp(across, -22.49, 22.49));
      ASSERT_EQ(t.At(n_in, e_in).surface, Surface::kRunway) << along << ", " << across;
      ASSERT_EQ(t.RunwayAt(n_in, e_in), &r);
    }
  // Just beside the rectangle: not the runway; well away: the slope is untouched.
  const auto [n_side, e_side] = at(600.0, 23.5);
  EXPECT_EQ(t.At(n_side, e_side).surface, Surface::kGrass);
  EXPECT_EQ(t.RunwayAt(n_side, e_side), nullptr);
  const auto [n_far, e_far] = at(600.0, 300.0);
  EXPECT_NEAR(t.HeightAt(n_far, e_far), slope(n_far, e_far), kFloatHeight_m);
}

TEST(Terrain, RunwayErrorsAreNamed) {
  const auto grid = [] {
    return MakeGrid(21, 21, 30.0, 0.0, 0.0, [](double, double) { return 50.0; });
  };
  // 1200 m from (200, 300) towards 050 ends beyond the 600 m grid.
  const auto off = Terrain::FromGrid(grid(), {Runway05(50.0)}, "test");
  ASSERT_FALSE(off.has_value());
  EXPECT_THAT(off.error().message, HasSubstr("runway 05 is off the terrain grid"));

  Runway small{"27", 100.0, 500.0, 50.0, 1.5 * std::numbers::pi, 400.0, 30.0};
  EXPECT_THAT(Terrain::FromGrid(grid(), {small, small}, "t").error().message,
              HasSubstr("runway 27 is listed twice"));
  Runway crossing{"36", 50.0, 300.0, 58.0, 0.0, 400.0, 30.0};
  EXPECT_THAT(Terrain::FromGrid(grid(), {small, crossing}, "t").error().message,
              HasSubstr("runways 27 and 36 overlap at different elevations"));
  crossing.elevation_m = 50.2;  // within 0.5 m: accepted
  EXPECT_TRUE(Terrain::FromGrid(grid(), {small, crossing}, "t").has_value());
  Runway nameless = small;
  nameless.name = "";
  EXPECT_THAT(Terrain::FromGrid(grid(), {nameless}, "t").error().message, HasSubstr("runway name"));
  Runway wide = small;
  wide.width_m = 400.0;
  EXPECT_THAT(Terrain::FromGrid(grid(), {wide}, "t").error().message,
              HasSubstr("runway 27: width"));
  Runway nan_heading = small;
  nan_heading.heading_rad = kNaN;
  EXPECT_THAT(Terrain::FromGrid(grid(), {nan_heading}, "t").error().message,
              HasSubstr("runway 27: heading"));
  EXPECT_THAT(Terrain::Flat(0.0, {small}).error().message, HasSubstr("runway 27"));
  EXPECT_TRUE(Terrain::Flat(50.3, {small}).has_value());
}

TEST(Terrain, GridErrorsAreNamed) {
  const auto flat = [](double, double) { return 0.0; };
  EXPECT_THAT(Terrain::FromGrid(MakeGrid(1, 5, 30.0, 0, 0, flat), {}, "t").error().message,
              HasSubstr("2 x 2"));
  EXPECT_THAT(Terrain::FromGrid(MakeGrid(3, 3, 0.0, 0, 0, flat), {}, "t").error().message,
              HasSubstr("spacing"));
  HeightGrid short_grid = MakeGrid(3, 3, 30.0, 0, 0, flat);
  short_grid.height_m.pop_back();
  EXPECT_THAT(Terrain::FromGrid(short_grid, {}, "t").error().message,
              HasSubstr("8 heights for 9 samples"));
  HeightGrid nan_grid = MakeGrid(3, 3, 30.0, 0, 0, flat);
  nan_grid.height_m[4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(Terrain::FromGrid(nan_grid, {}, "t").error().message, HasSubstr("row 1, column 1"));
  EXPECT_THAT(Terrain::Flat(kNaN).error().message, HasSubstr("flat terrain elevation"));
  EXPECT_THAT(Terrain::Flat(12000.0).error().message, HasSubstr("-500..9000"));
}

TEST(Terrain, SegmentOverFlatGroundIsExact) {
  const auto t = Terrain::Flat(10.0);
  ASSERT_TRUE(t.has_value());
  // From 110 m down to -90 m: meets 10 m exactly halfway.
  EXPECT_EQ(t->SegmentHit({0.0, 0.0, -110.0}, {100.0, 50.0, 90.0}), 0.5);
  EXPECT_EQ(t->SegmentHit({0.0, 0.0, -110.0}, {100.0, 50.0, -20.0}), std::nullopt);
  EXPECT_EQ(t->SegmentHit({0.0, 0.0, -5.0}, {100.0, 50.0, -20.0}), 0.0);  // starts below
}

TEST(Terrain, SegmentIntoAHillMeetsItsFace) {
  // A hillside rising north at 0.5 (26.6 deg) from 0 m at north 0 to 500 m at north 1000.
  const Terrain t =
      MakeTerrain(MakeGrid(21, 5, 50.0, 0.0, -100.0, [](double n, double) { return 0.5 * n; }));
  // Level flight at 200 m towards the hill meets the face at north 400 m.
  const auto level = t.SegmentHit({-300.0, 10.0, -200.0}, {900.0, 10.0, -200.0});
  ASSERT_TRUE(level.has_value());
  EXPECT_NEAR(-300.0 + *level * 1200.0, 400.0, 1e-9);
  // Diving at 45 deg from (0, 0, 600 m): 600 - n = 0.5 n at n = 400 m.
  const auto dive = t.SegmentHit({0.0, 0.0, -600.0}, {700.0, 0.0, 100.0});
  ASSERT_TRUE(dive.has_value());
  EXPECT_NEAR(*dive * 700.0, 400.0, 1e-9);
  // Climbing parallel to the face, above it: no hit.
  EXPECT_EQ(t.SegmentHit({0.0, 0.0, -10.0}, {800.0, 0.0, -410.0}), std::nullopt);

  // A smooth hill (a cosine bell on a 10 m grid) and many segments: the hit is on the
  // bilinear surface and nothing before it is under the ground.
  const auto bell = [](double n, double e) {
    const double r = std::hypot(n, e);
    return r < 400.0 ? 150.0 * std::pow(std::cos(0.5 * std::numbers::pi * r / 400.0), 2) : 0.0;
  };
  const Terrain hill = MakeTerrain(MakeGrid(101, 101, 10.0, -500.0, -500.0, bell));
  int hits = 0;
  for (int i = 0; i < 200; ++i) {
    const double angle = 0.1 * i, z0 = -60.0 - 0.5 * i;
    const math::Vec3 a(-600.0 * std::cos(angle), -600.0 * std::sin(angle), z0);
    const math::Vec3 b(500.0 * std::cos(angle + 0.3), 500.0 * std::sin(angle + 0.3), z0 + 80.0);
    const auto hit = hill.SegmentHit(a, b);
    const auto clearance = [&](double f) {
      const math::Vec3 p = a + f * (b - a);
      return -p.z() - hill.HeightAt(p.x(), p.y());
    };
    for (double f = 0.0; f < (hit ? *hit : 1.0); f += 1e-4)
      ASSERT_GT(clearance(f), -1e-9) << i << " at " << f;
    if (hit) {
      ++hits;
      EXPECT_NEAR(clearance(*hit), 0.0, 1e-8) << i;
    }
  }
  EXPECT_GT(hits, 50);
}

TEST(Terrain, SegmentFindsARidgeBetweenItsEnds) {
  // One raised sample: a 100 m ridge line along east = 500 m, 100 m samples.
  HeightGrid g = MakeGrid(11, 11, 100.0, 0.0, 0.0, [](double, double) { return 0.0; });
  g.height_m[5 * 11 + 5] = 100.0f;
  const Terrain t = MakeTerrain(std::move(g));
  // 40 m across the crest at 95 m: both ends 15 m above the ground, the crest 5 m
  // above the segment. The face is 100 - |500 - e|: met at e = 495.
  const auto hit = t.SegmentHit({500.0, 480.0, -95.0}, {500.0, 520.0, -95.0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(480.0 + *hit * 40.0, 495.0, 1e-9);
  // From far outside the grid, across it: the same face.
  const auto long_hit = t.SegmentHit({500.0, -1e6, -95.0}, {500.0, 1e6, -95.0});
  ASSERT_TRUE(long_hit.has_value());
  EXPECT_NEAR(-1e6 + *long_hit * 2e6, 495.0, 1e-6);
}

TEST(Terrain, NanAndFarAwayQueriesStayOnTheGrid) {
  const Terrain t = MakeTerrain(MakeGrid(11, 21, 30.0, -150.0, -300.0, Plane));
  const double big = std::numeric_limits<double>::max();
  const double inf = std::numeric_limits<double>::infinity();
  // A NaN coordinate is the first row or column; far away is the border.
  EXPECT_NEAR(t.HeightAt(kNaN, kNaN), Plane(-150.0, -300.0), kFloatHeight_m);
  EXPECT_NEAR(t.HeightAt(kNaN, 0.0), Plane(-150.0, 0.0), kFloatHeight_m);
  EXPECT_NEAR(t.HeightAt(big, -big), Plane(150.0, -300.0), kFloatHeight_m);
  EXPECT_NEAR(t.HeightAt(-inf, inf), Plane(-150.0, 300.0), kFloatHeight_m);
  EXPECT_NEAR(t.HeightAt(1e15, 1e-300), Plane(150.0, 0.0), kFloatHeight_m);
  const TerrainPoint p = t.At(kNaN, big);
  EXPECT_TRUE(std::isfinite(p.height_m));
  EXPECT_NEAR(p.normal_ned.norm(), 1.0, 1e-12);
  EXPECT_EQ(t.RunwayAt(kNaN, kNaN), nullptr);
  // Segments with a NaN end never hit; huge ones are answered without overflow.
  EXPECT_EQ(t.SegmentHit({kNaN, 0.0, -200.0}, {0.0, 0.0, 0.0}), std::nullopt);
  EXPECT_EQ(t.SegmentHit({0.0, 0.0, -200.0}, {inf, 0.0, 0.0}), std::nullopt);
  EXPECT_TRUE(t.SegmentHit({-1e300, 1e300, -200.0}, {1e300, -1e300, 0.0}).has_value());
  EXPECT_EQ(t.SegmentHit({-1e300, 1e300, -1e6}, {1e300, -1e300, -1e6}), std::nullopt);
}

TEST(Terrain, ChecksumFollowsTheContent) {
  const auto grid = [] { return MakeGrid(5, 5, 30.0, 0.0, 0.0, Plane); };
  const Terrain a = MakeTerrain(grid()), b = MakeTerrain(grid());
  EXPECT_EQ(a.Checksum(), b.Checksum());
  HeightGrid changed = grid();
  changed.height_m[7] += 0.01f;
  EXPECT_NE(MakeTerrain(std::move(changed)).Checksum(), a.Checksum());
  Runway r{"09", 30.0, 10.0, 110.0, 0.5 * std::numbers::pi, 100.0, 20.0};
  EXPECT_NE(MakeTerrain(grid(), {r}).Checksum(), a.Checksum());
  EXPECT_EQ(a.Name(), "test");
}

}  // namespace
}  // namespace sortie::environment
