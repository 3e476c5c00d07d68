// eyes.cpp — eyeball placement (sidecar or detection) and eyeball geometry (see eyes.hpp).
#include "mien/rig/eyes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <nlohmann/json.hpp>

#include "mien/rig_map.hpp"
#include "target_lookup.hpp"

namespace mien::rig {
namespace {

using detail::find_target;

struct SphereFit {
  glm::vec3 centre{0.0f};
  float radius = 0.0f;
  float rms = 1e30f;  // rms distance of the points from the sphere
};

// Algebraic least-squares sphere: |p|^2 = 2 p.c + d, d = r^2 - |c|^2 (centred for conditioning).
SphereFit fit_sphere(const std::vector<glm::vec3>& pts) {
  SphereFit f;
  if (pts.size() < 8) return f;
  glm::dvec3 mean(0.0);
  for (const auto& p : pts) mean += glm::dvec3(p);
  mean /= double(pts.size());
  double A[4][5] = {};
  for (const auto& p0 : pts) {
    const glm::dvec3 p = glm::dvec3(p0) - mean;
    const double row[4] = {2 * p.x, 2 * p.y, 2 * p.z, 1.0};
    const double rhs = glm::dot(p, p);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) A[i][j] += row[i] * row[j];
      A[i][4] += row[i] * rhs;
    }
  }
  for (int c = 0; c < 4; ++c) {  // Gauss-Jordan with partial pivoting
    int piv = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::abs(A[r][c]) > std::abs(A[piv][c])) piv = r;
    if (std::abs(A[piv][c]) < 1e-18) return f;
    for (int k = 0; k < 5; ++k) std::swap(A[c][k], A[piv][k]);
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double m = A[r][c] / A[c][c];
      for (int k = c; k < 5; ++k) A[r][k] -= m * A[c][k];
    }
  }
  const glm::dvec3 c(A[0][4] / A[0][0], A[1][4] / A[1][1], A[2][4] / A[2][2]);
  const double d = A[3][4] / A[3][3];
  const double r2 = d + glm::dot(c, c);
  if (!(r2 > 0)) return f;
  f.centre = glm::vec3(c + mean);
  f.radius = static_cast<float>(std::sqrt(r2));
  double e = 0;
  for (const auto& p : pts) {
    const double dist = glm::length(glm::dvec3(p) - glm::dvec3(f.centre)) - f.radius;
    e += dist * dist;
  }
  f.rms = static_cast<float>(std::sqrt(e / double(pts.size())));
  return f;
}

// Connected components of the triangle mesh: component id per vertex.
std::vector<std::uint32_t> components(const Rig& rig) {
  std::vector<std::uint32_t> parent(rig.vertex_count());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t t = 0; t + 2 < rig.triangles.size(); t += 3) {
    const std::uint32_t a = find(rig.triangles[t]), b = find(rig.triangles[t + 1]), c = find(rig.triangles[t + 2]);
    parent[b] = a;
    parent[find(c)] = a;
  }
  for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = find(v);
  return parent;
}

struct BlinkLids {
  bool found = false;
  glm::vec3 centre{0.0f};  // centre of the lid opening (x, y) at the front of the lids (z)
  float width = 0.0f;      // width of the strongly moving lid region
  std::vector<char> moved;  // per vertex: the blink moves it
};

BlinkLids lids_of(const Rig& rig, int blink) {
  BlinkLids l;
  if (blink < 0) return l;
  const MorphTarget& t = rig.targets[static_cast<std::size_t>(blink)];
  float most = 0.0f;
  for (const auto& d : t.position_deltas) most = std::max(most, glm::length(d));
  if (most <= 0.0f) return l;
  l.moved.assign(rig.vertex_count(), 0);
  glm::vec3 lo(1e30f), hi(-1e30f), acc(0.0f);
  float wsum = 0.0f;
  for (std::size_t i = 0; i < t.indices.size(); ++i) {
    const float m = glm::length(t.position_deltas[i]);
    if (m > 1e-4f * most) l.moved[t.indices[i]] = 1;
    if (m < 0.5f * most) continue;
    const glm::vec3 p = rig.positions[t.indices[i]];
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    acc += m * p;
    wsum += m;
  }
  if (wsum <= 0.0f) return l;
  l.found = true;
  l.centre = acc / wsum;
  l.centre.z = hi.z;
  l.width = hi.x - lo.x;
  return l;
}

