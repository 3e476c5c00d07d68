# tools/rig — the rig toolkit: mien::rig (default FACS head generator, glTF loading and
# .glb writing, software renderer, contact sheets, GIFs) and mien-rig-gen, which writes
# the default head into the build tree (default_head.glb) at build time.
find_package(glm REQUIRED)
find_library(MIEN_STB_LIBRARY NAMES stb REQUIRED)   # Debian libstb-dev: stb_image_write
find_package(GIF REQUIRED)                          # Debian libgif-dev: giflib

file(GLOB _rig_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/src/*.cpp")
add_library(mien_rig STATIC ${_rig_sources})
mien_unity(mien_rig)
add_library(mien::rig ALIAS mien_rig)
target_include_directories(mien_rig PUBLIC "${CMAKE_CURRENT_LIST_DIR}/include")
target_link_libraries(mien_rig
  PUBLIC mien::runtime mien::deformer glm::glm
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json GIF::GIF ${MIEN_STB_LIBRARY} mien::warnings)
target_compile_features(mien_rig PUBLIC cxx_std_20)

add_executable(mien-rig-gen "${CMAKE_CURRENT_LIST_DIR}/gen/main.cpp")
mien_no_fuzz_coverage(mien-rig-gen)
target_link_libraries(mien-rig-gen PRIVATE mien::rig mien::warnings)

set(MIEN_DEFAULT_HEAD_GLB "${PROJECT_BINARY_DIR}/default_head.glb" CACHE INTERNAL "Generated default head")
add_custom_command(OUTPUT "${MIEN_DEFAULT_HEAD_GLB}"
  COMMAND mien-rig-gen "${MIEN_DEFAULT_HEAD_GLB}"
  DEPENDS mien-rig-gen
  COMMENT "mien-rig-gen: writing the default FACS head (default_head.glb)"
  VERBATIM)
add_custom_target(mien_default_head ALL DEPENDS "${MIEN_DEFAULT_HEAD_GLB}")
