// controls.cpp — control lookup and FACS facts as indices (see controls.hpp).
#include "mien/evolver/controls.hpp"

#include <algorithm>
#include <cctype>

#include "mien/bank/facs_targets.hpp"
#include "mien/facs.hpp"

namespace mien::evolver {

namespace {

std::vector<int> indices_of(const std::vector<std::string>& controls, std::span<const int> aus) {
  std::vector<int> out;
  for (int au : aus) {
    const int i = au_index(controls, au);
    if (i >= 0) out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}
}  // namespace

const std::vector<std::string>& default_controls() {
  static const std::vector<std::string> list = [] {
    std::vector<std::string> v;
    for (const auto& c : facs::kDefaultControls) v.emplace_back(c.code);
    return v;
  }();
  return list;
}

int control_index(const std::vector<std::string>& controls, std::string_view name) {
  for (std::size_t i = 0; i < controls.size(); ++i)
    if (iequals(controls[i], name)) return static_cast<int>(i);
  return -1;
}

int au_index(const std::vector<std::string>& controls, int au) {
  return control_index(controls, "AU" + std::to_string(au));
}

std::vector<int> target_indices(const std::vector<std::string>& controls, Emotion e) {
  return indices_of(controls, facs::target_aus(e));
}

std::vector<int> prototype_indices(const std::vector<std::string>& controls, Emotion e) {
  return indices_of(controls, facs::composite_aus(e));
}

int composite_index(const std::vector<std::string>& controls, Emotion e) {
  if (e == Emotion::Neutral) return -1;
  std::string n(name_of(e));
  return control_index(controls, n);
}

bool parse_emotion_name(std::string_view text, Emotion& out) {
  const auto e = parse_emotion(text);
  if (e) out = *e;
  return e.has_value();
}

CompositeFold::CompositeFold(const std::vector<std::string>& controls) : size_(controls.size()) {
  for (Emotion e : kBasicEmotions)
    if (const int ci = composite_index(controls, e); ci >= 0) composites_.push_back({ci, prototype_indices(controls, e)});
}

void CompositeFold::apply(const float* face, std::span<float> eff) const {
  for (std::size_t i = 0; i < size_; ++i) eff[i] = face[i];
  for (const auto& c : composites_) {
    eff[static_cast<std::size_t>(c.index)] = 0.0f;
    const float w = face[c.index];
    if (w <= 0.0f) continue;
    for (int i : c.drives) eff[static_cast<std::size_t>(i)] += w;
  }
  for (std::size_t i = 0; i < size_; ++i) eff[i] = std::clamp(eff[i], 0.0f, 1.0f);
}

std::vector<float> CompositeFold::apply(const float* face) const {
  std::vector<float> eff(size_);
  apply(face, eff);
  return eff;
}

std::vector<float> effective_face(const std::vector<std::string>& controls, const float* face) {
  return CompositeFold(controls).apply(face);
}

}  // namespace mien::evolver
