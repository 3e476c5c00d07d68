// brows.cpp — brows found from a rig's brow targets and painted into its vertex colours
// (see brows.hpp).
#include "mien/rig/brows.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "mien/rig_map.hpp"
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

std::string brows_json(const BrowPlacement& p, std::size_t vertex_count) {
  nlohmann::json brows = nlohmann::json::array();
  for (const auto& b : p.brows) {
    nlohmann::json line = nlohmann::json::array();
    for (const auto& q : b.line) line.push_back({q.x, q.y, q.z});
    brows.push_back({{"side", b.side},
                     {"line", line},
                     {"half_height", b.half_height},
                     {"targets", b.targets},
                     {"vertices", b.vertices},
                     {"weights", b.weights}});
  }
  return nlohmann::json{{"source", p.source},
                        {"colour", {p.colour.r, p.colour.g, p.colour.b}},
                        {"brows", brows},
                        {"vertex_count", vertex_count}}
      .dump();
}

}  // namespace mien::rig
