# The whole suite runs through ctest: GoogleTest cases (one executable, discovered per test) and
# the Python tests of tools/ and analysis/.
find_package(GTest REQUIRED)
include(GoogleTest)

# tests/<folder>/ mirrors sim/src/<folder>/ (app/ the CLI's); support/ holds the shared fixtures.
file(GLOB_RECURSE HAZSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER HAZSIM_TEST_SOURCES EXCLUDE REGEX "/fuzz/")
# bench/'s yardstick for `hazsim bench replan` is tested here too (tests/bench/).
add_executable(hazsim_tests ${HAZSIM_TEST_SOURCES} support/test_support.cpp
               ${PROJECT_SOURCE_DIR}/bench/replan_limit/lazy_dstar_lite.cpp)
target_include_directories(hazsim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_SOURCE_DIR}/bench/replan_limit)
# libsvm: the SVM tests compare hazsim's models with libsvm evaluating its kernels itself. SQLite:
# the export tests read the databases back.
target_link_libraries(hazsim_tests PRIVATE libhazsim hazsim_warnings GTest::gtest_main GTest::gmock
                      fmt::fmt nlohmann_json::nlohmann_json libsvm::libsvm SQLite::SQLite3)
target_compile_definitions(hazsim_tests PRIVATE
  HAZSIM_CLI="$<TARGET_FILE:hazsim_cli>"
  HAZSIM_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  HAZSIM_PYTHON="${HAZSIM_PYTHON}")
if(HAZSIM_HAVE_MPI) # cli_mpi_test.cpp: `mpirun -np N hazsim …`
  target_compile_definitions(hazsim_tests PRIVATE HAZSIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(hazsim_tests hazsim_cli)
# The tests that signal, kill, resume or race a running sweep (and the MPI jobs) carry the label
# `signals`: `make test-repeat` runs them 20 times in a row (ctest -L signals --repeat
# until-fail:20), to show that none of them passes or fails by chance.
set(HAZSIM_SIGNAL_TESTS
    "SweepResume*:Mpi*:WriteBehindSink.*:BlockSchedulerTest.*:SweepReuse.AnInterruptedSweepIsNeverReusedNorOverwritten:ResultsFile.*")
# A hung test is stopped after 5 minutes; instrumented code runs 10–20 times slower (the exact
# solver's brute-force check takes 19 s in Release and over 300 s under ASan+UBSan), so a
# sanitizer build allows four times as long. No test asserts a duration either way.
if(HAZSIM_SANITIZE STREQUAL "")
  set(HAZSIM_TEST_TIMEOUT 300)
else()
  set(HAZSIM_TEST_TIMEOUT 1200)
endif()
gtest_discover_tests(hazsim_tests TEST_FILTER "-${HAZSIM_SIGNAL_TESTS}" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${HAZSIM_TEST_TIMEOUT})
gtest_discover_tests(hazsim_tests TEST_FILTER "${HAZSIM_SIGNAL_TESTS}" DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT ${HAZSIM_TEST_TIMEOUT} LABELS signals)

file(GLOB_RECURSE HAZSIM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.py)
# The tests in tests/python/ need the Python module (and the pip wheel is built from it), which a
# sanitizer build does not have (python/CMakeLists.txt).
if(NOT TARGET hazsim_python)
  list(FILTER HAZSIM_PYTHON_TESTS EXCLUDE REGEX "/tests/python/[^/]*_test\\.py$")
endif()
foreach(test_file ${HAZSIM_PYTHON_TESTS})
  get_filename_component(test_name ${test_file} NAME_WE)
  add_test(NAME python.${test_name} COMMAND ${HAZSIM_PYTHON} -m unittest -v ${test_file}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.${test_name} PROPERTIES
    ENVIRONMENT "HAZSIM_CLI=$<TARGET_FILE:hazsim_cli>;PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    TIMEOUT ${HAZSIM_TEST_TIMEOUT})
endforeach()
# The regression sweep builds the real language cache the first time (about a minute, longer while
# other tests share the cores). Tests inherit ctest's environment, so HAZSIM_UPDATE_REFERENCE=1
# reaches it.
set_tests_properties(python.regression_test PROPERTIES TIMEOUT 1200)
