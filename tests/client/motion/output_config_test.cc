// The [output] table: each kind parses into the options and the format it names, and
// every mistake (a missing field, an unknown key or one of another kind, a wrong type, an
// unknown preset, a bad template token) fails naming file:line.
#include "client/motion/output_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace sortie::motion {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::expected<OutputConfig, Error> Parse(const std::string& text) {
  const toml::table root = toml::parse(std::string_view(text), std::string_view("motion.toml"));
  const toml::table* output = root["output"].as_table();
  EXPECT_NE(output, nullptr);
  return ReadOutputTable(*output, "motion.toml");
}

std::string ErrorOf(const std::string& text) {
  auto config = Parse(text);
  EXPECT_FALSE(config.has_value()) << text;
  return config ? std::string() : config.error().message;
}

TEST(OutputConfig, SerialWithAPreset) {
  auto c = Parse(R"(
[output]
kind = "serial"
format = "smc3"
device = "/dev/ttyUSB0"
)");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->kind, SinkKind::kSerial);
  EXPECT_EQ(c->serial.device, "/dev/ttyUSB0");
  EXPECT_EQ(c->serial.baud, 500000u);  // the preset's
  EXPECT_EQ(c->serial.data_bits, 8u);
  EXPECT_EQ(c->serial.parity, Parity::kNone);
  EXPECT_EQ(c->serial.stop_bits, StopBits::kOne);
  ASSERT_TRUE(c->format);
  EXPECT_EQ(c->format->Spec().name, "smc3");
  EXPECT_EQ(c->format->AxisCount(), 3u);
  const auto sink = MakeSink(*c);
  EXPECT_EQ(sink->Name(), "serial /dev/ttyUSB0 (smc3)");
  EXPECT_FALSE(sink->IsOpen());
}

TEST(OutputConfig, SerialLineSettingsAndPresetOverrides) {
  auto c = Parse(R"(
[output]
kind = "serial"
format = "smc3"
axes = 2
bits = 12
start = "[ena]"
device = "/dev/ttyACM0"
baud = 115200
data_bits = 7
parity = "even"
stop_bits = 1.5
)");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->serial.baud, 115200u);
  EXPECT_EQ(c->serial.data_bits, 7u);
  EXPECT_EQ(c->serial.parity, Parity::kEven);
  EXPECT_EQ(c->serial.stop_bits, StopBits::kOnePointFive);
  EXPECT_EQ(c->format->AxisCount(), 2u);
  EXPECT_EQ(c->format->MaxValue(), 4095u);
  EXPECT_EQ(c->format->StartBytes().size(), 5u);
}

TEST(OutputConfig, UdpWithATemplate) {
  auto c = Parse(R"(
[output]
kind = "udp"
template = '<255><255>F1<Axis1a>2<Axis2a>!'
bits = 16
encoding = "binary-be"
start = '<255><255>S'
stop = '<255><255>E'
host = "10.0.0.7"
port = 4123
)");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->kind, SinkKind::kUdp);
  EXPECT_EQ(c->udp.host, "10.0.0.7");
  EXPECT_EQ(c->udp.port, 4123);
  EXPECT_EQ(c->format->Spec().name, "template");
  EXPECT_EQ(c->format->MaxFrameSize(), 2u + 2u + 2u + 1u + 2u + 1u);
  EXPECT_EQ(MakeSink(*c)->Name(), "udp 10.0.0.7:4123 (template)");
}

TEST(OutputConfig, UdpDefaultsToThePresetsPortOnLoopback) {
  auto c = Parse("[output]\nkind = \"udp\"\nformat = \"flypt-udp\"\n");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->udp.host, "127.0.0.1");
  EXPECT_EQ(c->udp.port, 9777);
}

TEST(OutputConfig, CsvWithOrWithoutAFormat) {
  auto plain = Parse("[output]\nkind = \"csv\"\npath = \"motion.csv\"\n");
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(plain->kind, SinkKind::kCsv);
  EXPECT_EQ(plain->csv.path, "motion.csv");
  EXPECT_FALSE(plain->format);
  EXPECT_EQ(MakeSink(*plain)->Name(), "csv motion.csv");
  auto counted = Parse("[output]\nkind = \"csv\"\npath = \"motion.csv\"\nformat = \"aa55\"\n");
  ASSERT_TRUE(counted) << counted.error().message;
  ASSERT_TRUE(counted->format);
  EXPECT_EQ(counted->format->AxisCount(), 6u);
}

TEST(OutputConfig, ServoCalibrationByServoOrForAll) {
  auto c = Parse(R"(
[output]
kind = "serial"
device = "/dev/ttyUSB1"
format = "servo-pulse"
axes = 3
servo_centre_us = [1500, 1480, 1520]
servo_us_per_deg = 10
servo_reversed = [false, true]
servo_min_us = 800
servo_max_us = 2200
)");
  ASSERT_TRUE(c) << c.error().message;
  const FormatSpec& s = c->format->Spec();
  EXPECT_EQ(s.mapping, ValueMapping::kServoPulse);
  EXPECT_EQ(s.servo[1].centre_us, 1480);
  EXPECT_FALSE(s.servo[0].reversed);
  EXPECT_TRUE(s.servo[1].reversed);
  EXPECT_FALSE(s.servo[2].reversed);
  EXPECT_NEAR(s.servo[2].us_per_rad, 10 * 180 / std::numbers::pi, 1e-9);
  EXPECT_EQ(s.servo[5].min_us, 800);
  SinkFrame f;
  f.actuators.count = 3;
  f.actuators.value = {10 * std::numbers::pi / 180, 10 * std::numbers::pi / 180, 0.0};
  FrameBuffer out{};
  const EncodeResult r = c->format->Encode(f, out);
  EXPECT_EQ(std::string(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(r.size)),
            "S1600,1380,1520\n");
}

