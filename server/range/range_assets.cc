#include "server/range/range_assets.h"

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>

#include "shared/geometry/bvh.h"
#include "shared/geometry/mesh.h"
#include "shared/geometry/target_meshes.h"
#include "shared/math/units.h"

namespace sortie::range {
namespace {

// The built-in meshes: whether they stand on the ground (the others fly or are towed),
// and how Tacview names and tags them.
struct BuiltInLooks {
  std::string_view mesh;
  bool on_ground;
  std::string_view display_name;
  std::string_view acmi_type;
};
constexpr BuiltInLooks kBuiltIn[] = {
    {"truck", true, "Truck", "Ground+Vehicle"},
    {"tank", true, "Tank", "Ground+Heavy+Armor+Vehicle+Tank"},
    {"container", true, "Shipping container", "Ground+Static+Container"},
    {"banner", false, "Towed banner", "Air+Minor+Decoy"},
    {"drone", false, "Target drone", "Air+Light+FixedWing"},
};

// A built-in target's looks, or a registered vehicle's for its collision mesh (an
// aircraft placed as a target looks like that aircraft); nothing for other meshes.
std::optional<BuiltInLooks> LooksOf(std::string_view mesh) {
  for (const BuiltInLooks& l : kBuiltIn)
    if (l.mesh == mesh) return l;
  for (const vehicle::VehicleInfo& info : vehicle::kVehicleInfos)
    if (info.collision_mesh == mesh) return BuiltInLooks{mesh, false, info.display_name, info.acmi_type};
  return std::nullopt;
}

// Two guns fire the same round if everything the weapons phase uses of it agrees.
bool SameRound(const weapons::GunType& a, const weapons::GunType& b) {
  return a.muzzle_velocity_mps == b.muzzle_velocity_mps && a.projectile_mass_kg == b.projectile_mass_kg &&
         a.projectile_diameter_m == b.projectile_diameter_m && a.max_time_of_flight_s == b.max_time_of_flight_s &&
         a.self_hit_safe_distance_m == b.self_hit_safe_distance_m;
}

constexpr std::string_view kGroundPrefix = "ground-";

std::expected<std::string, Error> ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected(Error{path.string() + ": cannot be read"});
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::unexpected(Error{path.string() + ": read error"});
  return text.str();
}

}  // namespace

RangeAssets::~RangeAssets() = default;

std::expected<void, Error> RangeAssets::Add(geometry::TriangleMesh mesh, bool on_ground, std::string display_name,
                                            std::string acmi_type) {
  const auto at = std::lower_bound(library_.begin(), library_.end(), mesh.Name(),
                                   [](const LibraryMesh& m, const std::string& name) { return m.name < name; });
  if (at != library_.end() && at->name == mesh.Name())
    return std::unexpected(Error{"a mesh named '" + mesh.Name() + "' is already loaded"});
  auto owned = std::make_unique<const geometry::TriangleMesh>(std::move(mesh));
  auto bvh = std::make_unique<const geometry::MeshBvh>(*owned);
  LibraryMesh entry{owned->Name(), MakeTargetModel(*owned, *bvh), on_ground, std::move(display_name),
                    std::move(acmi_type)};
  meshes_.push_back(std::move(owned));
  bvhs_.push_back(std::move(bvh));
  library_.insert(at, std::move(entry));
  return {};
}

std::expected<std::unique_ptr<const RangeAssets>, Error> RangeAssets::Load(const std::filesystem::path& extra) {
  auto vehicles = vehicle::VehicleModels::Load();
  if (!vehicles) return std::unexpected(vehicles.error());
  std::unique_ptr<RangeAssets> assets(new RangeAssets(std::move(*vehicles)));

  for (std::string_view name : geometry::TargetMeshNames()) {
    auto mesh = geometry::LoadTargetMesh(name);
    if (!mesh) return std::unexpected(mesh.error().WithContext("built-in mesh '" + std::string(name) + "'"));
    const std::optional<BuiltInLooks> looks = LooksOf(name);
    if (auto added = assets->Add(std::move(*mesh), looks && looks->on_ground,
                                 std::string(looks ? looks->display_name : name),
                                 std::string(looks ? looks->acmi_type : "Ground+Static+Building"));
        !added)
      return std::unexpected(added.error());
  }
  if (!extra.empty()) {
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(extra, ec))
      if (entry.path().extension() == ".obj") files.push_back(entry.path());
    if (ec) return std::unexpected(Error{extra.string() + ": cannot list the mesh directory: " + ec.message()});
    std::sort(files.begin(), files.end());
    for (const auto& path : files) {
      auto text = ReadFile(path);
      if (!text) return std::unexpected(text.error());
      const std::string name = path.stem().string();
      auto mesh = geometry::TriangleMesh::FromObj(name, *text, path.filename().string());
      if (!mesh) return std::unexpected(mesh.error().WithContext(path.string()));
      // A range's own mesh is named by its file and tagged by where it stands.
      const bool on_ground = name.starts_with(kGroundPrefix);
      if (auto added = assets->Add(std::move(*mesh), on_ground, name, on_ground ? "Ground+Static+Building" : "Air+Minor");
          !added)
        return std::unexpected(added.error().WithContext(path.string()));
    }
  }
  // Every type's collision mesh and gun; one round for every armed type.
  std::optional<Error> error;
  const weapons::GunType* round = nullptr;
  std::string round_type;
  vehicle::ForEachVehicle([&]<class V>() {
    if (error) return;
    constexpr vehicle::VehicleTypeIndex type = vehicle::kVehicleIndex<V>;
    auto mesh = assets->FindMesh(V::kInfo.collision_mesh);
    if (!mesh) {
      error = mesh.error().WithContext(std::string(V::kInfo.name) + " collision mesh");
      return;
    }
    assets->collision_[type] = (*mesh)->model;
    const weapons::GunType* gun = V::Gun(assets->vehicles_.Get<V>());
    assets->guns_[type] = gun;
    if (gun == nullptr) return;
    if (round == nullptr) {
      round = gun;
      round_type = V::kInfo.name;
    } else if (!SameRound(*round, *gun)) {
      error = Error{std::string(V::kInfo.name) + " fires another round than " + round_type +
                    ": the weapons phase flies one kind"};
    }
  });
  if (error) return std::unexpected(*error);
  if (round == nullptr) return std::unexpected(Error{"no registered vehicle type carries a gun"});
  assets->round_gun_ = *round;
  assets->round_ballistics_ = std::make_unique<const weapons::Ballistics>(*round, units::kStandardGravityMps2);
  return std::unique_ptr<const RangeAssets>(std::move(assets));
}

std::expected<const LibraryMesh*, Error> RangeAssets::FindMesh(std::string_view name) const {
  const auto at = std::lower_bound(library_.begin(), library_.end(), name,
                                   [](const LibraryMesh& m, std::string_view n) { return m.name < n; });
  if (at != library_.end() && at->name == name) return &*at;
  std::string known;
  for (const LibraryMesh& m : library_) known += (known.empty() ? "" : ", ") + m.name;
  return std::unexpected(Error{"unknown mesh '" + std::string(name) + "' (known: " + known + ")"});
}

std::vector<std::string> RangeAssets::MeshNames() const {
  std::vector<std::string> names;
  for (const LibraryMesh& m : library_) names.push_back(m.name);
  return names;
}

}  // namespace sortie::range
