# One libFuzzer executable per reader: tests/fuzz/<name>_fuzz.cpp → build/tests/fuzz/<name>_fuzz.
# Seed corpora live in tests/fuzz/corpus/<name>/; tools/fuzz.sh runs them (make fuzz). The other
# .cpp files here are shared helpers, linked into every target.
file(GLOB HAZSIM_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
file(GLOB HAZSIM_FUZZ_HELPERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM HAZSIM_FUZZ_HELPERS ${HAZSIM_FUZZ_SOURCES})
add_library(hazsim_fuzz_support STATIC ${HAZSIM_FUZZ_HELPERS})
target_link_libraries(hazsim_fuzz_support PUBLIC libhazsim PRIVATE hazsim_warnings)
foreach(source ${HAZSIM_FUZZ_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE hazsim_fuzz_support hazsim_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
