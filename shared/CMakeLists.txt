# sortie_core: the simulation core. No I/O in the step, no threads, no clocks, no
# sockets; depends only on the standard library, Eigen and GeographicLib.

sortie_embed_files(sortie_f16_data
  NAMESPACE sortie::aircraft
  FUNCTION EmbeddedF16DataFiles
  HEADER shared/aircraft/f16/f16_data.h
  FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/cx.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/cz.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/cm.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/cl.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/cn.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/dlda.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/dldr.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/dnda.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/dndr.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/damping.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/thrust_idle.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/thrust_mil.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/thrust_max.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/mass_properties.csv
    ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/f16/data/model_constants.csv)
target_link_libraries(sortie_f16_data PRIVATE Eigen3::Eigen)

# The target meshes (shared/geometry/meshes/README.md), written by generate.py there.
sortie_embed_files(sortie_target_meshes
  NAMESPACE sortie::geometry
  FUNCTION EmbeddedTargetMeshFiles
  HEADER shared/geometry/target_meshes.h
  FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry/meshes/truck.obj
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry/meshes/tank.obj
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry/meshes/container.obj
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry/meshes/banner.obj
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry/meshes/drone.obj
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry/meshes/f16.obj
    ${CMAKE_CURRENT_SOURCE_DIR}/geometry/meshes/c172.obj)
target_link_libraries(sortie_target_meshes PRIVATE Eigen3::Eigen)

add_library(sortie_core STATIC
  common/fault.cc
  math/rotation.cc
  geodesy/range_origin.cc
  atmosphere/us_standard_1976.cc
  tables/csv_table.cc
  dynamics/rigid_body.cc
  dynamics/flight_path.cc
  aircraft/f16/f16_data.cc
  aircraft/f16/f16_model.cc
  aircraft/f16/f16_engine.cc
  aircraft/f16/f16_aero.cc
  aircraft/f16/f16_step.cc
  aircraft/f16/f16_textbook.cc
  aircraft/f16/f16_trim.cc
  aircraft/f16/f16_allocation.cc
  aircraft/f16/f16_flight_control.cc
  weapons/gun.cc
  weapons/ballistics.cc
  weapons/ballistics_avx2.cc
  weapons/gun_sight.cc
  control/stick_shaping.cc
  control/rate_loop.cc
  control/actuator.cc
  control/pilot_controls.cc
  geometry/mesh.cc
  geometry/segment_triangle.cc
  geometry/bvh.cc
  geometry/target_meshes.cc
  environment/terrain.cc
  environment/runway_spec.cc
  environment/wind.cc
  vehicle/vehicle.cc
  vehicle/f16/f16_vehicle.cc
  vehicle/c172/c172_vehicle.cc)
target_include_directories(sortie_core PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sortie_core PUBLIC Eigen3::Eigen PkgConfig::GeographicLib
                                  PRIVATE sortie_f16_data sortie_target_meshes
                                          tinyobjloader::tinyobjloader_double)

# The Cessna 172 (shared/aircraft/c172/README.md): its data files compiled in, and its
# sources, in one block of their own.
set(sortie_c172_data_dir ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/c172/data)
sortie_embed_files(sortie_c172_data
  NAMESPACE sortie::aircraft
  FUNCTION EmbeddedC172DataFiles
  HEADER shared/aircraft/c172/c172_data.h
  FILES
    ${sortie_c172_data_dir}/coefficients.csv
    ${sortie_c172_data_dir}/structure_points.csv
    ${sortie_c172_data_dir}/c172p_CLwbh.csv
    ${sortie_c172_data_dir}/c172p_CLDf.csv
    ${sortie_c172_data_dir}/c172p_CDwbh.csv
    ${sortie_c172_data_dir}/c172p_CDDf.csv
    ${sortie_c172_data_dir}/c172p_CYb.csv
    ${sortie_c172_data_dir}/c172p_CYp.csv
    ${sortie_c172_data_dir}/c172p_CYr.csv
    ${sortie_c172_data_dir}/c172p_Clb.csv
    ${sortie_c172_data_dir}/c172p_Clr.csv
    ${sortie_c172_data_dir}/c172p_Cmdf.csv
    ${sortie_c172_data_dir}/c172p_Cnb.csv
    ${sortie_c172_data_dir}/c172p_kCLge.csv
    ${sortie_c172_data_dir}/c172p_kCDge.csv
    ${sortie_c172_data_dir}/naca640_2blade_C_THRUST.csv
    ${sortie_c172_data_dir}/naca640_2blade_C_POWER.csv
    ${sortie_c172_data_dir}/prop_75in2f_CT_MACH.csv
    ${sortie_c172_data_dir}/prop_75in2f_CP_MACH.csv)
target_link_libraries(sortie_c172_data PRIVATE Eigen3::Eigen)
target_sources(sortie_core PRIVATE
  aircraft/c172/c172_data.cc
  aircraft/c172/c172_model.cc
  aircraft/c172/c172_engine.cc
  aircraft/c172/c172_aero.cc
  aircraft/c172/c172_gear.cc
  aircraft/c172/c172_step.cc
  aircraft/c172/c172_flight_control.cc
  aircraft/c172/c172_trim.cc
  aircraft/c172/c172_performance.cc)
target_link_libraries(sortie_core PRIVATE sortie_c172_data)

# Every other vehicle type brings its own build file, shared/aircraft/<type>/sources.cmake
# (its data embedded, its sources and its vehicle adapter added to sortie_core), so a new
# type needs no line here.
file(GLOB sortie_vehicle_type_builds CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/aircraft/*/sources.cmake)
foreach(build IN LISTS sortie_vehicle_type_builds)
  include(${build})
endforeach()

add_subdirectory(wire)
# Motion platforms: cueing and kinematics (shared/motion/README.md).
add_subdirectory(motion)
add_subdirectory(tools)
# DEM loading through GDAL: I/O, so beside sortie_core, never inside it.
add_subdirectory(environment/dem)
