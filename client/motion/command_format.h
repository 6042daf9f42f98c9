// How a motion platform's controller wants its commands as bytes: one encoder driven by a
// template string, as SimTools and FlyPT Mover do it, and named presets built on it
// (SMC3, an AA55 binary frame, knaufinator's Mini-6DOF, FlyPT's UDP text, RC-servo pulse
// widths). A CommandFormat is built once from configuration and is const from then on:
// any thread may encode with it, into a buffer the caller owns (no allocation per frame).
//
// Template syntax. Every byte outside `<...>` is sent as it is (TOML's escapes give `\n`
// and friends). Tokens:
//   <Axis1a> .. <Axis6a>   actuator N's value (1-based), see "Values" below
//   <Surge> <Sway> <Heave> <Roll> <Pitch> <Yaw>
//                          an axis of the pose sent (for controllers that do their own
//                          kinematics), normalised over +-pose_range (see FormatSpec)
//   <0> .. <255>           one literal byte (`<60>` for a '<')
//   <CSTART>               the checksum covers the bytes after this point (default: the
//                          frame's first byte)
//   <XOR>                  one byte: XOR of the bytes since the checksum start
//   <SUM8>                 one byte: their sum modulo 256
// Start and stop strings use the same syntax without value or checksum tokens.
//
// Values. A value is an unsigned integer of `bits` (8..16) bits: 0 .. 2^bits - 1.
//   normalised mapping: n = (value - min) / (max - min) of the actuator's range, clamped to
//     0..1, sent as round(n * (2^bits - 1)); the centre n = 0.5 is sent as 2^(bits-1).
//     Pose tokens use n = 0.5 + v / (2 pose_range) (a negative range reverses the axis).
//   servo-us mapping: actuator N's arm angle (rad) as an RC-servo pulse width (us):
//     centre_us +- us_per_rad (angle - centre_rad), clamped to min_us..max_us (see
//     ServoCalibration); pose tokens stay normalised.
//   An actuator past the command's count is sent at its centre (2^(bits-1), or the
//   servo's centre_us). A NaN or infinite value, or an empty range, is sent at the centre
//   too and counted in EncodeResult::non_finite: the loop must never pass one.
// Encodings:
//   binary-be  bits <= 8: one byte; above: two bytes, high byte first (SimTools, FlyPT)
//   binary-le  the same, low byte first (knaufinator's frames)
//   decimal    ASCII digits, no padding ("0", "2048", "4095")
//   hex        upper-case ASCII hex, zero-padded to ceil(bits / 4) digits ("7FF")
//
// Presets (PresetSpec):
//   smc3        [A<Axis1a>][B<Axis2a>][C<Axis3a>] (1..3 axes), 10-bit binary-be, 500000
//               baud: SMC3's 5-byte position packets '[', 'A', hi, lo, ']'
//   aa55        <170><85><CSTART><Axis1a>..<Axis6a><XOR>: 15 bytes, 0xAA 0x55, six 12-bit
//               values (0..4095) binary-le, XOR of bytes 2..13; 115200 baud. A binary frame
//               with a checksum for a custom controller that takes actuator values.
//   mini6dof    the same frame with pose axes in knaufinator's Mini-6DOF order (surge,
//               sway, heave, pitch, roll, yaw), for its firmware's own kinematics
//   flypt-udp   <Axis1a>;<Axis2a>;...;<AxisNa>; (default 6 axes), 12-bit decimal, UDP port
//               9777: FlyPT Mover's documented UDP text, e.g. "2048;2048;2048;2048;2048;2048;"
//               (one datagram per frame, no line end). `text` is the same preset.
//   servo-pulse S<Axis1a>,<Axis2a>,...,<AxisNa>\n (default 6 axes), decimal microseconds,
//               servo-us mapping, 16-bit range, 115200 baud: e.g. "S1500,1500,1500\n" for
//               a microcontroller that drives hobby servos (50 Hz frames of 1000..2000 us)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <expected>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "client/motion/sink_frame.h"
#include "shared/common/error.h"

