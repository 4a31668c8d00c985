# Every dependency is a Debian package installed by tools/setup.sh; none is vendored.
find_package(Threads REQUIRED) # std::thread: the sweep journal's writer (results/write_behind_sink)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# SQLite's C API: `hazsim export --format sqlite` (results/export_sqlite.hpp).
find_package(SQLite3 REQUIRED)
# Boost (header-only): Boost.Math's Brent minimiser for the surrogate CNN's temperature and the
# exact binomial tail of McNemar's test.
find_package(Boost 1.74 REQUIRED)
if(HAZSIM_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# Random123 is header-only and ships no CMake package.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
add_library(Random123::Random123 INTERFACE IMPORTED)
target_include_directories(Random123::Random123 INTERFACE ${RANDOM123_INCLUDE_DIR})

# libsvm and liblinear ship neither CMake packages nor pkg-config files.
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(libsvm::libsvm UNKNOWN IMPORTED)
set_target_properties(libsvm::libsvm PROPERTIES IMPORTED_LOCATION ${LIBSVM_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${LIBSVM_INCLUDE_DIR})
find_path(LIBLINEAR_INCLUDE_DIR linear.h REQUIRED)
find_library(LIBLINEAR_LIBRARY linear REQUIRED)
add_library(liblinear::liblinear UNKNOWN IMPORTED)
set_target_properties(liblinear::liblinear PROPERTIES IMPORTED_LOCATION ${LIBLINEAR_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${LIBLINEAR_INCLUDE_DIR})
