#include "client/station/scene_renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <initializer_list>

namespace sortie::station {
namespace {

// ---- Shaders. Range coordinates throughout (north, east, down); the camera at the
// origin of what is drawn.

constexpr const char* kSkyVertex = R"(#version 330 core
out vec2 ndc;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  ndc = p;
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

// The colour of the sky along a ray (and of the haze below the horizon), shared by the
// sky and by everything that fades into it. The cloud deck changes it: under a deck
// the sky beyond the deck's planes greys (deck_above), above one the haze below whitens
// (deck_below), and inside a cloud everything is its fog.
constexpr const char* kSkyColour = R"(
uniform vec3 sun;  // towards the sun
uniform vec3 deck_colour;
uniform float deck_above;  // 0 .. 1: how much of the sky overhead the deck hides
uniform float deck_below;
uniform vec3 fog_colour;
uniform float fog;         // 0 .. 1: how deep in cloud the camera is
const vec3 zenith = vec3(0.20, 0.40, 0.80);
const vec3 horizon = vec3(0.60, 0.74, 0.92);
const vec3 haze = vec3(0.64, 0.66, 0.62);
vec3 SkyColour(vec3 d) {
  float up = -d.z;
  vec3 c = up >= 0.0 ? mix(horizon, zenith, pow(clamp(up, 0.0, 1.0), 0.6)) : haze;
  // Dusk: the sky warms and darkens as the sun nears and passes the horizon.
  float sun_up = -sun.z;
  float day = smoothstep(-0.12, 0.25, sun_up);
  vec3 dusk = mix(vec3(0.05, 0.06, 0.12), vec3(0.85, 0.45, 0.25), smoothstep(-0.12, 0.0, sun_up));
  c = mix(dusk * (up >= 0.0 ? 1.0 : 0.7), c, day);
  float toward = max(dot(d, sun), 0.0);
  if (up >= -0.02) c += (1.0 - deck_above) * vec3(1.0, 0.8, 0.5) * (0.25 * pow(toward, 32.0) + (toward > 0.99996 ? 4.0 : 0.0));
  c = mix(c, deck_colour, up >= 0.0 ? deck_above : deck_below);
  return mix(c, fog_colour, fog);
}
)";

constexpr const char* kSkyFragment = R"(
in vec2 ndc;
out vec4 colour;
uniform mat4 clip_to_ned;
void main() {
  vec4 p = clip_to_ned * vec4(ndc, 1.0, 1.0);
  colour = vec4(SkyColour(normalize(p.xyz / p.w)), 1.0);
}
)";

constexpr const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 vertex_colour;
uniform mat4 model;  // to range axes, relative to the camera
uniform mat4 view_projection;
uniform vec3 tint;
out vec3 relative;
out vec3 world_normal;
out vec3 base;
void main() {
  vec4 p = model * vec4(position, 1.0);
  relative = p.xyz;
  world_normal = mat3(model) * normal;
  base = vertex_colour * tint;
  gl_Position = view_projection * p;
}
)";

constexpr const char* kLitFragment = R"(
in vec3 relative;
in vec3 world_normal;
in vec3 base;
out vec4 colour;
uniform float visibility;
uniform float deck_base_down;  // the deck's base, NED down relative to the camera
uniform float deck_shade;      // 0 .. 1: how much of the sun the deck takes below it
uniform sampler2D photo;       // the orthophoto, if photo_on
uniform int photo_on;
uniform vec4 photo_area;       // north, east of its corner; 1 / its north and east extents
uniform vec2 camera_north_east;
void main() {
  vec3 n = normalize(world_normal);
  vec3 ground = base;
  if (photo_on == 1) {
    vec2 ne = camera_north_east + relative.xy;
    vec2 uv = vec2((ne.y - photo_area.y) * photo_area.w, (ne.x - photo_area.x) * photo_area.z);
    if (uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 && uv.y <= 1.0) ground = texture(photo, uv).rgb;
  }
  float day = smoothstep(-0.12, 0.25, -sun.z);
  float direct = relative.z > deck_base_down ? 1.0 - deck_shade : 1.0;
  float light = (0.35 + 0.65 * max(dot(n, sun), 0.0) * day * direct) * (relative.z > deck_base_down ? 1.0 - 0.3 * deck_shade : 1.0);
  vec3 lit = ground * light * mix(0.25, 1.0, day);
  float distance = length(relative);
  float clear = exp(-3.0 * distance / visibility);
  colour = vec4(mix(SkyColour(normalize(relative) * vec3(1.0, 1.0, 0.0) + vec3(0.0, 0.0, 0.001)), lit, clear), 1.0);
}
)";

