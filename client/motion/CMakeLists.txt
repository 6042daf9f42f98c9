# The motion platform's side of a station: configuration, output formats and drivers
# (serial, UDP, CSV), and the loop that turns the newest snapshot into commands.

# ---- Configuration: a platform's geometry read from the [platform] table of its file.
add_library(sortie_motion_config STATIC geometry_config.cc)
target_link_libraries(sortie_motion_config PUBLIC sortie_motion_kinematics tomlplusplus::tomlplusplus)

# ---- Drivers: output formats and sinks.
