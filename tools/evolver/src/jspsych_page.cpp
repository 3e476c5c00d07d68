// jspsych_page.cpp — the files of the jsPsych participant page (jspsych_parts.hpp): its
// own, compiled in at build time from tools/evolver/participant/web (index.html, study.js,
// study.css) and the studio's shared face shading (tools/evolver/studio/web/app/face_shading.js),
// each by runtime/cmake/embed_text.cmake (tools/evolver/CMakeLists.txt); and the libraries,
// read from node_modules when a study is exported or served.
#include <array>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>

#include "jspsych_parts.hpp"
#include "mien/evolver/data/participant_face_shading_js.hpp"
#include "mien/evolver/data/participant_index_html.hpp"
#include "mien/evolver/data/participant_study_css.hpp"
#include "mien/evolver/data/participant_study_js.hpp"
#include "mien/evolver/evaluation_jspsych.hpp"

namespace mien::evolver::evaluation {

namespace jspsych {

namespace {

namespace fs = std::filesystem;

constexpr std::array<PageFile, 4> kPageFiles = {{
    {"index.html", data::kParticipantIndexHtml},
    {"study.js", data::kParticipantStudyJs},
    {"study.css", data::kParticipantStudyCss},
    {"face_shading.js", data::kParticipantFaceShadingJs},
}};

// The libraries copied from node_modules (npm packages pinned in the root package.json):
// the browser bundles of jsPsych and its plugins (each defines a global), three.js's
// module build and GLTFLoader with what it imports.
constexpr std::array<Vendored, 11> kVendored = {{
    {"jspsych/dist/index.browser.min.js", "vendor/jspsych/jspsych.js"},
    {"jspsych/css/jspsych.css", "vendor/jspsych/jspsych.css"},
    {"@jspsych/plugin-survey-html-form/dist/index.browser.min.js", "vendor/jspsych/plugin-survey-html-form.js"},
    {"@jspsych/plugin-html-button-response/dist/index.browser.min.js",
     "vendor/jspsych/plugin-html-button-response.js"},
    {"three/build/three.module.js", "vendor/three/three.module.js"},
    {"three/build/three.core.js", "vendor/three/three.core.js"},
    {"three/examples/jsm/loaders/GLTFLoader.js", "vendor/three/addons/loaders/GLTFLoader.js"},
    {"three/examples/jsm/utils/BufferGeometryUtils.js", "vendor/three/addons/utils/BufferGeometryUtils.js"},
    {"three/examples/jsm/utils/SkeletonUtils.js", "vendor/three/addons/utils/SkeletonUtils.js"},
    {"three/LICENSE", "vendor/three/LICENSE"},
    {"jspsych/package.json", "vendor/jspsych/package.json"},  // its MIT licence and version
}};

}  // namespace

std::span<const PageFile> page_files() { return kPageFiles; }

std::span<const Vendored> vendored_files() { return kVendored; }

std::string read_vendored(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": missing; run `npm ci` in the source tree");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path.string() + ": cannot read");
  std::size_t end = s.size();
  while (end > 0 && (s[end - 1] == '\n' || s[end - 1] == '\r')) --end;
  const std::size_t start = s.rfind('\n', end == 0 ? 0 : end - 1);
  const std::size_t line = start == std::string::npos ? 0 : start + 1;
  if (s.compare(line, 21, "//# sourceMappingURL=") == 0) s.resize(line);
  return s;
}

}  // namespace jspsych

std::optional<std::string> jspsych_page_file(std::string_view path, const std::filesystem::path& node_modules) {
  for (const jspsych::PageFile& f : jspsych::page_files())
    if (path == f.path) return std::string(f.text);
  for (const jspsych::Vendored& v : jspsych::vendored_files())
    if (path == v.to) return jspsych::read_vendored(node_modules / v.from);
  return std::nullopt;
}

}  // namespace mien::evolver::evaluation