// A cloud plane: a square of `radius` about the camera at `plane_down` (NED, relative
// to the camera), its cover the deck's pattern where it is.
constexpr const char* kCloudVertex = R"(#version 330 core
uniform mat4 view_projection;
uniform float radius;
uniform float plane_down;
out vec3 relative;
void main() {
  vec2 corner = vec2(float((gl_VertexID == 1 || gl_VertexID == 2 || gl_VertexID == 4) ? 1 : -1),
                     float((gl_VertexID == 2 || gl_VertexID == 4 || gl_VertexID == 5) ? 1 : -1));
  relative = vec3(corner * radius, plane_down);
  gl_Position = view_projection * vec4(relative, 1.0);
}
)";

constexpr const char* kCloudFragment = R"(
in vec3 relative;
out vec4 colour;
uniform vec2 camera_north_east;
uniform float visibility;
uniform vec3 plane_colour;  // lit from above, or the underside's grey
uniform vec3 deck_haze;     // SkyColour of a level ray, without the sun's glow (DeckAir)
void main() {
  vec2 at = camera_north_east + relative.xy;
  float pattern = CloudPattern(at);
  float distance = length(relative);
  float clear = exp(-3.0 * distance / visibility);
  // Where a pixel spans more than the finest cells (far off, at a grazing angle) the
  // pattern would alias into stripes: there the deck fades to its mean cover.
  float detail = 1.0 - smoothstep(60.0, 240.0, length(fwidth(at)));
  float alpha = mix(float(cloud_oktas) / 8.0, CloudCoverOf(pattern), detail);
  if (alpha <= 0.002) discard;
  // Thicker cells (a higher pattern) are darker underneath and brighter on top.
  float thick = clamp((pattern - 0.3) * 2.5, 0.0, 1.0);
  vec3 c = plane_colour * mix(1.05, 0.85, thick * step(0.0, -relative.z) + (1.0 - thick) * step(0.0, relative.z));
  // The haze's colour level with the camera, without the sun's glow (the deck's cost
  // on llvmpipe is per pixel: SkyColour's powers here would add a third).
  vec3 hazed = mix(deck_haze, c, clear);
  colour = vec4(hazed, alpha);
}
)";

constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 line_colour;
uniform mat4 view_projection;
out vec3 c;
void main() {
  c = line_colour;
  gl_Position = view_projection * vec4(position, 1.0);
}
)";

constexpr const char* kLineFragment = R"(#version 330 core
in vec3 c;
out vec4 colour;
void main() { colour = vec4(c, 1.0); }
)";

std::expected<GLuint, Error> Compile(GLenum kind, const std::string& source, const char* what) {
  const GLuint s = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok) return s;
  char log[2048];
  glGetShaderInfoLog(s, sizeof log, nullptr, log);
  glDeleteShader(s);
  return std::unexpected(Error{std::string(what) + " shader does not compile: " + log});
}

std::expected<GLuint, Error> Link(const std::string& vertex, const std::string& fragment, const char* what) {
  auto v = Compile(GL_VERTEX_SHADER, vertex, what);
  if (!v) return std::unexpected(v.error());
  auto f = Compile(GL_FRAGMENT_SHADER, fragment, what);
  if (!f) return std::unexpected(f.error());
  const GLuint p = glCreateProgram();
  glAttachShader(p, *v);
  glAttachShader(p, *f);
  glLinkProgram(p);
  glDeleteShader(*v);
  glDeleteShader(*f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok) return p;
  char log[2048];
  glGetProgramInfoLog(p, sizeof log, nullptr, log);
  glDeleteProgram(p);
  return std::unexpected(Error{std::string(what) + " program does not link: " + log});
}

// Interleaved position, normal, colour.
struct Vertex {
  float p[3], n[3], c[3];
};

