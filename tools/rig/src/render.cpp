// render.cpp — software rasteriser: perspective camera, z-buffer, perspective-correct
// interpolation of normals and colours, Lambert + Blinn shading from a key and a fill
// light, back faces (the inside of the mouth, of the lids) shaded dark, a screen-space
// ambient occlusion pass that darkens folds and creases (lid over eyeball, nasolabial
// fold, pressed lips, wrinkles), supersampled.
#include "mien/rig/render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "mien/deformer.hpp"

namespace mien::rig {

Camera frame_face(const Rig& rig, float yaw_deg) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const auto& p : rig.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const float w = hi.x - lo.x;
  float h = hi.y - lo.y;
  if (h > 1.68f * w) {  // neck or torso below the head: keep the top
    lo.y = hi.y - 1.68f * w;
    h = hi.y - lo.y;
  }
  const glm::vec3 c = 0.5f * (lo + hi);
  Camera cam;
  cam.fov_y_deg = 20.0f;
  const float extent = std::max(h, w) * 1.08f;
  const float dist = 0.5f * extent / std::tan(glm::radians(cam.fov_y_deg) * 0.5f) + (hi.z - lo.z) * 0.5f;
  const float a = glm::radians(yaw_deg);
  cam.target = c;
  cam.eye = c + glm::vec3(std::sin(a), 0.0f, std::cos(a)) * dist;
  cam.up = {0, 1, 0};
  return cam;
}

Image render(const Rig& rig, std::span<const float> weights, const RenderOptions& options) {
  if (!weights.empty() && weights.size() != rig.targets.size())
    throw RigError(rig.name + ": " + std::to_string(weights.size()) + " weights for " +
                   std::to_string(rig.targets.size()) + " morph targets");
  const std::size_t n = rig.vertex_count();
  std::vector<glm::vec3> pos(n), nrm(n);
  if (weights.empty()) {
    pos = rig.positions;
    nrm = rig.normals;
  } else {
    const std::vector<MorphTargetView> views = rig.views();
    const DeformJob job{rig.positions, rig.normals, views, weights, pos, nrm};
    const Status deformed = deform(job);
    if (!deformed) throw RigError(rig.name + ": " + std::string(deformed.error().what()));
    bool has_nd = false;
    for (const auto& t : rig.targets) has_nd = has_nd || !t.normal_deltas.empty();
    if (!has_nd) nrm = smooth_normals(pos, rig.triangles);
  }
  return render_mesh(rig, pos, nrm, options);
}

