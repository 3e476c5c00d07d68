# mien_declared_functions(OUT FILE MARKER) — the names of the functions FILE declares on
# lines that begin with MARKER (e.g. MIEN_API in mien/mien.h), in order, into OUT: the
# first identifier on such a line followed by '('. One parser for everything that
# follows mien.h's function list: the shared library's export test
# (tests/capi/exports.cmake) and the WebAssembly module's export list (bindings/js).
# Usable from a project and from a `cmake -P` script.
function(mien_declared_functions out file marker)
  file(STRINGS "${file}" _decls REGEX "^${marker} ")
  set(_names)
  foreach(_d IN LISTS _decls)
    if(_d MATCHES "([A-Za-z_][A-Za-z0-9_]*)\\(")
      list(APPEND _names "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  set(${out} "${_names}" PARENT_SCOPE)
endfunction()
