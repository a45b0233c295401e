# A tiny project that uses an installed scm through find_package(scm) -> scm::scm.
cmake_minimum_required(VERSION 3.25)
project(scm_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(scm CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE scm::scm)
