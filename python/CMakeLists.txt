# The Python module `hazsim`: pybind11 bindings of libhazsim (python/src/, compiled into
# `hazsim/_hazsim*.so`) under a pure-Python package (python/hazsim/), assembled in build/python so
# that `PYTHONPATH=build/python python3 -c "import hazsim"` works straight after `make build`.
# Not built under sanitizers: an instrumented extension cannot be loaded by an uninstrumented Python.
if(NOT HAZSIM_PYTHON_MODULE)
  return()
endif()
if(NOT HAZSIM_SANITIZE STREQUAL "")
  message(STATUS "hazsim: the Python module is not built with HAZSIM_SANITIZE=${HAZSIM_SANITIZE}")
  return()
endif()

# The module is for the Python the tests use (Debian's, which has numpy and pandas).
set(Python3_EXECUTABLE ${HAZSIM_PYTHON})
# Development.Embed: the Python host (below) links libpython; the module itself does not.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module Development.Embed)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

set(HAZSIM_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/hazsim)
file(GLOB HAZSIM_PYTHON_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(hazsim_python MODULE ${HAZSIM_PYTHON_BINDINGS})
target_link_libraries(hazsim_python PRIVATE libhazsim hazsim_warnings fmt::fmt tomlplusplus::tomlplusplus)
set_target_properties(hazsim_python PROPERTIES OUTPUT_NAME _hazsim LIBRARY_OUTPUT_DIRECTORY ${HAZSIM_PYTHON_PACKAGE_DIR}
                      INSTALL_RPATH "$ORIGIN/../../..")
# pybind11 hides the module's symbols; hazsim's own warnings would flag pybind11's headers.
target_compile_options(hazsim_python PRIVATE -Wno-shadow)

# The pure-Python part, copied beside the extension at every build (a stale copy would shadow edits).
file(GLOB HAZSIM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hazsim/*.py)
set(HAZSIM_PYTHON_COPIES)
foreach(source ${HAZSIM_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${HAZSIM_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${HAZSIM_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${source} COMMENT "Python: hazsim/${name}")
  list(APPEND HAZSIM_PYTHON_COPIES ${HAZSIM_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(hazsim_python_package ALL DEPENDS ${HAZSIM_PYTHON_COPIES})
add_dependencies(hazsim_python hazsim_python_package)

# `cmake --install`: the package into the prefix's dist-packages (Debian's layout for python3).
set(HAZSIM_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the Python package, relative to the prefix")
install(TARGETS hazsim_python LIBRARY DESTINATION ${HAZSIM_PYTHON_INSTALL_DIR}/hazsim)
install(FILES ${HAZSIM_PYTHON_SOURCES} DESTINATION ${HAZSIM_PYTHON_INSTALL_DIR}/hazsim)

# The Python host (python/host/): the command line loads it for `--python FILE.py`
# (session/python_planners.hpp) from the package's directory, where it is built and installed.
add_library(hazsim_python_host MODULE ${CMAKE_CURRENT_SOURCE_DIR}/host/python_host.cpp)
target_link_libraries(hazsim_python_host PRIVATE libhazsim hazsim_warnings pybind11::embed)
set_target_properties(hazsim_python_host PROPERTIES OUTPUT_NAME hazsim_python_host PREFIX "lib"
                      LIBRARY_OUTPUT_DIRECTORY ${HAZSIM_PYTHON_PACKAGE_DIR} INSTALL_RPATH "$ORIGIN/../../..")
target_compile_options(hazsim_python_host PRIVATE -Wno-shadow)
add_dependencies(hazsim_python hazsim_python_host)
install(TARGETS hazsim_python_host LIBRARY DESTINATION ${HAZSIM_PYTHON_INSTALL_DIR}/hazsim)
