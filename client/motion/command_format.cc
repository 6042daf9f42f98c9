#include "client/motion/command_format.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>

namespace sortie::motion {
namespace {

constexpr std::array<std::string_view, 6> kPoseTokens{"Surge", "Sway",  "Heave",
                                                      "Roll",  "Pitch", "Yaw"};

std::unexpected<Error> TokenError(const char* which, std::string_view token, std::size_t offset,
                                  const std::string& why, const char* hint = "") {
  return std::unexpected(Error{std::string(which) + " template: " + why + " '" +
                               std::string(token) + "' at byte " + std::to_string(offset) + hint});
}

std::string AxisList(std::string_view separator, std::size_t count, std::string_view end) {
  std::string text;
  for (std::size_t i = 1; i <= count; ++i) {
    if (i > 1) text += separator;
    text += "<Axis" + std::to_string(i) + "a>";
  }
  return text + std::string(end);
}

}  // namespace

std::expected<ValueEncoding, Error> ParseEncoding(std::string_view name) {
  for (ValueEncoding e : {ValueEncoding::kBinaryBigEndian, ValueEncoding::kBinaryLittleEndian,
                          ValueEncoding::kDecimal, ValueEncoding::kHex})
    if (name == ToString(e)) return e;
  return std::unexpected(
      Error{"unknown encoding '" + std::string(name) + "' (binary-be, binary-le, decimal, hex)"});
}

const char* ToString(ValueEncoding encoding) {
  switch (encoding) {
    case ValueEncoding::kBinaryBigEndian:
      return "binary-be";
    case ValueEncoding::kBinaryLittleEndian:
      return "binary-le";
    case ValueEncoding::kDecimal:
      return "decimal";
    case ValueEncoding::kHex:
      return "hex";
  }
  return "?";
}

std::expected<ValueMapping, Error> ParseMapping(std::string_view name) {
  if (name == "normalised") return ValueMapping::kNormalised;
  if (name == "servo-us") return ValueMapping::kServoPulse;
  return std::unexpected(
      Error{"unknown mapping '" + std::string(name) + "' (normalised, servo-us)"});
}

const char* ToString(ValueMapping mapping) {
  return mapping == ValueMapping::kServoPulse ? "servo-us" : "normalised";
}

std::string_view PresetNames() { return "smc3, aa55, mini6dof, flypt-udp, text, servo-pulse"; }

std::expected<FormatSpec, Error> PresetSpec(std::string_view name, std::size_t axis_count) {
  FormatSpec spec;
  spec.name = std::string(name);
  const auto count_error = [&](const char* allowed) {
    return std::unexpected(Error{"format '" + std::string(name) + "' takes " + allowed +
                                 " axes, not " + std::to_string(axis_count)});
  };
  if (name == "smc3") {
    if (axis_count > 3) return count_error("1..3");
    const std::size_t n = axis_count == 0 ? 3 : axis_count;
    for (std::size_t i = 0; i < n; ++i) {
      const char letter = static_cast<char>('A' + i);
      spec.frame += std::string("[") + letter + "<Axis" + std::to_string(i + 1) + "a>]";
    }
    spec.bits = 10;
    spec.encoding = ValueEncoding::kBinaryBigEndian;
    spec.default_baud = 500000;
  } else if (name == "aa55" || name == "mini6dof") {
    if (axis_count != 0 && axis_count != 6) return count_error("6");
    spec.frame = name == "aa55" ? "<170><85><CSTART>" + AxisList("", 6, "<XOR>")
                                : "<170><85><CSTART><Surge><Sway><Heave><Pitch><Roll><Yaw><XOR>";
    spec.bits = 12;
    spec.encoding = ValueEncoding::kBinaryLittleEndian;
  } else if (name == "flypt-udp" || name == "text") {
    if (axis_count > 6) return count_error("1..6");
    spec.frame = AxisList(";", axis_count == 0 ? 6 : axis_count, ";");
    spec.bits = 12;
    spec.encoding = ValueEncoding::kDecimal;
    spec.default_udp_port = 9777;
  } else if (name == "servo-pulse") {
    if (axis_count > 6) return count_error("1..6");
    spec.frame = "S" + AxisList(",", axis_count == 0 ? 6 : axis_count, "\n");
    spec.bits = 16;
    spec.encoding = ValueEncoding::kDecimal;
    spec.mapping = ValueMapping::kServoPulse;
  } else {
    return std::unexpected(Error{"unknown format '" + std::string(name) +
                                 "' (presets: " + std::string(PresetNames()) + ")"});
  }
  return spec;
}

std::size_t CommandFormat::ValueWidth() const {
  switch (spec_.encoding) {
    case ValueEncoding::kBinaryBigEndian:
    case ValueEncoding::kBinaryLittleEndian:
      return bits_ <= 8 ? 1 : 2;
    case ValueEncoding::kDecimal:
      return static_cast<std::size_t>(std::to_string(MaxValue()).size());
    case ValueEncoding::kHex:
      return static_cast<std::size_t>((bits_ + 3) / 4);
  }
  return 0;
}

std::expected<CommandFormat, Error> CommandFormat::Parse(const FormatSpec& spec) {
  CommandFormat f;
  f.spec_ = spec;
  if (spec.bits < 8 || spec.bits > 16)
    return std::unexpected(Error{"bits must be within 8..16, not " + std::to_string(spec.bits)});
  f.bits_ = spec.bits;
  for (std::size_t i = 0; i < kMaxActuators; ++i) {
    const ServoCalibration& s = spec.servo[i];
    if (!std::isfinite(s.centre_us) || !std::isfinite(s.us_per_rad) ||
        !std::isfinite(s.centre_rad) || !(s.min_us <= s.max_us))
      return std::unexpected(Error{"servo " + std::to_string(i + 1) +
                                   ": calibration needs finite values and min_us <= max_us"});
  }
  for (std::size_t i = 0; i < kPoseTokens.size(); ++i)
    if (!std::isfinite(spec.pose_range[i]) || spec.pose_range[i] == 0.0)
      return std::unexpected(
          Error{"pose range of " + std::string(kPoseTokens[i]) + " must be finite and not 0"});

  // One pass per template: frame (values allowed), then start and stop (literals only).
  const auto parse = [&f](const std::string& text, const char* which,
                          bool frame) -> std::expected<std::vector<Op>, Error> {
    std::vector<Op> ops;
    for (std::size_t i = 0; i < text.size();) {
      if (text[i] != '<') {
        ops.push_back({OpKind::kLiteral, static_cast<std::uint8_t>(text[i])});
        ++i;
        continue;
      }
      const std::size_t end = text.find('>', i);
      if (end == std::string::npos)
        return TokenError(which, std::string_view(text).substr(i), i, "unterminated token");
      const std::string_view token = std::string_view(text).substr(i, end - i + 1);
      const std::string_view body = token.substr(1, token.size() - 2);
      Op op{OpKind::kLiteral, 0};
      bool value_token = false;
      if (!body.empty() && body.size() <= 3 &&
          std::all_of(body.begin(), body.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        unsigned byte = 0;
        std::from_chars(body.data(), body.data() + body.size(), byte);
        if (byte > 255) return TokenError(which, token, i, "literal byte above 255");
        op = {OpKind::kLiteral, static_cast<std::uint8_t>(byte)};
      } else if (body.size() == 6 && body.starts_with("Axis") && body[4] >= '1' &&
                 body[4] <= static_cast<char>('0' + kMaxActuators) && body[5] == 'a') {
        op = {OpKind::kActuator, static_cast<std::uint8_t>(body[4] - '1')};
        value_token = true;
      } else if (const auto* p = std::find(kPoseTokens.begin(), kPoseTokens.end(), body);
                 p != kPoseTokens.end()) {
        op = {OpKind::kPose, static_cast<std::uint8_t>(p - kPoseTokens.begin())};
        value_token = true;
      } else if (body == "CSTART" || body == "XOR" || body == "SUM8") {
        op = {body == "CSTART" ? OpKind::kChecksumStart
              : body == "XOR"  ? OpKind::kXor
                               : OpKind::kSum8,
              0};
        value_token = true;
      } else {
        return TokenError(
            which, token, i, "unknown token",
            " (known: <Axis1a>..<Axis6a>, <Surge> <Sway> <Heave> <Roll> <Pitch> <Yaw>, "
            "<0>..<255>, <CSTART>, <XOR>, <SUM8>)");
      }
      if (value_token && !frame)
        return TokenError(which, token, i,
                          "only literals may appear in a start or stop string, not");
      if (op.kind == OpKind::kActuator)
        f.axis_count_ = std::max<std::size_t>(f.axis_count_, op.arg + 1u);
      ops.push_back(op);
      i = end + 1;
    }
    return ops;
  };

  auto frame_ops = parse(spec.frame, "frame", true);
  if (!frame_ops) return std::unexpected(frame_ops.error());
  f.ops_ = std::move(*frame_ops);
  if (f.ops_.empty()) return std::unexpected(Error{"frame template is empty"});
  for (const Op& op : f.ops_)
    f.max_size_ += op.kind == OpKind::kActuator || op.kind == OpKind::kPose ? f.ValueWidth()
                   : op.kind == OpKind::kChecksumStart                      ? 0
                                                                            : 1;
  if (f.max_size_ > kMaxFrameBytes)
    return std::unexpected(Error{"frame template: a frame may be " + std::to_string(f.max_size_) +
                                 " bytes, more than " + std::to_string(kMaxFrameBytes)});
  for (auto [text, which, out] :
       {std::tuple{&spec.start, "start", &f.start_}, std::tuple{&spec.stop, "stop", &f.stop_}}) {
    auto ops = parse(*text, which, false);
    if (!ops) return std::unexpected(ops.error());
    for (const Op& op : *ops) out->push_back(op.arg);
  }
  return f;
}

std::uint32_t CommandFormat::Normalised(double n, EncodeResult& result) const {
  if (!std::isfinite(n)) {
    ++result.non_finite;
    return CentreValue();
  }
  if (n < 0.0 || n > 1.0) {
    ++result.clamped;
    n = std::clamp(n, 0.0, 1.0);
  }
  return static_cast<std::uint32_t>(std::lround(n * MaxValue()));
}

std::uint32_t CommandFormat::ActuatorValue(const SinkFrame& frame, std::size_t axis,
                                           EncodeResult& result) const {
  assert(axis < kMaxActuators);
  const bool present = axis < frame.actuators.count;
  const double v = frame.actuators.value[axis];
  if (spec_.mapping == ValueMapping::kServoPulse) {
    const ServoCalibration& s = spec_.servo[axis];
    double us = s.centre_us;
    if (present && !std::isfinite(v)) {
      ++result.non_finite;
    } else if (present) {
      us = s.centre_us + (s.reversed ? -1.0 : 1.0) * s.us_per_rad * (v - s.centre_rad);
    }
    const double lo = std::max(s.min_us, 0.0),
                 hi = std::min(s.max_us, static_cast<double>(MaxValue()));
    if (us < lo || us > hi) {
      ++result.clamped;
      us = std::clamp(us, lo, hi);
    }
    return static_cast<std::uint32_t>(std::lround(us));
  }
  if (!present) return CentreValue();
  const ActuatorRange& r = frame.range[axis];
  if (!(r.max > r.min) || !std::isfinite(r.max - r.min)) {
    ++result.non_finite;
    return CentreValue();
  }
  return Normalised((v - r.min) / (r.max - r.min), result);
}

AxisValues CommandFormat::Values(const SinkFrame& frame) const {
  AxisValues values;
  EncodeResult ignored;
  values.count = static_cast<std::uint8_t>(axis_count_);
  for (std::size_t i = 0; i < axis_count_; ++i) values.value[i] = ActuatorValue(frame, i, ignored);
  return values;
}

std::size_t CommandFormat::PutValue(std::uint32_t value, std::uint8_t* out) const {
  switch (spec_.encoding) {
    case ValueEncoding::kBinaryBigEndian:
      if (bits_ <= 8) {
        out[0] = static_cast<std::uint8_t>(value);
        return 1;
      }
      out[0] = static_cast<std::uint8_t>(value >> 8);
      out[1] = static_cast<std::uint8_t>(value);
      return 2;
    case ValueEncoding::kBinaryLittleEndian:
      out[0] = static_cast<std::uint8_t>(value);
      if (bits_ <= 8) return 1;
      out[1] = static_cast<std::uint8_t>(value >> 8);
      return 2;
    case ValueEncoding::kDecimal: {
      char digits[8];
      const auto r = std::to_chars(digits, digits + sizeof digits, value);
      const auto n = static_cast<std::size_t>(r.ptr - digits);
      std::copy(digits, r.ptr, out);
      return n;
    }
    case ValueEncoding::kHex: {
      const std::size_t n = ValueWidth();
      for (std::size_t i = 0; i < n; ++i)
        out[i] = static_cast<std::uint8_t>("0123456789ABCDEF"[(value >> (4 * (n - 1 - i))) & 0xF]);
      return n;
    }
  }
  return 0;
}

EncodeResult CommandFormat::Encode(const SinkFrame& frame, FrameBuffer& out) const {
  EncodeResult result;
  std::size_t pos = 0, checksum_from = 0;
  const auto pose_value = [&frame](std::size_t axis) {
    switch (axis) {
      case 0:
      case 1:
      case 2:
        return frame.sent.position_m[static_cast<Eigen::Index>(axis)];
      case 3:
        return frame.sent.roll_rad;
      case 4:
        return frame.sent.pitch_rad;
      default:
        return frame.sent.yaw_rad;
    }
  };
  for (const Op& op : ops_) {
    switch (op.kind) {
      case OpKind::kLiteral:
        out[pos++] = op.arg;
        break;
      case OpKind::kActuator:
        pos += PutValue(ActuatorValue(frame, op.arg, result), out.data() + pos);
        break;
      case OpKind::kPose:
        pos += PutValue(
            Normalised(0.5 + pose_value(op.arg) / (2.0 * spec_.pose_range[op.arg]), result),
            out.data() + pos);
        break;
      case OpKind::kChecksumStart:
        checksum_from = pos;
        break;
      case OpKind::kXor:
      case OpKind::kSum8: {
        std::uint8_t sum = 0;
        for (std::size_t i = checksum_from; i < pos; ++i)
          sum = op.kind == OpKind::kXor ? static_cast<std::uint8_t>(sum ^ out[i])
                                        : static_cast<std::uint8_t>(sum + out[i]);
        out[pos++] = sum;
        break;
      }
    }
  }
  assert(pos <= max_size_);
  result.size = pos;
  return result;
}

}  // namespace sortie::motion
