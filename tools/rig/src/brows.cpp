// brows.cpp — brows found from a rig's brow targets and painted into its vertex colours,
// or into its .glb's COLOR_0 (see brows.hpp).
#include "mien/rig/brows.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <nlohmann/json.hpp>

#include "mien/rig_map.hpp"
#include "glb_bytes.hpp"
#include "target_lookup.hpp"

namespace mien::rig {
namespace {

using detail::find_target;

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

}  // namespace

BrowPlacement find_brows(const Rig& rig) {
  BrowPlacement p;
  const std::size_t n = rig.vertex_count();
  const int inner_both = find_target(rig, "browinnerup");
  const char* sides[2] = {"left", "right"};
  const char* suffix[2] = {"left", "right"};
  struct SideTargets {
    std::vector<int> all;
    int down = -1;
  } st[2];
  for (int s = 0; s < 2; ++s) {
    st[s].down = find_target(rig, std::string("browdown") + suffix[s]);
    for (const char* base : {"browdown", "browouterup", "browinnerup"}) {
      const int t = find_target(rig, std::string(base) + suffix[s]);
      if (t >= 0) st[s].all.push_back(t);
    }
    if (inner_both >= 0) st[s].all.push_back(inner_both);
  }
  if (st[0].all.empty() || st[1].all.empty()) {
    p.source = "none: the rig has no ARKit brow targets (browDown, browInnerUp, browOuterUp)";
    return p;
  }
  // which side of x is the subject's left: where browDown_L (or the side's first target) moves
  float side_x[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    const MorphTarget& t = rig.targets[static_cast<std::size_t>(st[s].down >= 0 ? st[s].down : st[s].all[0])];
    double sx = 0, sw = 0;
    for (std::size_t k = 0; k < t.indices.size(); ++k) {
      const double w = glm::length(t.position_deltas[k]);
      sx += w * rig.positions[t.indices[k]].x;
      sw += w;
    }
    side_x[s] = sw > 0 ? float(sx / sw) : 0.0f;
  }
  float sign[2] = {side_x[0] >= side_x[1] ? 1.0f : -1.0f, side_x[0] >= side_x[1] ? -1.0f : 1.0f};
  if (side_x[0] == side_x[1]) {
    p.source = "none: the brow targets move nothing";
    return p;
  }
  // the face's midline: between the two sides' motion centroids
  const float mid = 0.5f * (side_x[0] + side_x[1]);

  std::vector<Brow> found;
  for (int s = 0; s < 2; ++s) {
    // the brow itself is where browDown moves the skin most (browInnerUp also lifts the
    // centre of the forehead, browOuterUp the temple); the raisers locate it only when the
    // rig has no browDown for the side
    std::vector<float> m(n, 0.0f);
    Brow b;
    b.side = sides[s];
    const std::vector<int> locate = st[s].down >= 0 ? std::vector<int>{st[s].down} : st[s].all;
    for (int ti : st[s].all) b.targets.push_back(rig.targets[static_cast<std::size_t>(ti)].name);
    for (int ti : locate) {
      const MorphTarget& t = rig.targets[static_cast<std::size_t>(ti)];
      for (std::size_t k = 0; k < t.indices.size(); ++k) {
        const std::uint32_t v = t.indices[k];
        if ((rig.positions[v].x - mid) * sign[s] <= 0) continue;  // the other side (browInnerUp)
        m[v] = std::max(m[v], glm::length(t.position_deltas[k]));
      }
    }
    const float mmax = *std::max_element(m.begin(), m.end());
    if (!(mmax > 0)) {
      p.source = "none: the brow targets move nothing";
      return p;
    }
    // the region: vertices moved by at least half the largest motion, facing forward
    std::vector<std::uint32_t> region;
    float x_in = 1e30f, x_out = -1e30f;
    for (std::uint32_t v = 0; v < n; ++v)
      if (m[v] >= 0.5f * mmax && rig.normals[v].z > 0.2f) {
        region.push_back(v);
        const float ax = (rig.positions[v].x - mid) * sign[s];
        x_in = std::min(x_in, ax);
        x_out = std::max(x_out, ax);
      }
    if (region.size() < 6 || !(x_out > x_in)) {
      p.source = "none: the brow targets move too few vertices";
      return p;
    }
    const float len = x_out - x_in;
    // the centre line: ten slices from the inner to the outer end, weighted by motion²
    constexpr int kSlices = 10;
    std::array<double, kSlices> sy{}, sz{}, sw{};
    for (auto v : region) {
      const float ax = (rig.positions[v].x - mid) * sign[s];
      const int k = std::clamp(int((ax - x_in) / len * kSlices), 0, kSlices - 1);
      const double w = double(m[v]) * m[v];
      sy[static_cast<std::size_t>(k)] += w * rig.positions[v].y;
      sz[static_cast<std::size_t>(k)] += w * rig.positions[v].z;
      sw[static_cast<std::size_t>(k)] += w;
    }
    for (int k = 0; k < kSlices; ++k) {
      if (sw[static_cast<std::size_t>(k)] <= 0) continue;
      const float ax = x_in + len * (k + 0.5f) / kSlices;
      b.line.push_back({mid + sign[s] * ax, float(sy[static_cast<std::size_t>(k)] / sw[static_cast<std::size_t>(k)]),
                        float(sz[static_cast<std::size_t>(k)] / sw[static_cast<std::size_t>(k)])});
      b.half_height.push_back(0.5f * len * (0.16f - 0.07f * float(k) / (kSlices - 1)));
    }
    if (b.line.size() < 3) {
      p.source = "none: the brow region is too small";
      return p;
    }
    // smooth the line (three passes of a 1-2-1 filter on y and z, ends kept)
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<glm::vec3> l = b.line;
      for (std::size_t k = 1; k + 1 < l.size(); ++k) {
        b.line[k].y = 0.25f * l[k - 1].y + 0.5f * l[k].y + 0.25f * l[k + 1].y;
        b.line[k].z = 0.25f * l[k - 1].z + 0.5f * l[k].z + 0.25f * l[k + 1].z;
      }
    }
    // the painted vertices: forward-facing skin within the strip around the line, ends
    // rounded, not far in front of or behind the brow's surface
    std::vector<glm::vec3> colours;
    for (std::uint32_t v = 0; v < n; ++v) {
      const glm::vec3 q = rig.positions[v];
      if (rig.normals[v].z < 0.2f) continue;
      const float ax = (q.x - mid) * sign[s];
      const float a0 = (b.line.front().x - mid) * sign[s], a1 = (b.line.back().x - mid) * sign[s];
      const float pad = 0.06f * len;
      if (ax < a0 - pad || ax > a1 + pad) continue;
      // the line's y, z and half height at this x (linear between its points)
      std::size_t k = 0;
      while (k + 2 < b.line.size() && (b.line[k + 1].x - mid) * sign[s] < ax) ++k;
      const float xa = (b.line[k].x - mid) * sign[s], xb = (b.line[k + 1].x - mid) * sign[s];
      const float t = std::clamp((ax - xa) / std::max(1e-9f, xb - xa), 0.0f, 1.0f);
      const float ly = b.line[k].y + t * (b.line[k + 1].y - b.line[k].y);
      const float lz = b.line[k].z + t * (b.line[k + 1].z - b.line[k].z);
      const float hh = b.half_height[k] + t * (b.half_height[k + 1] - b.half_height[k]);
      if (std::abs(q.z - lz) > 0.25f * len) continue;
      const float ends = smoothstep(a0 - pad, a0 + pad, ax) * smoothstep(a1 + pad, a1 - pad, ax);
      const float w = 0.9f * smoothstep(hh, 0.5f * hh, std::abs(q.y - ly)) * ends;
      if (w <= 0.02f) continue;
      b.vertices.push_back(v);
      b.weights.push_back(w);
      colours.push_back(rig.colors[v]);
    }
    // brows of its own (a texture mien does not decode aside, vertex colours or a
    // coloured material): the strip is not one colour
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& c : colours) {
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
    }
    if (!colours.empty() && glm::length(hi - lo) > 0.08f) {
      p.source = "none: the skin over the brows is not one colour (the rig has brows of its own)";
      return p;
    }
    found.push_back(std::move(b));
  }
  p.brows = std::move(found);
  p.source = "from the brow targets";
  return p;
}

