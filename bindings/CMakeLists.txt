# bindings/ — native side of the language bindings' tests: the reference program the
# JavaScript (WASM, bindings/js) and C# (bindings/csharp) bindings are compared with,
# and the C# binding's tests against libmien.so (when mono's C# compiler is installed).
add_executable(mien_bindings_replay tests/replay.c)
target_link_libraries(mien_bindings_replay PRIVATE mien::c)
set_target_properties(mien_bindings_replay PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(mien_bindings_replay PRIVATE -Wall -Wextra -Wpedantic -Werror)

# The sample bank when the tools are built (the ECA sample's evolved bank), else the
# consumer test's prototype bank (as tests/capi).
if(TARGET mien_eca_bank)
  set(_bank "${MIEN_ECA_BANK}")
  set(_fixture "")
else()
  set(_bank "${PROJECT_BINARY_DIR}/tests/consumer/anger.mienbank")
  set(_fixture consumer_bank)
endif()

# The C# binding (csharp/Mien.cs) and its test program, compiled with mono's C# compiler
# and run by mono against libmien.so (so only with MIEN_SHARED=ON: the release preset).
find_program(MIEN_MCS mcs)
find_program(MIEN_MONO mono)
if(MIEN_SHARED AND MIEN_MCS AND MIEN_MONO)
  set(_exe "${CMAKE_CURRENT_BINARY_DIR}/csharp/MienReplay.exe")
  set(_cs "${CMAKE_CURRENT_LIST_DIR}/csharp/Mien.cs" "${CMAKE_CURRENT_LIST_DIR}/csharp/tests/Replay.cs")
  add_custom_command(OUTPUT "${_exe}"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/csharp"
    COMMAND "${MIEN_MCS}" -langversion:7.2 -warnaserror -out:${_exe} ${_cs}
    DEPENDS ${_cs} COMMENT "mcs: MienReplay.exe (the C# binding and its tests)" VERBATIM)
  add_custom_target(mien_csharp_tests ALL DEPENDS "${_exe}")
  set(_drive "-DREF=$<TARGET_FILE:mien_bindings_replay>" "-DMONO=${MIEN_MONO}" "-DRUN=${_exe}" "-DBANK=${_bank}")
  add_test(NAME csharp.matches_native COMMAND "${CMAKE_COMMAND}" -DMODE=replay ${_drive}
    "-DSCRIPT=${CMAKE_CURRENT_LIST_DIR}/tests/sequence.txt" -P "${CMAKE_CURRENT_LIST_DIR}/tests/same_output.cmake")
  add_test(NAME csharp.hostile_refused_alike COMMAND "${CMAKE_COMMAND}" -DMODE=hostile ${_drive}
    "-DDIR=${CMAKE_CURRENT_BINARY_DIR}/csharp/hostile" -P "${CMAKE_CURRENT_LIST_DIR}/tests/same_output.cmake")
  add_test(NAME csharp.api COMMAND "${MIEN_MONO}" "${_exe}" --api "${_bank}")
  set(_cs_tests csharp.matches_native csharp.hostile_refused_alike csharp.api)
  # mono's DllImport("mien") finds libmien.so on the library path.
  set_tests_properties(${_cs_tests} PROPERTIES
    ENVIRONMENT "LD_LIBRARY_PATH=$<TARGET_FILE_DIR:mien_c>" PASS_REGULAR_EXPRESSION "identical|api: ok")
  if(_fixture)
    set_tests_properties(${_cs_tests} PROPERTIES FIXTURES_REQUIRED ${_fixture})
  endif()
elseif(MIEN_SHARED)
  message(STATUS "bindings: mcs or mono not found; the C# binding's tests are skipped (.ci/install-deps installs them)")
endif()
