# sortie-ctl: the instructor's command line (sessions and aircraft).
add_executable(sortie-ctl main.cc commands.cc)
target_link_libraries(sortie-ctl PRIVATE sortie_link CLI11::CLI11)
