# The quadrotor (shared/aircraft/quadrotor/README.md): its data compiled in, and its
# sources and its vehicle adapter added to sortie_core. Included by shared/CMakeLists.txt,
# which includes every shared/aircraft/<type>/sources.cmake, so the type needs no line
# there.
sortie_embed_files(sortie_quadrotor_data
  NAMESPACE sortie::aircraft
  FUNCTION EmbeddedQuadrotorDataFiles
  HEADER shared/aircraft/quadrotor/quadrotor_model.h
  FILES ${CMAKE_CURRENT_LIST_DIR}/data/parameters.csv)
target_link_libraries(sortie_quadrotor_data PRIVATE Eigen3::Eigen)
target_sources(sortie_core PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/quadrotor_model.cc
  ${CMAKE_CURRENT_LIST_DIR}/quadrotor_step.cc
  ${CMAKE_CURRENT_LIST_DIR}/quadrotor_flight_control.cc
  ${CMAKE_CURRENT_LIST_DIR}/../../vehicle/quadrotor/quadrotor_vehicle.cc)
target_link_libraries(sortie_core PRIVATE sortie_quadrotor_data)
