// mien/deformer.hpp — the optional CPU morph-target deformer (target mien::deformer, the
// only part of the runtime that needs GLM): applies target weights to a mesh's base
// positions and normals over sparse, structure-of-arrays deltas (V = B + sum_k w_k * D_k).
// Spans in, spans out: the caller owns every buffer; no allocation, no exceptions, no
// I/O, no globals.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "mien/result.hpp"

namespace mien {

// One morph target, sparse: the vertices it moves and, for each of them, the position
// delta and (optionally) the normal delta. `indices` are vertex indices into the base
// mesh; `position_deltas.size() == indices.size()`; `normal_deltas` is either empty
// (the target does not change normals) or the same size as `indices`.
struct MorphTargetView {
  std::span<const std::uint32_t> indices;
  std::span<const glm::vec3> position_deltas;
  std::span<const glm::vec3> normal_deltas;
};

// One frame's work. `weights[k]` is the weight of `targets[k]`; a weight of exactly 0
// costs nothing. Output spans must be `base_positions.size()` long; normals may be
// left out (both `base_normals` and `out_normals` empty).
struct DeformJob {
  std::span<const glm::vec3> base_positions;
  std::span<const glm::vec3> base_normals;  // empty, or one per vertex
  std::span<const MorphTargetView> targets;
  std::span<const float> weights;           // one per target
  std::span<glm::vec3> out_positions;       // one per vertex
  std::span<glm::vec3> out_normals;         // empty, or one per vertex
};

// Set-up check of a target set against a mesh of `vertex_count` vertices: span sizes
// agree and every index is in range. O(total indices); call once, not per frame.
// Fails with Errc::InvalidArgument naming the first bad target.
Status validate_morph_targets(std::span<const MorphTargetView> targets,
                              std::size_t vertex_count) noexcept;

// The per-frame call: out = base + sum of weights[k] * targets[k] (positions, and
// normals when given; normals are not renormalised). Checks only span sizes (O(1) per
// target): indices are trusted, so validate the targets once at set-up. Allocation-free.
// Fails with Errc::InvalidArgument (and leaves the outputs untouched) if sizes disagree.
Status deform(const DeformJob& job) noexcept;

}  // namespace mien
