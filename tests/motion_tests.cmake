# Tests of the motion platforms: kinematics and cueing (shared/motion/), drivers and the
# loop (client/motion/). Included from tests/CMakeLists.txt.

# The washout's filters against their transfer functions, its channels, the effects, the
# supervisor.
sortie_add_test(motion_cueing_test
  SOURCES shared/motion/washout_test.cc shared/motion/motion_effects_test.cc shared/motion/motion_supervisor_test.cc
  LIBS sortie_motion_cueing)

# Platform kinematics (Stewart linear and rotary, 3-RPS, 2-DOF seat), reachability, the
# actuator limiter, and the geometry's TOML reader.
sortie_add_test(motion_kinematics_test
  SOURCES
    shared/motion/platform_kinematics_test.cc
    shared/motion/actuator_limiter_test.cc
    client/motion/geometry_config_test.cc
  LIBS sortie_motion_kinematics sortie_motion_config)
target_compile_definitions(motion_kinematics_test PRIVATE SORTIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The platform's output: command formats, the serial (through a pseudo-terminal), UDP
# (on 127.0.0.1) and CSV sinks, and the [output] configuration.
sortie_add_test(motion_driver_test
  SOURCES
    client/motion/command_format_test.cc
    client/motion/serial_sink_test.cc
    client/motion/udp_sink_test.cc
    client/motion/csv_sink_test.cc
    client/motion/output_config_test.cc
  LIBS sortie_motion_drivers Boost::headers util)

# The platform file read whole, and the motion loop against a feed the test drives (no
# network; the real CSV sink).
sortie_add_test(motion_loop_test
  SOURCES client/motion/motion_loop_test.cc client/motion/platform_config_test.cc
  LIBS sortie_motion_loop util)
target_compile_definitions(motion_loop_test PRIVATE SORTIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# sortie-motion against the real sortie-server with a bot: SMC3 frames into a
# pseudo-terminal, neutral when the server stops or dies, clear errors at start.
sortie_add_test(sortie_motion_test
  SOURCES client/motion/sortie_motion_test.cc
  LIBS sortie_link util
  LABELS integration)
target_compile_definitions(sortie_motion_test PRIVATE
  SORTIE_SERVER_PATH="$<TARGET_FILE:sortie-server>"
  SORTIE_BOT_PATH="$<TARGET_FILE:sortie-bot>"
  SORTIE_MOTION_PATH="$<TARGET_FILE:sortie-motion>")
add_dependencies(sortie_motion_test sortie-server sortie-bot sortie-motion)

# On demand (docs/PERFORMANCE.md): the latency from a trainee's input to the platform's
# command, through the real server.
sortie_add_benchmark(sortie_motion_latency SOURCES bench/motion_latency.cc LIBS sortie_motion_loop util)
if(TARGET sortie_motion_latency)
  target_compile_definitions(sortie_motion_latency PRIVATE SORTIE_SERVER_PATH="$<TARGET_FILE:sortie-server>")
  add_dependencies(sortie_motion_latency sortie-server)
endif()
# On demand: what one update's parts cost.
sortie_add_benchmark(sortie_motion_bench SOURCES bench/motion_bench.cc LIBS sortie_motion_loop benchmark::benchmark)
if(TARGET sortie_motion_bench)
  target_compile_definitions(sortie_motion_bench PRIVATE SORTIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
