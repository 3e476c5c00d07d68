# tests/fuzz — libFuzzer targets (clang only: the `fuzz` preset) for every input mien
# reads from outside: banks (open + playback + RigMap + deformer + sample_preview), glTF
# rigs, the ECA sample's rules and BML, the command rater's reply lines and the studio's
# request fields. The build writes the seed corpora (make_seeds.cpp); ctest runs each target for
# MIEN_FUZZ_SECONDS with its corpus in the build tree. docs/reliability.md: what each
# target asserts and the figures of a long run.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MIEN_BUILD_FUZZ needs clang (libFuzzer); configure with the `fuzz` preset")
endif()
if(NOT MIEN_BUILD_TOOLS)
  message(FATAL_ERROR "MIEN_BUILD_FUZZ needs MIEN_BUILD_TOOLS=ON (the targets fuzz the tools' parsers)")
endif()

set(MIEN_FUZZ_SECONDS 30 CACHE STRING "Seconds ctest runs each fuzz target")
set(MIEN_FUZZ_RSS_MB 2048 CACHE STRING "libFuzzer -rss_limit_mb: more is a memory failure")
set(MIEN_FUZZ_TIMEOUT 10 CACHE STRING "libFuzzer -timeout: seconds one input may take")

# The seed corpora, written by the build into seeds/<target>/.
set(_seeds "${CMAKE_CURRENT_BINARY_DIR}/seeds")
add_executable(mien_fuzz_make_seeds make_seeds.cpp)
mien_no_fuzz_coverage(mien_fuzz_make_seeds)
target_link_libraries(mien_fuzz_make_seeds PRIVATE mien::bank_writer mien::rig nlohmann_json::nlohmann_json
  mien::warnings)
set(_rules_txt "${PROJECT_SOURCE_DIR}/samples/eca_demo/data/rules.txt")
set(_greeting_bml "${PROJECT_SOURCE_DIR}/samples/eca_demo/data/greeting.bml")
add_custom_command(OUTPUT "${_seeds}/stamp"
  COMMAND "${CMAKE_COMMAND}" -E rm -rf "${_seeds}"
  COMMAND mien_fuzz_make_seeds "${_seeds}" "${_rules_txt}" "${_greeting_bml}"
  COMMAND "${CMAKE_COMMAND}" -E touch "${_seeds}/stamp"
  DEPENDS mien_fuzz_make_seeds "${_rules_txt}" "${_greeting_bml}"
  COMMENT "fuzz: writing the seed corpora"
  VERBATIM)
add_custom_target(mien_fuzz_seeds DEPENDS "${_seeds}/stamp")

# mien_add_fuzzer(NAME SOURCE LIBS... [DICT file]): fuzz_<NAME>, and a ctest test
# fuzz.<NAME> running it for MIEN_FUZZ_SECONDS on corpus/<NAME> (grown) + seeds/<NAME>.
function(mien_add_fuzzer name)
  cmake_parse_arguments(F "" "DICT" "LIBS" ${ARGN})
  set(_exe fuzz_${name})
  add_executable(${_exe} fuzz_${name}.cpp)
  target_link_libraries(${_exe} PRIVATE ${F_LIBS} mien::warnings)
  target_link_options(${_exe} PRIVATE -fsanitize=fuzzer)
  add_dependencies(${_exe} mien_fuzz_seeds)
  set(_corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}")
  set(_work "${CMAKE_CURRENT_BINARY_DIR}/work/${name}")
  file(MAKE_DIRECTORY "${_corpus}" "${_work}")
  set(_args -max_total_time=${MIEN_FUZZ_SECONDS} -rss_limit_mb=${MIEN_FUZZ_RSS_MB}
      -timeout=${MIEN_FUZZ_TIMEOUT} -print_final_stats=1 -artifact_prefix=${_work}/)
  if(F_DICT)
    list(APPEND _args -dict=${CMAKE_CURRENT_LIST_DIR}/${F_DICT})
  endif()
  add_test(NAME fuzz.${name} COMMAND ${_exe} ${_args} "${_corpus}" "${_seeds}/${name}"
    WORKING_DIRECTORY "${_work}")
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600 LABELS fuzz)
endfunction()

mien_add_fuzzer(bank LIBS mien::runtime mien::deformer mien::bank_writer)
mien_add_fuzzer(gltf LIBS mien::rig DICT gltf.dict)
mien_add_fuzzer(rules LIBS mien_eca)
mien_add_fuzzer(bml LIBS mien_eca mien::bank_writer DICT bml.dict)
mien_add_fuzzer(rater_reply LIBS mien::evolver_core DICT json.dict)
mien_add_fuzzer(studio_fields LIBS mien::studio DICT json.dict)
target_include_directories(fuzz_studio_fields PRIVATE "${PROJECT_SOURCE_DIR}/tools/evolver/studio/src")