void Upload(GLuint& vao, GLuint& vbo, const std::vector<Vertex>& vertices) {
  if (!vao) glGenVertexArrays(1, &vao);
  if (!vbo) glGenBuffers(1, &vbo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
               GL_STATIC_DRAW);
  for (GLuint i = 0; i < 3; ++i) {
    glEnableVertexAttribArray(i);
    glVertexAttribPointer(i, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(static_cast<std::uintptr_t>(i * 3 * sizeof(float))));
  }
}

Vertex MakeVertex(const math::Vec3& p, const math::Vec3& n, const Eigen::Vector3f& c) {
  return Vertex{{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
                {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())},
                {c.x(), c.y(), c.z()}};
}

double SmoothStep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// What the cloud deck does to the air around the camera this frame (kSkyColour's and
// the lit shader's uniforms).
struct DeckAir {
  float deck_above = 0.0f, deck_below = 0.0f, fog = 0.0f;
  float deck_base_down = 1e9f, deck_shade = 0.0f;
  float visibility_m = 25000.0f;
  Eigen::Vector3f haze{0.64f, 0.66f, 0.62f};  // kSkyColour's level ray, without the sun's glow
  Eigen::Vector3f underside{0.7f, 0.7f, 0.7f}, topside{1.0f, 1.0f, 1.0f},
      deck_colour{0.7f, 0.7f, 0.7f}, fog_colour{0.8f, 0.8f, 0.8f};
};

DeckAir AirOf(const SceneFrame& frame) {
  DeckAir air;
  const CloudDeck& deck = frame.clouds;
  const double altitude = -frame.camera.position_ned_m.z();
  const double sun_up = -frame.sun_ned.normalized().z();
  const float daylight = static_cast<float>(0.25 + 0.75 * SmoothStep(-0.12, 0.25, sun_up));
  const double cover = deck.Present() ? std::clamp(deck.coverage_oktas, 0, 8) / 8.0 : 0.0;
  // The underside greys as the deck closes and thickens; the tops are white in the sun.
  const double thickness =
      deck.Present() ? std::clamp((deck.tops_m - deck.base_m) / 3000.0, 0.0, 1.0) : 0.0;
  air.underside = Eigen::Vector3f(0.78f, 0.80f, 0.84f) *
                  static_cast<float>((1.0 - 0.25 * cover) * (1.0 - 0.25 * thickness)) * daylight;
  air.topside = Eigen::Vector3f(0.96f, 0.96f, 0.97f) *
                static_cast<float>(0.6 + 0.4 * std::clamp(sun_up * 2.0, 0.0, 1.0)) * daylight;
  air.fog_colour = 0.5f * (air.underside + air.topside);
  double visibility = frame.visibility_m;
  if (deck.Present()) {
    const bool below = altitude<deck.base_m, above = altitude> deck.tops_m;
    air.deck_colour = below ? air.underside : air.topside;
    air.deck_above = below ? static_cast<float>(0.95 * cover * cover) : 0.0f;
    air.deck_below = above ? static_cast<float>(cover) : 0.0f;
    air.fog = static_cast<float>(InCloud(deck, frame.camera.position_ned_m));
    air.deck_base_down = static_cast<float>(altitude - deck.base_m);
    air.deck_shade = static_cast<float>(0.75 * cover);
    // Under an overcast the air is murkier; in cloud, 150 m.
    if (below) visibility *= 1.0 - 0.6 * cover * cover;
    visibility = 1.0 / (1.0 / visibility + air.fog / kInCloudVisibilityM);
  }
  air.visibility_m = static_cast<float>(visibility);
  // kSkyColour for the level ray everything fades into (its haze branch: the lit shader
  // nudges the ray 0.001 down), without the glow.
  const Eigen::Vector3f haze(0.64f, 0.66f, 0.62f), night(0.05f, 0.06f, 0.12f),
      dawn(0.85f, 0.45f, 0.25f);
  const float day = static_cast<float>(SmoothStep(-0.12, 0.25, sun_up));
  const Eigen::Vector3f dusk =
      0.7f * (night + (dawn - night) * static_cast<float>(SmoothStep(-0.12, 0.0, sun_up)));
  air.haze = dusk + (haze - dusk) * day;
  air.haze += (air.deck_colour - air.haze) * air.deck_below;
  air.haze += (air.fog_colour - air.haze) * air.fog;
  return air;
}

