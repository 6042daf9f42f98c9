# sortie_station_view: the station's rendering (window and GL context, camera, sky and
# terrain and meshes, HUD and instruments, the sun's position), a library so that the
# render tests draw known states into the same offscreen context as the program.
add_library(sortie_station_view STATIC
  gl_window.cc
  camera.cc
  sun_position.cc
  scene_renderer.cc
  hud.cc
  overlay.cc)
target_link_libraries(sortie_station_view PUBLIC sortie_core PkgConfig::SDL2 PkgConfig::epoxy PkgConfig::imgui
                      PkgConfig::stb)
