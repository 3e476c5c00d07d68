# bindings/js — the runtime and its C API as WebAssembly (Debian's emscripten), and the
# npm package around it. Configured by the `wasm` preset only (the top CMakeLists.txt
# comes here and stops when the toolchain is emscripten): the runtime's sources are
# compiled here directly, because its CMakeLists.txt links the host's FlatBuffers
# library, which a wasm link cannot take. The runtime needs FlatBuffers' headers only.
#
# Output: build/wasm/bindings/js/mien_core.mjs + mien.wasm, copied next to mien.mjs in
# bindings/js/ (git-ignored there) so `npm pack` in bindings/js packs them; the test step
# packs the package, installs the tarball in a scratch directory and runs the Node tests.
set(_src "${PROJECT_SOURCE_DIR}")
set(_js "${CMAKE_CURRENT_LIST_DIR}")

# flatc and FlatBuffers' headers come from the host (Debian's flatbuffers-compiler and
# libflatbuffers-dev); the headers go on the path through a directory holding only them,
# not /usr/include, whose glibc headers would shadow emscripten's.
find_program(MIEN_FLATC flatc REQUIRED)
find_path(MIEN_HOST_FLATBUFFERS_INCLUDE flatbuffers/flatbuffers.h PATHS /usr/include /usr/local/include
  NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH REQUIRED)
set(_fb "${CMAKE_CURRENT_BINARY_DIR}/flatbuffers_include")
file(MAKE_DIRECTORY "${_fb}")
file(CREATE_LINK "${MIEN_HOST_FLATBUFFERS_INCLUDE}/flatbuffers" "${_fb}/flatbuffers" SYMBOLIC)

