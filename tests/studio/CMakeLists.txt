# tests/studio — the studio: its HTTP API in process (GoogleTest + the cpp-httplib
# client) and the page in Debian's Chromium (Node's test runner + playwright-core).
mien_add_test(mien_test_studio SOURCES studio_test.cpp LIBS mien::studio mien::bank_writer PkgConfig::HTTPLIB)
mien_add_test(mien_test_studio_server SOURCES server_test.cpp LIBS mien::studio PkgConfig::HTTPLIB)
mien_add_test(mien_test_studio_study SOURCES study_mode_test.cpp LIBS mien::studio mien::bank_writer PkgConfig::HTTPLIB)

find_program(MIEN_NODE node REQUIRED)
# One ctest test per page test file (studio.browser.<name>), so they run beside the others
# and each has its own timeout. COST (seconds each took in CI at commit f8d8f62; ctest
# starts the costliest first when a fresh tree has no timing history of its own) puts the
# long page tests at the front, so the short C++ tests fill the other job at the end
# instead of one page test running alone there (~80 s of CI's time at f8d8f62).
set(_browser_cost study 110 reload 105 whole_run 85 editor 67 rough_edges 49 focus 44 strategy_labels 43
  screenshot 39 bad_input 34 eyes 20 shading 19 token 16 brows 16)
file(GLOB _browser_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/browser/*.test.mjs")
foreach(_file IN LISTS _browser_tests)
  get_filename_component(_name "${_file}" NAME)
  string(REPLACE ".test.mjs" "" _name "${_name}")
  add_test(NAME studio.browser.${_name}
    COMMAND "${MIEN_NODE}" --test "${_file}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  list(FIND _browser_cost ${_name} _at)
  set(_cost 30)  # a new page test: somewhere in the middle until it has a figure here
  if(_at GREATER_EQUAL 0)
    math(EXPR _at "${_at} + 1")
    list(GET _browser_cost ${_at} _cost)
  endif()
  set_tests_properties(studio.browser.${_name} PROPERTIES TIMEOUT 900 COST ${_cost}
    ENVIRONMENT "MIEN_EVOLVER=$<TARGET_FILE:mien-evolver>;MIEN_WRITE_DOCS=$ENV{MIEN_WRITE_DOCS}")
endforeach()
