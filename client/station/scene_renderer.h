// The out-the-window world in OpenGL 3.3 core: a sky shaded by the view ray's elevation
// with the sun's disk and glow, haze below the horizon; the range's terrain (its height
// grid lit by the sun, or a flat plane that follows the camera), its runways with
// centre-line and threshold marks; aircraft and targets from their meshes; tracers and
// bursts; the weather's cloud deck (cloud_deck.h) as two planes at its base and tops
// whose cover is the deck's pattern, lit by the sun, greying the sky under an overcast
// and fogging everything (visibility 150 m) inside a cloud. Everything fades into the
// haze with distance, into the same colour the sky has below the horizon, so the
// horizon is where the view ray is level whatever the terrain's extent. Drawn relative
// to the camera (see camera.h).
//
// Needs a current GL context (GlWindow) for its whole life; one thread.
#pragma once

#include <epoxy/gl.h>

#include <Eigen/Core>
#include <array>
#include <expected>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "client/station/camera.h"
#include "client/station/cloud_deck.h"
#include "client/station/display_model.h"
#include "shared/common/error.h"
#include "shared/environment/dem/orthophoto.h"
#include "shared/environment/terrain.h"
#include "shared/geometry/mesh.h"

namespace sortie::station {

inline constexpr std::size_t kMaxMovingParts = 8;

struct SceneObject {
  std::string mesh;  // a mesh given to AddMesh or AddDisplayModel
  math::Vec3 position_ned_m = math::Vec3::Zero();
  math::Quat q_ned_from_body = math::Quat::Identity();
  Eigen::Vector3f color{0.6f, 0.6f, 0.62f};
  // A display model's moving parts, turned about their hinges (PartAngles), rad.
  std::array<float, kMaxMovingParts> part_angles_rad{};
};

// A round's path over the last frame, or a flash (impact, hit, explosion).
struct SceneLine {
  math::Vec3 from_ned_m = math::Vec3::Zero();
  math::Vec3 to_ned_m = math::Vec3::Zero();
  Eigen::Vector3f color{1.0f, 0.85f, 0.3f};
};

struct SceneFrame {
  Camera camera;
  math::Vec3 sun_ned = math::Vec3(0.5, 0.3, -0.8).normalized();  // towards the sun
  double visibility_m = 25000.0;  // in clear air (less under an overcast and in cloud)
  CloudDeck clouds;               // the session's weather (none: coverage 0)
  std::vector<SceneObject> objects;
  std::vector<SceneLine> lines;
};

class SceneRenderer {
 public:
  static std::expected<std::unique_ptr<SceneRenderer>, Error> Create(const environment::Terrain& terrain);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Makes a mesh drawable under `name` (flat-shaded, body axes as in the mesh file).
  void AddMesh(const std::string& name, const geometry::TriangleMesh& mesh);
  // Makes a display model drawable under `name` (replacing a mesh of that name): its
  // body, and its moving parts each turned about its hinge by the object's angle.
  // Pre: model.parts.size() <= kMaxMovingParts + 1.
  void AddDisplayModel(const std::string& name, const DisplayModel& model);
  bool HasMesh(const std::string& name) const { return meshes_.count(name) != 0; }

  // Drapes an orthophoto over the terrain (range coordinates): where it covers the
  // ground, its colours replace the procedural ones (lit the same). A second call
  // replaces the first.
  void SetOrthophoto(const environment::Orthophoto& photo);
  bool HasOrthophoto() const { return photo_texture_ != 0; }

  // Draws the frame into the current framebuffer of `width` x `height` pixels.
  void Draw(const SceneFrame& frame, int width, int height);

 private:
  struct Buffer {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;  // vertices (arrays) or indices (elements)
    math::Vec3 origin_ned_m = math::Vec3::Zero();  // where its coordinates start
  };
  SceneRenderer() = default;
  std::expected<void, Error> Build(const environment::Terrain& terrain);
  void DrawLit(const Buffer& b, const Eigen::Matrix4f& view_projection,
               const math::Vec3& camera_ned, const math::Vec3& origin_ned,
               const math::Quat& rotation, const Eigen::Vector3f& tint, bool indexed);

  GLuint sky_program_ = 0, lit_program_ = 0, line_program_ = 0, cloud_program_ = 0;
  GLuint empty_vao_ = 0;
  Buffer terrain_;
  bool flat_ = true;
  double flat_height_m_ = 0.0;
  double flat_spacing_m_ = 1000.0;
  Buffer runways_;
  Buffer lines_;
  std::map<std::string, Buffer> meshes_;
  struct MovingPart {
    Buffer buffer;
    math::Vec3 pivot_body_m = math::Vec3::Zero();
    math::Vec3 axis_body = math::Vec3::UnitY();
  };
  std::map<std::string, std::vector<MovingPart>> moving_parts_;
  GLuint photo_texture_ = 0;
  static constexpr int kCloudTileTexels = 512;
  GLuint cloud_texture_ = 0;  // the cloud pattern's tile (cloud_deck.h)
  // The texture's extent: its first texel's corner (north, east) and 1 / its size (m).
  Eigen::Vector4f photo_area_ = Eigen::Vector4f::Zero();
};

}  // namespace sortie::station