float colour_range(const Rig& rig, const std::vector<std::uint32_t>& verts) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (auto v : verts) {
    lo = glm::min(lo, rig.colors[v]);
    hi = glm::max(hi, rig.colors[v]);
  }
  return verts.empty() ? 0.0f : std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
}

void add_look(const Rig& rig, Eyeball& eye, const std::string& side_suffix, bool outward_is_plus_x) {
  const float out = outward_is_plus_x ? kEyeLookYawDeg : -kEyeLookYawDeg;
  const std::pair<const char*, glm::vec2> dirs[] = {
      {"eyelookout", {out, 0.0f}},
      {"eyelookin", {-out, 0.0f}},
      {"eyelookup", {0.0f, kEyeLookPitchDeg}},
      {"eyelookdown", {0.0f, -kEyeLookPitchDeg}},
  };
  for (const auto& [base, rot] : dirs) {
    const int t = find_target(rig, std::string(base) + side_suffix);
    if (t >= 0) eye.look.push_back({rig.targets[static_cast<std::size_t>(t)].name, rot.x, rot.y});
  }
}

EyePlacement read_sidecar(const Rig& rig, const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RigError(path.string() + ": cannot open the eyes sidecar");
  std::stringstream ss;
  ss << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(ss.str(), nullptr, false);
  auto fail = [&](const std::string& m) { throw RigError(path.string() + ": " + m); };
  if (j.is_discarded() || !j.is_object()) fail("not a JSON object");
  if (!j.contains("eyes") || !j["eyes"].is_array()) fail("expected {\"eyes\": [...]}");
  EyePlacement p;
  p.source = "sidecar " + path.filename().string();
  if (j.contains("iris_deg")) p.iris_deg = j["iris_deg"].get<float>();
  if (j.contains("pupil_deg")) p.pupil_deg = j["pupil_deg"].get<float>();
  if (!(p.pupil_deg > 0 && p.pupil_deg < p.iris_deg && p.iris_deg < 80)) fail("need 0 < pupil_deg < iris_deg < 80");
  std::vector<Eyeball> eyes;
  for (const auto& e : j["eyes"]) {
    if (!e.is_object() || !e.contains("centre") || !e["centre"].is_array() || e["centre"].size() != 3 ||
        !e.contains("radius") || !e["radius"].is_number() || !e.contains("side") || !e["side"].is_string())
      fail("each eye needs \"side\" (left/right), \"centre\" [x, y, z] and \"radius\"");
    Eyeball b;
    b.side = e["side"].get<std::string>();
    if (b.side != "left" && b.side != "right") fail("\"side\" must be \"left\" or \"right\"");
    for (int k = 0; k < 3; ++k) {
      if (!e["centre"][static_cast<std::size_t>(k)].is_number()) fail("\"centre\" must be three numbers");
      b.centre[k] = e["centre"][static_cast<std::size_t>(k)].get<float>();
    }
    b.radius = e["radius"].get<float>();
    if (!(b.radius > 0) || !std::isfinite(b.radius) || !std::isfinite(glm::dot(b.centre, b.centre)))
      fail("\"radius\" must be positive and the centre finite");
    eyes.push_back(std::move(b));
  }
  for (auto& b : eyes) {
    // Outward: away from the other eye (or from x = 0 for a single eye).
    float mid = 0.0f;
    for (const auto& o : eyes)
      if (&o != &b) mid = o.centre.x;
    add_look(rig, b, b.side, b.centre.x > mid);
  }
  p.eyes = std::move(eyes);
  return p;
}

}  // namespace

