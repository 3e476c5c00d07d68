# bindings/js — the runtime and its C API as WebAssembly (Debian's emscripten), and the
# npm package around them. Configured by the `wasm` preset only: the top CMakeLists.txt
# builds runtime/ (mien::runtime and mien::c, the same targets, sources, flags and
# embedded tables as natively) and this directory, and stops.
#
# Output: build/wasm/bindings/js/mien_core.mjs + mien.wasm, copied next to mien.mjs in
# bindings/js/ (git-ignored there) so `npm pack` in bindings/js packs them; the test step
# packs the package, installs the tarball in a scratch directory and runs the Node tests.
set(_src "${PROJECT_SOURCE_DIR}")
set(_js "${CMAKE_CURRENT_LIST_DIR}")

# Exported: every function mien.h declares, with the helpers of src/mien_js.c (one parser
# for mien.h's list, as the shared library's export test uses).
include("${_src}/runtime/cmake/declared_functions.cmake")
mien_declared_functions(_api "${_src}/runtime/capi/include/mien/mien.h" MIEN_API)
mien_declared_functions(_shims "${_js}/src/mien_js.c" MIEN_JS_API)
set(_exports _malloc _free)
foreach(_f IN LISTS _api _shims)
  list(APPEND _exports "_${_f}")
endforeach()
list(JOIN _exports "," _exports)
# Both lists are configure dependencies: a function added to either re-runs CMake.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${_src}/runtime/capi/include/mien/mien.h" "${_js}/src/mien_js.c")

add_executable(mien_wasm "${_js}/src/mien_js.c")
set_target_properties(mien_wasm PROPERTIES OUTPUT_NAME mien_core SUFFIX .mjs LINKER_LANGUAGE CXX)
target_link_libraries(mien_wasm PRIVATE mien::c)
target_compile_options(mien_wasm PRIVATE -Wall -Wextra -Wpedantic)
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
