// jspsych_face.cpp — face.glb of the jsPsych study (mien/evolver/evaluation_jspsych.hpp,
// jspsych_face_glb): the rig with one morph animation per animation slot, each baked as
// `mien-evolver export gltf` bakes a variant.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "jspsych_parts.hpp"
#include "mien/evolver/evaluation_jspsych.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"

namespace mien::evolver::evaluation {

using jspsych::slot_names;

namespace {

struct Located {
  std::size_t bank = 0;
  VariantView variant;
};

Located locate(std::span<const Bank> banks, Emotion e, const std::string& id) {
  for (std::size_t b = 0; b < banks.size(); ++b)
    for (std::size_t i = 0; i < banks[b].variant_count(e); ++i)
      if (banks[b].variant(e, i).id == id) return {b, banks[b].variant(e, i)};
  throw std::invalid_argument("no bank has the " + std::string(mien::name_of(e)) + " variant '" + id + "'");
}

// One loop cycle of a variant's runtime preview, one key per frame at the bank's fps,
// the last frame back at neutral (as `mien-evolver export gltf` bakes it).
rig::MorphAnimation bake(const Bank& bank, const VariantView& v, const RigMap& map, std::size_t targets) {
  const Timing& timing = bank.timing();
  const std::size_t C = bank.control_count();
  std::vector<float> keys(std::size_t(v.key_count) * C), cw(C), tw(targets);
  for (std::size_t k = 0; k < v.key_count; ++k)
    for (std::size_t c = 0; c < C; ++c) keys[k * C + c] = v.weight(k, c, C);
  const std::size_t n = (std::size_t(v.key_count) + 1) * timing.frames_per_key + timing.hold_frames;
  rig::MorphAnimation a;
  a.times.reserve(n + 1);
  a.weights.reserve((n + 1) * targets);
  for (std::size_t f = 0; f <= n; ++f) {
    const float t = static_cast<float>(f) / timing.fps;
    mien::sample_preview(keys, v.key_count, C, timing, f == n ? 0.0f : t, true, cw);
    map.apply(cw, tw);
    a.times.push_back(t);
    a.weights.insert(a.weights.end(), tw.begin(), tw.end());
  }
  return a;
}

}  // namespace

// The rig with one baked animation per slot, in name order (a0 first).
std::vector<std::uint8_t> jspsych_face_glb(std::span<const Bank> banks, const Design& design, const JspsychOptions& o) {
  if (design.rated.empty() && design.pairs.empty()) throw std::invalid_argument("the design shows no animations");
  const rig::Rig& rig = o.rig ? *o.rig : rig::default_rig();
  if (rig.targets.empty()) throw std::invalid_argument(rig.name + ": the rig has no morph targets to animate");
  std::vector<std::pair<Emotion, const std::string*>> slots;
  for (const Stimulus& s : design.rated) slots.emplace_back(s.emotion, &s.variant_id);
  for (const Pair& p : design.pairs) {
    slots.emplace_back(p.emotion, &p.evolved_id);
    slots.emplace_back(p.emotion, &p.manual_id);
  }
  std::vector<Located> located;
  for (const auto& [e, id] : slots) located.push_back(locate(banks, e, *id));

  const std::vector<std::string> target_names = rig.target_names();
  const std::vector<std::string_view> views(target_names.begin(), target_names.end());
  std::map<std::size_t, RigMap> maps;
  std::uintmax_t floats = 0;
  for (const Located& l : located) {
    if (!maps.count(l.bank)) {
      auto m = RigMap::build(banks[l.bank], views);
      if (!m) throw std::invalid_argument(rig.name + ": cannot map a bank's controls to its targets: " +
                                          std::string(m.error().what()));
      maps.emplace(l.bank, m.value());
    }
    const Timing& t = banks[l.bank].timing();
    floats += ((std::size_t(l.variant.key_count) + 1) * t.frames_per_key + t.hold_frames + 1) * (target_names.size() + 1);
  }
  if (floats * sizeof(float) > rig::gltf_limits::kFileBytes)
    throw std::invalid_argument("the animations would take more than " + std::to_string(rig::gltf_limits::kFileBytes) +
                                " bytes");
  const std::vector<std::string> names = slot_names(design, o.seed);
  std::vector<rig::MorphAnimation> anims(slots.size());
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const std::size_t k = std::stoul(names[s].substr(1));
    anims[k] = bake(banks[located[s].bank], located[s].variant, maps.at(located[s].bank), target_names.size());
    anims[k].name = names[s];
  }
  return rig::glb_bytes(rig, anims);
}

}  // namespace mien::evolver::evaluation
