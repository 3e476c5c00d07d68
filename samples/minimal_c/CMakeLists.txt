# samples/minimal_c — the C API's smallest consumers: main.c (C99, links mien::c) and
# mien_ctypes.py (Python ctypes over the shared library, MIEN_SHARED=ON). tests/capi runs
# both and requires their output to equal the C++ API's.
add_executable(minimal_c main.c)
target_link_libraries(minimal_c PRIVATE mien::c)
# mien.h must stay plain C99: the sample is compiled as strict C with warnings as errors.
set_target_properties(minimal_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(minimal_c PRIVATE -Wall -Wextra -Wpedantic -Werror)