EyePlacement find_eyes(const Rig& rig, const std::filesystem::path& rig_path, const std::filesystem::path& sidecar) {
  if (!sidecar.empty()) return read_sidecar(rig, sidecar);
  if (!rig_path.empty()) {
    std::filesystem::path beside = rig_path;
    beside.replace_extension(".eyes.json");
    std::error_code ec;
    if (std::filesystem::exists(beside, ec)) return read_sidecar(rig, beside);
  }
  EyePlacement p;
  const int blink[2] = {find_target(rig, "eyeblinkleft"), find_target(rig, "eyeblinkright")};
  if (blink[0] < 0 || blink[1] < 0) {
    p.source = "none: the rig has no eyeBlink targets to find its eyes by";
    return p;
  }
  const BlinkLids lids[2] = {lids_of(rig, blink[0]), lids_of(rig, blink[1])};
  if (!lids[0].found || !lids[1].found) {
    p.source = "none: the eyeBlink targets move nothing";
    return p;
  }
  const std::vector<std::uint32_t> comp = components(rig);
  std::vector<std::vector<std::uint32_t>> members(rig.vertex_count());
  for (std::uint32_t v = 0; v < comp.size(); ++v) members[comp[v]].push_back(v);

  int fitted = 0;
  const char* sides[2] = {"left", "right"};
  for (int s = 0; s < 2; ++s) {
    const BlinkLids& l = lids[s];
    Eyeball eye;
    eye.side = sides[s];
    // The rig's own eyeball: a component behind the lids, spanning the opening, that no
    // blink moves, roughly a sphere of about the opening's size. Front-most fit wins.
    SphereFit best;
    std::vector<const std::vector<std::uint32_t>*> parts;
    bool have = false, coloured = false;
    for (std::uint32_t root = 0; root < members.size(); ++root) {
      const auto& vs = members[root];
      if (vs.size() < 24) continue;
      glm::vec3 lo(1e30f), hi(-1e30f);
      bool lid = false;
      for (auto v : vs) {
        lo = glm::min(lo, rig.positions[v]);
        hi = glm::max(hi, rig.positions[v]);
        lid = lid || l.moved[v];
      }
      if (lid) continue;
      if (l.centre.x < lo.x || l.centre.x > hi.x || l.centre.y < lo.y || l.centre.y > hi.y) continue;
      const float span = hi.x - lo.x;
      if (span < 0.4f * l.width || span > 2.0f * l.width || hi.z > l.centre.z + 0.2f * l.width) continue;
      std::vector<glm::vec3> pts;
      pts.reserve(vs.size());
      for (auto v : vs) pts.push_back(rig.positions[v]);
      const SphereFit f = fit_sphere(pts);
      if (!(f.radius > 0.2f * l.width && f.radius < 1.0f * l.width && f.rms < 0.08f * f.radius)) continue;
      if (colour_range(rig, vs) > 0.2f) coloured = true;  // painted sclera and iris: its own eyes
      if (!have || f.centre.z + f.radius > best.centre.z + best.radius) best = f;
      parts.push_back(&vs);
      have = true;
    }
    if (coloured) {
      p.eyes.clear();
      p.source = "none: the rig has coloured eyeballs of its own";
      return p;
    }
    if (have) {
      // Just over the untextured eyeball, and moved forward so that its front covers the
      // parts' cornea bulge too (a larger radius would cut through the lids).
      eye.centre = best.centre;
      eye.radius = best.radius * 1.01f;
      float front = eye.centre.z + eye.radius;
      for (const auto* vs : parts)
        for (auto v : *vs) {
          const glm::vec3 d = rig.positions[v] - best.centre;
          if (d.x * d.x + d.y * d.y < 0.25f * eye.radius * eye.radius) front = std::max(front, rig.positions[v].z);
        }
      eye.centre.z += front - (eye.centre.z + eye.radius) + 0.01f * eye.radius;
      ++fitted;
    } else {
      // No eyeball: size one from the opening (an adult eyeball is ~0.42 of the lid
      // fissure wide) with its front just behind the lids.
      eye.radius = 0.42f * l.width;
      eye.centre = {l.centre.x, l.centre.y, l.centre.z - 1.03f * eye.radius};
    }
    p.eyes.push_back(eye);
  }
  // The rig's own eye parts inside each new eyeball (every small part but the skin, wholly
  // within it): pulled in by add_eyeballs so that none shows through.
  std::size_t largest = 0;
  for (const auto& vs : members) largest = std::max(largest, vs.size());
  for (Eyeball& eye : p.eyes)
    for (const auto& vs : members) {
      if (vs.empty() || vs.size() == largest) continue;
      bool inside = true;
      for (auto v : vs) inside = inside && glm::length(rig.positions[v] - eye.centre) < 1.12f * eye.radius;
      if (inside) eye.covered.insert(eye.covered.end(), vs.begin(), vs.end());
    }
  for (int s = 0; s < 2; ++s)
    add_look(rig, p.eyes[static_cast<std::size_t>(s)], sides[s],
             p.eyes[static_cast<std::size_t>(s)].centre.x > p.eyes[static_cast<std::size_t>(1 - s)].centre.x);
  p.source = fitted == 2 ? "fitted to the rig's untextured eyeballs" : fitted ? "fitted (one eye) and from the lids"
                                                                              : "from the lids";
  return p;
}

