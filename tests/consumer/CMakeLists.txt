# tests/consumer — a stand-in for a game that embeds the runtime, built in its own
# CMake project in one of two ways: MIEN_CONSUME=subdirectory (add_subdirectory of
# mien's runtime/ alone) or MIEN_CONSUME=package (find_package(mien) from an install).
# `game` links mien::runtime alone; `skin` adds mien::deformer, the only target with GLM;
# `minimal_c` is samples/minimal_c/main.c over mien::c, the C API (in package mode a
# shared library when mien was built with MIEN_SHARED=ON: MIEN_EXPECT_C_TYPE says which).
cmake_minimum_required(VERSION 3.25)
project(mien_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
if(MIEN_CONSUME STREQUAL "subdirectory")
  add_subdirectory("${MIEN_RUNTIME_DIR}" mien_runtime)
else()
  find_package(mien 0.1 REQUIRED)
endif()
foreach(_target mien::runtime mien::deformer mien::c)
  if(NOT TARGET ${_target})
    message(FATAL_ERROR "${_target} not found (MIEN_CONSUME=${MIEN_CONSUME})")
  endif()
endforeach()
get_target_property(_runtime_libs mien::runtime INTERFACE_LINK_LIBRARIES)
if(_runtime_libs MATCHES "glm")
  message(FATAL_ERROR "mien::runtime links GLM (${_runtime_libs}); only mien::deformer may")
endif()
add_executable(game game.cpp)
target_link_libraries(game PRIVATE mien::runtime)
add_executable(skin skin.cpp)
target_link_libraries(skin PRIVATE mien::deformer)
get_target_property(_c_type mien::c TYPE)
if(MIEN_EXPECT_C_TYPE AND NOT _c_type STREQUAL MIEN_EXPECT_C_TYPE)
  message(FATAL_ERROR "mien::c is a ${_c_type}, expected a ${MIEN_EXPECT_C_TYPE}")
endif()
add_executable(minimal_c "${MIEN_SOURCE_DIR}/samples/minimal_c/main.c")
target_link_libraries(minimal_c PRIVATE mien::c)
