# tests/studio — the studio: its HTTP API in process (GoogleTest + the cpp-httplib
# client) and the page in Debian's Chromium (Node's test runner + playwright-core).
# The API, the server's connection handling and study mode: one executable, one unity
# file (docs/reliability.md, "CI time").
mien_add_test(mien_test_studio SOURCES studio_test.cpp server_test.cpp study_mode_test.cpp
  LIBS mien::studio mien::bank_writer PkgConfig::HTTPLIB)
mien_unity(mien_test_studio)

find_program(MIEN_NODE node REQUIRED)
# One ctest test per page test file (studio.browser.<name>), so they run beside the others
# and each has its own timeout.
file(GLOB _browser_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/browser/*.test.mjs")
foreach(_file IN LISTS _browser_tests)
  get_filename_component(_name "${_file}" NAME)
  string(REPLACE ".test.mjs" "" _name "${_name}")
  add_test(NAME studio.browser.${_name}
    COMMAND "${MIEN_NODE}" --test "${_file}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(studio.browser.${_name} PROPERTIES TIMEOUT 900
    ENVIRONMENT "MIEN_EVOLVER=$<TARGET_FILE:mien-evolver>;MIEN_WRITE_DOCS=$ENV{MIEN_WRITE_DOCS}")
endforeach()
