# tools/evolver — the offline evolver: mien::evolver_core (library, src/), the studio
# (mien::studio, studio/) and the mien-evolver command-line program (cli/).
file(GLOB _core_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/src/*.cpp")
add_library(mien_evolver_core STATIC ${_core_sources})
mien_unity(mien_evolver_core)
add_library(mien::evolver_core ALIAS mien_evolver_core)
target_include_directories(mien_evolver_core PUBLIC "${CMAKE_CURRENT_LIST_DIR}/include")
target_link_libraries(mien_evolver_core
  PUBLIC mien::runtime mien::bank_writer nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::FANN PkgConfig::SQLITE3 mien::warnings)

# The FACS data tables (data/*.json: plausibility rules, credible faces) are compiled in,
# each as one string constant in a generated private header (runtime/cmake/embed_text.cmake,
# the runtime's ARKit table uses the same). Editing a table re-runs CMake and rebuilds it.
include("${PROJECT_SOURCE_DIR}/runtime/cmake/embed_text.cmake")
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/data/plausibility.json"
  HEADER mien/evolver/data/plausibility_data.hpp NAMESPACE mien::evolver::data NAME kPlausibilityJson)
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/data/credible_faces.json"
  HEADER mien/evolver/data/credible_faces_data.hpp NAMESPACE mien::evolver::data NAME kCredibleFacesJson)
# Each emotion's signature: the AUs without which it does not read (signature.hpp).
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/data/signatures.tsv"
  HEADER mien/evolver/data/signatures_data.hpp NAMESPACE mien::evolver::data NAME kSignaturesTsv)
# The dissertation's participant-evaluation figures, printed beside mien's (evaluation_stats).
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/data/evaluation_dissertation.json"
  HEADER mien/evolver/data/evaluation_dissertation_data.hpp NAMESPACE mien::evolver::data
  NAME kEvaluationDissertationJson)
# The participant page (the jsPsych study, evaluation_jspsych.hpp): its own files in
# participant/web and the studio's shared face shading, compiled in so that
# `evaluation jspsych` / `study export` write them and the studio's /take/<key>/ pages
# serve them from the binary (jspsych_page.cpp); the libraries come from node_modules.
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/participant/web/index.html"
  HEADER mien/evolver/data/participant_index_html.hpp NAMESPACE mien::evolver::data NAME kParticipantIndexHtml)
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/participant/web/study.js"
  HEADER mien/evolver/data/participant_study_js.hpp NAMESPACE mien::evolver::data NAME kParticipantStudyJs)
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/participant/web/study.css"
  HEADER mien/evolver/data/participant_study_css.hpp NAMESPACE mien::evolver::data NAME kParticipantStudyCss)
mien_embed_text(TARGET mien_evolver_core FILE "${CMAKE_CURRENT_LIST_DIR}/studio/web/app/face_shading.js"
  HEADER mien/evolver/data/participant_face_shading_js.hpp NAMESPACE mien::evolver::data NAME kParticipantFaceShadingJs)
# Student's t and the binomial distribution for the evaluation's statistics (header-only).
find_package(Boost 1.74 REQUIRED)
target_link_libraries(mien_evolver_core PRIVATE Boost::headers)
target_link_libraries(mien_evolver_core PRIVATE mien::rig)  # the jsPsych study's face.glb (jspsych_face.cpp)

add_subdirectory(studio)

file(GLOB _cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/cli/*.cpp")
add_executable(mien-evolver ${_cli_sources})
mien_unity(mien-evolver)
mien_no_fuzz_coverage(mien-evolver)
target_include_directories(mien-evolver PRIVATE "${CMAKE_CURRENT_LIST_DIR}/cli")
target_link_libraries(mien-evolver PRIVATE mien::evolver_core mien::rig mien::studio mien::runtime
  mien::bank_writer nlohmann_json::nlohmann_json mien::warnings)
# `study export` copies jsPsych and three.js from the source tree's node_modules (npm ci).
target_compile_definitions(mien-evolver PRIVATE MIEN_NODE_MODULES_DIR="${PROJECT_SOURCE_DIR}/node_modules")
