# The C++ API's example, built against an installed scm (tests/consumer/run.sh builds it).
cmake_minimum_required(VERSION 3.25)
project(scm_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(scm CONFIG REQUIRED)
add_executable(drive_wheel drive_wheel.cpp)
target_link_libraries(drive_wheel PRIVATE scm::scm)
