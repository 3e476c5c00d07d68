// frames.cpp — keyframes to per-frame morph-target weights (see frames.hpp).
#include "mien/studio/frames.hpp"

#include <cmath>
#include <stdexcept>
#include <string_view>

#include "mien/tools/preview.hpp"

namespace mien::studio {

namespace {
// Four decimals are far below what a face shows and keep the JSON small.
double round4(float v) { return std::round(static_cast<double>(v) * 1e4) / 1e4; }
}  // namespace

RigFrames::RigFrames(const std::vector<std::string>& controls, const std::vector<std::string>& targets)
    : controls_(controls.size()), targets_(targets.size()) {
  std::vector<std::string_view> c(controls.begin(), controls.end()), t(targets.begin(), targets.end());
  auto m = RigMap::build(c, t);
  if (!m) throw std::runtime_error(std::string("cannot map the controls onto the rig: ") + m.error().message);
  map_ = m.value();
}

nlohmann::json RigFrames::row(const float* control_weights) const {
  std::vector<float> out(targets_, 0.0f);
  map_.apply({control_weights, controls_}, out);
  nlohmann::json r = nlohmann::json::array();
  for (float v : out) r.push_back(round4(v));
  return r;
}

nlohmann::json RigFrames::frames(const Keys& keys, const Timing& timing) const {
  std::vector<float> flat;
  for (const auto& k : keys) {
    if (k.size() != controls_) throw std::invalid_argument("a keyframe has " + std::to_string(k.size()) +
                                                           " weights, the rig map wants " + std::to_string(controls_));
    flat.insert(flat.end(), k.begin(), k.end());
  }
  nlohmann::json out = nlohmann::json::array();
  if (keys.empty()) return out;
  const float cycle = preview_cycle_seconds(keys.size(), timing);
  const int count = std::max(1, static_cast<int>(std::lround(cycle * timing.fps)));
  std::vector<float> w(controls_);
  for (int f = 0; f < count; ++f) {
    sample_preview(flat, keys.size(), controls_, timing, static_cast<float>(f) / timing.fps, true, w);
    out.push_back(row(w.data()));
  }
  return out;
}

nlohmann::json RigFrames::key_poses(const Keys& keys) const {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& k : keys) {
    if (k.size() != controls_) throw std::invalid_argument("a keyframe has the wrong number of weights");
    out.push_back(row(k.data()));
  }
  return out;
}

}  // namespace mien::studio
