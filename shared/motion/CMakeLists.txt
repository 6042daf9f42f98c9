# Motion platforms, without I/O (the drivers and the loop are in client/motion/): what a
# platform's geometry lets it do (kinematics) and what to ask of it (cueing). Both are
# deterministic and allocate nothing per update.

# ---- Kinematics: poses to actuator values, reachability, actuator limits.
add_library(sortie_motion_kinematics STATIC
  platform_geometry.cc
  platform_kinematics.cc
  actuator_limiter.cc)
target_link_libraries(sortie_motion_kinematics PUBLIC sortie_core)

# ---- Cueing: the classical washout, its filters and the special effects, and the
# supervisor that decides how much of the cue may go out (homing, easing to neutral).
add_library(sortie_motion_cueing STATIC washout.cc motion_effects.cc motion_supervisor.cc)
target_link_libraries(sortie_motion_cueing PUBLIC sortie_core)
