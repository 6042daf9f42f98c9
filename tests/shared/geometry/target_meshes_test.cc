// The shipped target meshes: every name loads from the embedded files, within the
// triangle budget, with the dimensions generate.py builds them to (and so, within its
// rounding, those of the real vehicles), in the frames target_meshes.h states; every
// mesh is closed and consistently oriented outward, a segment through its middle hits
// (what the BVH says equals the brute force), and an unknown name fails listing the
// known ones.
#include "shared/geometry/target_meshes.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "shared/geometry/bvh.h"
#include "tests/shared/geometry/test_shapes.h"

namespace sortie::geometry {
namespace {

using math::Vec3;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr std::uint64_t kSeed = 0x7a'96e7;

// Dimensions are checked to 1 cm: generate.py writes vertices to a micrometre, so this
// is the slack of the declared figures, not of the files.
constexpr double kDimensionTolerance = 0.01;  // m

// The bounding box each mesh is built to in generate.py, in the mesh's frame (x
// forward, y right, z down, metres), with the published figures they stand for.
struct Expected {
  const char* name;
  Vec3 min, max;
};
const Expected kExpected[] = {
    // A generic cargo truck, 7.0 long, 2.5 wide, 3.0 high; origin on the ground.
    {"truck", Vec3(-3.5, -1.25, -3.0), Vec3(3.5, 1.25, 0.0)},
    // T-72-like: 6.9 m over the tracks (published hull 6.95 m), 3.6 m wide (3.59 m),
    // 2.2 m to the turret roof (2.23 m); the gun reaches 6.08 m forward of the hull's
    // centre, 9.53 m overall (published: 9.53 m gun forward). generate.py's docstring
    // rounds this to 9.5 m. Origin on the ground at the hull's centre.
    {"tank", Vec3(-3.45, -1.8, -2.2), Vec3(6.08, 1.8, 0.0)},
    // ISO 668 20-ft container: 6.058 x 2.438 x 2.591 m, built as 6.06 x 2.44 x 2.59.
    {"container", Vec3(-3.03, -1.22, -2.59), Vec3(3.03, 1.22, 0.0)},
    // Towed banner 9 x 2 m, 5 cm thick (y); centred.
    {"banner", Vec3(-4.5, -0.025, -1.0), Vec3(4.5, 0.025, 1.0)},
    // BQM-167-like drone: 6.0 m long, 3.4 m span; 1.22 m from the fin's tip to the
    // belly; centred on its bounding box.
    {"drone", Vec3(-3.0, -1.7, -0.61), Vec3(3.0, 1.7, 0.61)},
    // F-16: 15.0 m long (published 15.06 m with the pitot), 9.45 m span over the
    // wing-tip launchers (31 ft), 4.9 m from the fin's tip to the wheels (16 ft,
    // 4.88 m); origin at the c.g., 40 % of the length (6.0 m) aft of the nose.
    {"f16", Vec3(-9.0, -4.725, -2.9), Vec3(6.0, 4.725, 2.0)},
    // Cessna 172: 8.25 m from the spinner to the tail (published 8.28 m), 11.0 m span
    // (36 ft 1 in); origin at the c172p data's c.g., 2.05 m aft of the spinner; from the
    // fin's tip (1.6 m up) to the nose tyre (1.42 m down): 3.0 m, the published 2.72 m
    // being the height standing on compressed gear.
    {"c172", Vec3(-6.2, -5.5, -1.6), Vec3(2.05, 5.5, 1.42)},
};

TriangleMesh Load(std::string_view name) {
  auto mesh = LoadTargetMesh(name);
  EXPECT_TRUE(mesh) << mesh.error().message;
  return *std::move(mesh);
}

TEST(TargetMeshesTest, NamesAreFixedAndEveryOneHasAnEmbeddedFile) {
  std::vector<std::string> names(TargetMeshNames().begin(), TargetMeshNames().end());
  EXPECT_THAT(names, ElementsAre("truck", "tank", "container", "banner", "drone", "f16", "c172"));
  for (const std::string& name : names) {
    const auto files = EmbeddedTargetMeshFiles();
    EXPECT_EQ(std::count_if(files.begin(), files.end(),
                            [&](const EmbeddedFile& f) { return f.name == name + ".obj"; }),
              1)
        << name;
  }
}

TEST(TargetMeshesTest, EveryMeshLoadsWithinTheTriangleBudget) {
  for (const std::string_view name : TargetMeshNames()) {
    auto mesh = LoadTargetMesh(name);
    ASSERT_TRUE(mesh) << mesh.error().message;
    EXPECT_EQ(mesh->Name(), name);
    EXPECT_EQ(mesh->DroppedTriangleCount(), 0u) << name;
    // Detailed enough to look like the vehicle, small enough that a query stays cheap.
    EXPECT_GE(mesh->Triangles().size(), 1000u) << name;
    EXPECT_LE(mesh->Triangles().size(), 5000u) << name;
  }
}

TEST(TargetMeshesTest, DimensionsAreTheDeclaredOnes) {
  ASSERT_EQ(std::size(kExpected), TargetMeshNames().size());
  for (const Expected& expected : kExpected) {
    const TriangleMesh mesh = Load(expected.name);
    const Aabb& bounds = mesh.Bounds();
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(bounds.min[axis], expected.min[axis], kDimensionTolerance)
          << expected.name << " axis " << axis;
      EXPECT_NEAR(bounds.max[axis], expected.max[axis], kDimensionTolerance)
          << expected.name << " axis " << axis;
    }
  }
  // The published figures themselves, where a mesh stands for a real object.
  EXPECT_NEAR(Load("container").Bounds().Extent().x(), 6.058, kDimensionTolerance);
  EXPECT_NEAR(Load("container").Bounds().Extent().y(), 2.438, kDimensionTolerance);
  EXPECT_NEAR(Load("container").Bounds().Extent().z(), 2.591, kDimensionTolerance);
  EXPECT_NEAR(Load("tank").Bounds().Extent().x(), 9.53, kDimensionTolerance);
  EXPECT_NEAR(Load("f16").Bounds().Extent().y(), 9.45, kDimensionTolerance);
  EXPECT_NEAR(Load("c172").Bounds().Extent().y(), 11.0, kDimensionTolerance);
  const TriangleMesh f16 = Load("f16");
  EXPECT_NEAR(f16.Bounds().max.x(), 0.4 * f16.Bounds().Extent().x(), kDimensionTolerance);
}

TEST(TargetMeshesTest, FramesAreTheDocumentedOnes) {
  // Ground vehicles stand on z = 0 with the vehicle above it (z down): every vertex of
  // a triangle has z <= 0, and some touch the ground.
  for (const char* name : {"truck", "tank", "container"}) {
    const TriangleMesh mesh = Load(name);
    for (const Triangle& t : mesh.Triangles())
      for (const std::uint32_t v : {t.a, t.b, t.c})
        ASSERT_LE(mesh.Vertices()[v].z(), 0.0) << name << " vertex " << v;
    EXPECT_EQ(mesh.Bounds().max.z(), 0.0) << name;
    // Centred across and along the body (the tank along its hull, not its gun).
    EXPECT_NEAR(mesh.Bounds().Center().y(), 0.0, 1e-6) << name;
  }
  EXPECT_NEAR(Load("truck").Bounds().Center().x(), 0.0, 1e-6);
  EXPECT_NEAR(Load("container").Bounds().Center().x(), 0.0, 1e-6);
  EXPECT_NEAR(Load("tank").Bounds().min.x(), -3.45, 1e-6);
  // The banner and the drone are centred on their bounding boxes.
  for (const char* name : {"banner", "drone"})
    EXPECT_LT(Load(name).Bounds().Center().norm(), 1e-6) << name;
}

// Each undirected edge (by vertex index) belongs to exactly two triangles, which run
// along it in opposite directions: the surface is closed, with no holes, cracks or
// T-junctions, and its faces are oriented consistently. Each connected part encloses
// a positive volume (counter-clockwise seen from outside, in these right-handed axes),
// so the whole surface faces outward.
TEST(TargetMeshesTest, EveryMeshIsClosedAndOrientedOutward) {
  for (const std::string_view name : TargetMeshNames()) {
    const TriangleMesh mesh = Load(name);
    const auto& triangles = mesh.Triangles();
    const auto& vertices = mesh.Vertices();
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const Triangle& t : triangles)
      for (const auto& [from, to] : {std::pair{t.a, t.b}, std::pair{t.b, t.c}, std::pair{t.c, t.a}})
        ++directed[{from, to}];
    int bad_edges = 0;
    for (const auto& [edge, count] : directed) {
      const auto reverse = directed.find({edge.second, edge.first});
      if (count != 1 || reverse == directed.end() || reverse->second != 1) ++bad_edges;
    }
    EXPECT_EQ(bad_edges, 0) << name;

    // Connected parts through shared vertices (union-find), and each part's volume by
    // the divergence theorem.
    std::vector<std::uint32_t> parent(vertices.size());
    std::iota(parent.begin(), parent.end(), 0u);
    const auto root = [&](std::uint32_t v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const Triangle& t : triangles) {
      parent[root(t.b)] = root(t.a);
      parent[root(t.c)] = root(t.a);
    }
    std::map<std::uint32_t, double> volume;
    for (const Triangle& t : triangles)
      volume[root(t.a)] += vertices[t.a].dot(vertices[t.b].cross(vertices[t.c])) / 6.0;
    EXPECT_GE(volume.size(), 1u);
    for (const auto& [part, v] : volume) EXPECT_GT(v, 0.0) << name << " part at vertex " << part;
  }
}