namespace sortie::motion {

enum class ValueEncoding : std::uint8_t { kBinaryBigEndian, kBinaryLittleEndian, kDecimal, kHex };
enum class ValueMapping : std::uint8_t { kNormalised, kServoPulse };

// "binary-be", "binary-le", "decimal", "hex"; the inverse of ToString.
std::expected<ValueEncoding, Error> ParseEncoding(std::string_view name);
const char* ToString(ValueEncoding encoding);
// "normalised", "servo-us".
std::expected<ValueMapping, Error> ParseMapping(std::string_view name);
const char* ToString(ValueMapping mapping);

// One RC servo: pulse_us = centre_us + s * us_per_rad * (angle_rad - centre_rad), s = -1 if
// reversed, clamped to min_us..max_us. The default is the nominal 1000..2000 us for 90 deg
// of arm travel (about 11.1 us per degree) about a horizontal arm.
struct ServoCalibration {
  double centre_us = 1500.0;
  double us_per_rad = 1000.0 / (std::numbers::pi / 2.0);
  double centre_rad = 0.0;  // the arm angle the servo holds at centre_us
  bool reversed = false;
  double min_us = 1000.0;
  double max_us = 2000.0;
};

// Everything a format is built from (configuration or a preset).
struct FormatSpec {
  std::string name = "template";  // for logs: the preset's name, or "template"
  std::string frame;              // the frame template (syntax in the file opener)
  std::string start;              // sent once when a sink opens (may be empty)
  std::string stop;               // sent once when it closes (may be empty)
  int bits = 10;                  // 8..16
  ValueEncoding encoding = ValueEncoding::kBinaryBigEndian;
  ValueMapping mapping = ValueMapping::kNormalised;
  std::array<ServoCalibration, kMaxActuators> servo{};  // by actuator, for kServoPulse
  // Half ranges of the pose tokens: surge, sway, heave (m), roll, pitch, yaw (rad). A pose
  // axis at +range is sent as 1, at -range as 0.
  std::array<double, 6> pose_range{0.1, 0.1, 0.1, 0.35, 0.35, 0.35};
  // Transport defaults the preset suggests (configuration may override them).
  unsigned default_baud = 115200;
  std::uint16_t default_udp_port = 9777;
};

// The names PresetSpec knows, for error messages: "smc3, aa55, mini6dof, flypt-udp, text,
// servo-pulse".
std::string_view PresetNames();

// The spec of preset `name` with `axis_count` actuator axes (0: the preset's default;
// smc3 takes 1..3, default 3; flypt-udp, text and servo-pulse 1..6, default 6; aa55 and
// mini6dof always send 6 and take 0 or 6). Fails naming an unknown preset or a count it
// cannot take.
std::expected<FormatSpec, Error> PresetSpec(std::string_view name, std::size_t axis_count = 0);

// The largest frame any format may encode; encoders write into a buffer this size.
inline constexpr std::size_t kMaxFrameBytes = 256;
using FrameBuffer = std::array<std::uint8_t, kMaxFrameBytes>;

struct EncodeResult {
  std::size_t size = 0;          // bytes written at the start of the buffer
  std::uint16_t clamped = 0;     // values outside their range, sent at the nearest end
  std::uint16_t non_finite = 0;  // NaN, infinite or empty-range values, sent at the centre
};

// The integer each actuator axis is sent as (counts, or microseconds for servo-us), for
// logs and the CSV; `count` of them are used (the highest <AxisNa> of the template).
struct AxisValues {
  std::array<std::uint32_t, kMaxActuators> value{};
  std::uint8_t count = 0;
};

class CommandFormat {
 public:
  // Parses `spec`'s templates. Fails naming the template (frame, start or stop), the bad
  // token and its byte offset: an unknown or unterminated token, a literal above 255, a
  // value or checksum token in a start or stop string, bits outside 8..16, or a frame that
  // could exceed kMaxFrameBytes. A servo calibration with min_us > max_us fails too.
  static std::expected<CommandFormat, Error> Parse(const FormatSpec& spec);

  // Encodes one frame into `out`; returns its size and what had to be corrected. Does not
  // allocate. Any thread (the format is const).
  EncodeResult Encode(const SinkFrame& frame, FrameBuffer& out) const;

  // The value actuator `axis` (0-based, < kMaxActuators) of `frame` is sent as, and
  // whether it was clamped or not finite (added to `result`'s counters). Encode uses it.
  std::uint32_t ActuatorValue(const SinkFrame& frame, std::size_t axis, EncodeResult& result) const;
  // Every actuator axis of the template, as sent.
  AxisValues Values(const SinkFrame& frame) const;

  std::span<const std::uint8_t> StartBytes() const { return start_; }
  std::span<const std::uint8_t> StopBytes() const { return stop_; }
  // The most bytes Encode can write for this template.
  std::size_t MaxFrameSize() const { return max_size_; }
  // The highest actuator axis the template sends (1-based; 0 if it sends none).
  std::size_t AxisCount() const { return axis_count_; }
  std::uint32_t MaxValue() const { return (1u << bits_) - 1u; }
  std::uint32_t CentreValue() const { return 1u << (bits_ - 1); }
  const FormatSpec& Spec() const { return spec_; }

 private:
  enum class OpKind : std::uint8_t { kLiteral, kActuator, kPose, kChecksumStart, kXor, kSum8 };
  struct Op {
    OpKind kind;
    std::uint8_t arg;  // the byte, the actuator index or the pose axis index
  };

  std::uint32_t Normalised(double n, EncodeResult& result) const;
  std::size_t PutValue(std::uint32_t value, std::uint8_t* out) const;
  std::size_t ValueWidth() const;

  FormatSpec spec_;
  int bits_ = 10;
  std::vector<Op> ops_;
  std::vector<std::uint8_t> start_, stop_;
  std::size_t max_size_ = 0;
  std::size_t axis_count_ = 0;
};

}  // namespace sortie::motion
