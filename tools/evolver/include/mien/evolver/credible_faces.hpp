// mien/evolver/credible_faces.hpp — the credible faces of each emotion: its EMFACS
// prototype(s) and their accepted alternatives (closed- and open-mouth smiles, Table
// 5's "or" AUs, the EMFACS variants of each emotion), each as AU levels. Data —
// tools/evolver/data/credible_faces.json, every face with its source — compiled into
// the evolver at build time. The `mien` strategy starts its population around them;
// the discerning simulated user builds its own wanted variant from one of them.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mien/emotion.hpp"

namespace mien::evolver {

struct CredibleFace {
  Emotion emotion = Emotion::Neutral;
  std::string name;                           // "open-mouth smile"
  std::vector<std::pair<int, float>> aus;     // (AU number, level in (0,1]), ascending AU
  std::string source;                         // "EMFACS (Friesen & Ekman 1983): 6+12+25+26"
};

// The compiled-in table, parsed once (thread-safe).
std::span<const CredibleFace> credible_faces();
// The faces of one emotion, in table order (at least one per basic emotion).
std::vector<const CredibleFace*> credible_faces(Emotion e);

// Parses the data file's JSON form; throws std::invalid_argument naming the face and
// field on bad input (unknown emotion or AU, level outside (0,1], no AUs).
std::vector<CredibleFace> parse_credible_faces(std::string_view json_text);

// The face as one weight per control (AUs the rig lacks are dropped).
std::vector<float> to_weights(const CredibleFace& f, const std::vector<std::string>& controls);

}  // namespace mien::evolver
