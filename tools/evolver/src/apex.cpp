// apex.cpp — apex poses and their distances (see apex.hpp).
#include "mien/evolver/apex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string_view>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "mien/evolver/controls.hpp"
#include "mien/facs.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig/rig.hpp"
#include "mien/rig_map.hpp"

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

// --- VisibleMeasure ---

namespace mien::evolver {

VisibleMeasure::VisibleMeasure(const std::vector<std::string>& controls, const rig::Rig& rig)
    : controls_(controls.size()) {
  const auto target_names = rig.target_names();
  std::vector<std::string_view> cv(controls.begin(), controls.end()), tv(target_names.begin(), target_names.end());
  auto built = RigMap::build(cv, tv);
  if (!built) throw std::invalid_argument("VisibleMeasure: " + std::string(built.error().message));
  const RigMap& map = built.value();
  const std::size_t nv = rig.vertex_count();
  // Per control, its image-plane motion at weight 1 (composites: zero, see apex.hpp).
  std::vector<std::vector<glm::vec2>> motion(controls_);
  for (std::size_t c = 0; c < controls_; ++c) {
    if (facs::parse_composite(controls[c])) continue;
    auto& m = motion[c];
    for (const auto& e : map.entries()) {
      if (e.control != c) continue;
      if (m.empty()) m.assign(nv, glm::vec2(0.0f));
      const auto& t = rig.targets[e.target];
      for (std::size_t k = 0; k < t.indices.size(); ++k)
        m[t.indices[k]] += e.weight * glm::vec2(t.position_deltas[k].x, t.position_deltas[k].y);
    }
  }
  // Landmarks: per control, the vertex it moves most on each side of the midline. The
  // head positions (FACS AU51-AU58: turns, nods, tilts) move the whole head, most at the
  // crown or the neck, which are not facial features: they choose no landmark of their
  // own, and their motion counts at the face's landmarks.
  constexpr float kMinMotion = 1e-5f;  // 0.01 mm: a target that moves nothing has no landmark
  auto head_position = [&](std::size_t c) {
    const auto au = facs::parse_au(controls[c]);
    return au && *au >= 51 && *au <= 58;
  };
  std::vector<std::uint32_t> chosen;
  for (std::size_t c = 0; c < controls_; ++c) {
    if (motion[c].empty() || head_position(c)) continue;
    for (int side = 0; side < 2; ++side) {
      float best = kMinMotion;
      std::int64_t at = -1;
      for (std::size_t v = 0; v < nv; ++v) {
        if ((rig.positions[v].x >= 0.0f) != (side == 0)) continue;
        const float len = glm::length(motion[c][v]);
        if (len > best) {
          best = len;
          at = static_cast<std::int64_t>(v);
        }
      }
      if (at < 0) continue;
      const auto v = static_cast<std::uint32_t>(at);
      if (std::find(chosen.begin(), chosen.end(), v) != chosen.end()) continue;
      chosen.push_back(v);
      landmarks_.push_back({v, static_cast<int>(c), rig.positions[v].x, rig.positions[v].y});
    }
  }
  if (!landmarks_.empty()) {
    float lo = landmarks_.front().y, hi = lo;
    for (const auto& l : landmarks_) {
      lo = std::min(lo, l.y);
      hi = std::max(hi, l.y);
    }
    if (hi - lo > 1e-4f) face_height_ = hi - lo;
  }
  const std::size_t rows = 2 * landmarks_.size();
  d_.assign(rows * controls_, 0.0f);
  for (std::size_t c = 0; c < controls_; ++c) {
    if (motion[c].empty()) continue;
    for (std::size_t l = 0; l < landmarks_.size(); ++l) {
      const glm::vec2 m = motion[c][landmarks_[l].vertex];
      d_[c * rows + 2 * l] = static_cast<float>(m.x / face_height_);
      d_[c * rows + 2 * l + 1] = static_cast<float>(m.y / face_height_);
    }
  }
}

std::vector<float> VisibleMeasure::project(std::span<const float> pose) const {
  if (pose.size() != controls_) throw std::invalid_argument("VisibleMeasure::project: a pose of the wrong size");
  const std::size_t rows = 2 * landmarks_.size();
  std::vector<float> out(rows, 0.0f);
  for (std::size_t c = 0; c < controls_; ++c) {
    const float w = pose[c];
    if (w == 0.0f) continue;
    const float* col = d_.data() + c * rows;
    for (std::size_t r = 0; r < rows; ++r) out[r] += w * col[r];
  }
  return out;
}

std::vector<float> VisibleMeasure::project(std::span<const float> pose, std::span<const int> columns) const {
  if (pose.size() != columns.size()) throw std::invalid_argument("VisibleMeasure::project: pose and columns differ in size");
  const std::size_t rows = 2 * landmarks_.size();
  std::vector<float> out(rows, 0.0f);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const float w = pose[k];
    const auto c = static_cast<std::size_t>(columns[k]);
    if (w == 0.0f) continue;
    if (c >= controls_) throw std::invalid_argument("VisibleMeasure::project: no such control");
    const float* col = d_.data() + c * rows;
    for (std::size_t r = 0; r < rows; ++r) out[r] += w * col[r];
  }
  return out;
}

double VisibleMeasure::between(std::span<const float> pa, std::span<const float> pb) {
  if (pa.size() != pb.size()) throw std::invalid_argument("VisibleMeasure::between: projections of different sizes");
  double sum = 0;
  for (std::size_t r = 0; r < pa.size(); ++r) {
    const double d = static_cast<double>(pa[r]) - pb[r];
    sum += d * d;
  }
  return std::sqrt(sum);
}

double VisibleMeasure::distance(std::span<const float> a, std::span<const float> b) const {
  return between(project(a), project(b));
}

double VisibleMeasure::min_pairwise(const std::vector<std::vector<float>>& poses) const {
  std::vector<std::vector<float>> p;
  p.reserve(poses.size());
  for (const auto& q : poses) p.push_back(project(q));
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) best = std::min(best, between(p[i], p[j]));
  return best;
}

const VisibleMeasure& visible_measure(const std::vector<std::string>& controls) {
  static std::mutex mu;
  static std::map<std::vector<std::string>, std::unique_ptr<VisibleMeasure>> cache;
  std::lock_guard lock(mu);
  auto& slot = cache[controls];
  if (!slot) slot = std::make_unique<VisibleMeasure>(controls, rig::default_rig());
  return *slot;
}

}  // namespace mien::evolver
