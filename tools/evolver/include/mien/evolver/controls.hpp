// mien/evolver/controls.hpp — the evolver's view of a rig's controls: the default
// 39-control list as strings, lookup by name, and the FACS facts (Table 5 target
// AUs, EMFACS prototypes, composites) expressed as control indices.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/emotion.hpp"

namespace mien::evolver {

// The default head's 43 controls in order (mien::facs::kDefaultControls).
const std::vector<std::string>& default_controls();

// Index of `name` in `controls` (case-insensitive), or -1.
int control_index(const std::vector<std::string>& controls, std::string_view name);

// Index of AU `au` ("AU<n>") in `controls`, or -1 when the rig lacks it.
int au_index(const std::vector<std::string>& controls, int au);

// Indices of the emotion's Table-5 target AUs present in `controls`, ascending.
std::vector<int> target_indices(const std::vector<std::string>& controls, Emotion e);

// Indices of the emotion's EMFACS prototype AUs present in `controls`, ascending.
std::vector<int> prototype_indices(const std::vector<std::string>& controls, Emotion e);

// Index of the emotion's composite control ("Anger", ...) or -1.
int composite_index(const std::vector<std::string>& controls, Emotion e);

// The emotion named by `text` (canonical names, composite names, common adjectives),
// or Neutral when it names none. Local to the evolver so it needs no runtime code.
bool parse_emotion_name(std::string_view text, Emotion& out);

// The face as seen: every AU's activation with the composites folded in
// (eff[au] = min(1, w[au] + sum of w[composite] driving it)); composites read 0.
// A CompositeFold resolves one rig's composites by name once; code that sees many faces
// of one rig (the evolver's breeding, a simulated user) keeps one and calls apply().
class CompositeFold {
 public:
  explicit CompositeFold(const std::vector<std::string>& controls);
  std::size_t size() const { return size_; }
  // `face` has size() weights; `eff` receives size() weights.
  void apply(const float* face, std::span<float> eff) const;
  std::vector<float> apply(const float* face) const;

 private:
  struct Composite {
    int index;                // the composite control
    std::vector<int> drives;  // the control indices of the AUs it drives
  };
  std::size_t size_ = 0;
  std::vector<Composite> composites_;
};

// effective_face() for one face of a rig seen once (resolves the composites each call).
// `face` has one weight per control.
std::vector<float> effective_face(const std::vector<std::string>& controls, const float* face);

}  // namespace mien::evolver
