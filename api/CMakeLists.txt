# scm_api: the stable C++ API (#include <scm/scm.hpp>): a Simulation over the engine and io.
add_library(scm_api STATIC simulation.cpp)
target_include_directories(scm_api PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(scm_api PUBLIC scm_io)
target_compile_options(scm_api PRIVATE ${SCM_WARNINGS})
install(FILES scm/scm.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/scm)
