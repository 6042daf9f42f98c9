# The range's environment: terrain, wind and turbulence, DEM loading, and their
# benchmark. Included from tests/CMakeLists.txt.

sortie_add_test(terrain_test
  SOURCES
    shared/environment/terrain_test.cc
    shared/environment/runway_spec_test.cc
  LIBS sortie_core)

# Terrain queries convert clamped coordinates to int: they must stay defined for NaN and
# huge inputs, a check GCC's -fsanitize=undefined leaves out.
if("undefined" IN_LIST SORTIE_SANITIZERS)
  target_compile_options(terrain_test PRIVATE -fsanitize=float-cast-overflow)
endif()

sortie_add_test(wind_test
  SOURCES shared/environment/wind_test.cc
  LIBS sortie_core)

# DEM loading through GDAL (sortie_dem), against the synthetic DEM in tests/data/terrain
# (deploy/make-synthetic-dem.sh writes it), and orthophotos. The tests write a few
# rasters of their own through GDAL's API.
sortie_add_test(dem_loader_test
  SOURCES shared/environment/dem_loader_test.cc shared/environment/orthophoto_test.cc
  LIBS sortie_dem GDAL::GDAL)
target_compile_definitions(dem_loader_test PRIVATE
  SORTIE_TERRAIN_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/terrain")

# Built with everything, run on demand (never by ctest):
#   build/release/bin/sortie_environment_bench
sortie_add_benchmark(sortie_environment_bench SOURCES bench/environment_bench.cc LIBS sortie_dem benchmark::benchmark)
if(TARGET sortie_environment_bench)
  target_compile_definitions(sortie_environment_bench PRIVATE
    SORTIE_TERRAIN_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/terrain")
endif()
