# GoogleTest suite: every tests/test_*.cpp joins one executable; ctest sees each test.
file(GLOB SCM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(scm_tests ${SCM_TEST_SOURCES})
target_link_libraries(scm_tests PRIVATE scm GTest::gtest_main GTest::gmock OpenVDB::openvdb)
if(SCM_HAVE_MUJOCO)
  target_link_libraries(scm_tests PRIVATE scm_mujoco)
endif()
target_compile_definitions(scm_tests PRIVATE
  SCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SCM_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_compile_options(scm_tests PRIVATE ${SCM_WARNINGS})
include(GoogleTest)
gtest_discover_tests(scm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Command-line checks: bad inputs and the bevameter scene's contract (1 vs 2 threads).
add_test(NAME cli.bad_inputs
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.sh $<TARGET_FILE:scm_cli> ${CMAKE_CURRENT_BINARY_DIR})
# The table of refused inputs by category (tests/cli/bad_inputs.py: ~300 cases, ~35 s).
add_test(NAME cli.bad_inputs_table
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_inputs.py $<TARGET_FILE:scm_cli> ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.bevameter_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bevameter_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.press_scenes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/press_scenes.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.wheel_rut_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/wheel_rut_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.wheel_rig_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/wheel_rig_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.rover_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/rover_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.steering_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/steering_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.soil_map_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/soil_map_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.throughput_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/throughput_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.mesh_segments_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mesh_segments_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.extremes
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/extremes.py $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME cli.trust_warnings
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/trust_warnings.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.bad_inputs cli.bad_inputs_table cli.bevameter_contract cli.press_scenes cli.wheel_rut_contract
  cli.wheel_rig_contract cli.rover_contract cli.steering_contract cli.throughput_contract cli.trust_warnings cli.extremes
  PROPERTIES TIMEOUT 600)

# The MuJoCo-driven rover (only in a build with MuJoCo): its contract, two slips against the
# tethered twin, 1 vs 2 threads, the hill and the turn (~2 minutes on 2 cores); and the whole
# slip sweep against the tethered twin, label `long` (~4 minutes).
if(SCM_HAVE_MUJOCO)
  add_test(NAME cli.mujoco_rover_contract
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mujoco_rover_contract.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cli.mujoco_rover_contract PROPERTIES TIMEOUT 900)
  add_test(NAME long.mujoco_rover_sweep
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/mujoco_rover.py --scm $<TARGET_FILE:scm_cli>
            --out ${CMAKE_CURRENT_BINARY_DIR}/mujoco_rover_sweep --check 0.05)
  set_tests_properties(long.mujoco_rover_sweep PROPERTIES LABELS long TIMEOUT 3600)
endif()

# The traverse scenes in full: label `long` (left out of scripts/test.sh; run them with
# `ctest --test-dir build -L long`). About 1 and 10 minutes on 2 cores.
foreach(scene rover-traverse-100m rover-traverse-1km)
  add_test(NAME long.${scene}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/traverse_long.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR} ${scene})
  set_tests_properties(long.${scene} PROPERTIES LABELS long TIMEOUT 7200)
endforeach()
# The Bekker wheel's convergence in grid spacing x time step (scripts/convergence.py), ~5 minutes.
add_test(NAME long.convergence
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/convergence_check.sh $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(long.convergence PROPERTIES LABELS long TIMEOUT 3600)
# The speed/accuracy trade's generator (scripts/tradeoffs.py, ~4 minutes), into the build folder.
add_test(NAME long.tradeoffs
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/tradeoffs.py --scm $<TARGET_FILE:scm_cli>
          --out ${CMAKE_CURRENT_BINARY_DIR}/tradeoffs --doc ${CMAKE_CURRENT_BINARY_DIR}/tradeoffs/tradeoffs.md)
set_tests_properties(long.tradeoffs PROPERTIES LABELS long TIMEOUT 3600)
# The stability matrix's slow corners (a 1 mm grid, dt 1e-5 s), beside its quick cases.
add_test(NAME long.extremes
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/extremes.py $<TARGET_FILE:scm_cli> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/long --long)
set_tests_properties(long.extremes PROPERTIES LABELS long TIMEOUT 3600)

# The fuzzers for 10 minutes each (scripts/fuzz.sh builds them with clang in build-fuzz; CI runs
# them for 60 s each).
add_test(NAME long.fuzz COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 600)
set_tests_properties(long.fuzz PROPERTIES LABELS long TIMEOUT 3600)

# The installed package: find_package(scm) -> scm::scm in a separate project.
add_test(NAME install.consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(install.consumer PROPERTIES TIMEOUT 900)
# The Python module (python/, pybind11), tests/python with pytest (~10 s): scm.run_scene against
# summary.json, the command line and 1 vs 2 threads, its errors; scm.sweep on a LocalCluster.
if(TARGET scm_python)
  add_test(NAME python.pytest
    COMMAND ${SCM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SCM_SOURCE_DIR=${PROJECT_SOURCE_DIR};SCM_CLI=$<TARGET_FILE:scm_cli>")
endif()