Image render_mesh(const Rig& rig, std::span<const glm::vec3> positions, std::span<const glm::vec3> normals,
                  const RenderOptions& o) {
  const int ss = std::clamp(o.supersample, 1, 4);
  const int W = o.width * ss, H = o.height * ss;
  if (o.width <= 0 || o.height <= 0 || o.width > 8192 || o.height > 8192)
    throw RigError("render: image size must be 1..8192 pixels a side");
  if (positions.size() != rig.vertex_count() || normals.size() != rig.vertex_count())
    throw RigError(rig.name + ": render needs one position and one normal per vertex");
  const Camera cam = o.camera ? *o.camera : frame_face(rig, o.yaw_deg);
  const glm::mat4 view = glm::lookAt(cam.eye, cam.target, cam.up);
  const float zn = std::max(1e-4f, glm::length(cam.eye - cam.target) * 0.05f);
  const glm::mat4 proj = glm::perspective(glm::radians(cam.fov_y_deg), float(W) / float(H), zn, zn * 400.0f);
  const glm::mat4 vp = proj * view;

  const std::size_t n = positions.size();
  std::vector<glm::vec4> clip(n);
  for (std::size_t i = 0; i < n; ++i) clip[i] = vp * glm::vec4(positions[i], 1.0f);

  std::vector<float> depth(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::max());
  std::vector<glm::vec3> color(static_cast<std::size_t>(W) * H, o.background);
  // for the occlusion pass: view-space position and normal per covered sample, the
  // specular part (not occluded) and whether the sample is a lit front face
  std::vector<glm::vec3> vpos(static_cast<std::size_t>(W) * H), vnrm(static_cast<std::size_t>(W) * H);
  std::vector<float> spec_part(static_cast<std::size_t>(W) * H, 0.0f);
  std::vector<std::uint8_t> cover(static_cast<std::size_t>(W) * H, 0);  // 0 none, 1 back face, 2 lit

  // Lights in world space, attached to the camera's frame (key upper left, fill right).
  const glm::vec3 fwd = glm::normalize(cam.target - cam.eye);
  const glm::vec3 right = glm::normalize(glm::cross(fwd, cam.up));
  const glm::vec3 upv = glm::cross(right, fwd);
  const glm::vec3 key = glm::normalize(-fwd * 1.0f - right * 0.45f + upv * 0.55f);
  const glm::vec3 fill = glm::normalize(-fwd * 0.8f + right * 0.7f + upv * 0.05f);
  const glm::vec3 bounce = glm::normalize(-fwd * 0.5f - upv * 1.0f);

  // A triangle on screen: its vertices (x, y in samples, z in NDC), signed area and the
  // sample box it covers; false when it is behind the camera, degenerate or off screen.
  struct Screen {
    glm::vec3 a, b, c;
    float area;
    int x0, x1, y0, y1;
  };
  auto to_screen = [&](const glm::vec4& c) {
    return glm::vec3((c.x / c.w * 0.5f + 0.5f) * W, (0.5f - c.y / c.w * 0.5f) * H, c.z / c.w);
  };
  auto setup = [&](std::size_t t, Screen& s) {
    const glm::vec4 ca = clip[rig.triangles[t]], cb = clip[rig.triangles[t + 1]], cc = clip[rig.triangles[t + 2]];
    if (ca.w <= zn * 0.5f || cb.w <= zn * 0.5f || cc.w <= zn * 0.5f) return false;  // behind the camera
    s.a = to_screen(ca), s.b = to_screen(cb), s.c = to_screen(cc);
    const glm::vec3 &a = s.a, &b = s.b, &c = s.c;
    s.area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    if (!(std::abs(s.area) >= 1e-12f)) return false;  // degenerate (or NaN)
    // clamped in float first: a vertex far off screen must not overflow the int
    auto lo = [](float v, int n) { return static_cast<int>(std::floor(std::clamp(v, -1.0f, float(n)))); };
    auto hi = [](float v, int n) { return static_cast<int>(std::ceil(std::clamp(v, -1.0f, float(n)))); };
    s.x0 = std::max(0, lo(std::min({a.x, b.x, c.x}), W));
    s.x1 = std::min(W - 1, hi(std::max({a.x, b.x, c.x}), W));
    s.y0 = std::max(0, lo(std::min({a.y, b.y, c.y}), H));
    s.y1 = std::min(H - 1, hi(std::max({a.y, b.y, c.y}), H));
    return s.x0 <= s.x1 && s.y0 <= s.y1;
  };

  // Work cap: the samples the triangles' boxes cover, summed, at most kMaxOverdraw per
  // sample of the frame plus kSamplesPerTriangle per triangle (a face, eyes, mouth and lids
  // and all, covers its frame a few times; at thumbnail sizes each small triangle still
  // costs a box of a few samples). A mesh of many large overlapping triangles (a fan
  // across the face) is refused up front rather than drawn for minutes.
  {
    const std::uint64_t ntris = rig.triangles.size() / 3, frame = std::uint64_t(W) * std::uint64_t(H);
    const std::uint64_t budget = std::uint64_t(kMaxOverdraw) * frame + std::uint64_t(kSamplesPerTriangle) * ntris;
    std::uint64_t work = 0;
    Screen s;
    for (std::size_t t = 0; t + 2 < rig.triangles.size(); t += 3)
      if (setup(t, s)) work += std::uint64_t(s.x1 - s.x0 + 1) * std::uint64_t(s.y1 - s.y0 + 1);
    if (work > budget)
      throw RigError(rig.name + ": render refused: its " + std::to_string(ntris) + " triangles cover " +
                     std::to_string(work / frame) + " times the frame's " + std::to_string(frame) +
                     " samples (at most " + std::to_string(kMaxOverdraw) + " times, plus " +
                     std::to_string(kSamplesPerTriangle) + " per triangle); too many large overlapping triangles");
  }

  for (std::size_t t = 0; t + 2 < rig.triangles.size(); t += 3) {
    const std::uint32_t ia = rig.triangles[t], ib = rig.triangles[t + 1], ic = rig.triangles[t + 2];
    Screen sc;
    if (!setup(t, sc)) continue;
    const glm::vec4 ca = clip[ia], cb = clip[ib], cc = clip[ic];
    const glm::vec3 a = sc.a, b = sc.b, c = sc.c;
    const float area = sc.area;
    const bool back = area > 0;  // screen y points down: CCW front faces have negative area
    const int x0 = sc.x0, x1 = sc.x1, y0 = sc.y0, y1 = sc.y1;
    const float iwa = 1.0f / ca.w, iwb = 1.0f / cb.w, iwc = 1.0f / cc.w;
    const float inv_area = 1.0f / area;
    for (int y = y0; y <= y1; ++y) {
      const float py = y + 0.5f;
      for (int x = x0; x <= x1; ++x) {
        const float px = x + 0.5f;
        float w0 = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inv_area;
        float w1 = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inv_area;
        float w2 = 1.0f - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = w0 * a.z + w1 * b.z + w2 * c.z;
        const std::size_t pi = static_cast<std::size_t>(y) * W + x;
        if (z >= depth[pi] || z < -1.0f) continue;
        depth[pi] = z;
        // perspective-correct weights
        float p0 = w0 * iwa, p1 = w1 * iwb, p2 = w2 * iwc;
        const float s = 1.0f / (p0 + p1 + p2);
        p0 *= s;
        p1 *= s;
        p2 *= s;
        const glm::vec3 albedo = p0 * rig.colors[ia] + p1 * rig.colors[ib] + p2 * rig.colors[ic];
        const glm::vec3 P = p0 * positions[ia] + p1 * positions[ib] + p2 * positions[ic];
        vpos[pi] = glm::vec3(view * glm::vec4(P, 1.0f));
        if (back) {
          color[pi] = albedo * 0.10f;
          spec_part[pi] = 0.0f;
          cover[pi] = 1;
          continue;
        }
        glm::vec3 N = p0 * normals[ia] + p1 * normals[ib] + p2 * normals[ic];
        const float nl = glm::length(N);
        N = nl > 1e-12f ? N / nl : -fwd;
        const glm::vec3 V = glm::normalize(cam.eye - P);
        if (glm::dot(N, V) < 0) N = glm::normalize(N - 1.05f * glm::dot(N, V) * V);
        const float dk = std::max(0.0f, glm::dot(N, key));
        const float df = std::max(0.0f, glm::dot(N, fill));
        const float db = std::max(0.0f, glm::dot(N, bounce));
        const glm::vec3 Hk = glm::normalize(key + V);
        const float spec = std::pow(std::max(0.0f, glm::dot(N, Hk)), 28.0f) * 0.10f;
        const float rim = std::pow(1.0f - std::max(0.0f, glm::dot(N, V)), 3.0f) * 0.10f;
        color[pi] = albedo * (0.27f + 0.72f * dk + 0.28f * df + 0.20f * db);
        spec_part[pi] = spec + rim;
        vnrm[pi] = glm::vec3(view * glm::vec4(N, 0.0f));
        cover[pi] = 2;
      }
    }
  }

  // Screen-space ambient occlusion: for each lit sample, points of the visible surface
  // within a radius R (3 % of the framed extent: ~8 mm on the default head) that lie
  // above its tangent plane occlude it, weighted by the cosine to its normal and fading
  // with distance. Flat or convex surfaces (however slanted) get none; folds, creases and
  // the eyeball under the lid margin get some. The sample pattern is a golden-angle
  // spiral, turned per pixel over a 4x4 tile (averaged away by the supersampling).
  {
    const float tan_y = std::tan(glm::radians(cam.fov_y_deg) * 0.5f);
    const float R = 0.03f * 2.0f * glm::length(cam.eye - cam.target) * tan_y;
    const float px_per_unit = float(H) / (2.0f * tan_y);  // pixels per world unit at depth 1
    constexpr int kSamples = 16;
    constexpr float kStrength = 1.7f;
    std::vector<float> ao(static_cast<std::size_t>(W) * H, 1.0f);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t pi = static_cast<std::size_t>(y) * W + x;
        if (cover[pi] != 2) continue;
        const glm::vec3 P = vpos[pi], N = vnrm[pi];
        const float d = std::max(-P.z, 1e-6f);
        const float rpx = R * px_per_unit / d;
        if (rpx < 1.0f) continue;
        const float rot = float((x & 3) * 4 + (y & 3)) * (6.2831853f / 16.0f);
        float occ = 0.0f;
        for (int k = 0; k < kSamples; ++k) {
          const float a = rot + 2.3999632f * float(k);
          const float r = rpx * std::sqrt((float(k) + 0.5f) / float(kSamples));
          const int sx = x + static_cast<int>(std::lround(r * std::cos(a)));
          const int sy = y + static_cast<int>(std::lround(r * std::sin(a)));
          if (sx < 0 || sy < 0 || sx >= W || sy >= H) continue;
          const std::size_t si = static_cast<std::size_t>(sy) * W + sx;
          if (cover[si] == 0) continue;
          const glm::vec3 v = vpos[si] - P;
          const float dist = glm::length(v);
          if (dist < 1e-9f) continue;
          const float c = glm::dot(v, N) / dist;
          occ += std::max(0.0f, c - 0.12f) * (1.0f - glm::smoothstep(R, 2.5f * R, dist));
        }
        ao[pi] = std::clamp(1.0f - kStrength * occ / float(kSamples), 0.35f, 1.0f);
      }
    for (std::size_t i = 0; i < ao.size(); ++i)
      if (cover[i] == 2) color[i] = color[i] * ao[i] + glm::vec3(spec_part[i]);
  }

  Image img(o.width, o.height);
  const float inv = 1.0f / float(ss * ss);
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      glm::vec3 acc(0.0f);
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) acc += color[static_cast<std::size_t>(y * ss + j) * W + (x * ss + i)];
      acc *= inv;
      std::uint8_t* p = img.at(x, y);
      for (int k = 0; k < 3; ++k)
        p[k] = static_cast<std::uint8_t>(std::clamp(std::lround(std::pow(std::clamp(acc[k], 0.0f, 1.0f), 1.0f) * 255.0f), 0L, 255L));
    }
  return img;
}

}  // namespace mien::rig
