# Tests of the client side (client/): the link against the real sortie-server (started
# as a child process on a free port, see support/server_process.h) and against fake
# servers that misbehave, the bot's patterns, and sortie-ctl and sortie-bot end to end.
# Included from tests/CMakeLists.txt.

sortie_add_test(client_test
  SOURCES
    client/link/histogram_test.cc
    client/link/endpoint_test.cc
    client/link/link_test.cc
    client/link/link_fault_test.cc
    client/link/prediction_link_test.cc
    client/bot/pattern_test.cc
    client/bot/bot_test.cc
    client/ctl/ctl_test.cc
  LIBS sortie_link sortie_client_view sortie_bot_cli
  LABELS integration)
target_compile_definitions(client_test PRIVATE
  SORTIE_SERVER_PATH="$<TARGET_FILE:sortie-server>"
  SORTIE_BOT_PATH="$<TARGET_FILE:sortie-bot>"
  SORTIE_CTL_PATH="$<TARGET_FILE:sortie-ctl>")
add_dependencies(client_test sortie-server sortie-bot sortie-ctl)

# The bots' circuit flown by a C172 in the range's World (no sockets: the World's own
# samples in, inputs out), in still air and in wind.
sortie_add_test(bot_flight_test
  SOURCES client/bot/circuit_test.cc client/bot/strafe_wind_test.cc
  LIBS sortie_range sortie_bot_cli)

# The station's world view over a World's snapshots and the own aircraft's prediction
# against the World over a simulated network (no sockets, no wall clock), and the state
# packing the prediction rests on.
sortie_add_test(prediction_test
  SOURCES client/link/own_prediction_test.cc client/link/world_view_test.cc client/station/frame_builder_test.cc
  LIBS sortie_client_view sortie_server_net sortie_station_frame)

# The station's rendering in a real offscreen OpenGL context (SDL's offscreen driver on
# Mesa's llvmpipe; no display), and the sun's position.
sortie_add_test(station_render_test
  SOURCES client/station/render_test.cc client/station/sound_test.cc support/no_dlclose.cc
  LIBS sortie_station_view)

# sortie-station headless against the real server with bots: join, frames, screenshot,
# a stopped server shown as lost while frames go on, an unreachable server.
sortie_add_test(station_test
  SOURCES client/station/station_test.cc
  LIBS sortie_link
  LABELS integration)
target_compile_definitions(station_test PRIVATE
  SORTIE_SERVER_PATH="$<TARGET_FILE:sortie-server>"
  SORTIE_BOT_PATH="$<TARGET_FILE:sortie-bot>"
  SORTIE_STATION_PATH="$<TARGET_FILE:sortie-station>"
  SORTIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(station_test sortie-server sortie-bot sortie-station)

# The station's input: axis shaping, mapping files, SDL's virtual joystick.
sortie_add_test(station_input_test
  SOURCES client/station/input_test.cc
  LIBS sortie_station_input sortie_wire)

# The station's frame time (on demand; docs/PERFORMANCE.md).
sortie_add_benchmark(sortie_station_bench SOURCES bench/station_frame_bench.cc support/no_dlclose.cc
                     LIBS sortie_station_view benchmark::benchmark)
