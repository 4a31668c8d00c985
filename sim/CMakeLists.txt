# libhazsim: every module of the simulator. The CLI, the tests, the benchmarks and the examples
# all link this one library, so nothing is compiled twice.
file(GLOB_RECURSE HAZSIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

set(GIT_REVISION_FILE ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp)
add_custom_target(hazsim_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GIT_REVISION_FILE}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${GIT_REVISION_FILE}
  COMMENT "Recording the git revision")

add_library(libhazsim SHARED ${HAZSIM_SOURCES} ${GIT_REVISION_FILE})
add_library(hazsim::hazsim ALIAS libhazsim)
add_dependencies(libhazsim hazsim_git_revision)
# A shared library's exported functions may be replaced at load time (semantic interposition), so
# GCC will not inline one into another within the library: small members such as the incremental
# search's key() stayed calls. hazsim never interposes its own functions.
target_compile_options(libhazsim PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
set_target_properties(libhazsim PROPERTIES OUTPUT_NAME hazsim EXPORT_NAME hazsim VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The plug-in API: the headers a planner includes, i.e. planners/planner_registry.hpp with everything it
# includes, map/path_search.hpp (TargetSearch, used by examples/greedy_planner) and its incremental
# form map/incremental_target_search.hpp. Only these
# are installed; none may reach Eigen, HDF5 or OpenMP (tests/examples/example_planner_test.py checks).
set(HAZSIM_PLANNER_API_HEADERS
  hazsim/planners/planner.hpp
  hazsim/planners/observation_simulator.hpp
  hazsim/planners/planner_parameters.hpp
  hazsim/planners/planner_metrics.hpp
  hazsim/planners/planner_registry.hpp
  hazsim/core/danger.hpp
  hazsim/core/enum_text.hpp
  hazsim/core/error.hpp
  hazsim/core/rng.hpp
  hazsim/fusion/belief_outcome.hpp
  hazsim/hazard/hazard_spec.hpp
  hazsim/map/graph.hpp
  hazsim/map/path_search.hpp
  hazsim/map/incremental_target_search.hpp)
# The build tree sees every header of include/; an install only the plug-in API.
target_include_directories(libhazsim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(libhazsim PUBLIC cxx_std_20)
# Headers outside the plug-in API use HDF5's C types (h5.hpp), Eigen and OpenMP: public for the
# CLI, tests and benchmarks, absent from the installed package, which is for planners only.
target_include_directories(libhazsim SYSTEM PUBLIC "$<BUILD_INTERFACE:${HDF5_C_INCLUDE_DIRS}>")
target_link_libraries(libhazsim
  PUBLIC $<BUILD_INTERFACE:Eigen3::Eigen> "$<BUILD_INTERFACE:${HDF5_C_LIBRARIES}>"
  PRIVATE hazsim_warnings fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
          OpenSSL::Crypto SQLite::SQLite3 Boost::headers Random123::Random123 libsvm::libsvm liblinear::liblinear Threads::Threads
          ${CMAKE_DL_LIBS})
if(HAZSIM_OPENMP)
  target_link_libraries(libhazsim PUBLIC $<BUILD_INTERFACE:OpenMP::OpenMP_CXX>)
endif()
# distributed/'s MPI parts compile only with HAZSIM_HAVE_MPI; the CLI tests it to offer mpirun.
if(HAZSIM_HAVE_MPI)
  target_link_libraries(libhazsim PUBLIC $<BUILD_INTERFACE:MPI::MPI_CXX>)
  target_compile_definitions(libhazsim PUBLIC $<BUILD_INTERFACE:HAZSIM_HAVE_MPI>)
endif()
# Eigen's own OpenMP GEMM would make results depend on the thread count; hazsim parallelises
# above it (folds, models, binary problems).
target_compile_definitions(libhazsim PRIVATE
  EIGEN_DONT_PARALLELIZE
  HAZSIM_VERSION="${PROJECT_VERSION}"
  HAZSIM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HAZSIM_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# The command line: a thin main over the library, one file per subcommand.
file(GLOB HAZSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
# `hazsim bench replan` measures against a yardstick written for the benchmark, apart from the library.
add_executable(hazsim_cli ${HAZSIM_APP_SOURCES} ${PROJECT_SOURCE_DIR}/bench/replan_limit/lazy_dstar_lite.cpp)
target_include_directories(hazsim_cli PRIVATE ${PROJECT_SOURCE_DIR}/bench/replan_limit)
# The installed CLI finds the installed library beside it (plug-ins link the same library).
set_target_properties(hazsim_cli PROPERTIES OUTPUT_NAME hazsim RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(hazsim_cli PRIVATE libhazsim hazsim_warnings CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)

# Installation: the CLI and the plug-in API (library, planner headers, CMake package, hazsim.pc),
# so that planners written outside sim/ (see examples/) can build against it.
include(CMakePackageConfigHelpers)
install(TARGETS libhazsim hazsim_cli EXPORT hazsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(header IN LISTS HAZSIM_PLANNER_API_HEADERS)
  cmake_path(GET header PARENT_PATH directory)
  install(FILES include/${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${directory})
endforeach()
install(EXPORT hazsimTargets NAMESPACE hazsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hazsim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hazsimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hazsimConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hazsim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hazsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hazsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hazsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hazsim)

# hazsim.pc, for planners built without CMake. It finds the prefix from its own directory, so
# that an install to any --prefix works; absolute install directories are written as they are.
file(RELATIVE_PATH HAZSIM_PC_UP /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" HAZSIM_PC_UP ${HAZSIM_PC_UP})
set(HAZSIM_PC_PREFIX "\${pcfiledir}/${HAZSIM_PC_UP}")
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(HAZSIM_PC_PREFIX ${CMAKE_INSTALL_PREFIX})
endif()
foreach(directory LIBDIR INCLUDEDIR)
  set(HAZSIM_PC_${directory} "\${prefix}/${CMAKE_INSTALL_${directory}}")
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${directory}}")
    set(HAZSIM_PC_${directory} ${CMAKE_INSTALL_${directory}})
  endif()
endforeach()
configure_file(${PROJECT_SOURCE_DIR}/cmake/hazsim.pc.in ${CMAKE_CURRENT_BINARY_DIR}/hazsim.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hazsim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# hazsim's own files, which the installed library finds in <prefix>/share/hazsim (core/paths.hpp):
# the scenarios, the analysis scripts, the docs and the dataset importer.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/analysis ${PROJECT_SOURCE_DIR}/docs
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hazsim PATTERN "__pycache__" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/tools/import_dataset.py ${PROJECT_SOURCE_DIR}/tools/igraph_pickle_to_map.py
              ${PROJECT_SOURCE_DIR}/tools/pickle_tool.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hazsim/tools)
