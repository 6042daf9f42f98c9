// The template-driven command formats: each preset's bytes for known values, read back by
// a decoder written here from the controllers' documented frames (not by the encoder),
// the edges 0 and 1, out-of-range and non-finite values, and templates that must fail
// naming their bad token.
#include "client/motion/command_format.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace sortie::motion {
namespace {

using ::testing::HasSubstr;

// A frame whose actuators sit at the fractions `n` of a [-0.05, 0.15] m travel.
SinkFrame FrameAt(const std::vector<double>& n) {
  SinkFrame f;
  f.actuators.count = static_cast<std::uint8_t>(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    f.range[i] = {-0.05, 0.15};
    f.actuators.value[i] = -0.05 + n[i] * 0.2;
  }
  return f;
}

CommandFormat Preset(const std::string& name, std::size_t axes = 0) {
  auto spec = PresetSpec(name, axes);
  EXPECT_TRUE(spec.has_value()) << name;
  auto format = CommandFormat::Parse(*spec);
  EXPECT_TRUE(format.has_value()) << (format ? "" : format.error().message);
  return std::move(*format);
}

std::vector<std::uint8_t> Encode(const CommandFormat& format, const SinkFrame& frame,
                                 EncodeResult* result = nullptr) {
  FrameBuffer buffer{};
  const EncodeResult r = format.Encode(frame, buffer);
  if (result) *result = r;
  return {buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(r.size)};
}

std::string Text(const std::vector<std::uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }

// SMC3's reader: 5-byte packets '[', command, high byte, low byte, ']'.
std::vector<std::pair<char, unsigned>> DecodeSmc3(const std::vector<std::uint8_t>& bytes) {
  std::vector<std::pair<char, unsigned>> packets;
  for (std::size_t i = 0; i + 5 <= bytes.size(); i += 5) {
    EXPECT_EQ(bytes[i], '[');
    EXPECT_EQ(bytes[i + 4], ']');
    packets.emplace_back(static_cast<char>(bytes[i + 1]),
                         (unsigned{bytes[i + 2]} << 8) | bytes[i + 3]);
  }
  EXPECT_EQ(bytes.size() % 5, 0u);
  return packets;
}

// knaufinator's frame: 0xAA 0x55, six uint16 little-endian, XOR of bytes 2..13.
std::vector<unsigned> DecodeAa55(const std::vector<std::uint8_t>& bytes) {
  EXPECT_EQ(bytes.size(), 15u);
  if (bytes.size() != 15) return {};
  EXPECT_EQ(bytes[0], 0xAA);
  EXPECT_EQ(bytes[1], 0x55);
  std::uint8_t x = 0;
  for (std::size_t i = 2; i <= 13; ++i) x ^= bytes[i];
  EXPECT_EQ(bytes[14], x) << "checksum";
  std::vector<unsigned> values;
  for (std::size_t i = 0; i < 6; ++i)
    values.push_back(bytes[2 + 2 * i] | (unsigned{bytes[3 + 2 * i]} << 8));
  return values;
}

// FlyPT's UDP text: decimal values each followed by ';'.
std::vector<unsigned> DecodeSemicolons(const std::string& text) {
  std::vector<unsigned> values;
  std::size_t start = 0;
  for (std::size_t semi; (semi = text.find(';', start)) != std::string::npos; start = semi + 1)
    values.push_back(static_cast<unsigned>(std::stoul(text.substr(start, semi - start))));
  EXPECT_EQ(start, text.size()) << "text after the last ';'";
  return values;
}

TEST(CommandFormat, Smc3SendsTenBitBigEndianPackets) {
  const CommandFormat smc3 = Preset("smc3");
  EXPECT_EQ(smc3.Spec().default_baud, 500000u);
  EXPECT_EQ(smc3.AxisCount(), 3u);
  const auto bytes = Encode(smc3, FrameAt({0.0, 0.5, 1.0}));
  const std::vector<std::uint8_t> expected{'[', 'A', 0,   0,   ']', '[', 'B', 2,
                                           0,   ']', '[', 'C', 3,   255, ']'};
  EXPECT_EQ(bytes, expected);
  const auto packets = DecodeSmc3(Encode(smc3, FrameAt({0.25, 0.1, 0.9})));
  ASSERT_EQ(packets.size(), 3u);
  EXPECT_EQ(packets[0], std::make_pair('A', 256u));  // round(0.25 * 1023) = 255.75
  EXPECT_EQ(packets[1], std::make_pair('B', 102u));
  EXPECT_EQ(packets[2], std::make_pair('C', 921u));
}

TEST(CommandFormat, ClampsOutOfRangeAndCentresNonFiniteValues) {
  const CommandFormat smc3 = Preset("smc3");
  SinkFrame f = FrameAt({-0.3, 1.7, 0.5});
  f.actuators.value[2] = std::numeric_limits<double>::quiet_NaN();
  EncodeResult r;
  const auto packets = DecodeSmc3(Encode(smc3, f, &r));
  ASSERT_EQ(packets.size(), 3u);
  EXPECT_EQ(packets[0].second, 0u);
  EXPECT_EQ(packets[1].second, 1023u);
  EXPECT_EQ(packets[2].second, 512u);
  EXPECT_EQ(r.clamped, 2);
  EXPECT_EQ(r.non_finite, 1);
  // An empty range is a fault too, not a division by zero.
  f = FrameAt({0.2});
  f.range[0] = {0.1, 0.1};
  EXPECT_EQ(smc3.ActuatorValue(f, 0, r), 512u);
  EXPECT_EQ(r.non_finite, 2);
}

TEST(CommandFormat, AxesPastTheCommandAreSentAtTheCentre) {
  const auto packets = DecodeSmc3(Encode(Preset("smc3"), FrameAt({1.0})));
  ASSERT_EQ(packets.size(), 3u);
  EXPECT_EQ(packets[0].second, 1023u);
  EXPECT_EQ(packets[1].second, 512u);
  EXPECT_EQ(packets[2].second, 512u);
  EXPECT_EQ(Encode(Preset("smc3", 2), FrameAt({1.0, 1.0})).size(), 10u);
}

TEST(CommandFormat, Aa55FrameIsLittleEndianWithXorChecksum) {
  const CommandFormat aa55 = Preset("aa55");
  const auto values = DecodeAa55(Encode(aa55, FrameAt({0.0, 1.0, 0.5, 0.25, 0.75, 0.2})));
  const std::vector<unsigned> expected{0, 4095, 2048, 1024, 3071, 819};
  EXPECT_EQ(values, expected);
  // The checksum of a frame whose value bytes cancel: 0x0FFF ^ 0x0FFF ... = 0.
  const auto bytes = Encode(aa55, FrameAt({1.0, 1.0, 0.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(bytes[14], 0);
}

TEST(CommandFormat, Mini6dofSendsPoseAxesInItsFirmwaresOrder) {
  auto spec = PresetSpec("mini6dof");
  ASSERT_TRUE(spec);
  spec->pose_range = {0.1, 0.1, 0.05, 0.4, 0.4, 0.4};
  const auto format = CommandFormat::Parse(*spec);
  ASSERT_TRUE(format);
  SinkFrame f;
  f.sent.position_m = {0.1, -0.1, 0.0};
  f.sent.pitch_rad = 0.2;  // n = 0.75
  f.sent.roll_rad = -0.4;  // n = 0
  f.sent.yaw_rad = 1.0;    // beyond the range: clamped
  EncodeResult r;
  const auto values = DecodeAa55(Encode(*format, f, &r));
  const std::vector<unsigned> expected{4095, 0, 2048,
                                       3071, 0, 4095};  // surge sway heave pitch roll yaw
  EXPECT_EQ(values, expected);
  EXPECT_EQ(r.clamped, 1);
}

TEST(CommandFormat, FlyptUdpTextIsTwelveBitDecimal) {
  const CommandFormat flypt = Preset("flypt-udp");
  EXPECT_EQ(flypt.Spec().default_udp_port, 9777);
  const std::string text = Text(Encode(flypt, FrameAt({0.0, 0.5, 1.0})));
  EXPECT_EQ(text, "0;2048;4095;2048;2048;2048;");
  const std::vector<unsigned> expected{819, 3276, 0};
  EXPECT_EQ(DecodeSemicolons(Text(Encode(Preset("text", 3), FrameAt({0.2, 0.8, 0.0001})))),
            expected);
}

TEST(CommandFormat, ServoPulsesFollowEachServosCalibration) {
  auto spec = PresetSpec("servo-pulse", 4);
  ASSERT_TRUE(spec);
  spec->servo[1].reversed = true;
  spec->servo[2].centre_us = 1520;
  spec->servo[2].centre_rad = 0.1;
  spec->servo[3].max_us = 1800;
  const auto format = CommandFormat::Parse(*spec);
  ASSERT_TRUE(format);
  SinkFrame f;
  f.actuators.count = 4;
  f.actuators.value = {0.0, std::numbers::pi / 8, 0.1 + std::numbers::pi / 8, std::numbers::pi / 4};
  EncodeResult r;
  // 1000 us per 90 degrees: +45 degrees is +500 us, a reversed +22.5 degrees -250 us.
  EXPECT_EQ(Text(Encode(*format, f, &r)), "S1500,1250,1770,1800\n");
  EXPECT_EQ(r.clamped, 1);                   // servo 4 at its 1800 us clamp
  f.actuators.value[0] = -std::numbers::pi;  // far below min_us
  const AxisValues v = format->Values(f);
  ASSERT_EQ(v.count, 4);
  EXPECT_EQ(v.value[0], 1000u);
}

TEST(CommandFormat, TemplatesTakeLiteralsHexAndChecksums) {
  FormatSpec spec;
  spec.frame = "<255>X<Axis1a>,<Axis2a><CSTART><Axis3a><SUM8>";
  spec.bits = 10;
  spec.encoding = ValueEncoding::kHex;
  spec.start = "<255><255>S";
  spec.stop = "<255><255>E";
  const auto format = CommandFormat::Parse(spec);
  ASSERT_TRUE(format) << format.error().message;
  const auto bytes = Encode(*format, FrameAt({1.0, 0.0, 0.5}));
  const std::string body = "\xFFX3FF,000200";
  ASSERT_EQ(bytes.size(), body.size() + 1);
  EXPECT_EQ(Text(bytes).substr(0, body.size()), body);
  EXPECT_EQ(bytes.back(), static_cast<std::uint8_t>('2' + '0' + '0'));
  EXPECT_EQ(std::vector<std::uint8_t>(format->StartBytes().begin(), format->StartBytes().end()),
            (std::vector<std::uint8_t>{255, 255, 'S'}));
  EXPECT_EQ(std::vector<std::uint8_t>(format->StopBytes().begin(), format->StopBytes().end()),
            (std::vector<std::uint8_t>{255, 255, 'E'}));
}

TEST(CommandFormat, BitDepthsFromEightToSixteen) {
  FormatSpec spec;
  spec.frame = "<Axis1a><Axis2a><Axis3a>";
  spec.bits = 8;
  auto eight = CommandFormat::Parse(spec);
  ASSERT_TRUE(eight);
  EXPECT_EQ(Encode(*eight, FrameAt({1.0, 0.0, 0.5})), (std::vector<std::uint8_t>{255, 0, 128}));
  spec.bits = 16;
  spec.encoding = ValueEncoding::kBinaryLittleEndian;
  auto sixteen = CommandFormat::Parse(spec);
  ASSERT_TRUE(sixteen);
  EXPECT_EQ(Encode(*sixteen, FrameAt({1.0, 0.0, 0.5})),
            (std::vector<std::uint8_t>{255, 255, 0, 0, 0, 128}));
  spec.encoding = ValueEncoding::kDecimal;
  auto decimal = CommandFormat::Parse(spec);
  ASSERT_TRUE(decimal);
  EXPECT_EQ(decimal->MaxFrameSize(), 15u);
  EXPECT_EQ(Text(Encode(*decimal, FrameAt({1.0, 0.0, 0.5}))), "65535032768");
}

TEST(CommandFormat, BadTemplatesFailNamingTheToken) {
  const auto error_of = [](FormatSpec spec) {
    auto f = CommandFormat::Parse(spec);
    EXPECT_FALSE(f.has_value());
    return f ? std::string() : f.error().message;
  };
  FormatSpec spec;
  spec.frame = "[A<Axis1a>][B<Axis7a>]";
  EXPECT_THAT(error_of(spec), HasSubstr("'<Axis7a>' at byte 13"));
  spec.frame = "<256>";
  EXPECT_THAT(error_of(spec), HasSubstr("'<256>'"));
  spec.frame = "[A<Axis1a";
  EXPECT_THAT(error_of(spec), HasSubstr("unterminated token '<Axis1a'"));
  spec.frame = "<Axis1b>";
  EXPECT_THAT(error_of(spec), HasSubstr("unknown token '<Axis1b>'"));
  spec.frame = "<Axis1a>";
  spec.start = "S<Axis1a>";
  EXPECT_THAT(error_of(spec), HasSubstr("start template: only literals"));
  spec.start.clear();
  spec.stop = "<XOR>";
  EXPECT_THAT(error_of(spec), HasSubstr("stop template"));
  spec.stop.clear();
  spec.bits = 17;
  EXPECT_THAT(error_of(spec), HasSubstr("bits must be within 8..16"));
  spec.bits = 16;
  spec.encoding = ValueEncoding::kDecimal;
  spec.frame.clear();
  for (int i = 0; i < 60; ++i) spec.frame += "<Axis1a>";
  EXPECT_THAT(error_of(spec), HasSubstr("300 bytes"));
  EXPECT_THAT(PresetSpec("smc4").error().message, HasSubstr("unknown format 'smc4'"));
  EXPECT_THAT(PresetSpec("smc3", 4).error().message, HasSubstr("1..3"));
  EXPECT_THAT(ParseEncoding("binary").error().message, HasSubstr("'binary'"));
}

}  // namespace
}  // namespace sortie::motion
