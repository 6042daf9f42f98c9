// An aircraft as the station draws it: its display mesh split into the body and the
// moving surfaces (one OBJ group each), every moving part with its hinge (a pivot and
// an axis in body axes) and the effectors whose weighted sum is its angle, from the
// hinge table beside the mesh (shared/geometry/meshes/README.md gives the convention).
// Loaded once at start-up, then immutable; any thread may read one.
#pragma once

#include <expected>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "shared/common/error.h"
#include "shared/geometry/mesh.h"
#include "shared/math/types.h"

namespace sortie::station {

struct DisplayPart {
  std::string name;  // the OBJ group: "body", "stabilator_left", "rudder", ...
  geometry::TriangleMesh mesh;
  // Moving parts only (all but the first, the body): the hinge, right-handed about
  // axis_body through pivot_body_m by the sum of gain x effector (rad).
  math::Vec3 pivot_body_m = math::Vec3::Zero();
  math::Vec3 axis_body = math::Vec3::UnitY();  // unit
  struct Term {
    std::string effector;  // a name of VehicleInfo::effectors, e.g. "elevator_rad"
    double gain = 1.0;
  };
  std::vector<Term> terms;
};

struct DisplayModel {
  std::string name;
  std::vector<DisplayPart> parts;  // the body first, then the moving parts
};

// The display models shipped: "f16", "c172" (the types' display_mesh names).
std::span<const std::string_view> DisplayModelNames();

// Loads a shipped display model. Fails naming the model for an unknown name, and
// naming the file and line for anything ParseDisplayModel rejects.
std::expected<DisplayModel, Error> LoadDisplayModel(std::string_view name);

// Parses a display mesh (OBJ text with `v`, `f` with positive indices, `g` groups,
// `o` and comments only; the first group is the body) and its hinge table (lines
// "part px py pz ax ay az effector*gain ..."; '#' comments). Fails with
// "<file>:<line>: <what>" for another statement, a bad number or term, a zero axis, a
// hinge for a part that is not a group, and "<file>: ..." for a moving part without a
// hinge or a group without triangles.
std::expected<DisplayModel, Error> ParseDisplayModel(std::string name, std::string_view obj_text,
                                                     std::string_view obj_file,
                                                     std::string_view hinge_text,
                                                     std::string_view hinge_file);

// Each moving part's angle (rad), in parts' order from the second part on, for an
// entity whose effectors are `names` with `values` (the first values.size() of the
// names count; an effector the entity lacks contributes nothing). `out` has at least
// parts.size() - 1 entries; the rest are left alone.
void PartAngles(const DisplayModel& model, std::span<const std::string_view> names,
                std::span<const double> values, std::span<float> out);

}  // namespace sortie::station