void add_brows(Rig& rig, const BrowPlacement& brows) {
  for (const Brow& b : brows.brows)
    for (std::size_t k = 0; k < b.vertices.size() && k < b.weights.size(); ++k) {
      if (b.vertices[k] >= rig.colors.size()) continue;
      glm::vec3& c = rig.colors[b.vertices[k]];
      c = c + (brows.colour - c) * b.weights[k];
    }
}

namespace {

using detail::le32;
using detail::put32;

// One triangle primitive as load_gltf took it: its vertices are rig vertices first..first+count.
struct Placed {
  std::size_t mesh, prim;
  std::uint32_t first, count;
};

// The triangle primitives of the file's scene in load_gltf's order (gltf.cpp: the default
// scene's (else scene 0's, else the parentless nodes') trees depth first, a node's mesh
// before its children, each mesh's primitives in order; points and lines skipped).
std::vector<Placed> placed_primitives(const nlohmann::json& j) {
  const auto& nodes = j.value("nodes", nlohmann::json::array());
  const auto& meshes = j.value("meshes", nlohmann::json::array());
  const auto& accessors = j.value("accessors", nlohmann::json::array());
  std::vector<int> roots;
  if (j.contains("scenes") && j["scenes"].is_array() && !j["scenes"].empty()) {
    const int n = int(j["scenes"].size());
    int s = j.value("scene", 0);
    if (s < 0 || s >= n) s = 0;
    roots = j["scenes"][std::size_t(s)].value("nodes", std::vector<int>{});
  } else {
    std::vector<char> child(nodes.size(), 0);
    for (const auto& n : nodes)
      for (int c : n.value("children", std::vector<int>{}))
        if (c >= 0 && std::size_t(c) < child.size()) child[std::size_t(c)] = 1;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if (!child[i]) roots.push_back(int(i));
  }
  std::vector<Placed> out;
  std::uint32_t next = 0;
  std::vector<int> stack(roots.rbegin(), roots.rend());
  while (!stack.empty()) {
    const int ni = stack.back();
    stack.pop_back();
    if (ni < 0 || std::size_t(ni) >= nodes.size()) return {};
    const auto& node = nodes[std::size_t(ni)];
    const int mi = node.value("mesh", -1);
    if (mi >= 0 && std::size_t(mi) < meshes.size()) {
      const auto& prims = meshes[std::size_t(mi)].value("primitives", nlohmann::json::array());
      for (std::size_t p = 0; p < prims.size(); ++p) {
        const int mode = prims[p].value("mode", 4);
        if (mode != 4 && mode != 5 && mode != 6) continue;
        const int a = prims[p].value("attributes", nlohmann::json::object()).value("POSITION", -1);
        if (a < 0 || std::size_t(a) >= accessors.size()) return {};
        const auto count = accessors[std::size_t(a)].value("count", std::uint32_t{0});
        out.push_back({std::size_t(mi), p, next, count});
        next += count;
      }
    }
    const auto children = node.value("children", std::vector<int>{});
    stack.insert(stack.end(), children.rbegin(), children.rend());
  }
  return out;
}

std::vector<std::uint8_t> paint_glb(std::span<const std::uint8_t> glb, const Rig& rig, const BrowPlacement& brows) {
  const std::vector<std::uint8_t> unchanged(glb.begin(), glb.end());
  if (brows.brows.empty() || glb.size() < 20 || std::memcmp(glb.data(), "glTF", 4) != 0) return unchanged;
  const std::uint32_t json_len = le32(&glb[12]);
  if (le32(&glb[16]) != 0x4E4F534Au || 20ull + json_len > glb.size()) return unchanged;
  nlohmann::json j = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_len, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return unchanged;
  // the binary chunk (buffer 0, no uri), kept as it is; new data goes after it
  std::vector<std::uint8_t> bin;
  const std::size_t at = 20 + json_len;
  if (at + 8 <= glb.size() && le32(&glb[at + 4]) == 0x004E4942u) {
    const std::uint32_t n = le32(&glb[at]);
    if (at + 8 + n > glb.size()) return unchanged;
    bin.assign(glb.begin() + std::ptrdiff_t(at + 8), glb.begin() + std::ptrdiff_t(at + 8 + n));
  }
  if (!j.contains("buffers")) j["buffers"] = nlohmann::json::array();
  auto& buffers = j["buffers"];
  if (!buffers.is_array()) return unchanged;
  if (buffers.empty()) buffers.push_back({{"byteLength", 0}});
  if (buffers[0].contains("uri")) return unchanged;

  const std::vector<Placed> placed = placed_primitives(j);
  if (placed.empty() || std::size_t(placed.back().first) + placed.back().count != rig.vertex_count()) return unchanged;
  // each brow vertex's weight, by rig vertex
  std::vector<float> weight(rig.vertex_count(), 0.0f);
  for (const Brow& b : brows.brows)
    for (std::size_t k = 0; k < b.vertices.size() && k < b.weights.size(); ++k)
      if (b.vertices[k] < weight.size()) weight[b.vertices[k]] = std::max(weight[b.vertices[k]], b.weights[k]);

  auto& meshes = j["meshes"];
  auto& accessors = j["accessors"];
  if (!j.contains("bufferViews")) j["bufferViews"] = nlohmann::json::array();
  auto& views = j["bufferViews"];
  std::vector<std::pair<std::size_t, std::size_t>> done;  // (mesh, primitive) painted (instanced meshes: once)
  for (const Placed& pl : placed) {
    if (std::find(done.begin(), done.end(), std::make_pair(pl.mesh, pl.prim)) != done.end()) continue;
    if (std::none_of(weight.begin() + pl.first, weight.begin() + pl.first + pl.count, [](float w) { return w > 0; }))
      continue;
    auto& prim = meshes[pl.mesh]["primitives"][pl.prim];
    auto& attrs = prim["attributes"];
    const int old_colour = attrs.value("COLOR_0", -1);
    if (old_colour >= 0 &&
        (std::size_t(old_colour) >= accessors.size() || accessors[std::size_t(old_colour)].value("type", "") != "VEC3"))
      continue;
    // the material's base colour factor (what viewers multiply COLOR_0 by) and, as the
    // loader reads it, whether its vertex colours are the colour itself or a multiplier
    glm::vec3 factor(1.0f);
    bool texture = false;
    const int mat = prim.value("material", -1);
    if (mat >= 0 && j.contains("materials") && std::size_t(mat) < j["materials"].size()) {
      const auto pbr = j["materials"][std::size_t(mat)].value("pbrMetallicRoughness", nlohmann::json::object());
      const auto f = pbr.value("baseColorFactor", std::vector<float>{1, 1, 1, 1});
      if (f.size() >= 3) factor = glm::clamp(glm::vec3(f[0], f[1], f[2]), 0.0f, 1.0f);
      texture = pbr.contains("baseColorTexture");
    }
    const bool white = white_factor(factor) || factor == kUncolouredSkin;
    // a primitive that gives no colour at all (no vertex colours, no texture, a white or
    // no base colour) is shown in the loader's skin tone, as the renderer shows it
    const bool no_colour = old_colour < 0 && white_factor(factor) && !texture;
    std::vector<float> colours(std::size_t(pl.count) * 3);
    for (std::uint32_t i = 0; i < pl.count; ++i) {
      const std::uint32_t v = pl.first + i;
      glm::vec3 c(1.0f);
      if (old_colour >= 0) c = white ? rig.colors[v] : rig.colors[v] / glm::max(factor, glm::vec3(1e-6f));
      else if (no_colour) c = rig.colors[v];
      if (weight[v] > 0) c += (brows.colour / glm::max(factor, glm::vec3(1e-6f)) - c) * weight[v];
      c = glm::clamp(c, 0.0f, 1.0f);
      for (int k = 0; k < 3; ++k) colours[3 * i + std::size_t(k)] = c[k];
    }
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t offset = bin.size(), bytes = colours.size() * sizeof(float);
    bin.resize(offset + bytes);
    std::memcpy(bin.data() + offset, colours.data(), bytes);
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", 34962}});
    accessors.push_back(
        {{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", pl.count}, {"type", "VEC3"}});
    attrs["COLOR_0"] = accessors.size() - 1;
    done.emplace_back(pl.mesh, pl.prim);
  }
  if (done.empty()) return unchanged;
  while (bin.size() % 4) bin.push_back(0);
  buffers[0]["byteLength"] = bin.size();

  std::string text = j.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<std::uint8_t> out;
  out.reserve(12 + 8 + text.size() + 8 + bin.size());
  out.insert(out.end(), {'g', 'l', 'T', 'F'});
  put32(out, 2);
  put32(out, std::uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  put32(out, std::uint32_t(text.size()));
  put32(out, 0x4E4F534Au);
  out.insert(out.end(), text.begin(), text.end());
  put32(out, std::uint32_t(bin.size()));
  put32(out, 0x004E4942u);
  out.insert(out.end(), bin.begin(), bin.end());
  return out;
}

}  // namespace

std::vector<std::uint8_t> glb_with_brows(std::span<const std::uint8_t> glb, const Rig& rig,
                                         const BrowPlacement& brows) {
  try {
    return paint_glb(glb, rig, brows);
  } catch (const nlohmann::json::exception&) {  // a field of an unexpected type: not a file it can paint
    return {glb.begin(), glb.end()};
  }
}

}  // namespace mien::rig
