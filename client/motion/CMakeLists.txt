# The motion platform's side of a station: configuration, output formats and drivers
# (serial, UDP, CSV), and the loop that turns the newest snapshot into commands.

# ---- Configuration: a platform's geometry read from the [platform] table of its file.
add_library(sortie_motion_config STATIC geometry_config.cc)
target_link_libraries(sortie_motion_config PUBLIC sortie_motion_kinematics tomlplusplus::tomlplusplus)

# ---- Drivers: output formats and sinks.
# sortie_motion_drivers: the template-driven command formats (SMC3, AA55, Mini-6DOF,
# FlyPT UDP text, RC-servo pulses), the serial, UDP and CSV sinks, and the [output]
# configuration that picks one (README.md).
add_library(sortie_motion_drivers STATIC
  command_format.cc serial_sink.cc udp_sink.cc csv_sink.cc output_config.cc)
target_link_libraries(sortie_motion_drivers
  PUBLIC sortie_core tomlplusplus::tomlplusplus
  PRIVATE Boost::headers Threads::Threads)
