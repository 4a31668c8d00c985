# One libFuzzer executable per reader: tests/fuzz/<name>_fuzz.cpp → build/tests/fuzz/<name>_fuzz.
# Seed corpora live in tests/fuzz/corpus/<name>/; tools/fuzz.sh runs them (make fuzz).
file(GLOB HAZSIM_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${HAZSIM_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source} fuzz_support.cpp)
  target_link_libraries(${name} PRIVATE libhazsim hazsim_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
