// deformer.cpp — the CPU morph-target deformer (see mien/deformer.hpp): a copy of the
// base mesh plus one scatter-add pass per non-zero-weighted sparse target.
#include "mien/deformer.hpp"

#include <cstring>

namespace mien {

Status validate_morph_targets(std::span<const MorphTargetView> targets,
                              std::size_t vertex_count) noexcept {
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const MorphTargetView& t = targets[k];
    if (t.position_deltas.size() != t.indices.size())
      return make_error(Errc::InvalidArgument,
                        "morph target %zu: %zu indices but %zu position deltas", k,
                        t.indices.size(), t.position_deltas.size());
    if (!t.normal_deltas.empty() && t.normal_deltas.size() != t.indices.size())
      return make_error(Errc::InvalidArgument,
                        "morph target %zu: %zu indices but %zu normal deltas", k,
                        t.indices.size(), t.normal_deltas.size());
    for (std::size_t i = 0; i < t.indices.size(); ++i)
      if (t.indices[i] >= vertex_count)
        return make_error(Errc::InvalidArgument,
                          "morph target %zu: vertex index %u out of range (%zu vertices)", k,
                          static_cast<unsigned>(t.indices[i]), vertex_count);
  }
  return {};
}

Status deform(const DeformJob& job) noexcept {
  const std::size_t n = job.base_positions.size();
  const bool with_normals = !job.out_normals.empty();
  if (job.out_positions.size() != n)
    return make_error(Errc::InvalidArgument, "deform: %zu output positions for %zu vertices",
                      job.out_positions.size(), n);
  if (with_normals ? (job.base_normals.size() != n || job.out_normals.size() != n)
                   : !job.base_normals.empty())
    return make_error(Errc::InvalidArgument,
                      "deform: normals need %zu base and %zu output entries (got %zu and %zu)", n,
                      n, job.base_normals.size(), job.out_normals.size());
  if (job.weights.size() != job.targets.size())
    return make_error(Errc::InvalidArgument, "deform: %zu weights for %zu targets",
                      job.weights.size(), job.targets.size());
  for (const MorphTargetView& t : job.targets)
    if (t.position_deltas.size() != t.indices.size() ||
        (!t.normal_deltas.empty() && t.normal_deltas.size() != t.indices.size()))
      return make_error(Errc::InvalidArgument, "deform: a target's delta and index counts differ");

  if (n != 0) {
    std::memcpy(job.out_positions.data(), job.base_positions.data(), n * sizeof(glm::vec3));
    if (with_normals)
      std::memcpy(job.out_normals.data(), job.base_normals.data(), n * sizeof(glm::vec3));
  }
  glm::vec3* const pos = job.out_positions.data();
  glm::vec3* const nrm = job.out_normals.data();
  for (std::size_t k = 0; k < job.targets.size(); ++k) {
    const float w = job.weights[k];
    if (w == 0.0f) continue;
    const MorphTargetView& t = job.targets[k];
    const std::uint32_t* idx = t.indices.data();
    const glm::vec3* dp = t.position_deltas.data();
    const std::size_t m = t.indices.size();
    for (std::size_t i = 0; i < m; ++i) pos[idx[i]] += w * dp[i];
    if (with_normals && !t.normal_deltas.empty()) {
      const glm::vec3* dn = t.normal_deltas.data();
      for (std::size_t i = 0; i < m; ++i) nrm[idx[i]] += w * dn[i];
    }
  }
  return {};
}

}  // namespace mien
