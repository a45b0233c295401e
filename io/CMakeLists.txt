# Reads and writes files into and out of engine types. Every .cpp here is part of scm_io.
file(GLOB SCM_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(scm_io STATIC ${SCM_IO_SOURCES})
target_include_directories(scm_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/scm>)
target_link_libraries(scm_io PUBLIC scm_scenarios nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp PNG::PNG OpenVDB::openvdb GDAL::GDAL)
target_compile_options(scm_io PRIVATE ${SCM_WARNINGS})
