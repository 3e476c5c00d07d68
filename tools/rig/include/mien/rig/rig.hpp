// mien/rig/rig.hpp — a face rig as the tools see it: one triangle mesh (base positions,
// normals, per-vertex colours) plus named sparse morph targets, in the order the rig
// file lists them. Built by the default-head generator or the glTF loader; read by the
// renderer, the evolver and the runtime deformer (through views()).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/geometric.hpp>

#include "mien/deformer.hpp"

namespace mien::rig {

// Thrown for unreadable, malformed or unsupported rig files; what() is one line that
// names the file and the fault.
struct RigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One morph target, sparse and structure-of-arrays: the vertices it moves, ascending,
// with their position deltas and normal deltas (normal_deltas empty when the source
// had none).
struct MorphTarget {
  std::string name;
  std::vector<std::uint32_t> indices;
  std::vector<glm::vec3> position_deltas;
  std::vector<glm::vec3> normal_deltas;
};

// A part of a rig drawn with its own material (one glTF primitive each): a contiguous
// range of vertices and a contiguous range of triangle indices that refer only to those
// vertices. The material's base colour multiplies the vertex colours.
struct RigPart {
  std::string name;                    // also the glTF material's name: "skin", "teeth", ...
  std::uint32_t first_vertex = 0, vertex_count = 0;
  std::uint32_t first_index = 0, index_count = 0;  // into Rig::triangles (3 per triangle)
  glm::vec3 base_color{1.0f, 1.0f, 1.0f};
  float roughness = 0.6f;
};

struct Rig {
  std::string name;                       // e.g. "mien default head", or the file name
  std::vector<glm::vec3> positions;       // base (neutral) positions, metres, world space
  std::vector<glm::vec3> normals;         // unit base normals, one per vertex
  std::vector<glm::vec3> colors;          // linear RGB albedo in [0,1], one per vertex
  std::vector<std::uint32_t> triangles;   // 3 vertex indices per triangle, CCW front faces
  std::vector<MorphTarget> targets;       // the morph targets, in file order
  std::vector<RigPart> parts;             // empty: the whole mesh is one part ("skin")

  std::size_t vertex_count() const { return positions.size(); }
  // Target names in order (what a RigMap matches bank controls against).
  std::vector<std::string> target_names() const;
  // Index of the target with exactly this name, or -1.
  int target_index(std::string_view name) const;
  // Views for mien::deform(), valid while the rig is alive and unchanged.
  std::vector<MorphTargetView> views() const;
};

// Throws RigError (prefixed by `what`) unless the rig is self-consistent: per-vertex
// arrays agree in size, triangle indices and target indices are in range, target
// indices ascend, delta counts match, parts (if any) tile the vertices and triangle
// indices in order and each part's triangles use only its own vertices.
void check_rig(const Rig& rig, const std::string& what);

// The colour load_gltf gives a primitive whose material gives none (no material, or a
// white base colour factor: glTF's default), and the test for such a factor; render shows
// these rigs in it, and glb_with_brows paints it in for the studio.
inline constexpr glm::vec3 kUncolouredSkin{0.80f, 0.64f, 0.55f};
inline bool white_factor(const glm::vec3& factor) {
  return factor.x >= 0.999f && factor.y >= 0.999f && factor.z >= 0.999f;
}

// Area-weighted smooth vertex normals of a triangle mesh (unit; (0,0,1) for unused vertices).
// vertex_normal() is one vertex's, from the sum of its faces' cross products.
inline glm::vec3 vertex_normal(const glm::vec3& face_sum) {
  const float l = glm::length(face_sum);
  return l > 1e-20f ? face_sum / l : glm::vec3(0, 0, 1);
}
std::vector<glm::vec3> smooth_normals(const std::vector<glm::vec3>& positions,
                                      const std::vector<std::uint32_t>& triangles);

// Weights of a rig's targets from "name=weight" pairs; unknown names throw RigError
// listing what is there. Names match exactly first, then case-insensitively.
std::vector<float> weights_from_pairs(const Rig& rig,
                                      const std::vector<std::pair<std::string, float>>& pairs);

}  // namespace mien::rig
