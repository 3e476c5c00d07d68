# tests/consumer/consume.cmake — ctest driver: configure, build and run the consumer.
# -DMODE=subdirectory|package -DSRC=<mien source> -DBIN=<scratch dir> -DBANK=<file>
# [-DPREFIX=<install prefix>] [-DMIEN_BUILD=<mien build tree to install from>]
# [-DCXX_FLAGS=...] [-DLD_FLAGS=...] (the parent build's, e.g. sanitizers)
# [-DC_TYPE=SHARED_LIBRARY|STATIC_LIBRARY] (what mien::c must be in package mode)
# Runs `game` (mien::runtime alone), `skin` (mien::deformer) and `minimal_c` (mien::c) on the bank.
file(REMOVE_RECURSE "${BIN}")
set(extra)
if(MODE STREQUAL "package")
  execute_process(COMMAND "${CMAKE_COMMAND}" --install "${MIEN_BUILD}" --prefix "${PREFIX}"
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(rc)
    message(FATAL_ERROR "cmake --install failed: ${rc}")
  endif()
  set(extra "-DCMAKE_PREFIX_PATH=${PREFIX}" "-DMIEN_EXPECT_C_TYPE=${C_TYPE}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${SRC}/tests/consumer" -B "${BIN}" -G Ninja
                -DMIEN_CONSUME=${MODE} "-DMIEN_RUNTIME_DIR=${SRC}/runtime" "-DMIEN_SOURCE_DIR=${SRC}" ${extra}
                "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LD_FLAGS}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "configure failed:\n${out}\n${err}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BIN}" -j2 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "build failed:\n${out}\n${err}")
endif()
execute_process(COMMAND "${BIN}/game" "${BANK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "game failed (${rc}): ${err}")
endif()
message(STATUS "${out}")
if(NOT out MATCHES "anger: strongest AU(4|5|7|23)=")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
# The deformer moves the anger AU's vertex and leaves the smile's alone.
execute_process(COMMAND "${BIN}/skin" "${BANK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "skin failed (${rc}): ${err}")
endif()
message(STATUS "${out}")
if(NOT out MATCHES "skin: AU4 vertex up (0\\.[1-9][0-9]|1\\.00), AU12 vertex up 0\\.00")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
# The C API: the sample's three takes of anger.
execute_process(COMMAND "${BIN}/minimal_c" "${BANK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "minimal_c failed (${rc}): ${err}")
endif()
if(NOT out MATCHES "anger #3: variant [0-9]+\n  AU1 ")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
message(STATUS "minimal_c ran")
