// The [platform] table reader: one good table per kind gives the geometry written out
// by hand in SI; a missing field, an unknown key, a wrong type, a bad list and an
// unreachable neutral each fail naming file and line; and the example files under
// deploy/motion/ all load.
#include "client/motion/geometry_config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>

#include "shared/math/units.h"
#include "shared/motion/platform_kinematics.h"

namespace sortie::motion {
namespace {

using units::DegToRad;

constexpr const char* kFile = "rig.toml";

// Parses `text` and reads its [platform] table. toml++ reports syntax errors by
// exception; the reader under test never sees them.
std::expected<PlatformGeometry, Error> ReadText(std::string_view text) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(kFile));
  } catch (const toml::parse_error& e) {
    ADD_FAILURE() << "test TOML does not parse: " << e.description();
    return std::unexpected(Error{"parse"});
  }
  const toml::table* platform = root["platform"].as_table();
  if (!platform) {
    ADD_FAILURE() << "no [platform]";
    return std::unexpected(Error{"no [platform]"});
  }
  return ReadPlatformGeometry(*platform, kFile);
}

// mm and degrees go through one multiplication: 1e-15 relative is what it can round.
constexpr double kTol = 1e-15;

void ExpectLimits(const ActuatorLimits& l, double min, double max, double speed, double accel) {
  EXPECT_NEAR(l.min, min, kTol);
  EXPECT_NEAR(l.max, max, kTol);
  EXPECT_NEAR(l.max_speed, speed, kTol);
  EXPECT_NEAR(l.max_accel, accel, 1e-12);
}

TEST(GeometryConfig, Rps3) {
  const auto g = ReadText(R"(
[platform]
kind = "3rps"
base_radius_mm = 150
platform_radius_mm = 100.0
neutral_height_mm = 167.7
[platform.actuator]
min_mm = 150.0
max_mm = 200.0
max_speed_mm_s = 50.0
max_accel_mm_s2 = 500
)");
  ASSERT_TRUE(g.has_value()) << g.error().message;
  const Rps3Geometry& r = std::get<Rps3Geometry>(*g);
  EXPECT_NEAR(r.base_radius_m, 0.150, kTol);  // an integer in the file reads as a number
  EXPECT_NEAR(r.platform_radius_m, 0.100, kTol);
  EXPECT_NEAR(r.neutral_height_m, 0.1677, kTol);
  for (const ActuatorLimits& l : r.limits) ExpectLimits(l, 0.150, 0.200, 0.050, 0.5);
}

TEST(GeometryConfig, Seat2DofWithOneLimitTablePerActuator) {
  const auto g = ReadText(R"(
[platform]
kind = "2dof"
neutral_height_mm = 350.0
actuator_x_mm = -300.0
actuator_y_mm = 250.0
[[platform.actuator]]
min_mm = 300.0
max_mm = 400.0
max_speed_mm_s = 100.0
max_accel_mm_s2 = 2000.0
[[platform.actuator]]
min_mm = 310.0
max_mm = 390.0
max_speed_mm_s = 90.0
max_accel_mm_s2 = 1000.0
)");
  ASSERT_TRUE(g.has_value()) << g.error().message;
  const Seat2DofGeometry& s = std::get<Seat2DofGeometry>(*g);
  EXPECT_NEAR(s.neutral_height_m, 0.35, kTol);
  EXPECT_NEAR(s.actuator_x_m, -0.30, kTol);
  EXPECT_NEAR(s.actuator_y_m, 0.25, kTol);
  ExpectLimits(s.limits[0], 0.300, 0.400, 0.100, 2.0);
  ExpectLimits(s.limits[1], 0.310, 0.390, 0.090, 1.0);
}

TEST(GeometryConfig, StewartLinearWithExplicitAnchors) {
  const auto g = ReadText(R"(
[platform]
kind = "stewart-linear"
neutral_height_mm = 1000.0
base_anchors_mm = [[1000, 0, 0], [-1000, 0, 0], [0, 1000, 0], [0, -1000, 0],
                   [1000, 1000, 0], [-1000, -1000, 0]]
platform_anchors_mm = [[500, 0, 0], [-500, 0, 0], [0, 500, 0], [0, -500, 0],
                       [500, 500, 0], [-500, -500, 0]]
[platform.actuator]
min_mm = 500.0
max_mm = 2000.0
max_speed_mm_s = 1000.0
max_accel_mm_s2 = 10000.0
)");
  ASSERT_TRUE(g.has_value()) << g.error().message;
  const StewartGeometry& s = std::get<StewartGeometry>(*g);
  EXPECT_FALSE(s.rotary.has_value());
  EXPECT_NEAR(s.neutral_height_m, 1.0, kTol);
  EXPECT_EQ(s.base_anchors_m[4], math::Vec3(1.0, 1.0, 0.0));
  EXPECT_EQ(s.platform_anchors_m[3], math::Vec3(0.0, -0.5, 0.0));
  for (const ActuatorLimits& l : s.limits) ExpectLimits(l, 0.5, 2.0, 1.0, 10.0);
}