void SetAir(GLuint program, const DeckAir& air, const Eigen::Vector3f& sun) {
  glUniform3f(glGetUniformLocation(program, "sun"), sun.x(), sun.y(), sun.z());
  glUniform3f(glGetUniformLocation(program, "deck_colour"), air.deck_colour.x(),
              air.deck_colour.y(), air.deck_colour.z());
  glUniform1f(glGetUniformLocation(program, "deck_above"), air.deck_above);
  glUniform1f(glGetUniformLocation(program, "deck_below"), air.deck_below);
  glUniform3f(glGetUniformLocation(program, "fog_colour"), air.fog_colour.x(), air.fog_colour.y(),
              air.fog_colour.z());
  glUniform1f(glGetUniformLocation(program, "fog"), air.fog);
}

Eigen::Vector3f GroundColour(environment::Surface surface, double height_m, double slope) {
  switch (surface) {
    case environment::Surface::kWater:
      return {0.16f, 0.30f, 0.45f};
    case environment::Surface::kRunway:
      return {0.25f, 0.25f, 0.26f};
    default:
      break;
  }
  // Grass in the valleys, drier and rockier up the hills and on steep slopes.
  const float up = static_cast<float>(std::clamp((height_m - 200.0) / 1500.0, 0.0, 1.0));
  const float steep = static_cast<float>(std::clamp(slope * 2.0, 0.0, 1.0));
  const Eigen::Vector3f grass(0.30f, 0.42f, 0.20f), dry(0.48f, 0.44f, 0.30f), rock(0.45f, 0.43f, 0.40f);
  return (grass * (1 - up) + dry * up) * (1 - steep) + rock * steep;
}

// A flat rectangle at height `down` (NED z), given by its centre line.
void AddStrip(std::vector<Vertex>& out, const math::Vec3& from, const math::Vec3& along, double length,
              double width, const Eigen::Vector3f& colour) {
  const math::Vec3 side = math::Vec3(-along.y(), along.x(), 0.0) * (0.5 * width);
  const math::Vec3 a = from - side, b = from + side, c = from + length * along + side, d = from + length * along - side;
  const math::Vec3 up(0.0, 0.0, -1.0);
  for (const math::Vec3& p : {a, b, c, a, c, d}) out.push_back(MakeVertex(p, up, colour));
}

}  // namespace

std::expected<std::unique_ptr<SceneRenderer>, Error> SceneRenderer::Create(const environment::Terrain& terrain) {
  std::unique_ptr<SceneRenderer> r(new SceneRenderer);
  if (auto built = r->Build(terrain); !built) return std::unexpected(built.error());
  return r;
}

SceneRenderer::~SceneRenderer() {
  const auto free = [](Buffer& b) {
    if (b.vbo) glDeleteBuffers(1, &b.vbo);
    if (b.ebo) glDeleteBuffers(1, &b.ebo);
    if (b.vao) glDeleteVertexArrays(1, &b.vao);
  };
  free(terrain_);
  free(runways_);
  free(lines_);
  for (auto& [name, b] : meshes_) free(b);
  for (auto& [name, parts] : moving_parts_)
    for (MovingPart& p : parts) free(p.buffer);
  if (empty_vao_) glDeleteVertexArrays(1, &empty_vao_);
  if (photo_texture_) glDeleteTextures(1, &photo_texture_);
  if (cloud_texture_) glDeleteTextures(1, &cloud_texture_);
  for (GLuint p : {sky_program_, lit_program_, line_program_, cloud_program_})
    if (p) glDeleteProgram(p);
}

