// The motion platform's file read whole: the literature's defaults where a table is left
// out, units converted at the edge, the cueing's degrees of freedom taken from the
// geometry, and every mistake (unknown table or key, wrong type, out of range, a missing
// table) an error naming the file and line. The example files in deploy/motion/ load.
#include "client/motion/platform_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "tests/support/motion_platforms.h"

namespace sortie::motion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const std::string kPlatform = testing::k3RpsPlatformTable;
const std::string kOutput = "[output]\nkind = \"csv\"\npath = \"motion.csv\"\n";

TEST(PlatformConfigTest, DefaultsUnitsAndTheGeometrysDegreesOfFreedom) {
  auto config = ParseMotionConfig(
      kPlatform +
          "[washout]\ntilt_rate_limit_deg_s = 2.5\nrotation_limit_deg_s = [30, 20, 10]\n"
          "[effects]\ngun = false\nbuffet_heave_mm = 6\n[loop]\nrate_hz = 250\n" +
          kOutput,
      "p.toml");
  ASSERT_TRUE(config) << config.error().message;
  EXPECT_NEAR(config->washout.tilt_rate_limit_radps, 2.5 * kDeg, 1e-15);
  EXPECT_NEAR(config->washout.rotation_limit_radps.y(), 20 * kDeg, 1e-15);
  EXPECT_EQ(config->washout.translation_wn_radps,
            WashoutParams{}.translation_wn_radps);  // default kept
  EXPECT_FALSE(config->effects.gun);
  EXPECT_NEAR(config->effects.buffet_heave_m, 0.006, 1e-15);
  EXPECT_EQ(config->loop.rate_hz, 250.0);
  // A 3-RPS platform: heave, roll and pitch only.
  EXPECT_EQ(config->washout.dofs.bits,
            DofSet{}.With(Dof::kHeave).With(Dof::kRoll).With(Dof::kPitch).bits);
  EXPECT_EQ(config->output.kind, SinkKind::kCsv);
}

void ExpectError(const std::string& text, const std::string& part) {
  auto config = ParseMotionConfig(text, "p.toml");
  ASSERT_FALSE(config) << "accepted:\n" << text;
  EXPECT_NE(config.error().message.find(part), std::string::npos) << config.error().message;
  EXPECT_EQ(config.error().message.rfind("p.toml", 0), 0u) << config.error().message;
}

TEST(PlatformConfigTest, MistakesAreErrorsNamingTheFileAndLine) {
  ExpectError(kPlatform + kOutput + "[washing]\ngain = 1\n", "unknown key 'washing'");
  ExpectError(kPlatform + kOutput + "[washout]\ntilt_rate_deg_s = 3\n",
              "p.toml:15: unknown key 'tilt_rate_deg_s'");
  ExpectError(kPlatform + kOutput + "[washout]\ntilt_gain = \"high\"\n",
              "'tilt_gain' has the wrong type");
  ExpectError(kPlatform + kOutput + "[washout]\ntilt_rate_limit_deg_s = 30\n",
              "tilt_rate_limit_deg_s");
  ExpectError(kPlatform + kOutput + "[washout]\ntranslation_wn_radps = [1, 2]\n",
              "list of 3 numbers");
  ExpectError(kPlatform + kOutput + "[washout]\nrotation_zeta = [1, nan, 1]\n", "item 2");
  ExpectError(kPlatform + kOutput + "[effects]\nrumble = 1\n", "'rumble' must be true or false");
  ExpectError(kPlatform + kOutput + "[loop]\nrate_hz = 5000\n", "'rate_hz'");
  ExpectError(kPlatform + kOutput + "[safety]\nmissing_snapshot_ms = 5\n", "'missing_snapshot_ms'");
  ExpectError(kPlatform, "needs an [output] table");
  ExpectError(kOutput, "needs a [platform] table");
  ExpectError("loop = 3\n" + kPlatform + kOutput, "must be a table");
  ExpectError(kPlatform + kOutput + "[loop\n", "p.toml:");
}

TEST(PlatformConfigTest, TheExampleFilesLoad) {
  const std::filesystem::path dir = std::filesystem::path(SORTIE_SOURCE_DIR) / "deploy" / "motion";
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    auto config = LoadMotionConfig(entry.path());
    EXPECT_TRUE(config) << entry.path() << ": " << config.error().message;
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
}

}  // namespace
}  // namespace sortie::motion
