# Warnings, sanitizers and floating-point flags for every Sortie target.
#
# Client and server must build the simulation core with identical floating-point
# behaviour (the world is bit-for-bit deterministic), so fast-math stays off and FMA
# contraction is disabled explicitly rather than left to the target's default.

option(SORTIE_WERROR "Treat warnings as errors" OFF)
set(SORTIE_SANITIZERS "" CACHE STRING "Sanitizers to build with, e.g. address;undefined")

add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-fast-math)
if(SORTIE_WERROR)
  add_compile_options(-Werror)
endif()

if(SORTIE_SANITIZERS)
  list(JOIN SORTIE_SANITIZERS "," sortie_sanitizer_list)
  add_compile_options(-fsanitize=${sortie_sanitizer_list} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${sortie_sanitizer_list})
  # GCC 12 with AddressSanitizer warns falsely inside libstdc++'s <regex> (GCC bug
  # 105616: std::function in the regex automaton "may be used uninitialized"). The
  # optimised presets keep the warning, as errors.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND "address" IN_LIST SORTIE_SANITIZERS)
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# A compiler cache, when the set-up installed one (deploy/packages.txt): rebuilds of an
# unchanged file, in any build folder, come from the cache. A machine without it builds
# the same, only slower.
find_program(SORTIE_CCACHE ccache)
if(SORTIE_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${SORTIE_CCACHE}")
endif()
