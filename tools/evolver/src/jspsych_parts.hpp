// jspsych_parts.hpp — what the pieces of the jsPsych study (mien/evolver/evaluation_jspsych.hpp)
// share, private to the evolver library:
//   evaluation_jspsych.cpp  study.json, the export directory, the answers back;
//   jspsych_face.cpp        face.glb (the rig with one baked animation per slot);
//   jspsych_page.cpp        the page's own files (compiled in from tools/evolver/participant/web
//                           and the studio's face_shading.js) and the vendored libraries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/evolver/evaluation.hpp"

namespace mien::evolver::evaluation::jspsych {

inline constexpr const char* kGlb = "face.glb";

// Animation slots: rated stimulus i is slot i; pair j's evolved side is slot R + 2j, its
// manual side R + 2j + 1 (pair_slot). slot_names gives each slot the name "a<k>", k a
// seeded random permutation of the slots, so neither a name nor the order of face.glb
// follows the design's order (which groups emotions and sources).
std::vector<std::string> slot_names(const Design& design, std::uint64_t seed);
std::size_t pair_slot(const Design& design, std::size_t pair, Source side);

// A file the page loads, by its path in the export directory.
struct PageFile {
  std::string_view path;
  std::string_view text;
};
// The page's own files: index.html, study.js, study.css, face_shading.js.
std::span<const PageFile> page_files();

// A library copied from node_modules (npm packages pinned in the root package.json).
struct Vendored {
  const char* from;  // relative to node_modules
  const char* to;    // relative to the export directory
};
std::span<const Vendored> vendored_files();
// A vendored file's text without a last "//# sourceMappingURL=" line (the maps are not
// shipped, and the comments point at a CDN); std::runtime_error naming it when missing.
std::string read_vendored(const std::filesystem::path& path);

}  // namespace mien::evolver::evaluation::jspsych
