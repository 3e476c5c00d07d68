# bench/evolver_bench.cmake — Google Benchmark programs for the evolver (included by
# bench/CMakeLists.txt when the tools are built). Figures: docs/BENCHMARKS.md, "Evolver".
if(TARGET mien::evolver_core)
  mien_add_bench(mien_bench_evolver SOURCES ${CMAKE_CURRENT_LIST_DIR}/evolver_bench.cpp LIBS mien::evolver_core)
endif()
