#include "client/motion/output_config.h"

#include <array>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <string_view>

#include "shared/common/toml_fields.h"

namespace sortie::motion {
namespace {

using toml_fields::Read;
using toml_fields::Where;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

std::unexpected<Error> FailAt(const std::string& file, const toml::node& node,
                              const std::string& what) {
  return std::unexpected(Error{Where(file, node) + ": " + what});
}

// A string key that must be there.
std::expected<std::string, Error> RequiredString(const toml::table& t, const std::string& file,
                                                 const char* key) {
  std::string value;
  if (auto r = Read(t, file, key, value); !r) return std::unexpected(r.error());
  if (!t.get(key)) return FailAt(file, t, std::string("[output] needs '") + key + "'");
  return value;
}

// `key` as one value for every entry, or an array of at most `max` (entry 0 first); calls
// `set(i, node)` for each entry given, which fails on a wrong type.
std::expected<void, Error> ReadEach(
    const toml::table& t, const std::string& file, const char* key, std::size_t max,
    const std::function<bool(std::size_t, const toml::node&)>& set) {
  const toml::node* node = t.get(key);
  if (!node) return {};
  const auto wrong = [&](const toml::node& at) {
    return FailAt(file, at, std::string("key '") + key + "' has the wrong type");
  };
  if (const toml::array* a = node->as_array()) {
    if (a->empty() || a->size() > max)
      return FailAt(file, *node,
                    std::string("key '") + key + "' needs 1.." + std::to_string(max) + " entries");
    for (std::size_t i = 0; i < a->size(); ++i)
      if (!set(i, *a->get(i))) return wrong(*a->get(i));
    return {};
  }
  for (std::size_t i = 0; i < max; ++i)
    if (!set(i, *node)) return wrong(*node);
  return {};
}

std::expected<void, Error> ReadEachNumber(const toml::table& t, const std::string& file,
                                          const char* key, std::size_t max, double scale,
                                          const std::function<void(std::size_t, double)>& set) {
  return ReadEach(t, file, key, max, [&](std::size_t i, const toml::node& n) {
    const auto v = n.value<double>();
    if (!(n.is_integer() || n.is_floating_point()) || !v || !std::isfinite(*v)) return false;
    set(i, *v * scale);
    return true;
  });
}

std::expected<std::optional<CommandFormat>, Error> ReadFormat(const toml::table& t,
                                                              const std::string& file,
                                                              bool required) {
  const toml::node* preset_node = t.get("format");
  const toml::node* template_node = t.get("template");
  if (preset_node && template_node)
    return FailAt(file, *template_node, "give either 'format' or 'template', not both");
  if (!preset_node && !template_node) {
    if (required) return FailAt(file, t, "[output] needs 'format' (a preset) or 'template'");
    // A csv without a format: a format's key here would be silently ignored, so refuse it.
    for (auto&& [key, node] : t)
      if (key.str() != "kind" && key.str() != "path")
        return FailAt(file, node,
                      "'" + std::string(key.str()) + "' applies only with 'format' or 'template'");
    return std::optional<CommandFormat>{};
  }

  std::int64_t axes = 0;
  if (auto r = Read(t, file, "axes", axes); !r) return std::unexpected(r.error());
  FormatSpec spec;
  if (preset_node) {
    std::string preset;
    if (auto r = Read(t, file, "format", preset); !r) return std::unexpected(r.error());
    auto s = PresetSpec(preset, static_cast<std::size_t>(axes));
    if (!s) {
      // A known preset fails only on its axis count, which `axes` gave.
      const bool known = PresetSpec(preset).has_value();
      return FailAt(file, known ? *t.get("axes") : *preset_node, s.error().message);
    }
    spec = std::move(*s);
  } else {
    if (t.get("axes"))
      return FailAt(file, *t.get("axes"), "'axes' applies to a preset; a template names its axes");
    if (auto r = Read(t, file, "template", spec.frame); !r) return std::unexpected(r.error());
    for (const char* key : {"bits", "encoding"})
      if (!t.get(key))
        return FailAt(file, t, std::string("[output] with a template needs '") + key + "'");
  }

  // Overrides, each reported at its own line.
  if (auto r = Read(t, file, "bits", spec.bits); !r) return std::unexpected(r.error());
  if (const toml::node* n = t.get("bits"); n && (spec.bits < 8 || spec.bits > 16))
    return FailAt(file, *n, "bits must be within 8..16");
  std::string text;
  if (auto r = Read(t, file, "encoding", text); !r) return std::unexpected(r.error());
  if (const toml::node* n = t.get("encoding")) {
    auto e = ParseEncoding(text);
    if (!e) return FailAt(file, *n, e.error().message);
    spec.encoding = *e;
  }
  text.clear();
  if (auto r = Read(t, file, "mapping", text); !r) return std::unexpected(r.error());
  if (const toml::node* n = t.get("mapping")) {
    auto m = ParseMapping(text);
    if (!m) return FailAt(file, *n, m.error().message);
    spec.mapping = *m;
  }
  if (auto r = Read(t, file, "start", spec.start); !r) return std::unexpected(r.error());
  if (auto r = Read(t, file, "stop", spec.stop); !r) return std::unexpected(r.error());

  // Servo calibration and pose ranges.
  auto& servo = spec.servo;
  for (auto r : {ReadEachNumber(t, file, "servo_centre_us", kMaxActuators, 1.0,
                                [&](std::size_t i, double v) { servo[i].centre_us = v; }),
                 ReadEachNumber(t, file, "servo_us_per_deg", kMaxActuators, 1.0 / kRadPerDeg,
                                [&](std::size_t i, double v) { servo[i].us_per_rad = v; }),
                 ReadEachNumber(t, file, "servo_centre_deg", kMaxActuators, kRadPerDeg,
                                [&](std::size_t i, double v) { servo[i].centre_rad = v; }),
                 ReadEachNumber(t, file, "servo_min_us", kMaxActuators, 1.0,
                                [&](std::size_t i, double v) { servo[i].min_us = v; }),
                 ReadEachNumber(t, file, "servo_max_us", kMaxActuators, 1.0,
                                [&](std::size_t i, double v) { servo[i].max_us = v; }),
                 ReadEach(t, file, "servo_reversed", kMaxActuators,
                          [&](std::size_t i, const toml::node&n) {
                            const auto v = n.value<bool>();
                            if (!n.is_boolean() || !v) return false;
                            servo[i].reversed = *v;
                            return true;
                          }),
                 ReadEachNumber(t, file, "pose_range_m", 3, 1.0,
                                [&](std::size_t i, double v) { spec.pose_range[i] = v; }),
                 ReadEachNumber(t, file, "pose_range_deg", 3, kRadPerDeg,
                                [&](std::size_t i, double v) { spec.pose_range[3 + i] = v; })})
    if (!r) return std::unexpected(r.error());

  auto format = CommandFormat::Parse(spec);
  if (!format) {
    // Report it at the line of the key it is about (Parse's messages start with what).
    const std::string& why = format.error().message;
    const toml::node* at = template_node ? template_node : preset_node;
    const auto about = [&](std::string_view prefix, std::initializer_list<const char*> keys) {
      if (!why.starts_with(prefix)) return;
      for (const char* key : keys)
        if (const toml::node* n = t.get(key)) at = n;
    };
    about("start template", {"start"});
    about("stop template", {"stop"});
    about("servo", {"servo_centre_us", "servo_us_per_deg", "servo_centre_deg", "servo_max_us",
                    "servo_min_us"});
    about("pose range", {"pose_range_deg", "pose_range_m"});
    return FailAt(file, *at, why);
  }
  return std::optional<CommandFormat>(std::move(*format));
}

}  // namespace

const char* ToString(SinkKind kind) {
  switch (kind) {
    case SinkKind::kSerial:
      return "serial";
    case SinkKind::kUdp:
      return "udp";
    case SinkKind::kCsv:
      return "csv";
  }
  return "?";
}

std::expected<OutputConfig, Error> ReadOutputTable(const toml::table& t, const std::string& file) {
  OutputConfig config;
  auto kind_text = RequiredString(t, file, "kind");
  if (!kind_text) return std::unexpected(kind_text.error());
  if (*kind_text == "serial")
    config.kind = SinkKind::kSerial;
  else if (*kind_text == "udp")
    config.kind = SinkKind::kUdp;
  else if (*kind_text == "csv")
    config.kind = SinkKind::kCsv;
  else
    return FailAt(file, *t.get("kind"),
                  "kind must be serial, udp or csv, not '" + *kind_text + "'");

    // The keys of every kind, then the kind's own.
#define SORTIE_OUTPUT_FORMAT_KEYS                                                                  \
  "kind", "format", "template", "bits", "encoding", "mapping", "axes", "start", "stop",            \
      "servo_centre_us", "servo_us_per_deg", "servo_centre_deg", "servo_reversed", "servo_min_us", \
      "servo_max_us", "pose_range_m", "pose_range_deg"
  const std::string section = std::string("[output] (kind ") + ToString(config.kind) + ")";
  std::expected<void, Error> keys;
  switch (config.kind) {
    case SinkKind::kSerial:
      keys = toml_fields::CheckKeys(
          t, file, section.c_str(),
          {SORTIE_OUTPUT_FORMAT_KEYS, "device", "baud", "data_bits", "parity", "stop_bits"});
      break;
    case SinkKind::kUdp:
      keys = toml_fields::CheckKeys(t, file, section.c_str(),
                                    {SORTIE_OUTPUT_FORMAT_KEYS, "host", "port"});
      break;
    case SinkKind::kCsv:
      keys = toml_fields::CheckKeys(t, file, section.c_str(), {SORTIE_OUTPUT_FORMAT_KEYS, "path"});
      break;
  }
#undef SORTIE_OUTPUT_FORMAT_KEYS
  if (!keys) return std::unexpected(keys.error());

  auto format = ReadFormat(t, file, config.kind != SinkKind::kCsv);
  if (!format) return std::unexpected(format.error());
  config.format = std::move(*format);

  switch (config.kind) {
    case SinkKind::kSerial: {
      SerialOptions& s = config.serial;
      auto device = RequiredString(t, file, "device");
      if (!device) return std::unexpected(device.error());
      s.device = *device;
      s.baud = config.format->Spec().default_baud;
      std::string parity;
      double stop_bits = 1.0;
      for (auto r : {Read(t, file, "baud", s.baud), Read(t, file, "data_bits", s.data_bits),
                     Read(t, file, "parity", parity), Read(t, file, "stop_bits", stop_bits)})
        if (!r) return std::unexpected(r.error());
      if (const toml::node* n = t.get("baud"); n && (s.baud == 0 || s.baud > 4000000))
        return FailAt(file, *n, "baud must be within 1..4000000");
      if (const toml::node* n = t.get("data_bits"); n && (s.data_bits < 5 || s.data_bits > 8))
        return FailAt(file, *n, "data_bits must be within 5..8");
      if (const toml::node* n = t.get("parity")) {
        if (parity == "none")
          s.parity = Parity::kNone;
        else if (parity == "odd")
          s.parity = Parity::kOdd;
        else if (parity == "even")
          s.parity = Parity::kEven;
        else
          return FailAt(file, *n, "parity must be none, odd or even, not '" + parity + "'");
      }
      if (const toml::node* n = t.get("stop_bits")) {
        if (stop_bits == 1.0)
          s.stop_bits = StopBits::kOne;
        else if (stop_bits == 1.5)
          s.stop_bits = StopBits::kOnePointFive;
        else if (stop_bits == 2.0)
          s.stop_bits = StopBits::kTwo;
        else
          return FailAt(file, *n, "stop_bits must be 1, 1.5 or 2");
      }
      break;
    }
    case SinkKind::kUdp: {
      std::int64_t port = config.format->Spec().default_udp_port;
      if (auto r = Read(t, file, "host", config.udp.host); !r) return std::unexpected(r.error());
      if (auto r = Read(t, file, "port", port); !r) return std::unexpected(r.error());
      if (const toml::node* n = t.get("port"); n && (port < 1 || port > 65535))
        return FailAt(file, *n, "port must be within 1..65535");
      if (const toml::node* n = t.get("host"); n && config.udp.host.empty())
        return FailAt(file, *n, "host must not be empty");
      config.udp.port = static_cast<std::uint16_t>(port);
      break;
    }
    case SinkKind::kCsv: {
      auto path = RequiredString(t, file, "path");
      if (!path) return std::unexpected(path.error());
      if (path->empty()) return FailAt(file, *t.get("path"), "path must not be empty");
      config.csv.path = *path;
      break;
    }
  }
  return config;
}

std::expected<OutputConfig, Error> LoadOutputConfig(const std::filesystem::path& file) {
  toml::table root;
  // Debian's toml++ is built with exceptions: catch them here, at the boundary.
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    return std::unexpected(Error{file.string() + ":" + std::to_string(e.source().begin.line) +
                                 ": " + std::string(e.description())});
  }
  const toml::node* output = root.get("output");
  if (!output) return std::unexpected(Error{file.string() + ": needs an [output] table"});
  if (!output->as_table()) return FailAt(file.string(), *output, "'output' must be a table");
  return ReadOutputTable(*output->as_table(), file.string());
}

std::unique_ptr<CommandSink> MakeSink(const OutputConfig& config) {
  switch (config.kind) {
    case SinkKind::kSerial:
      return std::make_unique<SerialSink>(config.serial, *config.format);
    case SinkKind::kUdp:
      return std::make_unique<UdpSink>(config.udp, *config.format);
    case SinkKind::kCsv:
      break;
  }
  return std::make_unique<CsvSink>(config.csv, config.format);
}

}  // namespace sortie::motion
