# The Python module: build/python/scm (import with PYTHONPATH=build/python), installed into
# this Python's dist-packages under the install prefix. Needs Debian's pybind11-dev.
# Debian's Python by default: its packages (pytest, numpy, matplotlib, dask) are what the
# set-up installs, whatever other python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(NOT pybind11_FOUND OR NOT Python3_FOUND)
  message(STATUS "scm: pybind11 or the Python headers not found: no Python module (apt install pybind11-dev python3-dev)")
  return()
endif()
pybind11_add_module(scm_python MODULE NO_EXTRAS scm_module.cpp)
set_target_properties(scm_python PROPERTIES OUTPUT_NAME _scm LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/scm)
target_link_libraries(scm_python PRIVATE scm_app scm_api)
target_compile_options(scm_python PRIVATE ${SCM_WARNINGS})
# The pure-Python part beside the extension, copied whenever a file changes.
file(GLOB SCM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scm/*.py)
set(copied)
foreach(src ${SCM_PYTHON_SOURCES})
  get_filename_component(name ${src} NAME)
  set(dst ${PROJECT_BINARY_DIR}/python/scm/${name})
  add_custom_command(OUTPUT ${dst} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${dst} DEPENDS ${src})
  list(APPEND copied ${dst})
endforeach()
add_custom_target(scm_python_files ALL DEPENDS ${copied})
add_dependencies(scm_python scm_python_files)
set(SCM_PYTHON_INSTALL_DIR "lib/python3.${Python3_VERSION_MINOR}/dist-packages/scm"
    CACHE STRING "where cmake --install puts the Python package, relative to the prefix")
install(TARGETS scm_python LIBRARY DESTINATION ${SCM_PYTHON_INSTALL_DIR})
install(FILES ${SCM_PYTHON_SOURCES} DESTINATION ${SCM_PYTHON_INSTALL_DIR})
set(SCM_PYTHON ${Python3_EXECUTABLE} PARENT_SCOPE)  # the interpreter the tests use
