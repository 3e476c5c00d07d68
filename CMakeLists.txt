# mien — evolved facial-expression variety for games and conversational agents.
# Top level: the runtime (always), the offline tools, sample, tests and benchmarks.
cmake_minimum_required(VERSION 3.25)
project(mien VERSION 0.1.0 DESCRIPTION "Evolved facial-expression variants" LANGUAGES C CXX)

option(MIEN_BUILD_TOOLS "Build the evolver, rig toolkit and the ECA sample" ON)
option(MIEN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MIEN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MIEN_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; the fuzz preset)" OFF)
# Unity builds for the tools' libraries (docs/reliability.md, "CI time"): most of their
# sources instantiate nlohmann::json's parser and serializer, ~4.5 s of -O2 each; one
# unity file of several sources instantiates them once.
option(MIEN_UNITY_BUILD "Compile the tools' libraries as unity builds" ON)
function(mien_unity target)
  if(MIEN_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)
  endif()
endfunction()

# The fuzz build's coverage instrumentation (-fsanitize=fuzzer-no-link, the `asan` preset)
# is for what the fuzz targets link: the libraries. The big programs no fuzzer links (the
# test suites, the CLIs, the seed writer) are compiled without it: it makes their files
# ~10 % slower to compile and gives them nothing (docs/reliability.md, "CI time").
function(mien_no_fuzz_coverage target)
  if(CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    target_compile_options(${target} PRIVATE -fno-sanitize=fuzzer-no-link)
  endif()
endfunction()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings for mien's own targets (not for third-party headers: those are SYSTEM).
add_library(mien_warnings INTERFACE)
target_compile_options(mien_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 at -O3 warns falsely about `"literal" + std::string` (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mien_warnings INTERFACE -Wno-restrict)
endif()
add_library(mien::warnings ALIAS mien_warnings)

# The WebAssembly build (the `wasm` preset, emscripten): the runtime and its C API (the
# same targets as natively, runtime/CMakeLists.txt), the npm package around them
# (bindings/js/CMakeLists.txt), and nothing else. The target machine has WebAssembly
# SIMD: -msimd128 -msse2 compile the runtime's SSE2 paths (src/lanes.hpp, the per-control
# loops) through emscripten's SSE2-on-wasm-SIMD headers, the same IEEE operations as
# natively (docs/BENCHMARKS.md, "Bindings"; Chrome 91, Firefox 89, Safari 16.4, Node 16.4).
# -mbulk-memory: memcpy/memset as wasm's memory.copy/fill (Chrome 75, Firefox 79, Safari
# 15, Node 12.5), not a byte loop in wasm; -flto: the runtime, the C API and the shims
# optimised as one (the weights stay bit-equal: bindings/js/test/equality.test.mjs).
if(EMSCRIPTEN)
  enable_testing()
  add_compile_options(-msimd128 -msse2 -mbulk-memory -flto)
  add_link_options(-mbulk-memory -flto)
  add_subdirectory(runtime)
  add_subdirectory(bindings/js)
  return()
endif()

# The runtime needs only FlatBuffers and GLM; it is usable on its own through
# add_subdirectory(runtime) or find_package(mien).
add_subdirectory(runtime)
# The C API's smallest consumer (C99 over mien::c; samples/minimal_c/README.md).
add_subdirectory(samples/minimal_c)

# The bank writer (tools side, FlatBuffers only): used by every tool and by the
# runtime's tests and benchmarks to make banks, so it builds whenever they do.
if(MIEN_BUILD_TOOLS OR MIEN_BUILD_TESTS OR MIEN_BUILD_BENCH)
  add_subdirectory(tools/bank)
endif()

if(MIEN_BUILD_TOOLS)
  find_package(TinyGLTF REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FANN REQUIRED IMPORTED_TARGET fann)
  pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
  pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)   # the studio's server
  add_subdirectory(tools)
  add_subdirectory(samples/eca_demo)
endif()

if(MIEN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  # The bindings' native reference program and the C# binding's tests (bindings/).
  add_subdirectory(bindings)
endif()
add_subdirectory(samples/minimal_game)

if(MIEN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(MIEN_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
