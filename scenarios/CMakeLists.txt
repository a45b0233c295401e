# Scenarios on the engine: prescribed motion, the wheel rig and its slip sweep, the bevameter
# and its identification. Each drives the engine's step; none knows a file format.
add_library(scm_scenarios STATIC
  bevameter.cpp
  identification.cpp
  motion.cpp
  prescribed.cpp
  rig.cpp
  slip_sweep.cpp)
target_include_directories(scm_scenarios PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/scm>)
target_link_libraries(scm_scenarios PUBLIC scm_engine)
target_compile_options(scm_scenarios PRIVATE ${SCM_WARNINGS})

# The MuJoCo-driven rover (Debian's libmujoco-dev): its own library, so that scm builds and
# runs without MuJoCo; SCM_HAVE_MUJOCO tells its users it is there.
if(SCM_HAVE_MUJOCO)
  add_library(scm_mujoco STATIC mujoco_rover.cpp)
  target_link_libraries(scm_mujoco PUBLIC scm_scenarios PRIVATE mujoco::mujoco)
  target_compile_definitions(scm_mujoco PUBLIC SCM_HAVE_MUJOCO)
  target_compile_options(scm_mujoco PRIVATE ${SCM_WARNINGS})
endif()