// The middle of each bounding box lies inside the solid (in the hull, the body, the
// fuselage): a segment from well outside the bounding sphere through any point within
// a centimetre of it hits before reaching it, and one from there outwards hits on the
// way out. Each answer is also the brute force's.
TEST(TargetMeshesTest, SegmentsThroughTheMiddleHit) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> centimetre(-0.01, 0.01);
  for (const std::string_view name : TargetMeshNames()) {
    const TriangleMesh mesh = Load(name);
    const MeshBvh bvh(mesh);
    const Vec3 center = mesh.BoundingSphereCenter();
    const double radius = mesh.BoundingSphereRadius();
    for (int trial = 0; trial < 300; ++trial) {
      const Vec3 middle = center + Vec3(centimetre(rng), centimetre(rng), centimetre(rng));
      const Vec3 far = middle + 3.0 * radius * testing::RandomDirection(rng);
      const auto inbound = bvh.FirstHit(far, middle);
      ASSERT_TRUE(inbound) << name << " trial " << trial;
      EXPECT_LE((inbound->point - center).norm(), radius * (1 + 1e-12)) << name;
      const auto reference = testing::BruteForceFirstHit(mesh, far, middle);
      ASSERT_TRUE(reference);
      EXPECT_EQ(inbound->t, reference->t) << name;
      EXPECT_EQ(inbound->triangle, reference->triangle) << name;
      EXPECT_TRUE(bvh.FirstHit(middle, far)) << name << " trial " << trial;
    }
  }
}

