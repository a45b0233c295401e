# Pure data-parallel passes over dense windows: explicit inputs and outputs, no global state.
add_library(scm_kernels STATIC
  centrality.cpp
  contact_forces.cpp
  deposition.cpp
  erosion.cpp
  footprint_columns.cpp
  footprint_wholecell.cpp
  footprint_rays.cpp
  footprint_subcell.cpp
  footprint_traced.cpp
  sidewall.cpp
  marching_squares.cpp
  patches.cpp
  ray_caster.cpp
  surface_mesh.cpp
  vertical_response.cpp)
target_include_directories(scm_kernels PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/scm>)
target_link_libraries(scm_kernels PUBLIC TBB::tbb embree Eigen3::Eigen PRIVATE PkgConfig::FFTW3)
target_compile_options(scm_kernels PRIVATE ${SCM_WARNINGS})
