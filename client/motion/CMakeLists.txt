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

# ---- The loop: the platform file read whole, the feed of the followed aircraft from the
# session link, and the update loop (cueing, limits, output) on its own thread.
add_library(sortie_motion_loop STATIC platform_config.cc motion_feed.cc motion_loop.cc)
target_link_libraries(sortie_motion_loop
  PUBLIC sortie_motion_config sortie_motion_drivers sortie_motion_cueing sortie_link
  PRIVATE spdlog::spdlog)

# sortie-motion: a platform on its own computer, following one aircraft as an observer.
add_executable(sortie-motion main.cc)
target_link_libraries(sortie-motion PRIVATE sortie_motion_loop CLI11::CLI11)
