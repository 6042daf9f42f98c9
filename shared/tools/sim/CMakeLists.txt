# sortie-sim: trim, check and fly the aircraft models from the command line.
add_library(sortie_sim_cli STATIC
  quantity.cc
  control_schedule.cc
  maneuver.cc
  maneuver_report.cc
  trajectory.cc
  commands.cc
  c172_commands.cc
  c172_performance_command.cc)
target_link_libraries(sortie_sim_cli PUBLIC sortie_core fmt::fmt)

add_executable(sortie-sim main.cc)
target_link_libraries(sortie-sim PRIVATE sortie_sim_cli CLI11::CLI11)
