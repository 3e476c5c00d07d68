# tests/consumer/consume.cmake — ctest driver: configure, build and run the consumer.
# -DMODE=subdirectory|package -DSRC=<mien source> -DBIN=<scratch dir> -DBANK=<file>
# [-DPREFIX=<install prefix>] [-DMIEN_BUILD=<mien build tree to install from>]
# [-DCXX_FLAGS=...] [-DLD_FLAGS=...] (the parent build's, e.g. sanitizers)
# Runs `game` (mien::runtime alone) and `skin` (mien::deformer) on the bank.
file(REMOVE_RECURSE "${BIN}")
set(extra)
if(MODE STREQUAL "package")
  execute_process(COMMAND "${CMAKE_COMMAND}" --install "${MIEN_BUILD}" --prefix "${PREFIX}"
                  RESULT_VARIABLE rc OUTPUT_QUIET)
  if(rc)
    message(FATAL_ERROR "cmake --install failed: ${rc}")
  endif()
  set(extra "-DCMAKE_PREFIX_PATH=${PREFIX}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${SRC}/tests/consumer" -B "${BIN}" -G Ninja
                -DMIEN_CONSUME=${MODE} "-DMIEN_RUNTIME_DIR=${SRC}/runtime" ${extra}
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
