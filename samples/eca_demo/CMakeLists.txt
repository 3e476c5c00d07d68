# samples/eca_demo — mien-eca-demo, a rule-based conversational agent driving the
# runtime. mien_eca (rules, emotional state, conversation, BML input and its player,
# the text-timed speech layer) is the testable core; the program adds rendering through
# the rig toolkit. The bank it plays is made at build time (see README.md in this folder).
find_package(tinyxml2 REQUIRED)                   # Debian libtinyxml2-dev: the BML parser
add_library(mien_eca STATIC src/rules.cpp src/emotional_state.cpp src/conversation.cpp
  src/bml.cpp src/bml_player.cpp src/speech.cpp)
mien_unity(mien_eca)
target_include_directories(mien_eca PUBLIC "${CMAKE_CURRENT_LIST_DIR}/src")
target_link_libraries(mien_eca PUBLIC mien::runtime PRIVATE tinyxml2::tinyxml2 mien::warnings)
# The BML 1.0 faceLexeme lexicon (lexeme -> FACS AUs), compiled in; parsed by bml.cpp.
include("${PROJECT_SOURCE_DIR}/runtime/cmake/embed_text.cmake")
mien_embed_text(TARGET mien_eca FILE "${CMAKE_CURRENT_LIST_DIR}/data/lexemes.tsv"
  HEADER mien_eca/lexemes_tsv.hpp NAMESPACE mien::eca::data NAME kLexemesTsv)

# The shipped rules and conversation are compiled in: no arguments, no files needed.
foreach(_f rules conversation)
  file(READ "${CMAKE_CURRENT_LIST_DIR}/data/${_f}.txt" _text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/data/${_f}.txt")
  set(MIEN_TEXT "${_text}")
  set(_inc "${_f}")
  if(_f STREQUAL "conversation")
    set(_inc "script")
  endif()
  configure_file("${CMAKE_CURRENT_LIST_DIR}/src/text.inc.in" "${CMAKE_CURRENT_BINARY_DIR}/generated/default_${_inc}.inc" @ONLY)
endforeach()

# The bank the sample plays, evolved at build time by the evolver in batch mode with
# simulated users (make_bank.cmake says how). MIEN_ECA_BANK_FROM names a bank another
# build tree evolved from the same sources (the sanitizer presets name the release tree's,
# which CI builds first): when that file is there at configure time it is verified and
# copied instead of evolved again, because evolving under ASan takes ~260 s of CI's
# budget while the evolver's run paths are under ASan in the session and CLI tests.
set(MIEN_ECA_BANK_FROM "" CACHE FILEPATH "A bank to copy instead of evolving the sample's (empty: evolve)")
set(MIEN_ECA_BANK "${CMAKE_CURRENT_BINARY_DIR}/eca_demo.mienbank" CACHE INTERNAL "The ECA sample's bank")
if(MIEN_ECA_BANK_FROM AND EXISTS "${MIEN_ECA_BANK_FROM}")
  message(STATUS "eca bank: copied from ${MIEN_ECA_BANK_FROM}")
  add_custom_command(OUTPUT "${MIEN_ECA_BANK}"
    COMMAND mien-evolver bank verify "${MIEN_ECA_BANK_FROM}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${MIEN_ECA_BANK_FROM}" "${MIEN_ECA_BANK}"
    DEPENDS mien-evolver "${MIEN_ECA_BANK_FROM}"
    COMMENT "eca_demo.mienbank: verified and copied from ${MIEN_ECA_BANK_FROM}"
    VERBATIM)
else()
  add_custom_command(OUTPUT "${MIEN_ECA_BANK}"
    COMMAND "${CMAKE_COMMAND}" "-DEVOLVER=$<TARGET_FILE:mien-evolver>" "-DOUT=${MIEN_ECA_BANK}"
            "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/bank_runs" -P "${CMAKE_CURRENT_LIST_DIR}/make_bank.cmake"
    DEPENDS mien-evolver "${CMAKE_CURRENT_LIST_DIR}/make_bank.cmake"
    COMMENT "mien-evolver: evolving the ECA sample's bank (6 emotions, simulated users)"
    VERBATIM)
endif()
add_custom_target(mien_eca_bank ALL DEPENDS "${MIEN_ECA_BANK}")

add_executable(mien-eca-demo src/main.cpp)
mien_no_fuzz_coverage(mien-eca-demo)
target_include_directories(mien-eca-demo PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_compile_definitions(mien-eca-demo PRIVATE MIEN_ECA_DEFAULT_BANK="${MIEN_ECA_BANK}")
target_link_libraries(mien-eca-demo PRIVATE mien_eca mien::rig mien::bank_writer mien::warnings)
add_dependencies(mien-eca-demo mien_eca_bank)
