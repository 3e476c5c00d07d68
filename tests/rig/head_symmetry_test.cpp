// head_symmetry_test.cpp — symmetric action units deform the default head symmetrically.
// The head is built mirror-symmetric about its mid-plane x = 0 (+x the subject's left);
// every target must then equal its own mirror image (the six composites too, sums of
// bilateral AUs), and each target one-sided by construction (head turns AU51/AU52, head
// tilts AU55/AU56, eye turns AU61/AU62) the mirror image of its partner: the delta of each vertex equals the
// reflected (x -> -x) delta of its mirror vertex, for positions and for normals (a
// one-sided fold shading comes from asymmetric normal deltas even where positions agree).
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "mien/facs.hpp"
#include "mien/rig/head.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

const Rig& head() { return default_rig(); }

glm::vec3 reflect(glm::vec3 v) { return {-v.x, v.y, v.z}; }

// The mirror vertex of every vertex: the vertex at the reflected position whose one-ring
// (mean of its neighbours) is the reflected one-ring, which tells the two coincident copies
// of a lid or mouth slit vertex apart. -1 where no vertex lies within 0.05 mm.
std::vector<int> mirror_map(const Rig& r) {
  const std::size_t n = r.vertex_count();
  std::vector<glm::vec3> ring(n, glm::vec3(0));
  std::vector<int> deg(n, 0);
  for (std::size_t t = 0; t < r.triangles.size(); t += 3)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) {
          ring[r.triangles[t + a]] += r.positions[r.triangles[t + b]];
          ++deg[r.triangles[t + a]];
        }
  for (std::size_t i = 0; i < n; ++i)
    if (deg[i]) ring[i] /= float(deg[i]);
  constexpr float kCell = 0.0005f;
  auto key = [&](glm::vec3 p) {
    return std::make_tuple(int(std::floor(p.x / kCell)), int(std::floor(p.y / kCell)), int(std::floor(p.z / kCell)));
  };
  std::map<std::tuple<int, int, int>, std::vector<int>> grid;
  for (std::size_t i = 0; i < n; ++i) grid[key(r.positions[i])].push_back(int(i));
  std::vector<int> m(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 q = reflect(r.positions[i]), rq = reflect(ring[i]);
    const auto [kx, ky, kz] = key(q);
    float best = 1e9f;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({kx + dx, ky + dy, kz + dz});
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (glm::length(r.positions[std::size_t(j)] - q) > 0.00005f) continue;
            const float score = glm::length(ring[std::size_t(j)] - rq);
            if (score < best) best = score, m[i] = j;
          }
        }
  }
  return m;
}

TEST(DefaultHeadSymmetry, TheNeutralMeshIsMirrorSymmetric) {
  const auto m = mirror_map(head());
  std::size_t missing = 0, unpaired = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i] < 0) ++missing;
    else if (m[std::size_t(m[i])] != int(i)) ++unpaired;
  }
  EXPECT_EQ(missing, 0u) << "vertices without a mirror vertex";
  EXPECT_EQ(unpaired, 0u) << "mirror pairs that do not map back";
  // triangles mirror to triangles, so fold shading is the same on both sides
  std::set<std::array<int, 3>> tris;
  for (std::size_t t = 0; t < head().triangles.size(); t += 3) {
    std::array<int, 3> a{int(head().triangles[t]), int(head().triangles[t + 1]), int(head().triangles[t + 2])};
    std::sort(a.begin(), a.end());
    tris.insert(a);
  }
  std::size_t unmatched = 0;
  for (std::size_t t = 0; t < head().triangles.size(); t += 3) {
    std::array<int, 3> a{};
    for (int k = 0; k < 3; ++k) a[std::size_t(k)] = m[head().triangles[t + std::size_t(k)]];
    std::sort(a.begin(), a.end());
    if (!tris.count(a)) ++unmatched;
  }
  EXPECT_EQ(unmatched, 0u) << "triangles whose mirror image is not a triangle";
}

TEST(DefaultHeadSymmetry, EveryBilateralTargetEqualsItsMirrorImage) {
  const auto m = mirror_map(head());
  // One-sided targets by construction come in mirror pairs (head turns, head tilts, eye
  // turns): each equals the mirror image of its partner; every other target its own.
  const std::map<std::string, std::string> partner = {{"AU51", "AU52"}, {"AU52", "AU51"}, {"AU55", "AU56"},
                                                      {"AU56", "AU55"}, {"AU61", "AU62"}, {"AU62", "AU61"}};
  auto normal_deltas = [](const MorphTarget& t) {
    std::vector<glm::vec3> dn(head().vertex_count(), glm::vec3(0));
    for (std::size_t i = 0; i < t.indices.size(); ++i) dn[t.indices[i]] = t.normal_deltas[i];
    return dn;
  };
  int checked = 0;
  for (const auto& info : facs::kDefaultControls) {
    const std::string name(info.code);
    const auto p = partner.find(name);
    const std::string mirror_name = p == partner.end() ? name : p->second;
    const MorphTarget& t = test::target(head(), name);
    const MorphTarget& mt = test::target(head(), mirror_name);
    const auto d = test::dense_deltas(head(), t), md = test::dense_deltas(head(), mt);
    const auto dn = normal_deltas(t), mdn = normal_deltas(mt);
    float dmax = 0, nmax = 0, derr = 0, nerr = 0;
    std::size_t worst = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      dmax = std::max(dmax, glm::length(d[i]));
      nmax = std::max(nmax, glm::length(dn[i]));
      if (m[i] < 0) continue;
      const float e = glm::length(d[i] - reflect(md[std::size_t(m[i])]));
      if (e > derr) derr = e, worst = i;
      nerr = std::max(nerr, glm::length(dn[i] - reflect(mdn[std::size_t(m[i])])));
    }
    ASSERT_GT(dmax, 0.0f) << name;
    // Threshold: 1 % of the target's largest displacement (float rounding is ~1e-7 m), and
    // 2 % of its largest normal change.
    EXPECT_LT(derr, 0.01f * dmax) << name << " against the mirror of " << mirror_name << ": worst at vertex " << worst << " ("
                                  << head().positions[worst].x << ", " << head().positions[worst].y << ", "
                                  << head().positions[worst].z << "), error " << derr << " m of " << dmax;
    EXPECT_LT(nerr, 0.02f * std::max(nmax, 1e-3f)) << name << ": normal deltas, error " << nerr << " of " << nmax;
    ++checked;
  }
  EXPECT_EQ(checked, int(facs::kDefaultControlCount));
}

}  // namespace
}  // namespace mien::rig
