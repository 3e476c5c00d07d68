// apex.cpp — apex poses and their distances (see apex.hpp).
#include "mien/evolver/apex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mien/evolver/controls.hpp"

namespace mien::evolver {

std::vector<float> apex_pose(const std::vector<std::string>& controls,
                             const std::vector<std::vector<float>>& keyframes) {
  std::vector<float> apex(controls.size(), 0.0f);
  for (const auto& key : keyframes) {
    if (key.size() != controls.size()) throw std::invalid_argument("apex_pose: a keyframe has the wrong size");
    const auto eff = effective_face(controls, key.data());
    for (std::size_t i = 0; i < apex.size(); ++i) apex[i] = std::max(apex[i], eff[i]);
  }
  return apex;
}

double pose_distance(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("pose_distance: poses of different sizes");
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = static_cast<double>(a[i]) - b[i];
    s += d * d;
  }
  return std::sqrt(s);
}

double min_pairwise_distance(const std::vector<std::vector<float>>& poses) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poses.size(); ++i)
    for (std::size_t j = i + 1; j < poses.size(); ++j) best = std::min(best, pose_distance(poses[i], poses[j]));
  return best;
}

}  // namespace mien::evolver
