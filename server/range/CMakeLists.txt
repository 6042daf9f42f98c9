# sortie_range: the World and range sessions, runnable without a network.
add_library(sortie_range STATIC
  world.cc
  spawn.cc
  session.cc
  range_assets.cc
  target.cc
  target_placement.cc
  gun_mount.cc
  scoreboard.cc
  weapons.cc
  round_sieve.cc
  ground_ceiling.cc
  round_sieve_avx2.cc)
# The World knows the core and nothing of the protocol: it uses the wire's core types
# (shared/wire/entity_state.h, event.h), which are header-only and protobuf-free.
target_link_libraries(sortie_range PUBLIC sortie_core)
