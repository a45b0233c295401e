cmake_minimum_required(VERSION 3.25)
project(scm VERSION 0.1.0 LANGUAGES CXX)

# scm: the DLR Soil Contact Model on Embree, oneTBB and OpenVDB.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SCM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SCM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SCM_BUILD_APPS "Build the scm command line" ON)
option(SCM_BUILD_PYTHON "Build the Python module (pybind11; with the apps)" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer over every scm target (scripts/sanitize.sh
# builds it in build-asan and runs the tests under it; docs/robustness.md).
option(SCM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# libFuzzer harnesses (tests/fuzz) with ASan and UBSan; clang only (scripts/fuzz.sh).
option(SCM_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang)" OFF)
if(SCM_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SCM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Order matters: TBB and embree in CONFIG mode before OpenVDB's module path,
# whose own FindTBB.cmake would otherwise shadow TBB's config package.
find_package(TBB 2021 CONFIG REQUIRED COMPONENTS tbb)
find_package(embree 3 CONFIG REQUIRED)
find_package(Eigen3 3.3 CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(GDAL CONFIG REQUIRED)
# FFTW has no CMake package in Debian 12: pkg-config's imported target (deposition's convolution).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET GLOBAL fftw3)
# MuJoCo (Debian's libmujoco-dev, scripts/setup.sh installs it) drives the mujoco_rover
# scenario; without it scm builds the rest and that scenario says so when asked for.
option(SCM_WITH_MUJOCO "Build the MuJoCo-driven rover when MuJoCo is found" ON)
set(SCM_HAVE_MUJOCO OFF)
if(SCM_WITH_MUJOCO)
  find_package(mujoco CONFIG QUIET)
  if(mujoco_FOUND)
    set(SCM_HAVE_MUJOCO ON)
  else()
    message(STATUS "scm: MuJoCo not found (apt install libmujoco-dev): the mujoco_rover scenario is left out")
  endif()
endif()
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

include(GNUInstallDirs)
set(SCM_WARNINGS -Wall -Wextra -Wno-unused-parameter)

# One library per layer; dependencies point one way: kernels <- engine <- io <- api, apps.
add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(scenarios)
add_subdirectory(io)
add_subdirectory(api)

add_library(scm INTERFACE)
target_link_libraries(scm INTERFACE scm_kernels scm_engine scm_scenarios scm_io scm_api)
add_library(scm::scm ALIAS scm)

if(SCM_BUILD_APPS)
  find_package(CLI11 CONFIG REQUIRED)
  add_subdirectory(apps)
  if(SCM_BUILD_PYTHON)
    add_subdirectory(python)
  endif()
endif()
if(SCM_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
if(SCM_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
if(SCM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# --- install and export: find_package(scm) -> scm::scm ----------------------
install(TARGETS scm scm_kernels scm_engine scm_scenarios scm_io scm_api EXPORT scmTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/scm)
foreach(layer kernels engine scenarios io)
  install(DIRECTORY ${layer}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/scm/${layer}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT scmTargets NAMESPACE scm:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scm)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/scmConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/scmConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scm)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/scmConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/scmConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/scmConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scm)
install(DIRECTORY datasets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/scm/datasets)
