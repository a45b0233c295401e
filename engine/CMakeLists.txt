# The model, its state and the step; uses kernels, knows no file format.
add_library(scm_engine STATIC
  base_surface.cpp
  body_model.cpp
  errors.cpp
  height_field.cpp
  mesh.cpp
  mesh_generators.cpp
  model.cpp
  stage_contact.cpp
  stage_displacement.cpp
  stage_erosion.cpp
  stage_footprint.cpp
  stage_kinematics.cpp
  step.cpp
  soil.cpp
  soil_map.cpp
  terrain.cpp)
target_include_directories(scm_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/scm>)
target_link_libraries(scm_engine PUBLIC scm_kernels PRIVATE OpenVDB::openvdb)
target_compile_options(scm_engine PRIVATE ${SCM_WARNINGS})
