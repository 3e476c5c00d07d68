# tests/runtime — the runtime's behaviour: banks, expressers, rig maps, crowds,
# allocation-freedom, and the CPU deformer (mien::deformer). Banks are made with the bank
# writer (tools/bank).
mien_add_test(mien_runtime_tests
  SOURCES bank_test.cpp expresser_test.cpp rig_map_test.cpp crowd_test.cpp emotion_test.cpp preview_test.cpp
          result_test.cpp layers_test.cpp liveliness_test.cpp
  LIBS mien::runtime mien::bank_writer mien::schema)
# liveliness_test.cpp tests the internal living-face engine (runtime/src) directly.
target_include_directories(mien_runtime_tests PRIVATE "${CMAKE_CURRENT_LIST_DIR}"
  "${CMAKE_CURRENT_LIST_DIR}/../../runtime/src")
# the runtime's own float rules (runtime/CMakeLists.txt): the tests that compare kernels
# of runtime/src bit for bit compile them as the library does
target_compile_options(mien_runtime_tests PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
find_package(Threads REQUIRED)
target_link_libraries(mien_runtime_tests PRIVATE Threads::Threads)
# Three unity files (docs/reliability.md, "CI time"); a group holds files whose
# file-local helpers (Fixture, make(), run(), ...) do not share names.
if(MIEN_UNITY_BUILD)
  set_target_properties(mien_runtime_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(expresser_test.cpp bank_test.cpp rig_map_test.cpp emotion_test.cpp result_test.cpp
    PROPERTIES UNITY_GROUP runtime_a)
  set_source_files_properties(layers_test.cpp crowd_test.cpp PROPERTIES UNITY_GROUP runtime_b)
  set_source_files_properties(liveliness_test.cpp preview_test.cpp PROPERTIES UNITY_GROUP runtime_c)
endif()

# Its own executable: it replaces the global operator new to count allocations
# (tests/support/counting_new.cpp).
mien_add_test(mien_runtime_alloc_tests SOURCES alloc_test.cpp ../support/counting_new.cpp
  LIBS mien::runtime mien::bank_writer)
target_include_directories(mien_runtime_alloc_tests PRIVATE "${CMAKE_CURRENT_LIST_DIR}" "${CMAKE_CURRENT_LIST_DIR}/../support")

# The deformer alone (mien::deformer, the only runtime target with GLM); its own
# executable because it too counts the global operator new.
mien_add_test(mien_deformer_tests SOURCES deformer_test.cpp ../support/counting_new.cpp LIBS mien::deformer)
target_include_directories(mien_deformer_tests PRIVATE "${CMAKE_CURRENT_LIST_DIR}/../support")
