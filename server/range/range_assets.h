// What every World on a server shares, built once at start and immutable after: every
// registered vehicle type's model, collision mesh and gun, the ballistics of the range's
// cannon round, and the mesh library (target meshes and the vehicles' collision meshes,
// each with its BVH). Any thread may read it; it must outlive every World and session
// that uses it.
#pragma once

#include <expected>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "server/range/target.h"
#include "shared/common/error.h"
#include "shared/vehicle/registry.h"
#include "shared/weapons/ballistics.h"
#include "shared/weapons/gun.h"

namespace sortie::range {

// A mesh in the library: what to test rounds against and how targets made of it are
// placed.
struct LibraryMesh {
  std::string name;
  TargetModel model;
  bool on_ground = false;  // a ground vehicle or object: placed on the terrain
  // How the debrief names and tags a target of this mesh in Tacview.
  std::string display_name;  // "Truck"
  std::string acmi_type;     // "Ground+Vehicle"
};

class RangeAssets {
 public:
  // Every registered vehicle type's model, the built-in meshes (shared/geometry/meshes),
  // plus every *.obj in `extra_mesh_directory` if not empty (a range's own target
  // models; the file name without .obj is the mesh name, a name starting "ground-"
  // sits on the terrain). Fails with the file and what is wrong for a malformed or
  // unreadable OBJ or a name taken, with the type for a model that does not load or a
  // collision mesh that is missing, and if armed types fire different rounds (the
  // weapons phase flies one).
  static std::expected<std::unique_ptr<const RangeAssets>, Error> Load(
      const std::filesystem::path& extra_mesh_directory = {});

  const vehicle::VehicleModels& Vehicles() const { return vehicles_; }
  // A type's collision mesh (for air-to-air gunnery), frame at its c.g.
  const TargetModel& CollisionMesh(vehicle::VehicleTypeIndex type) const { return collision_[type]; }
  // A type's gun, or null if it carries none.
  const weapons::GunType* Gun(vehicle::VehicleTypeIndex type) const { return guns_[type]; }
  // The range's cannon round: the gun whose rounds the weapons phase flies, and their
  // ballistics (standard gravity, drag). Every armed type fires this round.
  const weapons::GunType& RoundGun() const { return round_gun_; }
  const weapons::Ballistics& RoundBallistics() const { return *round_ballistics_; }

  // A mesh by name, or an error naming the known ones.
  std::expected<const LibraryMesh*, Error> FindMesh(std::string_view name) const;
  std::vector<std::string> MeshNames() const;

  RangeAssets(const RangeAssets&) = delete;
  RangeAssets& operator=(const RangeAssets&) = delete;
  ~RangeAssets();

 private:
  explicit RangeAssets(vehicle::VehicleModels vehicles) : vehicles_(std::move(vehicles)) {}
  std::expected<void, Error> Add(geometry::TriangleMesh mesh, bool on_ground, std::string display_name,
                                 std::string acmi_type);

  vehicle::VehicleModels vehicles_;
  std::array<TargetModel, vehicle::kVehicleTypeCount> collision_{};
  std::array<const weapons::GunType*, vehicle::kVehicleTypeCount> guns_{};
  weapons::GunType round_gun_;
  std::unique_ptr<const weapons::Ballistics> round_ballistics_;
  // Owned meshes and BVHs, at stable addresses (TargetModel points into them).
  std::vector<std::unique_ptr<const geometry::TriangleMesh>> meshes_;
  std::vector<std::unique_ptr<const geometry::MeshBvh>> bvhs_;
  std::vector<LibraryMesh> library_;  // sorted by name
};

}  // namespace sortie::range
