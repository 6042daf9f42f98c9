// The aircraft's display meshes and their hinge tables (shared/geometry/meshes/
// NAME_display.obj and NAME_display.hinges), compiled into the station at build time
// (cmake/EmbedFiles.cmake). Static storage; any thread.
#pragma once

#include <span>

#include "shared/common/embedded_file.h"

namespace sortie::station {

std::span<const EmbeddedFile> EmbeddedDisplayMeshFiles();

}  // namespace sortie::station
