# bench/rig_bench.cmake — the runtime's CPU deformer against a naive dense loop, in the
# same run, on the default head and (when ../shared is present) the ICT-FaceKit head.
if(TARGET mien::rig)
  mien_add_bench(mien_bench_rig SOURCES "${CMAKE_CURRENT_LIST_DIR}/rig_bench.cpp" LIBS mien::rig mien::runtime)
endif()