TEST(GeometryConfig, StewartRotaryByLayout) {
  const auto g = ReadText(R"(
[platform]
kind = "stewart-rotary"
base_radius_mm = 16.0
platform_radius_mm = 15.75
base_pair_separation_deg = 60.0
platform_pair_separation_deg = 20.0
layout_rotation_deg = -30.0
neutral_height_mm = 25.517
arm_length_mm = 7.25
rod_length_mm = 28.5
arm_beta_deg = [-90.0, 150.0, 30.0, -90.0, 150.0, 30.0]
mirrored = [false, true, false, true, false, true]
[platform.actuator]
min_deg = -60.0
max_deg = 60.0
max_speed_deg_s = 300.0
max_accel_deg_s2 = 5000.0
)");
  ASSERT_TRUE(g.has_value()) << g.error().message;
  const StewartGeometry& s = std::get<StewartGeometry>(*g);
  ASSERT_TRUE(s.rotary.has_value());
  const StewartAnchors expected =
      PairedAnchors(0.016, 0.01575, DegToRad(60.0), DegToRad(20.0), DegToRad(-30.0));
  for (std::size_t i = 0; i < kStewartLegs; ++i) {
    EXPECT_LT((s.base_anchors_m[i] - expected.base_m[i]).norm(), 1e-17);
    EXPECT_LT((s.platform_anchors_m[i] - expected.platform_m[i]).norm(), 1e-17);
    EXPECT_EQ(s.rotary->mirrored[i], i % 2 == 1);
  }
  // Shaft 0 on +x, shaft 1 at 60°.
  EXPECT_NEAR(s.base_anchors_m[0].x(), 0.016, 1e-17);
  EXPECT_NEAR(s.base_anchors_m[1].y(), 0.016 * std::sin(DegToRad(60.0)), 1e-17);
  EXPECT_NEAR(s.neutral_height_m, 0.025517, kTol);
  EXPECT_NEAR(s.rotary->arm_length_m, 0.00725, kTol);
  EXPECT_NEAR(s.rotary->rod_length_m, 0.0285, kTol);
  EXPECT_NEAR(s.rotary->arm_beta_rad[1], DegToRad(150.0), kTol);
  for (const ActuatorLimits& l : s.limits)
    ExpectLimits(l, DegToRad(-60), DegToRad(60), DegToRad(300), DegToRad(5000));
}

// The message starts "rig.toml:<line>:" and mentions `what`.
void ExpectFailure(std::string_view text, int line, std::string_view what) {
  const auto g = ReadText(text);
  ASSERT_FALSE(g.has_value()) << "expected a failure mentioning " << what;
  const std::string& m = g.error().message;
  EXPECT_EQ(m.rfind(std::string(kFile) + ":" + std::to_string(line) + ":", 0), 0u) << m;
  EXPECT_NE(m.find(what), std::string::npos) << m;
}

constexpr std::string_view kGood3rps = R"([platform]
kind = "3rps"
base_radius_mm = 150
platform_radius_mm = 100.0
neutral_height_mm = 167.7
[platform.actuator]
min_mm = 150.0
max_mm = 200.0
max_speed_mm_s = 50.0
max_accel_mm_s2 = 500
)";

// kGood3rps with its line `line` (1-based) replaced by `with`.
std::string Edit(int line, std::string_view with) {
  std::string out;
  int n = 1;
  std::size_t start = 0;
  while (start < kGood3rps.size()) {
    const std::size_t end = kGood3rps.find('\n', start);
    const std::string_view current = kGood3rps.substr(start, end - start);
    out += n == line ? std::string(with) : std::string(current);
    out += '\n';
    start = end + 1;
    ++n;
  }
  return out;
}