// The BVH over each shipped mesh: a tree of sane shape that agrees with the brute force
// on steps of a round (1.1 m) anywhere in the bounding sphere, and through a random
// point of the surface.
TEST(TargetMeshesTest, BvhOfEachMeshEqualsBruteForce) {
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const std::string_view name : TargetMeshNames()) {
    const TriangleMesh mesh = Load(name);
    const MeshBvh bvh(mesh);
    EXPECT_EQ(bvh.TriangleCount(), mesh.Triangles().size());
    EXPECT_LT(bvh.Depth(), 32) << name;
    const Vec3 center = mesh.BoundingSphereCenter();
    const double radius = mesh.BoundingSphereRadius();
    std::uniform_int_distribution<std::size_t> pick(0, mesh.Triangles().size() - 1);
    int hits = 0;
    for (int trial = 0; trial < 600; ++trial) {
      const Vec3 direction = testing::RandomDirection(rng);
      Vec3 p0;
      if (trial % 2 == 0) {
        // Uniform in the bounding sphere.
        p0 = center + radius * std::cbrt(unit(rng)) * testing::RandomDirection(rng);
      } else {
        const Triangle& t = mesh.Triangles()[pick(rng)];
        const auto& v = mesh.Vertices();
        double a = unit(rng), b = unit(rng);
        if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
        p0 = v[t.a] + a * (v[t.b] - v[t.a]) + b * (v[t.c] - v[t.a]) - 1.1 * unit(rng) * direction;
      }
      const Vec3 p1 = p0 + 1.1 * direction;
      const auto expected = testing::BruteForceFirstHit(mesh, p0, p1);
      const auto actual = bvh.FirstHit(p0, p1);
      ASSERT_EQ(actual.has_value(), expected.has_value()) << name << " trial " << trial;
      if (!expected) continue;
      ++hits;
      EXPECT_EQ(actual->t, expected->t) << name;
      EXPECT_EQ(actual->triangle, expected->triangle) << name;
    }
    EXPECT_GT(hits, 300) << name;
  }
}

TEST(TargetMeshesTest, UnknownNameFailsListingTheKnownOnes) {
  for (const std::string_view bad : {"tonk", "Tank", "", "truck.obj", "f-16"}) {
    auto mesh = LoadTargetMesh(bad);
    ASSERT_FALSE(mesh) << bad;
    EXPECT_THAT(mesh.error().message,
                AllOf(HasSubstr("unknown target mesh '" + std::string(bad) + "'"),
                      HasSubstr("truck, tank, container, banner, drone, f16, c172")));
  }
}

}  // namespace
}  // namespace sortie::geometry
