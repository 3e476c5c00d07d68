# tests/studio — the studio: its HTTP API in process (GoogleTest + the cpp-httplib
# client) and the page in Debian's Chromium (Node's test runner + playwright-core).
mien_add_test(mien_test_studio SOURCES studio_test.cpp LIBS mien::studio mien::bank_writer PkgConfig::HTTPLIB)
mien_add_test(mien_test_studio_server SOURCES server_test.cpp LIBS mien::studio PkgConfig::HTTPLIB)
mien_add_test(mien_test_studio_study SOURCES study_mode_test.cpp LIBS mien::studio mien::bank_writer PkgConfig::HTTPLIB)

find_program(MIEN_NODE node REQUIRED)
add_test(NAME studio.browser
  COMMAND "${MIEN_NODE}" --test "${CMAKE_CURRENT_LIST_DIR}/browser/"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(studio.browser PROPERTIES TIMEOUT 900
  ENVIRONMENT "MIEN_EVOLVER=$<TARGET_FILE:mien-evolver>;MIEN_WRITE_DOCS=$ENV{MIEN_WRITE_DOCS}")
