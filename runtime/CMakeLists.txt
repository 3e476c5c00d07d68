# mien::runtime — the embedded library: Bank, Expresser, RigMap, crowd update (needs only
# FlatBuffers); mien::deformer — the optional CPU morph-target deformer (deformer/, the only
# target that needs GLM). Both build on their own (add_subdirectory(runtime) from a game,
# or find_package(mien) after install).
cmake_minimum_required(VERSION 3.25)
if(NOT DEFINED PROJECT_NAME)
  project(mien_runtime VERSION 0.1.0 LANGUAGES CXX)
endif()

# Code that games embed (the runtime, the C API, the deformer): no exceptions, no RTTI, and
# the project's warnings (mien::warnings when built inside the project, else the basics).
function(mien_runtime_code target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
  if(TARGET mien::warnings)
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:mien::warnings>)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
endfunction()

if(EMSCRIPTEN)
  # WebAssembly (the `wasm` preset; the top CMakeLists.txt builds only this directory and
  # bindings/js then): flatc runs on the host, and the runtime needs FlatBuffers' headers
  # only, so flatbuffers::flatbuffers stands for the host's headers alone (its library
  # cannot go into a wasm link). They go on the path through a directory holding only
  # them, not /usr/include, whose glibc headers would shadow emscripten's.
  find_program(MIEN_FLATC flatc REQUIRED)
  find_path(MIEN_HOST_FLATBUFFERS_INCLUDE flatbuffers/flatbuffers.h PATHS /usr/include /usr/local/include
    NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH REQUIRED)
  set(_fb "${CMAKE_CURRENT_BINARY_DIR}/flatbuffers_include")
  file(MAKE_DIRECTORY "${_fb}")
  file(CREATE_LINK "${MIEN_HOST_FLATBUFFERS_INCLUDE}/flatbuffers" "${_fb}/flatbuffers" SYMBOLIC)
  add_executable(flatbuffers::flatc IMPORTED GLOBAL)
  set_target_properties(flatbuffers::flatc PROPERTIES IMPORTED_LOCATION "${MIEN_FLATC}")
  add_library(flatbuffers::flatbuffers INTERFACE IMPORTED GLOBAL)
  set_target_properties(flatbuffers::flatbuffers PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_fb}")
  # Static wasm code is not position-independent (-fPIC would reach globals through
  # imported GOT entries).
  set(_pic OFF)
else()
  find_package(FlatBuffers REQUIRED GLOBAL)
  find_package(glm REQUIRED GLOBAL)
  set(_pic ON)
endif()

