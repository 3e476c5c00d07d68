// mien/studio/frames.hpp — what the page plays: keyframes (control weights) turned into
// per-frame morph-target weights of the rig on show, by the runtime's own preview
// timeline (mien::sample_preview: timing, cosine easing, hold, loop) and RigMap. The
// page never interpolates, so what a designer rates moves exactly as the game plays it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/bank.hpp"
#include "mien/rig_map.hpp"

namespace mien::studio {

using Keys = std::vector<std::vector<float>>;  // [key][control]

class RigFrames {
 public:
  // Maps `controls` onto the rig's `targets` (exact FACS names, ARKit, composites).
  // Throws std::runtime_error when the map cannot be built.
  RigFrames(const std::vector<std::string>& controls, const std::vector<std::string>& targets);

  // frames[f][t]: one preview cycle at timing.fps, frame f at t = f / fps.
  nlohmann::json frames(const Keys& keys, const Timing& timing) const;
  // keys[k][t]: each keyframe on the rig.
  nlohmann::json key_poses(const Keys& keys) const;
  std::size_t control_count() const { return controls_; }

 private:
  nlohmann::json row(const float* control_weights) const;
  std::size_t controls_ = 0, targets_ = 0;
  RigMap map_;
};

}  // namespace mien::studio
