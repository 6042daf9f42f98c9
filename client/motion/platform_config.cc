#include "client/motion/platform_config.h"

#include <toml++/toml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "client/motion/geometry_config.h"
#include "shared/common/toml_fields.h"

namespace sortie::motion {
namespace {

using toml_fields::CheckKeys;
using toml_fields::Read;
using toml_fields::Where;

constexpr double kDeg = std::numbers::pi / 180.0;

using Result = std::expected<void, Error>;

Error At(const std::string& file, const toml::node& node, const std::string& what) {
  return Error{Where(file, node) + ": " + what};
}

// A number that must be finite and within [lo, hi] (open at lo when `open_low`).
Result ReadNumber(const toml::table& t, const std::string& file, const char* key, double& out,
                  double lo, double hi, bool open_low = false) {
  if (auto r = Read(t, file, key, out); !r) return r;
  const toml::node* node = t.get(key);
  if (!node) return {};
  if (!std::isfinite(out) || out > hi || out < lo || (open_low && out == lo))
    return std::unexpected(At(file, *node,
                              std::string("key '") + key + "' is " + std::to_string(out) +
                                  ", outside " + (open_low ? "(" : "[") + std::to_string(lo) +
                                  ", " + std::to_string(hi) + "]"));
  return {};
}

Result ReadBool(const toml::table& t, const std::string& file, const char* key, bool& out) {
  const toml::node* node = t.get(key);
  if (!node) return {};
  if (node->is_boolean()) {
    out = node->as_boolean()->get();
    return {};
  }
  return std::unexpected(At(file, *node, std::string("key '") + key + "' must be true or false"));
}

// Three numbers, each within [lo, hi] (open at lo when `open_low`), times `scale`.
Result ReadVec3(const toml::table& t, const std::string& file, const char* key, math::Vec3& out,
                double lo, double hi, bool open_low, double scale = 1.0) {
  const toml::node* node = t.get(key);
  if (!node) return {};
  const toml::array* array = node->as_array();
  if (!array || array->size() != 3)
    return std::unexpected(
        At(file, *node, std::string("key '") + key + "' must be a list of 3 numbers"));
  for (std::size_t i = 0; i < 3; ++i) {
    const auto v = (*array)[i].value<double>();
    if (!v || !std::isfinite(*v) || *v > hi || *v < lo || (open_low && *v == lo))
      return std::unexpected(At(file, *node,
                                std::string("key '") + key + "': item " + std::to_string(i + 1) +
                                    " is not a number in " + (open_low ? "(" : "[") +
                                    std::to_string(lo) + ", " + std::to_string(hi) + "]"));
    out[static_cast<int>(i)] = *v * scale;
  }
  return {};
}

#define SORTIE_TRY(expr)                                     \
  do {                                                       \
    if (auto sortie_try_result = (expr); !sortie_try_result) \
      return std::unexpected(sortie_try_result.error());     \
  } while (false)

Result ReadWashout(const toml::table& t, const std::string& file, WashoutParams& w) {
  SORTIE_TRY(
      CheckKeys(t, file, "[washout]",
                {"translation_gain", "translation_limit_mps2", "translation_wn_radps",
                 "translation_zeta", "translation_wb_radps", "tilt_gain", "tilt_limit_mps2",
                 "tilt_wn_radps", "tilt_zeta", "tilt_rate_limit_deg_s", "tilt_max_deg",
                 "rotation_gain", "rotation_limit_deg_s", "rotation_wn_radps", "rotation_zeta"}));
  SORTIE_TRY(ReadVec3(t, file, "translation_gain", w.translation_gain, 0.0, 2.0, false));
  SORTIE_TRY(
      ReadVec3(t, file, "translation_limit_mps2", w.translation_limit_mps2, 0.0, 50.0, true));
  SORTIE_TRY(ReadVec3(t, file, "translation_wn_radps", w.translation_wn_radps, 0.0, 50.0, true));
  SORTIE_TRY(ReadVec3(t, file, "translation_zeta", w.translation_zeta, 0.0, 5.0, true));
  SORTIE_TRY(ReadVec3(t, file, "translation_wb_radps", w.translation_wb_radps, 0.0, 50.0, true));
  SORTIE_TRY(ReadNumber(t, file, "tilt_gain", w.tilt_gain, 0.0, 2.0));
  SORTIE_TRY(ReadNumber(t, file, "tilt_limit_mps2", w.tilt_limit_mps2, 0.0, 50.0, true));
  SORTIE_TRY(ReadNumber(t, file, "tilt_wn_radps", w.tilt_wn_radps, 0.0, 50.0, true));
  SORTIE_TRY(ReadNumber(t, file, "tilt_zeta", w.tilt_zeta, 0.0, 5.0, true));
  double rate_deg = w.tilt_rate_limit_radps / kDeg, max_deg = w.tilt_max_rad / kDeg;
  SORTIE_TRY(ReadNumber(t, file, "tilt_rate_limit_deg_s", rate_deg, 0.0, 10.0, true));
  SORTIE_TRY(ReadNumber(t, file, "tilt_max_deg", max_deg, 0.0, 30.0, true));
  w.tilt_rate_limit_radps = rate_deg * kDeg;
  w.tilt_max_rad = max_deg * kDeg;
  SORTIE_TRY(ReadVec3(t, file, "rotation_gain", w.rotation_gain, 0.0, 2.0, false));
  SORTIE_TRY(
      ReadVec3(t, file, "rotation_limit_deg_s", w.rotation_limit_radps, 0.0, 360.0, true, kDeg));
  SORTIE_TRY(ReadVec3(t, file, "rotation_wn_radps", w.rotation_wn_radps, 0.0, 50.0, true));
  SORTIE_TRY(ReadVec3(t, file, "rotation_zeta", w.rotation_zeta, 0.0, 5.0, true));
  return {};
}

Result ReadEffects(const toml::table& t, const std::string& file, EffectsParams& e) {
  SORTIE_TRY(CheckKeys(t, file, "[effects]",
                       {"buffet",
                        "buffet_hz",
                        "buffet_heave_mm",
                        "buffet_roll_deg",
                        "gun",
                        "gun_hz",
                        "gun_surge_mm",
                        "gun_heave_mm",
                        "rumble",
                        "rumble_hz",
                        "rumble_heave_mm",
                        "rumble_full_speed_mps",
                        "touchdown",
                        "touchdown_hz",
                        "touchdown_decay_s",
                        "touchdown_mm_per_mps",
                        "touchdown_max_mm",
                        "turbulence",
                        "turbulence_hz",
                        "turbulence_heave_mm_per_mps",
                        "turbulence_roll_deg_per_mps",
                        "turbulence_max_mm"}));
  for (auto [key, flag] :
       {std::pair{"buffet", &e.buffet}, std::pair{"gun", &e.gun}, std::pair{"rumble", &e.rumble},
        std::pair{"touchdown", &e.touchdown}, std::pair{"turbulence", &e.turbulence}})
    SORTIE_TRY(ReadBool(t, file, key, *flag));
  // Frequencies within what a platform can follow; amplitudes in mm and degrees.
  for (auto [key, hz] :
       {std::pair{"buffet_hz", &e.buffet_hz}, std::pair{"gun_hz", &e.gun_hz},
        std::pair{"rumble_hz", &e.rumble_hz}, std::pair{"touchdown_hz", &e.touchdown_hz},
        std::pair{"turbulence_hz", &e.turbulence_hz}})
    SORTIE_TRY(ReadNumber(t, file, key, *hz, 0.0, 100.0, true));
  struct Scaled {
    const char* key;
    double* value;
    double scale;
    double max;
  };
  for (const Scaled& s :
       {Scaled{"buffet_heave_mm", &e.buffet_heave_m, 1e-3, 50.0},
        Scaled{"buffet_roll_deg", &e.buffet_roll_rad, kDeg, 5.0},
        Scaled{"gun_surge_mm", &e.gun_surge_m, 1e-3, 50.0},
        Scaled{"gun_heave_mm", &e.gun_heave_m, 1e-3, 50.0},
        Scaled{"rumble_heave_mm", &e.rumble_heave_m, 1e-3, 50.0},
        Scaled{"touchdown_mm_per_mps", &e.touchdown_m_per_mps, 1e-3, 50.0},
        Scaled{"touchdown_max_mm", &e.touchdown_max_m, 1e-3, 100.0},
        Scaled{"turbulence_heave_mm_per_mps", &e.turbulence_heave_m_per_mps, 1e-3, 50.0},
        Scaled{"turbulence_roll_deg_per_mps", &e.turbulence_roll_rad_per_mps, kDeg, 5.0},
        Scaled{"turbulence_max_mm", &e.turbulence_max_m, 1e-3, 100.0}}) {
    double v = *s.value / s.scale;
    SORTIE_TRY(ReadNumber(t, file, s.key, v, 0.0, s.max));
    *s.value = v * s.scale;
  }
  SORTIE_TRY(
      ReadNumber(t, file, "rumble_full_speed_mps", e.rumble_full_speed_mps, 0.0, 200.0, true));
  SORTIE_TRY(ReadNumber(t, file, "touchdown_decay_s", e.touchdown_decay_s, 0.0, 5.0, true));
  return {};
}

Result ReadSafety(const toml::table& t, const std::string& file, SupervisorParams& s) {
  SORTIE_TRY(CheckKeys(t, file, "[safety]",
                       {"home_time_s", "engage_time_s", "ease_time_s", "max_engagement_accel",
                        "missing_snapshot_ms"}));
  SORTIE_TRY(ReadNumber(t, file, "home_time_s", s.home_time_s, 0.0, 60.0));
  SORTIE_TRY(ReadNumber(t, file, "engage_time_s", s.engage_time_s, 0.0, 60.0, true));
  SORTIE_TRY(ReadNumber(t, file, "ease_time_s", s.ease_time_s, 0.0, 60.0, true));
  SORTIE_TRY(ReadNumber(t, file, "max_engagement_accel", s.max_accel_per_s2, 0.0, 1000.0, true));
  double missing_ms = s.missing_snapshot_s * 1e3;
  SORTIE_TRY(ReadNumber(t, file, "missing_snapshot_ms", missing_ms, 10.0, 2000.0));
  s.missing_snapshot_s = missing_ms * 1e-3;
  return {};
}

Result ReadLoop(const toml::table& t, const std::string& file, LoopParams& l) {
  SORTIE_TRY(CheckKeys(t, file, "[loop]", {"rate_hz", "max_rate_hz", "max_extrapolation_ms"}));
  SORTIE_TRY(ReadNumber(t, file, "rate_hz", l.rate_hz, 1.0, 1000.0));
  SORTIE_TRY(ReadNumber(t, file, "max_rate_hz", l.max_rate_hz, l.rate_hz, 1000.0));
  double extrapolation_ms = l.max_extrapolation_s * 1e3;
  SORTIE_TRY(ReadNumber(t, file, "max_extrapolation_ms", extrapolation_ms, 0.0, 200.0));
  l.max_extrapolation_s = extrapolation_ms * 1e-3;
  return {};
}

const toml::table* Table(const toml::table& root, const char* name) {
  const toml::node* node = root.get(name);
  return node ? node->as_table() : nullptr;
}

}  // namespace

std::expected<MotionConfig, Error> ParseMotionConfig(std::string_view text,
                                                     const std::string& name) {
  // Debian's toml++ is built with exceptions: they are caught here, at the boundary.
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    return std::unexpected(Error{name + ":" + std::to_string(e.source().begin.line) + ": " +
                                 std::string(e.description())});
  }
  SORTIE_TRY(CheckKeys(root, name, "the motion file",
                       {"platform", "washout", "effects", "safety", "loop", "output"}));
  for (auto&& [key, node] : root)
    if (!node.is_table())
      return std::unexpected(At(
          name, node,
          "'" + std::string(key.str()) + "' must be a table ([" + std::string(key.str()) + "])"));
  MotionConfig config;
  config.file = name;
  const toml::table* platform = Table(root, "platform");
  if (!platform)
    return std::unexpected(Error{name + ": needs a [platform] table (the platform's geometry)"});
  auto geometry = ReadPlatformGeometry(*platform, name);
  if (!geometry) return std::unexpected(geometry.error());
  config.geometry = *geometry;
  if (const auto* t = Table(root, "washout")) SORTIE_TRY(ReadWashout(*t, name, config.washout));
  if (const auto* t = Table(root, "effects")) SORTIE_TRY(ReadEffects(*t, name, config.effects));
  if (const auto* t = Table(root, "safety")) SORTIE_TRY(ReadSafety(*t, name, config.safety));
  if (const auto* t = Table(root, "loop")) SORTIE_TRY(ReadLoop(*t, name, config.loop));
  const toml::table* output = Table(root, "output");
  if (!output)
    return std::unexpected(Error{name + ": needs an [output] table (where the commands go)"});
  auto out = ReadOutputTable(*output, name);
  if (!out) return std::unexpected(out.error());
  config.output = std::move(*out);
  // The cueing asks only for what the platform can do.
  config.washout.dofs = PlatformDofs(config.geometry);
  return config;
}

std::expected<MotionConfig, Error> LoadMotionConfig(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::unexpected(Error{file.string() + ": cannot open the motion platform file"});
  std::ostringstream text;
  text << in.rdbuf();
  return ParseMotionConfig(text.str(), file.string());
}

}  // namespace sortie::motion
