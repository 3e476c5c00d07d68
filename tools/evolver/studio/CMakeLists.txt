# tools/evolver/studio — the designer's web UI: mien::studio (the HTTP server, the
# studio's state and the rater an IGA run waits on) and the static web root in the
# build tree (the page from web/ plus three.js from node_modules, installed by npm ci).

file(GLOB _studio_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/src/*.cpp")
add_library(mien_studio STATIC ${_studio_sources})
mien_unity(mien_studio)
# server.cpp's Server::Impl holds its file-local HttpCore: compiled alone, as its own
# main file (in a unity file GCC warns of the anonymous namespace, -Wsubobject-linkage).
set_source_files_properties(src/server.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_library(mien::studio ALIAS mien_studio)
target_include_directories(mien_studio PUBLIC "${CMAKE_CURRENT_LIST_DIR}/include")
target_link_libraries(mien_studio
  PUBLIC mien::evolver_core mien::rig nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::HTTPLIB mien::warnings)

# The web root: web/ as is, three.js under vendor/three (build/ and examples/jsm as addons/).
set(_three "${PROJECT_SOURCE_DIR}/node_modules/three")
if(NOT EXISTS "${_three}/build/three.module.js")
  find_program(MIEN_NPM npm)
  if(MIEN_NPM)
    message(STATUS "studio: three.js missing; running npm ci in ${PROJECT_SOURCE_DIR}")
    execute_process(COMMAND "${MIEN_NPM}" ci --no-audit --no-fund WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                    RESULT_VARIABLE _npm_rc)
  endif()
  if(NOT EXISTS "${_three}/build/three.module.js")
    message(FATAL_ERROR "studio: ${_three} is missing; run `npm ci` in ${PROJECT_SOURCE_DIR} (.ci/install-deps does)")
  endif()
endif()
set(MIEN_STUDIO_WEB_DIR "${PROJECT_BINARY_DIR}/studio_web" CACHE INTERNAL "The studio's static web root")
add_custom_target(mien_studio_web ALL
  COMMAND "${CMAKE_COMMAND}" -E copy_directory "${CMAKE_CURRENT_LIST_DIR}/web" "${MIEN_STUDIO_WEB_DIR}"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${MIEN_STUDIO_WEB_DIR}/vendor/three"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_three}/build/three.module.js" "${_three}/build/three.core.js"
          "${MIEN_STUDIO_WEB_DIR}/vendor/three/"
  COMMAND "${CMAKE_COMMAND}" -E copy_directory "${_three}/examples/jsm" "${MIEN_STUDIO_WEB_DIR}/vendor/three/addons"
  COMMENT "studio: web root ${MIEN_STUDIO_WEB_DIR}"
  VERBATIM)
add_dependencies(mien_studio mien_studio_web)
target_compile_definitions(mien_studio PRIVATE MIEN_STUDIO_WEB_DIR="${MIEN_STUDIO_WEB_DIR}"
  MIEN_NODE_MODULES_DIR="${PROJECT_SOURCE_DIR}/node_modules")
