# Tests of the flight-control building blocks: stick shaping, actuators, the rate loop
# and the F-16's control allocation. Included from tests/CMakeLists.txt.

sortie_add_test(control_test
  SOURCES
    shared/control/stick_shaping_test.cc
    shared/control/actuator_test.cc
    shared/control/rate_loop_test.cc
    shared/aircraft/f16/f16_allocation_test.cc
  LIBS sortie_core)
