// rig.cpp — Rig helpers: names, views for the deformer, consistency check, normals.
#include "mien/rig/rig.hpp"

#include "mien/emotion.hpp"

#include <algorithm>
#include <cctype>

#include <glm/geometric.hpp>

namespace mien::rig {

std::vector<std::string> Rig::target_names() const {
  std::vector<std::string> out;
  out.reserve(targets.size());
  for (const auto& t : targets) out.push_back(t.name);
  return out;
}

int Rig::target_index(std::string_view n) const {
  for (std::size_t i = 0; i < targets.size(); ++i)
    if (targets[i].name == n) return static_cast<int>(i);
  return -1;
}

std::vector<MorphTargetView> Rig::views() const {
  std::vector<MorphTargetView> out;
  out.reserve(targets.size());
  for (const auto& t : targets) out.push_back({t.indices, t.position_deltas, t.normal_deltas});
  return out;
}

void check_rig(const Rig& rig, const std::string& what) {
  const std::size_t n = rig.positions.size();
  auto fail = [&](const std::string& m) { throw RigError(what + ": " + m); };
  if (n == 0) fail("the rig has no vertices");
  if (rig.normals.size() != n) fail("normal count differs from vertex count");
  if (rig.colors.size() != n) fail("colour count differs from vertex count");
  if (rig.triangles.size() % 3 != 0) fail("triangle index count is not a multiple of 3");
  for (auto i : rig.triangles)
    if (i >= n) fail("triangle index " + std::to_string(i) + " out of range");
  for (const auto& t : rig.targets) {
    if (t.position_deltas.size() != t.indices.size())
      fail("target '" + t.name + "': index and delta counts differ");
    if (!t.normal_deltas.empty() && t.normal_deltas.size() != t.indices.size())
      fail("target '" + t.name + "': index and normal-delta counts differ");
    for (std::size_t i = 0; i < t.indices.size(); ++i) {
      if (t.indices[i] >= n) fail("target '" + t.name + "': vertex index out of range");
      if (i > 0 && t.indices[i] <= t.indices[i - 1])
        fail("target '" + t.name + "': indices not ascending");
    }
  }
  std::size_t v = 0, ix = 0;
  for (const auto& p : rig.parts) {
    if (p.first_vertex != v || p.first_index != ix || p.index_count % 3 != 0)
      fail("part '" + p.name + "' does not start where the previous part ends");
    v += p.vertex_count;
    ix += p.index_count;
    if (v > n || ix > rig.triangles.size()) fail("part '" + p.name + "' runs past the end of the mesh");
    for (std::size_t i = p.first_index; i < ix; ++i)
      if (rig.triangles[i] < p.first_vertex || rig.triangles[i] >= v)
        fail("part '" + p.name + "': a triangle uses a vertex of another part");
  }
  if (!rig.parts.empty() && (v != n || ix != rig.triangles.size())) fail("the parts do not cover the whole mesh");
}

std::vector<glm::vec3> smooth_normals(const std::vector<glm::vec3>& positions,
                                      const std::vector<std::uint32_t>& triangles) {
  std::vector<glm::vec3> acc(positions.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < triangles.size(); t += 3) {
    const auto a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
    const glm::vec3 fn = glm::cross(positions[b] - positions[a], positions[c] - positions[a]);
    acc[a] += fn;
    acc[b] += fn;
    acc[c] += fn;
  }
  for (auto& v : acc) v = vertex_normal(v);
  return acc;
}


std::vector<float> weights_from_pairs(const Rig& rig,
                                      const std::vector<std::pair<std::string, float>>& pairs) {
  std::vector<float> w(rig.targets.size(), 0.0f);
  for (const auto& [name, value] : pairs) {
    int k = rig.target_index(name);
    if (k < 0)
      for (std::size_t i = 0; i < rig.targets.size(); ++i)
        if (mien::iequals(rig.targets[i].name, name)) {
          k = static_cast<int>(i);
          break;
        }
    if (k < 0) {
      std::string list;
      for (std::size_t i = 0; i < rig.targets.size() && i < 60; ++i)
        list += (i ? "," : "") + rig.targets[i].name;
      throw RigError("rig '" + rig.name + "' has no morph target '" + name + "' (it has: " + list + ")");
    }
    w[static_cast<std::size_t>(k)] = value;
  }
  return w;
}

}  // namespace mien::rig
