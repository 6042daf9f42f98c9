#include "client/motion/geometry_config.h"

#include <array>
#include <cstddef>
#include <initializer_list>
#include <string_view>

#include "shared/common/toml_fields.h"
#include "shared/math/units.h"

namespace sortie::motion {
namespace {

using toml_fields::CheckKeys;
using toml_fields::Read;
using toml_fields::Required;
using toml_fields::Where;

constexpr const char* kSection = "[platform]";
constexpr const char* kActuatorSection = "[platform.actuator]";
constexpr double kMetresPerMm = 1e-3;

Error At(const std::string& file, const toml::node& node, const std::string& what) {
  return Error{Where(file, node) + ": " + what};
}

std::expected<double, Error> Mm(const toml::table& t, const std::string& file, const char* key) {
  auto v = Required(t, file, kSection, key);
  if (!v) return std::unexpected(v.error());
  return *v * kMetresPerMm;
}

std::expected<double, Error> Deg(const toml::table& t, const std::string& file, const char* key) {
  auto v = Required(t, file, kSection, key);
  if (!v) return std::unexpected(v.error());
  return units::DegToRad(*v);
}

// The array `key` of `t`, which must hold exactly N elements.
template <std::size_t N>
std::expected<const toml::array*, Error> ArrayOf(const toml::table& t, const std::string& file,
                                                 const char* key) {
  const toml::node* node = t.get(key);
  if (!node)
    return std::unexpected(Error{Where(file, t) + ": " + kSection + " needs '" + key + "'"});
  const toml::array* array = node->as_array();
  if (!array || array->size() != N)
    return std::unexpected(
        At(file, *node,
           std::string("key '") + key + "' must be a list of " + std::to_string(N) + " values"));
  return array;
}

std::expected<double, Error> NumberIn(const toml::node& node, const std::string& file,
                                      const char* key) {
  if (auto v = node.value<double>()) return *v;
  return std::unexpected(At(file, node, std::string("key '") + key + "' must hold numbers"));
}

template <std::size_t N>
std::expected<std::array<double, N>, Error> Numbers(const toml::table& t, const std::string& file,
                                                    const char* key, double scale) {
  auto array = ArrayOf<N>(t, file, key);
  if (!array) return std::unexpected(array.error());
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    auto v = NumberIn(*(*array)->get(i), file, key);
    if (!v) return std::unexpected(v.error());
    out[i] = *v * scale;
  }
  return out;
}

std::expected<std::array<math::Vec3, kStewartLegs>, Error> Points(const toml::table& t,
                                                                  const std::string& file,
                                                                  const char* key) {
  auto array = ArrayOf<kStewartLegs>(t, file, key);
  if (!array) return std::unexpected(array.error());
  std::array<math::Vec3, kStewartLegs> out{};
  for (std::size_t i = 0; i < kStewartLegs; ++i) {
    const toml::node& element = *(*array)->get(i);
    const toml::array* xyz = element.as_array();
    if (!xyz || xyz->size() != 3)
      return std::unexpected(
          At(file, element, std::string("key '") + key + "' must hold six [x, y, z] lists"));
    for (std::size_t k = 0; k < 3; ++k) {
      auto v = NumberIn(*xyz->get(k), file, key);
      if (!v) return std::unexpected(v.error());
      out[i][static_cast<Eigen::Index>(k)] = *v * kMetresPerMm;
    }
  }
  return out;
}

std::expected<std::array<bool, kStewartLegs>, Error> Flags(const toml::table& t,
                                                           const std::string& file,
                                                           const char* key) {
  std::array<bool, kStewartLegs> out{};
  if (!t.get(key)) return out;
  auto array = ArrayOf<kStewartLegs>(t, file, key);
  if (!array) return std::unexpected(array.error());
  for (std::size_t i = 0; i < kStewartLegs; ++i) {
    const toml::node& element = *(*array)->get(i);
    auto v = element.value_exact<bool>();
    if (!v)
      return std::unexpected(
          At(file, element, std::string("key '") + key + "' must hold booleans"));
    out[i] = *v;
  }
  return out;
}

std::expected<ActuatorLimits, Error> ReadLimits(const toml::table& t, const std::string& file,
                                                bool rotary) {
  const std::initializer_list<std::string_view> linear_keys = {"min_mm", "max_mm", "max_speed_mm_s",
                                                               "max_accel_mm_s2"};
  const std::initializer_list<std::string_view> rotary_keys = {
      "min_deg", "max_deg", "max_speed_deg_s", "max_accel_deg_s2"};
  if (auto r = CheckKeys(t, file, kActuatorSection, rotary ? rotary_keys : linear_keys); !r)
    return std::unexpected(r.error());
  const double scale = rotary ? units::kRadiansPerDegree : kMetresPerMm;
  std::array<double, 4> v{};
  const std::array<const char*, 4> names =
      rotary
          ? std::array<const char*, 4>{"min_deg", "max_deg", "max_speed_deg_s", "max_accel_deg_s2"}
          : std::array<const char*, 4>{"min_mm", "max_mm", "max_speed_mm_s", "max_accel_mm_s2"};
  for (std::size_t i = 0; i < 4; ++i) {
    auto x = Required(t, file, kActuatorSection, names[i]);
    if (!x) return std::unexpected(x.error());
    v[i] = *x * scale;
  }
  return ActuatorLimits{v[0], v[1], v[2], v[3]};
}

// [platform.actuator] as one table for all N actuators, or [[platform.actuator]] with N.
template <std::size_t N>
std::expected<std::array<ActuatorLimits, N>, Error> Limits(const toml::table& t,
                                                           const std::string& file, bool rotary) {
  const toml::node* node = t.get("actuator");
  if (!node)
    return std::unexpected(Error{Where(file, t) + ": " + kSection +
                                 " needs its actuator limits ([platform.actuator])"});
  std::array<ActuatorLimits, N> out{};
  if (const toml::table* one = node->as_table()) {
    auto limits = ReadLimits(*one, file, rotary);
    if (!limits) return std::unexpected(limits.error());
    out.fill(*limits);
    return out;
  }
  const toml::array* each = node->as_array();
  if (!each || each->size() != N || !each->is_array_of_tables())
    return std::unexpected(At(file, *node,
                              "'actuator' must be one [platform.actuator] table or " +
                                  std::to_string(N) + " [[platform.actuator]] tables"));
  for (std::size_t i = 0; i < N; ++i) {
    auto limits = ReadLimits(*each->get(i)->as_table(), file, rotary);
    if (!limits) return std::unexpected(limits.error());
    out[i] = *limits;
  }
  return out;
}

std::expected<PlatformGeometry, Error> ReadStewart(const toml::table& t, const std::string& file,
                                                   bool rotary) {
  const std::initializer_list<std::string_view> linear_keys = {"kind",
                                                               "neutral_height_mm",
                                                               "base_radius_mm",
                                                               "platform_radius_mm",
                                                               "base_pair_separation_deg",
                                                               "platform_pair_separation_deg",
                                                               "layout_rotation_deg",
                                                               "base_anchors_mm",
                                                               "platform_anchors_mm",
                                                               "actuator"};
  const std::initializer_list<std::string_view> rotary_keys = {"kind",
                                                               "neutral_height_mm",
                                                               "base_radius_mm",
                                                               "platform_radius_mm",
                                                               "base_pair_separation_deg",
                                                               "platform_pair_separation_deg",
                                                               "layout_rotation_deg",
                                                               "base_anchors_mm",
                                                               "platform_anchors_mm",
                                                               "actuator",
                                                               "arm_length_mm",
                                                               "rod_length_mm",
                                                               "arm_beta_deg",
                                                               "mirrored"};
  if (auto r = CheckKeys(t, file, kSection, rotary ? rotary_keys : linear_keys); !r)
    return std::unexpected(r.error());

  StewartGeometry g;
  auto height = Mm(t, file, "neutral_height_mm");
  if (!height) return std::unexpected(height.error());
  g.neutral_height_m = *height;

  const bool explicit_anchors = t.get("base_anchors_mm") || t.get("platform_anchors_mm");
  const bool layout = t.get("base_radius_mm") || t.get("platform_radius_mm") ||
                      t.get("base_pair_separation_deg") || t.get("platform_pair_separation_deg") ||
                      t.get("layout_rotation_deg");
  if (explicit_anchors == layout)
    return std::unexpected(Error{
        Where(file, t) + ": " + kSection +
        " needs its anchors either as base_radius_mm, platform_radius_mm, "
        "base_pair_separation_deg and platform_pair_separation_deg, or as base_anchors_mm and "
        "platform_anchors_mm (one of the two)"});
  if (explicit_anchors) {
    auto base = Points(t, file, "base_anchors_mm");
    if (!base) return std::unexpected(base.error());
    auto platform = Points(t, file, "platform_anchors_mm");
    if (!platform) return std::unexpected(platform.error());
    g.base_anchors_m = *base;
    g.platform_anchors_m = *platform;
  } else {
    auto base_r = Mm(t, file, "base_radius_mm");
    if (!base_r) return std::unexpected(base_r.error());
    auto platform_r = Mm(t, file, "platform_radius_mm");
    if (!platform_r) return std::unexpected(platform_r.error());
    auto base_sep = Deg(t, file, "base_pair_separation_deg");
    if (!base_sep) return std::unexpected(base_sep.error());
    auto platform_sep = Deg(t, file, "platform_pair_separation_deg");
    if (!platform_sep) return std::unexpected(platform_sep.error());
    double rotation_deg = 0.0;
    if (auto r = Read(t, file, "layout_rotation_deg", rotation_deg); !r)
      return std::unexpected(r.error());
    const StewartAnchors anchors = PairedAnchors(*base_r, *platform_r, *base_sep, *platform_sep,
                                                 units::DegToRad(rotation_deg));
    g.base_anchors_m = anchors.base_m;
    g.platform_anchors_m = anchors.platform_m;
  }

  if (rotary) {
    RotaryServos servos;
    auto arm = Mm(t, file, "arm_length_mm");
    if (!arm) return std::unexpected(arm.error());
    auto rod = Mm(t, file, "rod_length_mm");
    if (!rod) return std::unexpected(rod.error());
    auto beta = Numbers<kStewartLegs>(t, file, "arm_beta_deg", units::kRadiansPerDegree);
    if (!beta) return std::unexpected(beta.error());
    auto mirrored = Flags(t, file, "mirrored");
    if (!mirrored) return std::unexpected(mirrored.error());
    servos.arm_length_m = *arm;
    servos.rod_length_m = *rod;
    servos.arm_beta_rad = *beta;
    servos.mirrored = *mirrored;
    g.rotary = servos;
  }

  auto limits = Limits<kStewartLegs>(t, file, rotary);
  if (!limits) return std::unexpected(limits.error());
  g.limits = *limits;
  return g;
}

std::expected<PlatformGeometry, Error> ReadRps3(const toml::table& t, const std::string& file) {
  if (auto r = CheckKeys(
          t, file, kSection,
          {"kind", "base_radius_mm", "platform_radius_mm", "neutral_height_mm", "actuator"});
      !r)
    return std::unexpected(r.error());
  Rps3Geometry g;
  auto base_r = Mm(t, file, "base_radius_mm");
  if (!base_r) return std::unexpected(base_r.error());
  auto platform_r = Mm(t, file, "platform_radius_mm");
  if (!platform_r) return std::unexpected(platform_r.error());
  auto height = Mm(t, file, "neutral_height_mm");
  if (!height) return std::unexpected(height.error());
  auto limits = Limits<kRps3Legs>(t, file, false);
  if (!limits) return std::unexpected(limits.error());
  g.base_radius_m = *base_r;
  g.platform_radius_m = *platform_r;
  g.neutral_height_m = *height;
  g.limits = *limits;
  return g;
}

std::expected<PlatformGeometry, Error> ReadSeat2Dof(const toml::table& t, const std::string& file) {
  if (auto r =
          CheckKeys(t, file, kSection,
                    {"kind", "neutral_height_mm", "actuator_x_mm", "actuator_y_mm", "actuator"});
      !r)
    return std::unexpected(r.error());
  Seat2DofGeometry g;
  auto height = Mm(t, file, "neutral_height_mm");
  if (!height) return std::unexpected(height.error());
  auto x = Mm(t, file, "actuator_x_mm");
  if (!x) return std::unexpected(x.error());
  auto y = Mm(t, file, "actuator_y_mm");
  if (!y) return std::unexpected(y.error());
  auto limits = Limits<kSeat2DofActuators>(t, file, false);
  if (!limits) return std::unexpected(limits.error());
  g.neutral_height_m = *height;
  g.actuator_x_m = *x;
  g.actuator_y_m = *y;
  g.limits = *limits;
  return g;
}

}  // namespace

std::expected<PlatformGeometry, Error> ReadPlatformGeometry(const toml::table& platform_table,
                                                            const std::string& file) {
  const toml::table& t = platform_table;
  std::string kind;
  if (auto r = Read(t, file, "kind", kind); !r) return std::unexpected(r.error());
  std::expected<PlatformGeometry, Error> geometry;
  if (kind == "stewart-linear" || kind == "stewart-rotary")
    geometry = ReadStewart(t, file, kind == "stewart-rotary");
  else if (kind == "3rps")
    geometry = ReadRps3(t, file);
  else if (kind == "2dof")
    geometry = ReadSeat2Dof(t, file);
  else if (kind.empty())
    return std::unexpected(Error{Where(file, t) + ": " + kSection +
                                 " needs 'kind' (stewart-linear, stewart-rotary, 3rps or 2dof)"});
  else
    return std::unexpected(
        At(file, *t.get("kind"),
           "unknown platform kind '" + kind + "' (stewart-linear, stewart-rotary, 3rps or 2dof)"));
  if (!geometry) return geometry;
  if (auto r = Validate(*geometry); !r)
    return std::unexpected(Error{Where(file, t) + ": " + kSection + ": " + r.error().message});
  return geometry;
}

}  // namespace sortie::motion