set(_gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(_gen_hdr "${_gen}/mien/schema/bank_generated.h")
add_custom_command(OUTPUT "${_gen_hdr}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_gen}/mien/schema"
  COMMAND "${MIEN_FLATC}" --cpp --gen-mutable --scoped-enums --reflect-names -o "${_gen}/mien/schema"
          "${_src}/schemas/bank.fbs"
  DEPENDS "${_src}/schemas/bank.fbs"
  COMMENT "flatc: generating bank_generated.h from bank.fbs (wasm)" VERBATIM)

file(STRINGS "${_src}/runtime/capi/include/mien/mien.h" _abi REGEX "^#define MIEN_ABI_VERSION [0-9]+$")
string(REGEX REPLACE ".* " "" _abi "${_abi}")
# Every function mien.h declares is exported, with the helpers of src/mien_js.c.
file(STRINGS "${_src}/runtime/capi/include/mien/mien.h" _decls REGEX "^MIEN_API ")
set(_exports _malloc _free)
foreach(_d IN LISTS _decls)
  if(_d MATCHES "(mien_[a-z_]+)\\(")
    list(APPEND _exports "_${CMAKE_MATCH_1}")
  endif()
endforeach()
file(STRINGS "${_js}/src/mien_js.c" _shims REGEX "^MIEN_JS_API ")
foreach(_d IN LISTS _shims)
  if(_d MATCHES "(mienjs_[a-z_]+)\\(")
    list(APPEND _exports "_${CMAKE_MATCH_1}")
  endif()
endforeach()
list(JOIN _exports "," _exports)

file(GLOB _runtime_sources CONFIGURE_DEPENDS "${_src}/runtime/src/*.cpp")
add_executable(mien_wasm ${_runtime_sources} "${_src}/runtime/capi/src/mien_c.cpp" "${_js}/src/mien_js.c"
  "${_gen_hdr}")
set_target_properties(mien_wasm PROPERTIES OUTPUT_NAME mien_core SUFFIX .mjs)
target_include_directories(mien_wasm PRIVATE "${_src}/runtime/include" "${_src}/runtime/capi/include" "${_gen}")
target_include_directories(mien_wasm SYSTEM PRIVATE "${_fb}")
target_compile_definitions(mien_wasm PRIVATE MIEN_VERSION_STRING="${PROJECT_VERSION}")
# As the native runtime (runtime/CMakeLists.txt): no exceptions, no RTTI, and no fused
# multiply-add contraction, so the weights round as the native build's do. -msimd128
# -msse2: the runtime's SSE2 paths (src/lanes.hpp, the per-control loops) through
# emscripten's SSE2-on-WebAssembly-SIMD headers, the same IEEE operations as natively
# (one agent's update about 3x faster than the scalar build: docs/BENCHMARKS.md,
# "Bindings"; needs WebAssembly SIMD: Chrome 91, Firefox 89, Safari 16.4, Node 16.4).
target_compile_options(mien_wasm PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off -msimd128 -msse2 -Wall -Wextra)
include("${_src}/runtime/cmake/embed_text.cmake")
mien_embed_text(TARGET mien_wasm FILE "${_src}/runtime/data/arkit_map.tsv"
  HEADER mien/data/arkit_map_data.hpp NAMESPACE mien::data NAME kArkitMapTsv)
mien_embed_text(TARGET mien_wasm FILE "${_src}/runtime/data/controls.tsv"
  HEADER mien/data/controls_data.hpp NAMESPACE mien::data NAME kControlsTsv)
mien_embed_text(TARGET mien_wasm FILE "${_src}/runtime/data/blend_priorities.tsv"
  HEADER mien/data/blend_priorities_data.hpp NAMESPACE mien::data NAME kBlendPrioritiesTsv)
# An ES module for the web: mien.mjs hands it the .wasm bytes (fetched in a page, read
# from disk in Node), so emscripten's own Node loader, which Node 20's fetch trips, is
# never used. No file system, no main; memory grows on demand (mien.mjs re-makes its
# views when it does).
target_link_options(mien_wasm PRIVATE --no-entry -sEXPORT_ES6=1 -sMODULARIZE=1
  -sEXPORT_NAME=createMienModule -sENVIRONMENT=web -sALLOW_MEMORY_GROWTH=1 -sFILESYSTEM=0
  "-sEXPORTED_FUNCTIONS=${_exports}" -sEXPORTED_RUNTIME_METHODS=UTF8ToString,stringToUTF8,lengthBytesUTF8)
add_custom_command(TARGET mien_wasm POST_BUILD
  COMMAND "${CMAKE_COMMAND}" -E copy "$<TARGET_FILE:mien_wasm>" "${_js}/mien_core.mjs"
  COMMAND "${CMAKE_COMMAND}" -E copy "$<TARGET_FILE_DIR:mien_wasm>/mien_core.wasm" "${_js}/mien.wasm"
  COMMENT "bindings/js: mien_core.mjs and mien.wasm next to mien.mjs" VERBATIM)

# The tests: Node's test runner, one ctest test per file (wasm.<name>); they compare with
# the native reference build (MIEN_REFERENCE_BUILD, the release tree: its
# mien_bindings_replay and sample bank), so `cmake --workflow --preset release` comes first.
set(MIEN_REFERENCE_BUILD "${PROJECT_SOURCE_DIR}/build/release" CACHE PATH
  "The native build tree the WASM tests compare with")
find_program(MIEN_NODE node REQUIRED NO_CMAKE_FIND_ROOT_PATH)
# The web sample's page test (samples/web_agent/test) runs here too: it needs the package
# and the release build's default head and bank.
file(GLOB _js_tests CONFIGURE_DEPENDS "${_js}/test/*.test.mjs" "${_src}/samples/web_agent/test/*.test.mjs")
foreach(_file IN LISTS _js_tests)
  get_filename_component(_name "${_file}" NAME)
  string(REPLACE ".test.mjs" "" _name "${_name}")
  add_test(NAME wasm.${_name} COMMAND "${MIEN_NODE}" --test "${_file}" WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(wasm.${_name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "MIEN_REFERENCE_BUILD=${MIEN_REFERENCE_BUILD};MIEN_WRITE_DOCS=$ENV{MIEN_WRITE_DOCS}")
endforeach()