TEST(GeometryConfig, FailuresNameFileAndLine) {
  ASSERT_TRUE(ReadText(kGood3rps).has_value());
  // Missing field: reported at the table's header.
  ExpectFailure(Edit(5, ""), 1, "needs 'neutral_height_mm'");
  ExpectFailure(Edit(9, ""), 6, "needs 'max_speed_mm_s'");
  // Unknown key, at its own line (a misspelt unit, a key of another kind).
  ExpectFailure(Edit(3, "base_radius_m = 0.15"), 3, "unknown key 'base_radius_m'");
  ExpectFailure(Edit(8, "max_deg = 60"), 8, "unknown key 'max_deg'");
  // Wrong type.
  ExpectFailure(Edit(4, "platform_radius_mm = \"100\""), 4, "wrong type");
  ExpectFailure(Edit(2, "kind = 3"), 2, "wrong type");
  // Unknown kind, at the kind.
  ExpectFailure(Edit(2, "kind = \"4rps\""), 2, "unknown platform kind '4rps'");
  // Unreachable neutral: legs of √(50² + 167.7²) ≈ 175 mm cannot reach at most 170.
  ExpectFailure(Edit(8, "max_mm = 170.0"), 1, "cannot reach neutral");
  // Non-positive size, found by Validate().
  ExpectFailure(Edit(3, "base_radius_mm = -150"), 1, "base radius must be finite and positive");
  // Limits missing altogether.
  std::string no_limits(kGood3rps.substr(0, kGood3rps.find("[platform.actuator]")));
  ExpectFailure(no_limits, 1, "actuator limits");
}

TEST(GeometryConfig, BadListsAndAnchorChoices) {
  const std::string rotary = R"([platform]
kind = "stewart-rotary"
base_radius_mm = 16.0
platform_radius_mm = 15.75
base_pair_separation_deg = 60.0
platform_pair_separation_deg = 20.0
layout_rotation_deg = -30.0
neutral_height_mm = 25.517
arm_length_mm = 7.25
rod_length_mm = 28.5
arm_beta_deg = [-90.0, 150.0, 30.0, -90.0, 150.0, 30.0]
[platform.actuator]
min_deg = -60.0
max_deg = 60.0
max_speed_deg_s = 300.0
max_accel_deg_s2 = 5000.0
)";
  ASSERT_TRUE(ReadText(rotary).has_value());
  const auto replace = [&](std::string_view from, std::string_view to) {
    std::string s = rotary;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  ExpectFailure(replace("30.0]", "30.0, 1.0]"), 11, "list of 6");
  ExpectFailure(replace("[-90.0,", "[\"west\","), 11, "must hold numbers");
  ExpectFailure(replace("arm_beta_deg", "mirrored = [1, 2, 3, 4, 5, 6]\narm_beta_deg"), 11,
                "must hold booleans");
  ExpectFailure(replace("neutral_height_mm", "base_anchors_mm = []\nneutral_height_mm"), 1,
                "one of the two");
  ExpectFailure(replace("min_deg = -60.0", "min_mm = -60.0"), 13, "unknown key 'min_mm'");
  // A rod too short for the arm to reach the platform at neutral.
  ExpectFailure(replace("rod_length_mm = 28.5", "rod_length_mm = 10.0"), 1, "no servo arm angle");
  // Two limit tables for six servos.
  ExpectFailure(replace("[platform.actuator]", "[[platform.actuator]]"), 12,
                "6 [[platform.actuator]]");
}

TEST(GeometryConfig, DeployExamplesLoadAndReachNeutral) {
  for (const char* name :
       {"3rps-trainer.toml", "stewart-rotary.toml", "stewart-linear.toml", "2dof-seat.toml"}) {
    const std::string path = std::string(SORTIE_SOURCE_DIR) + "/deploy/motion/" + name;
    toml::table root;
    try {
      root = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
      ADD_FAILURE() << name << ": " << e.description();
      continue;
    }
    const toml::table* platform = root["platform"].as_table();
    ASSERT_NE(platform, nullptr) << name;
    const auto g = ReadPlatformGeometry(*platform, name);
    ASSERT_TRUE(g.has_value()) << g.error().message;
    const std::optional<ActuatorCommand> neutral = Solve(*g, PlatformPose{});
    ASSERT_TRUE(neutral.has_value()) << name;
    // Each example's actuators sit mid-range at neutral (the rotary's arms level), so
    // the cueing has the same travel both ways.
    const auto limits = LimitsOf(*g);
    for (std::size_t i = 0; i < neutral->count; ++i) {
      const double mid = 0.5 * (limits[i].min + limits[i].max);
      EXPECT_NEAR(neutral->value[i], mid, 1e-3 * (limits[i].max - limits[i].min))
          << name << " actuator " << i;
    }
  }
}

}  // namespace
}  // namespace sortie::motion