TEST(OutputConfig, LoadsTheOutputTableOfAFile) {
  std::string pattern = (fs::path(::testing::TempDir()) / "sortie-output-XXXXXX").string();
  ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
  const fs::path dir = pattern;
  {
    std::ofstream(dir / "station.toml")
        << "[platform]\nkind = \"3rps\"\n\n[output]\nkind = \"csv\"\npath = \"x.csv\"\n";
    std::ofstream(dir / "none.toml") << "[platform]\nkind = \"3rps\"\n";
    std::ofstream(dir / "bad.toml")
        << "[output]\nkind = \"udp\"\nformat = \"text\"\nport = 70000\n";
  }
  auto c = LoadOutputConfig(dir / "station.toml");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->csv.path, "x.csv");
  EXPECT_THAT(LoadOutputConfig(dir / "none.toml").error().message,
              HasSubstr("needs an [output] table"));
  EXPECT_THAT(LoadOutputConfig(dir / "bad.toml").error().message,
              HasSubstr((dir / "bad.toml").string() + ":4: port must be within 1..65535"));
  EXPECT_FALSE(LoadOutputConfig(dir / "missing.toml"));
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}

TEST(OutputConfig, MistakesFailNamingFileAndLine) {
  EXPECT_THAT(ErrorOf("[output]\nformat = \"smc3\"\n"),
              HasSubstr("motion.toml:1: [output] needs 'kind'"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"serial\"\nformat = \"smc3\"\n"),
              HasSubstr("motion.toml:1: [output] needs 'device'"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"serial\"\ndevice = \"/dev/ttyS0\"\n"),
              HasSubstr("motion.toml:1: [output] needs 'format' (a preset) or 'template'"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"csv\"\n"),
              HasSubstr("motion.toml:1: [output] needs 'path'"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"csv\"\npath = \"m.csv\"\nbits = 12\n"),
              HasSubstr("motion.toml:4: 'bits' applies only with 'format' or 'template'"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"can\"\n"),
              HasSubstr("motion.toml:2: kind must be serial, udp or csv"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"serial\"\nformat = \"smc3\"\ndevice = "
                      "\"/dev/ttyS0\"\nbaudrate = 9600\n"),
              HasSubstr("motion.toml:5: unknown key 'baudrate' in [output] (kind serial)"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\nformat = \"text\"\ndevice = \"/dev/ttyS0\"\n"),
              HasSubstr("motion.toml:4: unknown key 'device' in [output] (kind udp)"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"serial\"\nformat = \"smc3\"\ndevice = "
                      "\"/dev/ttyS0\"\nbaud = \"fast\"\n"),
              HasSubstr("motion.toml:5: key 'baud' has the wrong type"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"serial\"\nformat = 3\ndevice = \"/dev/ttyS0\"\n"),
              HasSubstr("motion.toml:3: key 'format' has the wrong type"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\nformat = \"smc4\"\n"),
              HasSubstr("motion.toml:3: unknown format 'smc4' (presets: smc3, aa55"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\nformat = \"smc3\"\naxes = 4\n"),
              HasSubstr("motion.toml:4: format 'smc3' takes 1..3 axes"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\ntemplate = '<Axis1a><Axis9a>'\nbits = "
                      "12\nencoding = \"hex\"\n"),
              HasSubstr("motion.toml:3: frame template: unknown token '<Axis9a>' at byte 8"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\ntemplate = '<Axis1a>'\nbits = 12\n"),
              HasSubstr("motion.toml:1: [output] with a template needs 'encoding'"));
  EXPECT_THAT(
      ErrorOf("[output]\nkind = \"udp\"\ntemplate = '<Axis1a>'\nbits = 12\nencoding = \"ascii\"\n"),
      HasSubstr("motion.toml:5: unknown encoding 'ascii'"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\nformat = \"text\"\nbits = 20\n"),
              HasSubstr("motion.toml:4: bits must be within 8..16"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\nformat = \"text\"\nstop = '<XOR>'\n"),
              HasSubstr("motion.toml:4: stop template"));
  EXPECT_THAT(
      ErrorOf("[output]\nkind = \"udp\"\nformat = \"servo-pulse\"\nservo_reversed = [true, 1]\n"),
      HasSubstr("motion.toml:4: key 'servo_reversed' has the wrong type"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\nformat = \"servo-pulse\"\nservo_min_us = [1, 2, "
                      "3, 4, 5, 6, 7]\n"),
              HasSubstr("motion.toml:4: key 'servo_min_us' needs 1..6 entries"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"udp\"\nformat = \"servo-pulse\"\nservo_min_us = 2100\n"),
              HasSubstr("motion.toml:4: servo 1: calibration"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"serial\"\nformat = \"smc3\"\ndevice = "
                      "\"/dev/ttyS0\"\nparity = \"mark\"\n"),
              HasSubstr("motion.toml:5: parity must be none, odd or even"));
  EXPECT_THAT(ErrorOf("[output]\nkind = \"serial\"\nformat = \"smc3\"\ndevice = "
                      "\"/dev/ttyS0\"\nstop_bits = 3\n"),
              HasSubstr("motion.toml:5: stop_bits must be 1, 1.5 or 2"));
}

}  // namespace
}  // namespace sortie::motion
