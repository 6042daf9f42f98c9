# Tests of the Cessna 172 model (shared/aircraft/c172) and its benchmark. Included from
# tests/CMakeLists.txt.

sortie_add_test(c172_test
  SOURCES
    shared/aircraft/c172/c172_data_test.cc
    shared/aircraft/c172/c172_step_test.cc
    shared/aircraft/c172/c172_gear_test.cc
    shared/aircraft/c172/c172_flight_control_test.cc
    shared/aircraft/c172/c172_trim_test.cc
    shared/aircraft/c172/c172_performance_test.cc
    shared/aircraft/c172/c172_flight_test.cc
  LIBS sortie_core)

# The tick's speed, per aircraft, on the ground and in flight (run on demand).
sortie_add_benchmark(sortie_c172_bench SOURCES bench/c172_tick_bench.cc LIBS sortie_core benchmark::benchmark)

# sortie-sim's performance command (shared/tools/sim/c172_performance_command.cc), run as
# the real binary.
sortie_add_test(c172_sim_cli_test
  SOURCES shared/tools/sim/c172_performance_command_test.cc
  LIBS sortie_core)
target_compile_definitions(c172_sim_cli_test PRIVATE SORTIE_SIM_PATH="$<TARGET_FILE:sortie-sim>")
add_dependencies(c172_sim_cli_test sortie-sim)