void add_eyeballs(Rig& rig, const EyePlacement& placement) {
  constexpr int kSegments = 32;
  const float pupil = glm::radians(placement.pupil_deg), iris = glm::radians(placement.iris_deg);
  const glm::vec3 kPupil(0.02f, 0.02f, 0.025f), kIrisIn(0.42f, 0.28f, 0.15f), kIrisOut(0.20f, 0.12f, 0.07f),
      kSclera(0.90f, 0.88f, 0.85f), kScleraBack(0.75f, 0.70f, 0.68f);
  // Bands of polar angle from the eye's front, each with its own rings so colour edges are sharp.
  struct Band {
    float from, to;
    glm::vec3 c_from, c_to;
    int rings;
  };
  const Band bands[] = {
      {0.0f, pupil, kPupil, kPupil, 2},
      {pupil, iris * 0.8f, kIrisIn, kIrisOut * 1.3f, 3},
      {iris * 0.8f, iris, kIrisOut * 1.3f, kIrisOut * 0.6f, 2},
      {iris, glm::pi<float>(), kSclera, kScleraBack, 10},
  };
  for (const Eyeball& eye : placement.eyes) {
    for (auto v : eye.covered) {
      if (v >= rig.vertex_count()) continue;
      const glm::vec3 d = rig.positions[v] - eye.centre;
      const float l = glm::length(d);
      if (l > 0.96f * eye.radius) rig.positions[v] = eye.centre + d * (0.96f * eye.radius / l);
    }
  }
  const auto first_added = static_cast<std::uint32_t>(rig.positions.size());
  const auto first_added_index = static_cast<std::uint32_t>(rig.triangles.size());
  for (const Eyeball& eye : placement.eyes) {
    const glm::vec3 f = glm::normalize(eye.forward);
    const glm::vec3 helper = std::abs(f.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    const glm::vec3 u = glm::normalize(glm::cross(helper, f)), v = glm::cross(f, u);
    const auto first = static_cast<std::uint32_t>(rig.positions.size());
    for (const Band& b : bands) {
      const auto band_start = static_cast<std::uint32_t>(rig.positions.size());
      for (int r = 0; r <= b.rings; ++r) {
        const float a = float(r) / float(b.rings);
        const float theta = b.from + (b.to - b.from) * a;
        const glm::vec3 col = b.c_from + (b.c_to - b.c_from) * a;
        for (int k = 0; k < kSegments; ++k) {
          const float phi = glm::two_pi<float>() * float(k) / float(kSegments);
          const glm::vec3 n = std::cos(theta) * f + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * v);
          rig.positions.push_back(eye.centre + eye.radius * n);
          rig.normals.push_back(n);
          rig.colors.push_back(col);
        }
      }
      for (int r = 0; r < b.rings; ++r)
        for (int k = 0; k < kSegments; ++k) {
          const std::uint32_t a0 = band_start + static_cast<std::uint32_t>(r * kSegments + k);
          const std::uint32_t a1 = band_start + static_cast<std::uint32_t>(r * kSegments + (k + 1) % kSegments);
          const std::uint32_t b0 = a0 + kSegments, b1 = a1 + kSegments;
          for (const std::array<std::uint32_t, 3> tri : {std::array{a0, b0, b1}, std::array{a0, b1, a1}}) {
            const glm::vec3 P = rig.positions[tri[0]], Q = rig.positions[tri[1]], R = rig.positions[tri[2]];
            const glm::vec3 n = glm::cross(Q - P, R - P);
            if (glm::dot(n, n) < 1e-30f) continue;  // the pole's degenerate triangles
            const bool outward = glm::dot(n, P + Q + R - 3.0f * eye.centre) > 0.0f;
            rig.triangles.push_back(tri[0]);
            rig.triangles.push_back(outward ? tri[1] : tri[2]);
            rig.triangles.push_back(outward ? tri[2] : tri[1]);
          }
        }
    }
    const auto last = static_cast<std::uint32_t>(rig.positions.size());
    // The look targets: rotations about the centre, stored as linear deltas.
    for (const EyeLook& look : eye.look) {
      const int ti = rig.target_index(look.target);
      if (ti < 0) continue;
      MorphTarget& t = rig.targets[static_cast<std::size_t>(ti)];
      glm::mat4 rot(1.0f);
      rot = glm::rotate(rot, glm::radians(look.yaw_deg), v);     // towards +x for yaw > 0 (v ~ +y)
      rot = glm::rotate(rot, glm::radians(look.pitch_deg), -u);  // towards +y for pitch > 0 (u ~ +x)
      const glm::mat3 R(rot);
      const bool with_normals = !t.normal_deltas.empty();
      for (std::uint32_t i = first; i < last; ++i) {
        const glm::vec3 d = rig.positions[i] - eye.centre;
        t.indices.push_back(i);
        t.position_deltas.push_back(R * d - d);
        if (with_normals) t.normal_deltas.push_back(R * rig.normals[i] - rig.normals[i]);
      }
    }
  }
  // a rig drawn in parts gets the eyeballs as a part of their own
  if (!rig.parts.empty() && rig.positions.size() > first_added)
    rig.parts.push_back(RigPart{"eyes", first_added, static_cast<std::uint32_t>(rig.positions.size()) - first_added,
                                first_added_index, static_cast<std::uint32_t>(rig.triangles.size()) - first_added_index,
                                glm::vec3(1.0f), 0.3f});
}

std::string eyes_json(const EyePlacement& p, std::size_t vertex_count) {
  nlohmann::json eyes = nlohmann::json::array();
  for (const auto& e : p.eyes) {
    nlohmann::json look = nlohmann::json::array();
    for (const auto& l : e.look) look.push_back({{"target", l.target}, {"yaw_deg", l.yaw_deg}, {"pitch_deg", l.pitch_deg}});
    eyes.push_back({{"side", e.side},
                    {"centre", {e.centre.x, e.centre.y, e.centre.z}},
                    {"radius", e.radius},
                    {"forward", {e.forward.x, e.forward.y, e.forward.z}},
                    {"look", look},
                    {"covered", e.covered}});
  }
  return nlohmann::json{{"source", p.source},     {"iris_deg", p.iris_deg},         {"pupil_deg", p.pupil_deg},
                        {"eyes", eyes},           {"vertex_count", vertex_count}}
      .dump();
}

}  // namespace mien::rig
