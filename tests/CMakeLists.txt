# GoogleTest suites, one folder per part of the tree (tests/runtime mirrors runtime/, ...).
include(GoogleTest)

# Where tests find ../shared/assets (real rigs made by others); tests skip when absent.
get_filename_component(MIEN_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)

# mien_add_test(NAME SOURCES... LIBS...): one gtest executable registered with ctest.
function(mien_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main mien::warnings)
  # Test code itself is compiled at -O1 in Release: what it tests (the libraries) keeps
  # the build's -O3, and -O1 compiles the GoogleTest-heavy test files ~35% faster
  # (docs/reliability.md, "CI time").
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  mien_no_fuzz_coverage(${name})
  target_compile_definitions(${name} PRIVATE
    MIEN_SHARED_DIR="${MIEN_SHARED_DIR}"
    MIEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MIEN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(runtime)
add_subdirectory(bank)
add_subdirectory(capi)
if(MIEN_BUILD_TOOLS)
  foreach(_part rig evolver studio eca_demo)
    add_subdirectory(${_part})
  endforeach()
endif()

# A game embedding the runtime alone: add_subdirectory(runtime) and find_package(mien)
# in a separate CMake project (needs only FlatBuffers and GLM).
add_executable(mien_consumer_make_bank consumer/make_bank.cpp)
target_link_libraries(mien_consumer_make_bank PRIVATE mien::bank_writer)
set(_cbank "${CMAKE_CURRENT_BINARY_DIR}/consumer/anger.mienbank")
add_test(NAME consumer.make_bank COMMAND mien_consumer_make_bank "${_cbank}")
set_tests_properties(consumer.make_bank PROPERTIES FIXTURES_SETUP consumer_bank)
foreach(_mode subdirectory package)
  add_test(NAME consumer.${_mode} COMMAND "${CMAKE_COMMAND}" -DMODE=${_mode} "-DSRC=${PROJECT_SOURCE_DIR}"
    "-DBIN=${CMAKE_CURRENT_BINARY_DIR}/consumer/${_mode}" "-DBANK=${_cbank}"
    "-DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/consumer/prefix" "-DMIEN_BUILD=${PROJECT_BINARY_DIR}"
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLD_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    "-DCXX=${CMAKE_CXX_COMPILER}" "-DCC=${CMAKE_C_COMPILER}"
    "-DC_TYPE=$<IF:$<BOOL:${MIEN_SHARED}>,SHARED_LIBRARY,STATIC_LIBRARY>"
    -P "${CMAKE_CURRENT_LIST_DIR}/consumer/consume.cmake")
  set_tests_properties(consumer.${_mode} PROPERTIES FIXTURES_REQUIRED consumer_bank TIMEOUT 600)
endforeach()
# The C API without CMake: plain C99 and pkg-config against an installed prefix. Not in
# the sanitizer trees, whose libraries need the sanitizer runtimes a plain cc link lacks.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME consumer.pkg_config COMMAND "${CMAKE_COMMAND}" "-DSRC=${PROJECT_SOURCE_DIR}"
    "-DBIN=${CMAKE_CURRENT_BINARY_DIR}/consumer/pkg_config" "-DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/consumer/pc_prefix"
    "-DMIEN_BUILD=${PROJECT_BINARY_DIR}" "-DBANK=${_cbank}" "-DCC=${CMAKE_C_COMPILER}"
    "-DSTATIC=$<NOT:$<BOOL:${MIEN_SHARED}>>" -P "${CMAKE_CURRENT_LIST_DIR}/consumer/pkg_config.cmake")
  set_tests_properties(consumer.pkg_config PROPERTIES FIXTURES_REQUIRED consumer_bank TIMEOUT 300)
endif()
