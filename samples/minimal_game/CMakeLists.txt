# samples/minimal_game — mien-minimal-game, the smallest game loop on the runtime (one
# file, main.cpp; README.md walks through it). Links mien::runtime only, so it builds in
# every configuration, the runtime-only preset included.
add_executable(mien-minimal-game main.cpp)
target_link_libraries(mien-minimal-game PRIVATE mien::runtime mien::warnings)

# Tests: the sample plays the FACS-prototype bank (made by the consumer tests' bank
# maker, tests/consumer/make_bank.cpp, which needs only the bank writer) and its output
# is checked; a missing or foreign file gives one line and a failing exit.
if(MIEN_BUILD_TESTS)
  set(_bank "${CMAKE_CURRENT_BINARY_DIR}/prototypes.mienbank")
  add_test(NAME minimal_game.make_bank COMMAND mien_consumer_make_bank "${_bank}")
  set_tests_properties(minimal_game.make_bank PROPERTIES FIXTURES_SETUP minimal_game_bank)
  # The picks are printed, anger lowers the brows (AU4), happiness pulls the lip corners
  # (AU12) after the switch, and every printed weight is in [0,1].
  add_test(NAME minimal_game.plays COMMAND mien-minimal-game "${_bank}")
  set_tests_properties(minimal_game.plays PROPERTIES FIXTURES_REQUIRED minimal_game_bank
    PASS_REGULAR_EXPRESSION "express anger 0\\.80 -> variant [0-9]+ \\(anger-[^)]+\\).* anger +AU4=0\\.[1-9][0-9]*.*express happiness 0\\.70 -> variant [0-9]+ \\(happiness-[^)]+\\).* happiness +AU4=[0-9.]+ AU12=0\\.[1-9]"
    FAIL_REGULAR_EXPRESSION "=-|=1\\.[0-9]*[1-9]|=[2-9]|nan|inf|mien-minimal-game:")
  add_test(NAME minimal_game.missing_file COMMAND mien-minimal-game "${CMAKE_CURRENT_BINARY_DIR}/no-such.mienbank")
  set_tests_properties(minimal_game.missing_file PROPERTIES
    PASS_REGULAR_EXPRESSION "^mien-minimal-game: [^\n]*no-such\\.mienbank: cannot open \\([^\n]*\\)\n?$")
  add_test(NAME minimal_game.missing_file_exit COMMAND mien-minimal-game "${CMAKE_CURRENT_BINARY_DIR}/no-such.mienbank")
  set_tests_properties(minimal_game.missing_file_exit PROPERTIES WILL_FAIL TRUE)
  add_test(NAME minimal_game.foreign_file COMMAND mien-minimal-game "${CMAKE_CURRENT_LIST_FILE}")
  set_tests_properties(minimal_game.foreign_file PROPERTIES
    PASS_REGULAR_EXPRESSION "^mien-minimal-game: [^\n]*CMakeLists\\.txt: [^\n]+\n?$")
endif()
