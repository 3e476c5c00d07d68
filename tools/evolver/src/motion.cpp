// motion.cpp — the mien strategy's motion genome (see motion.hpp).
#include "mien/evolver/motion.hpp"

#include <algorithm>
#include <stdexcept>

#include "mien/facs.hpp"

namespace mien::evolver {

namespace {

// AU -> face region. Brows: the frontalis and corrugator AUs; eyes: the lid AUs and
// gaze; mid-face: cheek and nose; mouth: lips and jaw; head: head turns, nods and tilts.
struct RegionRow { int au; Region region; };
constexpr RegionRow kRegions[] = {
    {1, Region::Brows},   {2, Region::Brows},   {4, Region::Brows},
    {5, Region::Eyes},    {7, Region::Eyes},    {41, Region::Eyes},  {43, Region::Eyes},
    {61, Region::Eyes},   {62, Region::Eyes},   {63, Region::Eyes},  {64, Region::Eyes},
    {6, Region::MidFace}, {9, Region::MidFace}, {11, Region::MidFace}, {38, Region::MidFace},
    {10, Region::Mouth},  {12, Region::Mouth},  {13, Region::Mouth}, {14, Region::Mouth},
    {15, Region::Mouth},  {16, Region::Mouth},  {17, Region::Mouth}, {18, Region::Mouth},
    {20, Region::Mouth},  {22, Region::Mouth},  {23, Region::Mouth}, {24, Region::Mouth},
    {25, Region::Mouth},  {26, Region::Mouth},  {27, Region::Mouth}, {28, Region::Mouth},
    {51, Region::Head},   {52, Region::Head},   {53, Region::Head},  {54, Region::Head},
    {55, Region::Head},   {56, Region::Head},
};

float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3.0f - 2.0f * x);
}

}  // namespace

Region region_of(const std::string& control) {
  if (auto au = facs::parse_au(control))
    for (const auto& r : kRegions)
      if (r.au == *au) return r.region;
  return Region::MidFace;
}

std::vector<float> Motion::flatten() const {
  std::vector<float> f(apex);
  f.push_back(onset);
  f.push_back(settle);
  f.insert(f.end(), lead.begin(), lead.end());
  return f;
}

Motion Motion::unflatten(std::span<const float> flat, std::size_t controls) {
  if (flat.size() != controls + 2 + kRegionCount)
    throw std::invalid_argument("a mien motion genome has the wrong size");
  Motion m;
  m.apex.assign(flat.begin(), flat.begin() + static_cast<std::ptrdiff_t>(controls));
  m.onset = flat[controls];
  m.settle = flat[controls + 1];
  for (int r = 0; r < kRegionCount; ++r) m.lead[static_cast<std::size_t>(r)] = flat[controls + 2 + static_cast<std::size_t>(r)];
  return m;
}

void Motion::clamp() {
  for (float& a : apex) a = std::clamp(a, 0.0f, 1.0f);
  onset = std::clamp(onset, kOnsetMin, kOnsetMax);
  settle = std::clamp(settle, kSettleMin, 1.0f);
  for (float& l : lead) l = std::clamp(l, 0.0f, kLeadMax);
}

void render(const Motion& m, int genes, std::span<const Region> regions, std::span<float> out) {
  const std::size_t n = m.apex.size();
  if (regions.size() != n || out.size() != static_cast<std::size_t>(genes) * n)
    throw std::invalid_argument("render: sizes do not match");
  // Per region: the time its rise starts and the time it peaks.
  std::array<float, kRegionCount> start{}, peak{};
  for (int r = 0; r < kRegionCount; ++r) {
    start[static_cast<std::size_t>(r)] = m.lead[static_cast<std::size_t>(r)];
    peak[static_cast<std::size_t>(r)] = std::min(1.0f, m.lead[static_cast<std::size_t>(r)] + m.onset);
  }
  for (int k = 1; k <= genes; ++k) {
    const float t = static_cast<float>(k) / static_cast<float>(genes);
    std::array<float, kRegionCount> env{};
    for (int r = 0; r < kRegionCount; ++r) {
      const auto ri = static_cast<std::size_t>(r);
      const float rise = smoothstep((t - start[ri]) / std::max(1e-3f, peak[ri] - start[ri]));
      const float fall = t <= peak[ri] || peak[ri] >= 1.0f
                             ? 1.0f
                             : 1.0f - (1.0f - m.settle) * smoothstep((t - peak[ri]) / (1.0f - peak[ri]));
      env[ri] = rise * fall;
    }
    float* key = out.data() + static_cast<std::size_t>(k - 1) * n;
    for (std::size_t c = 0; c < n; ++c) key[c] = m.apex[c] * env[static_cast<std::size_t>(regions[c])];
  }
}

std::vector<float> peak_envelope(const Motion& m, int genes, std::span<const Region> regions) {
  Motion unit = m;
  std::fill(unit.apex.begin(), unit.apex.end(), 1.0f);
  const std::size_t n = unit.apex.size();
  std::vector<float> keys(static_cast<std::size_t>(genes) * n), peak(n, 0.0f);
  render(unit, genes, regions, keys);
  for (int k = 0; k < genes; ++k)
    for (std::size_t c = 0; c < n; ++c) peak[c] = std::max(peak[c], keys[static_cast<std::size_t>(k) * n + c]);
  return peak;
}

}  // namespace mien::evolver
