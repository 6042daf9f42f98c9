# Tests of the quadrotor (shared/aircraft/quadrotor, shared/vehicle/quadrotor) and its
# benchmark. Included from tests/CMakeLists.txt.

sortie_add_test(quadrotor_test
  SOURCES shared/aircraft/quadrotor/quadrotor_test.cc
  LIBS sortie_core)

# The tick's speed, per vehicle, hovering and on the ground (run on demand).
sortie_add_benchmark(sortie_quadrotor_bench SOURCES bench/quadrotor_tick_bench.cc LIBS sortie_core benchmark::benchmark)
