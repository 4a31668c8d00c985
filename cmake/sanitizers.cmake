# HAZSIM_SANITIZE: build everything (library, CLI, tests) with sanitizers.
#   address  AddressSanitizer + UndefinedBehaviorSanitizer (any finding aborts the test)
#   thread   ThreadSanitizer; use clang with LLVM's libomp, whose Archer tool tells TSan about
#            OpenMP's synchronisation (GCC's libgomp is not instrumented: TSan would report its
#            barriers as races). tools/sanitize.sh sets OMP_TOOL_LIBRARIES accordingly.
set(HAZSIM_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address' (ASan+UBSan) or 'thread' (TSan)")
set_property(CACHE HAZSIM_SANITIZE PROPERTY STRINGS "" address thread)

if(HAZSIM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
elseif(HAZSIM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=thread)
elseif(NOT HAZSIM_SANITIZE STREQUAL "")
  message(FATAL_ERROR "HAZSIM_SANITIZE must be empty, 'address' or 'thread', not '${HAZSIM_SANITIZE}'")
endif()

# HAZSIM_FUZZ: libFuzzer targets for every reader of user files (tests/fuzz/, clang only). The
# whole build gets coverage instrumentation; pair it with HAZSIM_SANITIZE=address.
option(HAZSIM_FUZZ "Build the libFuzzer targets in tests/fuzz (requires clang)" OFF)
if(HAZSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HAZSIM_FUZZ needs clang (libFuzzer); configure with CXX=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
