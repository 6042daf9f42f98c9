// CsvSink: the header names the columns csv_sink.h documents, and each row parses back
// to the frame it was written from (poses, actuators, the format's values); Reopen appends.
#include "client/motion/csv_sink.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sortie::motion {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

class CsvSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::path(::testing::TempDir()) / "sortie-csv-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  fs::path dir_;
};

SinkFrame Frame(double t) {
  SinkFrame f;
  f.time_s = t;
  f.commanded.position_m = {0.01 * t, -0.02, 0.03};
  f.commanded.roll_rad = 0.1;
  f.commanded.pitch_rad = -0.2 * t;
  f.commanded.yaw_rad = 0.05;
  f.sent = Scaled(f.commanded, 0.5);
  f.actuators.count = 3;
  f.actuators.value = {0.25, 0.5 + 0.1 * t, 0.123456789};
  for (auto& r : f.range) r = {0.0, 1.0};
  return f;
}

TEST_F(CsvSinkTest, HeaderAndRowsParseBack) {
  const fs::path path = dir_ / "motion.csv";
  CsvSink sink(CsvOptions{path.string()}, *CommandFormat::Parse(*PresetSpec("smc3")));
  ASSERT_TRUE(sink.Open());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(sink.Write(Frame(0.01 * i)));
  ASSERT_TRUE(sink.Close());

  const auto lines = Lines(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0],
            "time_s,cmd_surge_m,cmd_sway_m,cmd_heave_m,cmd_roll_rad,cmd_pitch_rad,cmd_yaw_rad,"
            "sent_surge_m,sent_sway_m,sent_heave_m,sent_roll_rad,sent_pitch_rad,sent_yaw_rad,"
            "act1,act2,act3,act4,act5,act6,out1,out2,out3");
  const CommandFormat smc3 = *CommandFormat::Parse(*PresetSpec("smc3"));
  for (int i = 0; i < 3; ++i) {
    const SinkFrame f = Frame(0.01 * i);
    const auto v = Fields(lines[1 + i]);
    ASSERT_EQ(v.size(), 22u) << lines[1 + i];
    const auto num = [&](std::size_t k) { return std::strtod(v[k].c_str(), nullptr); };
    EXPECT_NEAR(num(0), f.time_s, 1e-9);
    const std::vector<double> poses{f.commanded.position_m.x(), f.commanded.position_m.y(),
                                    f.commanded.position_m.z(), f.commanded.roll_rad,
                                    f.commanded.pitch_rad,      f.commanded.yaw_rad,
                                    f.sent.position_m.x(),      f.sent.position_m.y(),
                                    f.sent.position_m.z(),      f.sent.roll_rad,
                                    f.sent.pitch_rad,           f.sent.yaw_rad};
    for (std::size_t k = 0; k < poses.size(); ++k)
      EXPECT_NEAR(num(1 + k), poses[k], 1e-9) << "column " << 1 + k;
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(num(13 + k), f.actuators.value[k], 1e-9);
    for (std::size_t k = 3; k < 6; ++k) EXPECT_EQ(v[13 + k], "") << "actuator past the count";
    const AxisValues sent = smc3.Values(f);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(v[19 + k], std::to_string(sent.value[k]));
  }
  // 0.25, 0.5 and 0.123456789 of the travel at 10 bits.
  EXPECT_THAT(lines[1], ::testing::EndsWith(",256,512,126"));
}

TEST_F(CsvSinkTest, WithoutAFormatThereAreNoOutColumnsAndReopenAppends) {
  const fs::path path = dir_ / "plain.csv";
  CsvSink sink(CsvOptions{path.string()});
  ASSERT_TRUE(sink.Open());
  ASSERT_TRUE(sink.Write(Frame(0.0)));
  ASSERT_TRUE(sink.Reopen());
  ASSERT_TRUE(sink.Write(Frame(1.0)));
  ASSERT_TRUE(sink.Close());
  const auto lines = Lines(path);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], CsvSink::Header(0));
  EXPECT_EQ(Fields(lines[2]).size(), 19u);
  EXPECT_EQ(Fields(lines[2])[0], "1.000000");
}

TEST_F(CsvSinkTest, AnUnwritablePathIsAnErrorNamingIt) {
  const std::string path = (dir_ / "no-such-directory" / "motion.csv").string();
  CsvSink sink(CsvOptions{path});
  const auto opened = sink.Open();
  ASSERT_FALSE(opened);
  EXPECT_THAT(opened.error().message, HasSubstr(path));
  EXPECT_FALSE(sink.Write(Frame(0.0)));
}

}  // namespace
}  // namespace sortie::motion