std::expected<void, Error> SceneRenderer::Build(const environment::Terrain& terrain) {
  const std::string header = "#version 330 core\n";
  auto sky = Link(kSkyVertex, header + kSkyColour + kSkyFragment, "sky");
  if (!sky) return std::unexpected(sky.error());
  sky_program_ = *sky;
  auto lit = Link(kLitVertex, header + kSkyColour + kLitFragment, "lit");
  if (!lit) return std::unexpected(lit.error());
  lit_program_ = *lit;
  auto cloud =
      Link(kCloudVertex, header + kSkyColour + kCloudPatternGlsl + kCloudFragment, "cloud");
  if (!cloud) return std::unexpected(cloud.error());
  cloud_program_ = *cloud;
  // The cloud pattern's tile (512 texels of 56 m over its 28.8 km), mipmapped: far off
  // the deck averages instead of aliasing.
  const std::vector<std::uint8_t> tile = CloudPatternTile(kCloudTileTexels);
  glGenTextures(1, &cloud_texture_);
  glBindTexture(GL_TEXTURE_2D, cloud_texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kCloudTileTexels, kCloudTileTexels, 0, GL_RED,
               GL_UNSIGNED_BYTE, tile.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  glBindTexture(GL_TEXTURE_2D, 0);
  auto line = Link(kLineVertex, kLineFragment, "line");
  if (!line) return std::unexpected(line.error());
  line_program_ = *line;
  glGenVertexArrays(1, &empty_vao_);

  // The ground.
  std::vector<Vertex> vertices;
  std::vector<GLuint> indices;
  int rows = 0, cols = 0;
  if (terrain.IsFlat()) {
    // A square of 80 km at 1 km spacing, moved with the camera (snapped to its spacing).
    flat_ = true;
    flat_height_m_ = terrain.MaxHeight();
    rows = cols = 81;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const Eigen::Vector3f colour = GroundColour(environment::Surface::kGrass, flat_height_m_, 0.0) *
                                       (((r + c) % 2) ? 1.0f : 0.93f);  // a faint checker for motion
        vertices.push_back(MakeVertex(math::Vec3(r * flat_spacing_m_, c * flat_spacing_m_, 0.0),
                                      math::Vec3(0.0, 0.0, -1.0), colour));
      }
  } else {
    // The height grid, thinned to at most 256 samples a side (50 m over a 12 km range
    // grid of 25 m): llvmpipe draws 130,000 triangles a frame in time, not 320,000.
    flat_ = false;
    const environment::HeightGrid& g = terrain.Grid();
    const int stride = std::max(1, (std::max(g.rows, g.cols) + 255) / 256);
    rows = (g.rows - 1) / stride + 1;
    cols = (g.cols - 1) / stride + 1;
    const double spacing = g.spacing_m * stride;
    terrain_.origin_ned_m = math::Vec3(g.north0_m, g.east0_m, 0.0);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const double n = g.north0_m + r * spacing, e = g.east0_m + c * spacing;
        const environment::TerrainPoint t = terrain.At(n, e);
        const double slope = std::sqrt(std::max(0.0, 1.0 - t.normal_ned.z() * t.normal_ned.z()));
        vertices.push_back(MakeVertex(math::Vec3(r * spacing, c * spacing, -t.height_m), t.normal_ned,
                                      GroundColour(t.surface == environment::Surface::kRunway ? environment::Surface::kGrass
                                                                                              : t.surface,
                                                   t.height_m, slope)));
      }
  }
  for (int r = 0; r + 1 < rows; ++r)
    for (int c = 0; c + 1 < cols; ++c) {
      const GLuint i = static_cast<GLuint>(r * cols + c);
      const GLuint right = i + 1, up = i + static_cast<GLuint>(cols), diagonal = up + 1;
      indices.insert(indices.end(), {i, up, diagonal, i, diagonal, right});
    }
  Upload(terrain_.vao, terrain_.vbo, vertices);
  glGenBuffers(1, &terrain_.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, terrain_.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLuint)), indices.data(),
               GL_STATIC_DRAW);
  terrain_.count = static_cast<GLsizei>(indices.size());

  // Runways: asphalt, a dashed centre line, threshold bars (drawn just above the ground).
  std::vector<Vertex> runway;
  for (const environment::Runway& r : terrain.Runways()) {
    const math::Vec3 along(std::cos(r.heading_rad), std::sin(r.heading_rad), 0.0);
    const math::Vec3 start(r.threshold_north_m, r.threshold_east_m, -r.elevation_m - 0.05);
    AddStrip(runway, start, along, r.length_m, r.width_m, {0.22f, 0.22f, 0.23f});
    const math::Vec3 marks = start + math::Vec3(0.0, 0.0, -0.02);
    for (double at = 60.0; at + 30.0 < r.length_m - 60.0; at += 60.0)
      AddStrip(runway, marks + at * along, along, 30.0, 0.9, {0.9f, 0.9f, 0.9f});
    const math::Vec3 side(-along.y(), along.x(), 0.0);
    for (int bar = -3; bar <= 3; ++bar) {
      if (bar == 0) continue;
      const math::Vec3 offset = side * (bar * r.width_m / 8.0);
      AddStrip(runway, marks + 6.0 * along + offset, along, 30.0, 1.8, {0.9f, 0.9f, 0.9f});
      AddStrip(runway, marks + (r.length_m - 36.0) * along + offset, along, 30.0, 1.8, {0.9f, 0.9f, 0.9f});
    }
  }
  if (!runway.empty()) {
    Upload(runways_.vao, runways_.vbo, runway);
    runways_.count = static_cast<GLsizei>(runway.size());
  }
  glGenVertexArrays(1, &lines_.vao);
  glGenBuffers(1, &lines_.vbo);
  return {};
}