# --- schema: flatc turns schemas/bank.fbs into a header at build time ---------------
set(MIEN_SCHEMA_DIR "${CMAKE_CURRENT_LIST_DIR}/../schemas" CACHE PATH "Directory of bank.fbs")
set(MIEN_BANK_FBS "${MIEN_SCHEMA_DIR}/bank.fbs")
set(_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
set(_gen_hdr "${_gen_dir}/mien/schema/bank_generated.h")
add_custom_command(
  OUTPUT "${_gen_hdr}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${_gen_dir}/mien/schema"
  COMMAND flatbuffers::flatc --cpp --gen-mutable --scoped-enums --reflect-names
          -o "${_gen_dir}/mien/schema" "${MIEN_BANK_FBS}"
  DEPENDS "${MIEN_BANK_FBS}" flatbuffers::flatc
  COMMENT "flatc: generating bank_generated.h from bank.fbs"
  VERBATIM)
add_custom_target(mien_schema_gen DEPENDS "${_gen_hdr}")

add_library(mien_schema INTERFACE)
add_dependencies(mien_schema mien_schema_gen)
target_include_directories(mien_schema INTERFACE
  "$<BUILD_INTERFACE:${_gen_dir}>" "$<INSTALL_INTERFACE:include>")
target_link_libraries(mien_schema INTERFACE flatbuffers::flatbuffers)
add_library(mien::schema ALIAS mien_schema)
set_target_properties(mien_schema PROPERTIES EXPORT_NAME schema)

# --- the library ---------------------------------------------------------------------
file(GLOB _runtime_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/src/*.cpp")
add_library(mien_runtime STATIC ${_runtime_sources})
add_library(mien::runtime ALIAS mien_runtime)
set_target_properties(mien_runtime PROPERTIES OUTPUT_NAME mien_runtime EXPORT_NAME runtime
  POSITION_INDEPENDENT_CODE ${_pic})
target_compile_features(mien_runtime PUBLIC cxx_std_20)
target_include_directories(mien_runtime PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/include>" "$<INSTALL_INTERFACE:include>")
# The generated header is private: the public API never exposes FlatBuffers types.
target_include_directories(mien_runtime PRIVATE "${_gen_dir}")
add_dependencies(mien_runtime mien_schema_gen)
target_link_libraries(mien_runtime PRIVATE flatbuffers::flatbuffers)

# --- the CPU deformer: its own target, so only what deforms meshes needs GLM -------------
# (not in the WebAssembly build: the npm package has no deformer; three.js deforms)
set(_installed mien_runtime mien_schema mien_c)
if(NOT EMSCRIPTEN)
  list(APPEND _installed mien_deformer)
  add_library(mien_deformer STATIC "${CMAKE_CURRENT_LIST_DIR}/deformer/src/deformer.cpp")
  add_library(mien::deformer ALIAS mien_deformer)
  set_target_properties(mien_deformer PROPERTIES OUTPUT_NAME mien_deformer EXPORT_NAME deformer
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(mien_deformer PUBLIC
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/deformer/include>" "$<INSTALL_INTERFACE:include>")
  target_link_libraries(mien_deformer PUBLIC mien_runtime glm::glm)
  mien_runtime_code(mien_deformer)  # like the runtime: no exceptions, no RTTI
endif()

# --- the C API (capi/): mien/mien.h over the runtime, for engines that reach a library
# through a C ABI. Static by default; MIEN_SHARED=ON makes it libmien.so.<ABI version>
# exporting only the mien_* functions (hidden visibility, the static runtime's symbols
# excluded from the dynamic table). docs/runtime.md, "The C API".
option(MIEN_SHARED "Build the C API (mien::c) as a shared library" OFF)
# The shared library's SONAME follows the ABI version the header declares.
file(STRINGS "${CMAKE_CURRENT_LIST_DIR}/capi/include/mien/mien.h" _abi REGEX "^#define MIEN_ABI_VERSION [0-9]+$")
string(REGEX REPLACE ".* " "" MIEN_ABI_VERSION "${_abi}")
if(MIEN_SHARED)
  add_library(mien_c SHARED "${CMAKE_CURRENT_LIST_DIR}/capi/src/mien_c.cpp")
  target_compile_definitions(mien_c PRIVATE MIEN_C_BUILDING_SHARED INTERFACE MIEN_C_SHARED)
  target_link_options(mien_c PRIVATE "LINKER:--exclude-libs,ALL")
  set_target_properties(mien_c PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${MIEN_ABI_VERSION})
else()
  add_library(mien_c STATIC "${CMAKE_CURRENT_LIST_DIR}/capi/src/mien_c.cpp")
endif()
add_library(mien::c ALIAS mien_c)
set_property(TARGET mien_c PROPERTY MIEN_ABI_VERSION ${MIEN_ABI_VERSION})  # for tests and samples
set_target_properties(mien_c PROPERTIES OUTPUT_NAME mien EXPORT_NAME c POSITION_INDEPENDENT_CODE ${_pic}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(mien_c PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_LIST_DIR}/capi/include>" "$<INSTALL_INTERFACE:include>")
target_compile_definitions(mien_c PRIVATE MIEN_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(mien_c PRIVATE mien_runtime)
mien_runtime_code(mien_c)

# --- data: the built-in AU -> ARKit table (runtime/data/arkit_map.tsv) ---------------------
# Embedded as one string constant in a generated private header (mien_embed_text); rig_map.cpp
# parses it at compile time into a constexpr table (a malformed row fails the build), so the
# runtime reads no file. The .tsv is a configure dependency: editing it re-runs CMake.
include("${CMAKE_CURRENT_LIST_DIR}/cmake/embed_text.cmake")
mien_embed_text(TARGET mien_runtime FILE "${CMAKE_CURRENT_LIST_DIR}/data/arkit_map.tsv"
  HEADER mien/data/arkit_map_data.hpp NAMESPACE mien::data NAME kArkitMapTsv)
# Likewise the region and living-face role of every control name (runtime/data/controls.tsv)
# and the per-region priorities of mixed emotions (runtime/data/blend_priorities.tsv).
mien_embed_text(TARGET mien_runtime FILE "${CMAKE_CURRENT_LIST_DIR}/data/controls.tsv"
  HEADER mien/data/controls_data.hpp NAMESPACE mien::data NAME kControlsTsv)
mien_embed_text(TARGET mien_runtime FILE "${CMAKE_CURRENT_LIST_DIR}/data/blend_priorities.tsv"
  HEADER mien/data/blend_priorities_data.hpp NAMESPACE mien::data NAME kBlendPrioritiesTsv)
# The runtime never throws and never uses RTTI. No fused multiply-add contraction: the
# crowd update's SIMD lanes and the per-agent path must round alike (src/lanes.hpp).
mien_runtime_code(mien_runtime)
target_compile_options(mien_runtime PRIVATE -ffp-contract=off)

# --- install + package config: find_package(mien) ---------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS ${_installed} EXPORT mienTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY "${CMAKE_CURRENT_LIST_DIR}/include/mien"
  "${CMAKE_CURRENT_LIST_DIR}/deformer/include/mien" "${CMAKE_CURRENT_LIST_DIR}/capi/include/mien" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${_gen_hdr}" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mien/schema)
install(FILES "${MIEN_BANK_FBS}" DESTINATION ${CMAKE_INSTALL_DATADIR}/mien)
install(EXPORT mienTargets NAMESPACE mien:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mien)
configure_package_config_file("${CMAKE_CURRENT_LIST_DIR}/cmake/mienConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/mienConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mien)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/mienConfigVersion.cmake"
  VERSION 0.1.0 COMPATIBILITY SameMinorVersion)
# pkg-config (mien.pc) for builds without CMake. A static libmien.a needs the static
# runtime and the C++ library after it (Libs.private, pkg-config --static); the shared
# libmien.so carries them. MIEN_C_SHARED selects dllimport on Windows.
file(RELATIVE_PATH MIEN_PC_UP "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
if(MIEN_SHARED)
  set(MIEN_PC_CFLAGS " -DMIEN_C_SHARED")
  set(MIEN_PC_LIBS_PRIVATE "")
else()
  set(MIEN_PC_CFLAGS "")
  set(MIEN_PC_LIBS_PRIVATE "-lmien_runtime -lstdc++ -lm")
endif()
configure_file("${CMAKE_CURRENT_LIST_DIR}/cmake/mien.pc.in" "${CMAKE_CURRENT_BINARY_DIR}/mien.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/mien.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/mienConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/mienConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mien)
