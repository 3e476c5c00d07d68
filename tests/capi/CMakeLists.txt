# tests/capi — the C API (runtime/capi, mien/mien.h): bit-equal to the C++ API, the same
# errors, no allocation after set-up; its consumers (samples/minimal_c: C and Python
# ctypes) print what the C++ API prints; the shared library exports mien.h and nothing else.
mien_add_test(mien_test_capi SOURCES c_api_test.cpp LIBS mien::c mien::runtime mien::bank_writer)
target_include_directories(mien_test_capi PRIVATE "${CMAKE_CURRENT_LIST_DIR}/../runtime")
# Its own executable: it replaces the global operator new to count allocations
# (tests/support/counting_new.cpp).
mien_add_test(mien_test_capi_alloc SOURCES c_api_alloc_test.cpp ../support/counting_new.cpp
  LIBS mien::c mien::runtime mien::bank_writer)
target_include_directories(mien_test_capi_alloc PRIVATE "${CMAKE_CURRENT_LIST_DIR}/../runtime"
  "${CMAKE_CURRENT_LIST_DIR}/../support")

get_target_property(_abi mien_c MIEN_ABI_VERSION)
add_executable(mien_capi_reference reference.cpp)
target_link_libraries(mien_capi_reference PRIVATE mien::runtime mien::warnings)
target_compile_definitions(mien_capi_reference PRIVATE MIEN_VERSION_STRING="${PROJECT_VERSION}"
  MIEN_ABI_VERSION=${_abi})

# The sample bank when the tools are built (the ECA sample's evolved bank), else the
# consumer test's prototype bank.
if(TARGET mien_eca_bank)
  set(_bank "${MIEN_ECA_BANK}")
  set(_fixture "")
else()
  set(_bank "${CMAKE_CURRENT_BINARY_DIR}/../consumer/anger.mienbank")
  set(_fixture consumer_bank)
endif()
set(_drive "-DREF=$<TARGET_FILE:mien_capi_reference>" "-DBANK=${_bank}" -DSEED=7
  -P "${CMAKE_CURRENT_LIST_DIR}/same_output.cmake")
add_test(NAME capi.c_matches_cpp COMMAND "${CMAKE_COMMAND}" "-DRUN=$<TARGET_FILE:minimal_c>" ${_drive})
set(_capi_tests capi.c_matches_cpp)
if(MIEN_SHARED)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME capi.python_matches_cpp COMMAND "${CMAKE_COMMAND}" "-DRUN=${Python3_EXECUTABLE}"
    "-DPRE=${PROJECT_SOURCE_DIR}/samples/minimal_c/mien_ctypes.py|--lib|$<TARGET_FILE:mien_c>" ${_drive})
  add_test(NAME capi.exports_only_the_api COMMAND "${CMAKE_COMMAND}" "-DLIB=$<TARGET_FILE:mien_c>"
    "-DHEADER=${PROJECT_SOURCE_DIR}/runtime/capi/include/mien/mien.h" "-DNM=${CMAKE_NM}"
    -P "${CMAKE_CURRENT_LIST_DIR}/exports.cmake")
  list(APPEND _capi_tests capi.python_matches_cpp)
endif()
if(_fixture)
  set_tests_properties(${_capi_tests} PROPERTIES FIXTURES_REQUIRED ${_fixture})
endif()
