# The test suite mirrors the source tree; one GoogleTest executable per component.

sortie_add_test(math_test
  SOURCES
    shared/math/rotation_test.cc
    shared/math/newton_test.cc
    shared/math/units_test.cc
  LIBS sortie_core)

sortie_add_test(geodesy_test
  SOURCES shared/geodesy/range_origin_test.cc
  LIBS sortie_core)

sortie_add_test(atmosphere_test
  SOURCES
    shared/atmosphere/us_standard_1976_test.cc
    shared/atmosphere/tp1538_test.cc
  LIBS sortie_core)

sortie_add_test(tables_test
  SOURCES
    shared/tables/lookup_test.cc
    shared/tables/csv_table_test.cc
  LIBS sortie_core)
# The look-up's float-to-int conversion must stay defined for NaN and huge inputs;
# GCC's -fsanitize=undefined leaves that check out, so ask for it here.
if("undefined" IN_LIST SORTIE_SANITIZERS)
  target_compile_options(tables_test PRIVATE -fsanitize=float-cast-overflow)
endif()

# Every header compiles on its own (part of the default build). One preset checking
# is enough, the sanitizers change nothing there: the dev preset turns it off.
option(SORTIE_HEADER_CHECK "Compile every header on its own" ON)
if(SORTIE_HEADER_CHECK)
  include("${CMAKE_CURRENT_LIST_DIR}/HeaderCheck.cmake")
endif()

# The flight model, dynamics, tools and benchmarks.
include(${CMAKE_CURRENT_SOURCE_DIR}/flight_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/control_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/db_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/server_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/client_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/weapons_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/geometry_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/c172_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/quadrotor_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/environment_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/motion_tests.cmake)
