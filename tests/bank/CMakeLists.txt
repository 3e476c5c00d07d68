# tests/bank — the bank writer and the bank files tools write: JSON through flatc,
# atomic saving, and (with the tools) the `mien-evolver bank` command line.
mien_add_test(mien_bank_tests SOURCES writer_test.cpp LIBS mien::bank_writer)
target_include_directories(mien_bank_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/runtime")
target_compile_definitions(mien_bank_tests PRIVATE
  MIEN_FLATC="$<TARGET_FILE:flatbuffers::flatc>" MIEN_BANK_FBS="${MIEN_SCHEMA_DIR}/bank.fbs")

if(TARGET mien-evolver)
  mien_add_test(mien_bank_cli_tests SOURCES cli_test.cpp LIBS mien::bank_writer)
  target_include_directories(mien_bank_cli_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/runtime")
  target_compile_definitions(mien_bank_cli_tests PRIVATE MIEN_EVOLVER="$<TARGET_FILE:mien-evolver>")
  add_dependencies(mien_bank_cli_tests mien-evolver)
endif()
