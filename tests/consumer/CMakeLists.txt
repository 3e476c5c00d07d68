# tests/consumer — a stand-in for a game that embeds the runtime, built in its own
# CMake project in one of two ways: MIEN_CONSUME=subdirectory (add_subdirectory of
# mien's runtime/ alone) or MIEN_CONSUME=package (find_package(mien) from an install).
cmake_minimum_required(VERSION 3.25)
project(mien_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
if(MIEN_CONSUME STREQUAL "subdirectory")
  add_subdirectory("${MIEN_RUNTIME_DIR}" mien_runtime)
else()
  find_package(mien 0.1 REQUIRED)
endif()
add_executable(game game.cpp)
target_link_libraries(game PRIVATE mien::runtime)