namespace {

std::vector<Vertex> FlatShaded(const geometry::TriangleMesh& mesh) {
  std::vector<Vertex> vertices;
  vertices.reserve(mesh.Triangles().size() * 3);
  const Eigen::Vector3f white(1.0f, 1.0f, 1.0f);
  for (const auto& t : mesh.Triangles()) {
    const math::Vec3& a = mesh.Vertices()[t.a];
    const math::Vec3& b = mesh.Vertices()[t.b];
    const math::Vec3& c = mesh.Vertices()[t.c];
    const math::Vec3 n = (b - a).cross(c - a).normalized();
    for (const math::Vec3* p : {&a, &b, &c}) vertices.push_back(MakeVertex(*p, n, white));
  }
  return vertices;
}

}  // namespace

void SceneRenderer::AddDisplayModel(const std::string& name, const DisplayModel& model) {
  assert(!model.parts.empty() && model.parts.size() <= kMaxMovingParts + 1);
  AddMesh(name, model.parts[0].mesh);  // also frees the moving parts drawn under this name
  std::vector<MovingPart>& parts = moving_parts_[name];
  for (std::size_t i = 1; i < model.parts.size(); ++i) {
    MovingPart p;
    const std::vector<Vertex> vertices = FlatShaded(model.parts[i].mesh);
    Upload(p.buffer.vao, p.buffer.vbo, vertices);
    p.buffer.count = static_cast<GLsizei>(vertices.size());
    p.pivot_body_m = model.parts[i].pivot_body_m;
    p.axis_body = model.parts[i].axis_body;
    parts.push_back(p);
  }
}

