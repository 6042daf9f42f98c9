#include "shared/geometry/target_meshes.h"

#include <array>
#include <string>

namespace sortie::geometry {
namespace {

constexpr std::array<std::string_view, 7> kNames = {"truck", "tank", "container", "banner",
                                                     "drone", "f16",  "c172"};

}  // namespace

std::span<const std::string_view> TargetMeshNames() { return kNames; }

std::expected<TriangleMesh, Error> LoadTargetMesh(std::string_view name) {
  bool known = false;
  std::string listing;
  for (const std::string_view known_name : kNames) {
    known = known || known_name == name;
    listing += (listing.empty() ? "" : ", ") + std::string(known_name);
  }
  if (!known)
    return std::unexpected(Error{"unknown target mesh '" + std::string(name) + "' (known: " +
                                 listing + ")"});
  const std::string file_name = std::string(name) + ".obj";
  for (const EmbeddedFile& file : EmbeddedTargetMeshFiles())
    if (file.name == file_name) return TriangleMesh::FromObj(std::string(name), file.text, file_name);
  return std::unexpected(Error{file_name + ": not among the embedded target mesh files"});
}

}  // namespace sortie::geometry
