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
set_target_properties(libhazsim PROPERTIES OUTPUT_NAME hazsim EXPORT_NAME hazsim VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR} LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_include_directories(libhazsim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Public headers use HDF5's C types (h5.hpp) and Eigen; everything else stays private.
target_include_directories(libhazsim SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(libhazsim
  PUBLIC Eigen3::Eigen ${HDF5_C_LIBRARIES}
  PRIVATE hazsim_warnings fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
          OpenSSL::Crypto Boost::headers Random123::Random123 libsvm::libsvm liblinear::liblinear
          ${CMAKE_DL_LIBS})
if(HAZSIM_OPENMP)
  target_link_libraries(libhazsim PUBLIC OpenMP::OpenMP_CXX)
endif()
# Eigen's own OpenMP GEMM would make results depend on the thread count; hazsim parallelises
# above it (folds, models, binary problems).
target_compile_definitions(libhazsim PRIVATE
  EIGEN_DONT_PARALLELIZE
  HAZSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HAZSIM_VERSION="${PROJECT_VERSION}"
  HAZSIM_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  HAZSIM_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# The command line: a thin main over the library, one file per subcommand.
file(GLOB HAZSIM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(hazsim_cli ${HAZSIM_APP_SOURCES})
# The installed CLI finds the installed library beside it (plug-ins link the same library).
set_target_properties(hazsim_cli PROPERTIES OUTPUT_NAME hazsim RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
                      INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(hazsim_cli PRIVATE libhazsim hazsim_warnings CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)

# Installation, so that planners written outside sim/ (see examples/) can build against it.
include(CMakePackageConfigHelpers)
install(TARGETS libhazsim hazsim_cli EXPORT hazsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hazsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hazsimTargets NAMESPACE hazsim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hazsim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hazsimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hazsimConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hazsim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hazsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hazsimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hazsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hazsim)
