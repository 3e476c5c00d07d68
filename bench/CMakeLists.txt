# Google Benchmark programs. Figures (as ratios to a baseline measured in the same run)
# go in docs/BENCHMARKS.md with the command that produced them.
function(mien_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark mien::warnings)
  target_compile_definitions(${name} PRIVATE MIEN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
endfunction()

mien_add_bench(mien_bench_runtime SOURCES runtime_bench.cpp LIBS mien::runtime mien::c mien::bank_writer)
if(MIEN_BUILD_TOOLS)
  include("${CMAKE_CURRENT_LIST_DIR}/rig_bench.cmake")
  include("${CMAKE_CURRENT_LIST_DIR}/evolver_bench.cmake")
endif()
