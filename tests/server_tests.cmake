# Tests of the wire codecs, the World, sessions and the server's simulation side.
# Included from tests/CMakeLists.txt.

sortie_add_test(wire_test
  SOURCES
    shared/wire/framing_test.cc
    shared/wire/entity_codec_test.cc
    shared/wire/event_codec_test.cc
    shared/wire/pilot_input_codec_test.cc
  LIBS sortie_wire)

sortie_add_test(range_test
  SOURCES
    server/range/world_test.cc
    server/range/gunnery_test.cc
    server/range/round_sieve_test.cc
    server/range/ground_ceiling_test.cc
    server/range/terrain_world_test.cc
    server/range/session_test.cc
    shared/vehicle/vehicle_seam_test.cc
    server/net/simulation_test.cc
    server/net/server_config_test.cc
    server/net/export_test.cc
    server/net/tacview_host_test.cc
  LIBS sortie_server_net sortie_bot_cli sortie_ctl_export PkgConfig::libzip sortie_dem)
# terrain_world_test.cc flies the World over the synthetic DEM (loaded through sortie_dem).
target_compile_definitions(range_test PRIVATE SORTIE_TERRAIN_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/terrain")

# The real server binary on loopback (and sortie-bot for the twenty-bot run).
sortie_add_test(server_integration_test
  SOURCES server/net/server_integration_test.cc
  LIBS sortie_server_net sortie_db
  LABELS integration)
target_compile_definitions(server_integration_test PRIVATE
  SORTIE_SERVER_PATH="$<TARGET_FILE:sortie-server>"
  SORTIE_BOT_PATH="$<TARGET_FILE:sortie-bot>"
  SORTIE_TERRAIN_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/terrain")
add_dependencies(server_integration_test sortie-server sortie-bot)

# The weapons phase's speed: built with everything, run on demand (never by ctest).
#   build/release/bin/sortie_weapons_bench
# (Its terrain runs load the synthetic DEM through sortie_dem.)
sortie_add_benchmark(sortie_weapons_bench SOURCES bench/weapons_bench.cc LIBS sortie_range sortie_dem benchmark::benchmark)
if(TARGET sortie_weapons_bench)
  target_compile_definitions(sortie_weapons_bench PRIVATE
    SORTIE_TERRAIN_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/terrain")
endif()
