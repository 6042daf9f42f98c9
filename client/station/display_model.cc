#include "client/station/display_model.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>

#include "client/station/display_mesh_files.h"

namespace sortie::station {
namespace {

constexpr std::array<std::string_view, 2> kNames = {"f16", "c172"};

std::vector<std::string_view> Words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t at = 0;
  while (at < line.size()) {
    while (at < line.size() && (line[at] == ' ' || line[at] == '\t' || line[at] == '\r')) ++at;
    std::size_t end = at;
    while (end < line.size() && line[end] != ' ' && line[end] != '\t' && line[end] != '\r') ++end;
    if (end > at) words.push_back(line.substr(at, end - at));
    at = end;
  }
  return words;
}

std::optional<double> Number(std::string_view word) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (error != std::errc() || end != word.data() + word.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

// Calls f(line number, words) for each line that is not empty or a comment.
template <class F>
std::expected<void, Error> ForEachLine(std::string_view text, F&& f) {
  int number = 0;
  std::size_t at = 0;
  while (at <= text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    const auto words = Words(text.substr(at, end - at));
    if (!words.empty() && words[0][0] != '#')
      if (auto r = f(number, words); !r) return r;
    at = end + 1;
  }
  return {};
}

}  // namespace

std::span<const std::string_view> DisplayModelNames() { return kNames; }

std::expected<DisplayModel, Error> ParseDisplayModel(std::string name, std::string_view obj_text,
                                                     std::string_view obj_file,
                                                     std::string_view hinge_text,
                                                     std::string_view hinge_file) {
  const std::string obj(obj_file), hinges(hinge_file);
  std::vector<math::Vec3> vertices;
  struct Group {
    std::string name;
    std::vector<std::uint32_t> corners;  // three per triangle, into vertices
  };
  std::vector<Group> groups;
  auto parsed = ForEachLine(
      obj_text,
      [&](int line, const std::vector<std::string_view>& w) -> std::expected<void, Error> {
        const auto fail = [&](const std::string& what) {
          return std::unexpected(Error{obj + ":" + std::to_string(line) + ": " + what});
        };
        if (w[0] == "o") return {};
        if (w[0] == "g") {
          if (w.size() != 2) return fail("a group needs one name");
          groups.push_back({std::string(w[1]), {}});
          return {};
        }
        if (w[0] == "v") {
          if (w.size() != 4) return fail("a vertex needs three numbers");
          math::Vec3 p;
          for (int i = 0; i < 3; ++i) {
            const auto n = Number(w[static_cast<std::size_t>(i) + 1]);
            if (!n)
              return fail("'" + std::string(w[static_cast<std::size_t>(i) + 1]) +
                          "' is not a finite number");
            p[i] = *n;
          }
          vertices.push_back(p);
          return {};
        }
        if (w[0] == "f") {
          if (w.size() != 4) return fail("a face needs three vertices (triangles only)");
          if (groups.empty()) return fail("a face before the first group");
          for (int i = 1; i <= 3; ++i) {
            const auto n = Number(w[static_cast<std::size_t>(i)]);
            if (!n || *n < 1.0 || *n > static_cast<double>(vertices.size()) || *n != std::floor(*n))
              return fail("'" + std::string(w[static_cast<std::size_t>(i)]) +
                          "' is not a vertex defined above");
            groups.back().corners.push_back(static_cast<std::uint32_t>(*n) - 1);
          }
          return {};
        }
        return fail("unsupported statement '" + std::string(w[0]) + "'");
      });
  if (!parsed) return std::unexpected(parsed.error());
  if (groups.empty()) return std::unexpected(Error{obj + ": no groups"});

  DisplayModel model;
  model.name = std::move(name);
  for (const Group& g : groups) {
    // Each part's own vertices, renumbered.
    std::map<std::uint32_t, std::uint32_t> index;
    std::vector<math::Vec3> own;
    std::vector<geometry::Triangle> triangles;
    std::array<std::uint32_t, 3> t{};
    for (std::size_t i = 0; i < g.corners.size(); ++i) {
      const auto [it, added] =
          index.try_emplace(g.corners[i], static_cast<std::uint32_t>(own.size()));
      if (added) own.push_back(vertices[g.corners[i]]);
      t[i % 3] = it->second;
      if (i % 3 == 2) triangles.push_back({t[0], t[1], t[2]});
    }
    auto mesh = geometry::TriangleMesh::FromTriangles(model.name + "." + g.name, std::move(own),
                                                      std::move(triangles));
    if (!mesh) return std::unexpected(mesh.error().WithContext(obj));
    model.parts.push_back({g.name, std::move(*mesh), math::Vec3::Zero(), math::Vec3::UnitY(), {}});
  }

  std::vector<bool> hinged(model.parts.size(), false);
  auto read = ForEachLine(
      hinge_text,
      [&](int line, const std::vector<std::string_view>& w) -> std::expected<void, Error> {
        const auto fail = [&](const std::string& what) {
          return std::unexpected(Error{hinges + ":" + std::to_string(line) + ": " + what});
        };
        if (w.size() < 8)
          return fail("a hinge needs a part, a pivot, an axis and at least one effector*gain");
        std::size_t part = 0;
        for (std::size_t i = 1; i < model.parts.size(); ++i)
          if (model.parts[i].name == w[0]) part = i;
        if (part == 0) return fail("'" + std::string(w[0]) + "' is not a moving part of " + obj);
        std::array<double, 6> v{};
        for (std::size_t i = 0; i < 6; ++i) {
          const auto n = Number(w[i + 1]);
          if (!n) return fail("'" + std::string(w[i + 1]) + "' is not a finite number");
          v[i] = *n;
        }
        DisplayPart& p = model.parts[part];
        p.pivot_body_m = math::Vec3(v[0], v[1], v[2]);
        const math::Vec3 axis(v[3], v[4], v[5]);
        if (!(axis.norm() > 1e-9)) return fail("the axis of '" + p.name + "' is zero");
        p.axis_body = axis.normalized();
        for (std::size_t i = 7; i < w.size(); ++i) {
          const std::size_t star = w[i].find('*');
          const auto gain =
              star == std::string_view::npos ? std::nullopt : Number(w[i].substr(star + 1));
          if (!gain || star == 0) return fail("'" + std::string(w[i]) + "' is not effector*gain");
          p.terms.push_back({std::string(w[i].substr(0, star)), *gain});
        }
        hinged[part] = true;
        return {};
      });
  if (!read) return std::unexpected(read.error());
  for (std::size_t i = 1; i < model.parts.size(); ++i)
    if (!hinged[i])
      return std::unexpected(
          Error{hinges + ": no hinge for the moving part '" + model.parts[i].name + "'"});
  return model;
}

std::expected<DisplayModel, Error> LoadDisplayModel(std::string_view name) {
  bool known = false;
  for (const std::string_view n : kNames) known = known || n == name;
  if (!known)
    return std::unexpected(
        Error{"no display model '" + std::string(name) + "' (known: f16, c172)"});
  const std::string obj = std::string(name) + "_display.obj",
                    hinges = std::string(name) + "_display.hinges";
  const auto source = EmbeddedTextSource(EmbeddedDisplayMeshFiles());
  auto obj_text = source(obj);
  if (!obj_text) return std::unexpected(obj_text.error().WithContext(obj));
  auto hinge_text = source(hinges);
  if (!hinge_text) return std::unexpected(hinge_text.error().WithContext(hinges));
  return ParseDisplayModel(std::string(name), *obj_text, obj, *hinge_text, hinges);
}

void PartAngles(const DisplayModel& model, std::span<const std::string_view> names,
                std::span<const double> values, std::span<float> out) {
  for (std::size_t i = 1; i < model.parts.size() && i - 1 < out.size(); ++i) {
    double angle = 0.0;
    for (const DisplayPart::Term& t : model.parts[i].terms)
      for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
        if (names[k] == t.effector) angle += t.gain * values[k];
    out[i - 1] = static_cast<float>(angle);
  }
}

}  // namespace sortie::station
