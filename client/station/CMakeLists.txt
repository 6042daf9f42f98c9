# sortie_station_view: the station's rendering (window and GL context, camera, sky and
# terrain and meshes, tracers, HUD and instruments, the sun's position) and its sound, a
# library so that the render tests draw known states into the same offscreen context as
# the program.
# The aircraft's display meshes (the body and the moving surfaces) and their hinge
# tables, generated beside the target meshes (shared/geometry/meshes/generate.py).
sortie_embed_files(sortie_display_meshes
  NAMESPACE sortie::station
  FUNCTION EmbeddedDisplayMeshFiles
  HEADER client/station/display_mesh_files.h
  FILES
    ${PROJECT_SOURCE_DIR}/shared/geometry/meshes/f16_display.obj
    ${PROJECT_SOURCE_DIR}/shared/geometry/meshes/f16_display.hinges
    ${PROJECT_SOURCE_DIR}/shared/geometry/meshes/c172_display.obj
    ${PROJECT_SOURCE_DIR}/shared/geometry/meshes/c172_display.hinges)

add_library(sortie_station_view STATIC
  gl_window.cc
  camera.cc
  sun_position.cc
  scene_renderer.cc
  hud.cc
  overlay.cc
  sound.cc
  tracers.cc
  cloud_deck.cc
  display_model.cc)
target_link_libraries(sortie_station_view PUBLIC sortie_core PkgConfig::SDL2 PkgConfig::epoxy PkgConfig::imgui
                      PkgConfig::stb PRIVATE sortie_display_meshes)

# The station's input devices (SDL joystick and controller, keyboard) and its axis shaping.
add_library(sortie_station_input STATIC axis_shaping.cc station_input.cc)
target_link_libraries(sortie_station_input PUBLIC sortie_core PkgConfig::SDL2 PRIVATE spdlog::spdlog tomlplusplus::tomlplusplus)

# sortie-station: the program (link thread, input timer, render loop).
# From the world view to a frame (scene, instruments, gunsight, sound state): no GL
# needed, so its tests build frames without a window.
add_library(sortie_station_frame STATIC frame_builder.cc)
target_link_libraries(sortie_station_frame PUBLIC sortie_station_view sortie_client_view)

add_executable(sortie-station main.cc station.cc)
target_link_libraries(sortie-station PRIVATE sortie_station_frame sortie_station_input sortie_dem sortie_motion_loop
                      CLI11::CLI11)
# Under the sanitizers, keep Mesa's driver loaded to the end (tests/support/no_dlclose.cc
# says why), so that a station run by the tests exits with a clean leak report.
if(SORTIE_SANITIZERS)
  target_sources(sortie-station PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/no_dlclose.cc)
endif()