void SceneRenderer::SetOrthophoto(const environment::Orthophoto& photo) {
  assert(photo.rows > 0 && photo.cols > 0 &&
         photo.rgb.size() == static_cast<std::size_t>(photo.rows) * photo.cols * 3);
  if (!photo_texture_) glGenTextures(1, &photo_texture_);
  glBindTexture(GL_TEXTURE_2D, photo_texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Row 0 is the southernmost: texture coordinate v = 0.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, photo.cols, photo.rows, 0, GL_RGB, GL_UNSIGNED_BYTE,
               photo.rgb.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  // Trilinear, no anisotropy: llvmpipe's anisotropic filtering costs 20x a frame.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  // Texel centres at north0 + r spacing: the texture's edge half a texel outside them.
  photo_area_ = Eigen::Vector4f(static_cast<float>(photo.north0_m - 0.5 * photo.spacing_m),
                                static_cast<float>(photo.east0_m - 0.5 * photo.spacing_m),
                                static_cast<float>(1.0 / (photo.rows * photo.spacing_m)),
                                static_cast<float>(1.0 / (photo.cols * photo.spacing_m)));
}

void SceneRenderer::AddMesh(const std::string& name, const geometry::TriangleMesh& mesh) {
  const std::vector<Vertex> vertices = FlatShaded(mesh);
  if (const auto moving = moving_parts_.find(name); moving != moving_parts_.end()) {
    for (MovingPart& p : moving->second) {
      glDeleteBuffers(1, &p.buffer.vbo);
      glDeleteVertexArrays(1, &p.buffer.vao);
    }
    moving_parts_.erase(moving);
  }
  Buffer& buffer = meshes_[name];
  Upload(buffer.vao, buffer.vbo, vertices);
  buffer.count = static_cast<GLsizei>(vertices.size());
}

void SceneRenderer::DrawLit(const Buffer& b, const Eigen::Matrix4f& view_projection,
                            const math::Vec3& camera, const math::Vec3& origin,
                            const math::Quat& rotation, const Eigen::Vector3f& tint, bool indexed) {
  Eigen::Matrix4d model = Eigen::Matrix4d::Identity();
  model.topLeftCorner<3, 3>() = rotation.toRotationMatrix();
  model.topRightCorner<3, 1>() = origin - camera;
  const Eigen::Matrix4f m = model.cast<float>();
  glUniformMatrix4fv(glGetUniformLocation(lit_program_, "model"), 1, GL_FALSE, m.data());
  glUniformMatrix4fv(glGetUniformLocation(lit_program_, "view_projection"), 1, GL_FALSE, view_projection.data());
  glUniform3f(glGetUniformLocation(lit_program_, "tint"), tint.x(), tint.y(), tint.z());
  glBindVertexArray(b.vao);
  if (indexed)
    glDrawElements(GL_TRIANGLES, b.count, GL_UNSIGNED_INT, nullptr);
  else
    glDrawArrays(GL_TRIANGLES, 0, b.count);
}

void SceneRenderer::Draw(const SceneFrame& frame, int width, int height) {
  const Camera& cam = frame.camera;
  const Eigen::Matrix4f projection = ProjectionMatrix(cam, static_cast<double>(width) / height);
  const Eigen::Matrix4f view_projection = projection * RotationMatrix(cam);
  const Eigen::Vector3f sun = frame.sun_ned.normalized().cast<float>();
  const DeckAir air = AirOf(frame);
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // Sky first, without depth.
  glDisable(GL_DEPTH_TEST);
  glUseProgram(sky_program_);
  const Eigen::Matrix4f clip_to_ned = view_projection.inverse();
  glUniformMatrix4fv(glGetUniformLocation(sky_program_, "clip_to_ned"), 1, GL_FALSE, clip_to_ned.data());
  SetAir(sky_program_, air, sun);
  glBindVertexArray(empty_vao_);
  glDrawArrays(GL_TRIANGLES, 0, 3);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  // No face culling: the meshes' winding is not guaranteed, and the ground seen from
  // below (a crash) should still be seen.
  glDisable(GL_CULL_FACE);
  glUseProgram(lit_program_);
  SetAir(lit_program_, air, sun);
  glUniform1f(glGetUniformLocation(lit_program_, "visibility"), air.visibility_m);
  glUniform1f(glGetUniformLocation(lit_program_, "deck_base_down"), air.deck_base_down);
  glUniform1f(glGetUniformLocation(lit_program_, "deck_shade"), air.deck_shade);
  math::Vec3 ground_origin = terrain_.origin_ned_m;
  if (flat_) {
    const double half = 40.0 * flat_spacing_m_;
    ground_origin = math::Vec3(std::round(cam.position_ned_m.x() / flat_spacing_m_) * flat_spacing_m_ - half,
                               std::round(cam.position_ned_m.y() / flat_spacing_m_) * flat_spacing_m_ - half,
                               -flat_height_m_);
  }
  // The ground takes the orthophoto's colours where it has one.
  glUniform1i(glGetUniformLocation(lit_program_, "photo"), 0);
  glUniform4f(glGetUniformLocation(lit_program_, "photo_area"), photo_area_.x(), photo_area_.y(),
              photo_area_.z(), photo_area_.w());
  glUniform2f(glGetUniformLocation(lit_program_, "camera_north_east"),
              static_cast<float>(cam.position_ned_m.x()),
              static_cast<float>(cam.position_ned_m.y()));
  if (photo_texture_) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, photo_texture_);
    glUniform1i(glGetUniformLocation(lit_program_, "photo_on"), 1);
  }
  DrawLit(terrain_, view_projection, cam.position_ned_m, ground_origin, math::Quat::Identity(),
          {1.0f, 1.0f, 1.0f}, true);
  glUniform1i(glGetUniformLocation(lit_program_, "photo_on"), 0);
  if (runways_.count > 0) {
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-2.0f, -2.0f);
    DrawLit(runways_, view_projection, cam.position_ned_m, math::Vec3::Zero(),
            math::Quat::Identity(), {1.0f, 1.0f, 1.0f}, false);
    glDisable(GL_POLYGON_OFFSET_FILL);
  }
  for (const SceneObject& o : frame.objects) {
    const auto it = meshes_.find(o.mesh);
    if (it == meshes_.end()) continue;
    DrawLit(it->second, view_projection, cam.position_ned_m, o.position_ned_m, o.q_ned_from_body,
            o.color, false);
    // Moving parts: p -> pivot + R (p - pivot) in body axes, then the body's pose.
    if (const auto moving = moving_parts_.find(o.mesh); moving != moving_parts_.end())
      for (std::size_t i = 0; i < moving->second.size(); ++i) {
        const MovingPart& p = moving->second[i];
        const math::Quat turn(Eigen::AngleAxisd(o.part_angles_rad[i], p.axis_body));
        const math::Vec3 origin =
            o.position_ned_m + o.q_ned_from_body * (p.pivot_body_m - turn * p.pivot_body_m);
        DrawLit(p.buffer, view_projection, cam.position_ned_m, origin, o.q_ned_from_body * turn,
                o.color, false);
      }
  }

  if (!frame.lines.empty()) {
    std::vector<float> data;
    data.reserve(frame.lines.size() * 12);
    for (const SceneLine& l : frame.lines)
      for (const math::Vec3* p : {&l.from_ned_m, &l.to_ned_m}) {
        const math::Vec3 r = *p - cam.position_ned_m;
        data.insert(data.end(), {static_cast<float>(r.x()), static_cast<float>(r.y()), static_cast<float>(r.z()),
                                 l.color.x(), l.color.y(), l.color.z()});
      }
    glUseProgram(line_program_);
    glUniformMatrix4fv(glGetUniformLocation(line_program_, "view_projection"), 1, GL_FALSE, view_projection.data());
    glBindVertexArray(lines_.vao);
    glBindBuffer(GL_ARRAY_BUFFER, lines_.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
    glLineWidth(1.0f);
    glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(frame.lines.size() * 2));
  }

  // The cloud deck last, blended over what is behind it (without writing depth): its
  // base when the camera is below its tops, its tops when above its base (inside:
  // both), each a square as wide as the far plane about the camera.
  if (frame.clouds.Present()) {
    const CloudDeck& deck = frame.clouds;
    const double altitude = -cam.position_ned_m.z();
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glUseProgram(cloud_program_);
    SetAir(cloud_program_, air, sun);
    glUniformMatrix4fv(glGetUniformLocation(cloud_program_, "view_projection"), 1, GL_FALSE,
                       view_projection.data());
    glUniform1f(glGetUniformLocation(cloud_program_, "radius"),
                static_cast<float>(cam.far_m * 0.7));
    // The pattern repeats every tile: the camera's place in it, in double, keeps the
    // shader's float texture coordinates small.
    glUniform2f(glGetUniformLocation(cloud_program_, "camera_north_east"),
                static_cast<float>(std::fmod(cam.position_ned_m.x(), kCloudTileM)),
                static_cast<float>(std::fmod(cam.position_ned_m.y(), kCloudTileM)));
    glUniform1f(glGetUniformLocation(cloud_program_, "visibility"), air.visibility_m);
    glUniform1i(glGetUniformLocation(cloud_program_, "cloud_oktas"), deck.coverage_oktas);
    glUniform1f(glGetUniformLocation(cloud_program_, "cloud_tile_m"),
                static_cast<float>(kCloudTileM));
    glUniform3f(glGetUniformLocation(cloud_program_, "deck_haze"), air.haze.x(), air.haze.y(),
                air.haze.z());
    glUniform1i(glGetUniformLocation(cloud_program_, "cloud_tile"), 1);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, cloud_texture_);
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(empty_vao_);
    for (const double plane_m : {deck.base_m, deck.tops_m}) {
      const bool seen = plane_m == deck.base_m ? altitude < deck.tops_m : altitude > deck.base_m;
      if (!seen) continue;
      const Eigen::Vector3f& c = altitude < plane_m ? air.underside : air.topside;
      glUniform1f(glGetUniformLocation(cloud_program_, "plane_down"),
                  static_cast<float>(altitude - plane_m));
      glUniform3f(glGetUniformLocation(cloud_program_, "plane_colour"), c.x(), c.y(), c.z());
      glDrawArrays(GL_TRIANGLES, 0, 6);
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  glUseProgram(0);
}

}  // namespace sortie::station
