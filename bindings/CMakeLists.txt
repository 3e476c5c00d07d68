# bindings/ — native side of the language bindings' tests: the reference program the
# JavaScript (WASM, bindings/js) and C# (bindings/csharp) bindings are compared with,
# and the C# binding's tests against libmien.so (when mono's C# compiler is installed).
add_executable(mien_bindings_replay tests/replay.c)
target_link_libraries(mien_bindings_replay PRIVATE mien::c)
set_target_properties(mien_bindings_replay PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(mien_bindings_replay PRIVATE -Wall -Wextra -Wpedantic -Werror)
