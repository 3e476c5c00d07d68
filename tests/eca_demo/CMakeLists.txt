# tests/eca_demo — the sample agent: rules parsing and its errors, the emotional
# state's dynamics, the shipped conversation played headless, BML parsing, its errors
# and its player on a real Expresser, and the text-timed speech layer.
mien_add_test(mien_eca_tests SOURCES rules_test.cpp emotional_state_test.cpp conversation_test.cpp
  bml_test.cpp speech_test.cpp
  LIBS mien_eca mien::bank_writer)
# Two unity files (docs/reliability.md, "CI time"); rules_test and bml_test each have an error_of().
if(MIEN_UNITY_BUILD)
  set_target_properties(mien_eca_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(rules_test.cpp emotional_state_test.cpp conversation_test.cpp PROPERTIES UNITY_GROUP eca_a)
  set_source_files_properties(bml_test.cpp speech_test.cpp PROPERTIES UNITY_GROUP eca_b)
endif()
target_include_directories(mien_eca_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/runtime")
target_compile_definitions(mien_eca_tests PRIVATE MIEN_ECA_BANK="${MIEN_ECA_BANK}")
add_dependencies(mien_eca_tests mien_eca_bank)
# The shipped sample bank shows no plausibility violation and every variant carries its
# emotion's signature (mien-evolver bank lint; tools/evolver/data/signatures.tsv).
add_test(NAME eca_demo.bank_lint COMMAND mien-evolver bank lint "${MIEN_ECA_BANK}")
# The sample performs a BML file (the shipped greeting), and names file and line of bad BML.
add_test(NAME eca_demo.performs_bml
  COMMAND mien-eca-demo --bml "${PROJECT_SOURCE_DIR}/samples/eca_demo/data/greeting.bml"
          --out "${CMAKE_CURRENT_BINARY_DIR}/bml_out" --size 64)
set_tests_properties(eca_demo.performs_bml PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*performance.gif")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/bad.bml"
  "<bml id=\"b\" xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\">\n  <faceLexeme lexeme=\"WINK\"/>\n</bml>\n")
add_test(NAME eca_demo.bad_bml_names_file_and_line
  COMMAND mien-eca-demo --bml "${CMAKE_CURRENT_BINARY_DIR}/bad.bml" --out "${CMAKE_CURRENT_BINARY_DIR}/bml_out")
set_tests_properties(eca_demo.bad_bml_names_file_and_line PROPERTIES
  PASS_REGULAR_EXPRESSION "bad\\.bml:2: .*WINK")
# A real SmartBody file (tests/eca_demo/data/bml_real): what mien cannot perform is
# skipped with a warning, the rest plays, and the BML feedback reaches the speech marks.
add_test(NAME eca_demo.performs_real_bml
  COMMAND mien-eca-demo --bml "${CMAKE_CURRENT_LIST_DIR}/data/bml_real/smartbody_test-events.xml"
          --out "${CMAKE_CURRENT_BINARY_DIR}/bml_real_out" --size 64)
set_tests_properties(eca_demo.performs_real_bml PROPERTIES
  PASS_REGULAR_EXPRESSION "<event> skipped: .*syncPointProgress \"bml1\":\"sp1\":T9 .*wrote .*performance\\.gif \\(28 frames\\)")
