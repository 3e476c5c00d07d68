// apex.cpp — apex poses and their distances (see apex.hpp).
#include "mien/evolver/apex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mien/evolver/controls.hpp"

namespace mien::evolver {

std::vector<float> apex_pose(const CompositeFold& fold, const std::vector<std::vector<float>>& keyframes) {
  std::vector<float> apex(fold.size(), 0.0f), eff(fold.size());
  for (const auto& key : keyframes) {
    if (key.size() != fold.size()) throw std::invalid_argument("apex_pose: a keyframe has the wrong size");
    fold.apply(key.data(), eff);
    for (std::size_t i = 0; i < apex.size(); ++i) apex[i] = std::max(apex[i], eff[i]);
  }
  return apex;
}

std::vector<float> apex_pose(const std::vector<std::string>& controls,
                             const std::vector<std::vector<float>>& keyframes) {
  return apex_pose(CompositeFold(controls), keyframes);
}

std::size_t strongest_key(const std::vector<std::vector<float>>& keyframes) {
  std::size_t best = 0;
  double best_sum = -1;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    double sum = 0;
    for (float w : keyframes[k]) sum += w;
    if (sum > best_sum) {
      best_sum = sum;
      best = k;
    }
  }
  return best;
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
