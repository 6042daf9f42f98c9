# sortie_header_check: every public header under shared/ must compile on its own.
#
# For each shared/, server/, client/ and db/ header outside detail/ folders, a translation unit holding nothing but
# `#include "<header>"` is generated into the build tree at configure time and compiled
# into a static library that is part of the default build, so a header that relies on
# its includer for an include (or a declaration) breaks the build. CONFIGURE_DEPENDS
# re-runs the glob at build time, so a new header is checked without re-running CMake.

file(GLOB_RECURSE sortie_checked_headers CONFIGURE_DEPENDS
     RELATIVE "${PROJECT_SOURCE_DIR}"
     "${PROJECT_SOURCE_DIR}/shared/*.h" "${PROJECT_SOURCE_DIR}/server/*.h"
     "${PROJECT_SOURCE_DIR}/client/*.h" "${PROJECT_SOURCE_DIR}/db/*.h")
list(FILTER sortie_checked_headers EXCLUDE REGEX "(^|/)detail/")
list(SORT sortie_checked_headers)

set(sortie_header_check_dir "${CMAKE_CURRENT_BINARY_DIR}/header_check")
set(sortie_header_check_sources "")
foreach(header IN LISTS sortie_checked_headers)
  string(REGEX REPLACE "\\.h$" ".cc" source "${sortie_header_check_dir}/${header}")
  # file(CONFIGURE) rewrites the file only when its content changes, so re-configuring
  # does not recompile every check.
  file(CONFIGURE OUTPUT "${source}" CONTENT "#include \"${header}\"\n" @ONLY)
  list(APPEND sortie_header_check_sources "${source}")
endforeach()

# Drop checks left behind by headers that were deleted or moved.
file(GLOB_RECURSE sortie_stale_checks "${sortie_header_check_dir}/*.cc")
list(REMOVE_ITEM sortie_stale_checks ${sortie_header_check_sources})
if(sortie_stale_checks)
  file(REMOVE ${sortie_stale_checks})
endif()

add_library(sortie_header_check STATIC ${sortie_header_check_sources})
# The component libraries carry the include root and the third-party headers (Eigen,
# GeographicLib, protobuf, Asio, SQLiteCpp, ...).
target_link_libraries(sortie_header_check PRIVATE sortie_core sortie_wire sortie_db sortie_range sortie_server_net
                                                  sortie_link)
