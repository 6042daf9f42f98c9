# Tests of the motion platforms: kinematics and cueing (shared/motion/), drivers and the
# loop (client/motion/). Included from tests/CMakeLists.txt.

# The washout's filters against their transfer functions, its channels, the effects.
sortie_add_test(motion_cueing_test
  SOURCES shared/motion/washout_test.cc shared/motion/motion_effects_test.cc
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
