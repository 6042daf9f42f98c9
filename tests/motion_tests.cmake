# Tests of the motion platforms: kinematics and cueing (shared/motion/), drivers and the
# loop (client/motion/). Included from tests/CMakeLists.txt.

# The washout's filters against their transfer functions, its channels, the effects.
sortie_add_test(motion_cueing_test
  SOURCES shared/motion/washout_test.cc shared/motion/motion_effects_test.cc
  LIBS sortie_motion_cueing)
