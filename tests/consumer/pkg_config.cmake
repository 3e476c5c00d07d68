# tests/consumer/pkg_config.cmake — ctest driver: the C API used without CMake, as a C
# programmer would: install mien into a prefix, then build samples/minimal_c/main.c with
# the plain C compiler in strict C99 and the flags `pkg-config mien` gives, and run it.
# -DSRC=<mien source> -DBIN=<scratch dir> -DPREFIX=<install prefix> -DMIEN_BUILD=<build tree>
# -DBANK=<bank> -DCC=<C compiler> [-DSTATIC=ON: pkg-config --static]
file(REMOVE_RECURSE "${BIN}" "${PREFIX}")
file(MAKE_DIRECTORY "${BIN}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${MIEN_BUILD}" --prefix "${PREFIX}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
file(GLOB_RECURSE pc "${PREFIX}/*/mien.pc")
if(NOT pc)
  message(FATAL_ERROR "the install has no mien.pc")
endif()
get_filename_component(pcdir "${pc}" DIRECTORY)
set(ENV{PKG_CONFIG_PATH} "${pcdir}")
set(static)
if(STATIC)
  set(static --static)
endif()
execute_process(COMMAND pkg-config ${static} --cflags --libs mien RESULT_VARIABLE rc OUTPUT_VARIABLE flags
                ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(rc)
  message(FATAL_ERROR "pkg-config mien failed: ${err}")
endif()
message(STATUS "pkg-config ${static} --cflags --libs mien: ${flags}")
separate_arguments(flags UNIX_COMMAND "${flags}")
execute_process(COMMAND "${CC}" -std=c99 -pedantic-errors -Wall -Wextra -Werror "${SRC}/samples/minimal_c/main.c"
                        -o "${BIN}/minimal_c" ${flags}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "${CC} -std=c99 with pkg-config's flags failed:\n${out}\n${err}")
endif()
# The shared library is found where the prefix has it, as a user's LD_LIBRARY_PATH would.
get_filename_component(libdir "${pcdir}" DIRECTORY)
set(ENV{LD_LIBRARY_PATH} "${libdir}")
execute_process(COMMAND "${BIN}/minimal_c" "${BANK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc)
  message(FATAL_ERROR "minimal_c failed (${rc}): ${err}")
endif()
if(NOT out MATCHES "\\(ABI [0-9]+\\): [0-9]+ controls, [1-9][0-9]* anger variants" OR NOT out MATCHES "anger #3: variant [0-9]+\n  AU1 ")
  message(FATAL_ERROR "unexpected output: ${out}")
endif()
message(STATUS "minimal_c built by ${CC} -std=c99 from pkg-config's flags ran")
