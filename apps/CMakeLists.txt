# scm_app: one scene run from file to output folder (run_scene), shared by the command line
# and the Python module.
add_library(scm_app STATIC run_scene.cpp progress.cpp references.cpp trust.cpp work_estimate.cpp)
target_link_libraries(scm_app PUBLIC scm)
if(SCM_HAVE_MUJOCO)
  target_link_libraries(scm_app PUBLIC scm_mujoco PRIVATE mujoco::mujoco)
endif()
target_include_directories(scm_app PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_definitions(scm_app PRIVATE
  SCM_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  SCM_INSTALLED_SCRIPTS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/scm/scripts")
target_compile_options(scm_app PRIVATE ${SCM_WARNINGS})

add_executable(scm_cli scm.cpp)
set_target_properties(scm_cli PROPERTIES OUTPUT_NAME scm RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(scm_cli PRIVATE scm_app CLI11::CLI11)
target_compile_options(scm_cli PRIVATE ${SCM_WARNINGS})
install(TARGETS scm_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/scm/scripts
  FILES_MATCHING PATTERN "*.py")
