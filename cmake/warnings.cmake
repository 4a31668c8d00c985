add_library(hazsim_warnings INTERFACE)
target_compile_options(hazsim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
