// cli/cmd_export_gltf.cpp — `mien-evolver export gltf`: every variant of a bank (or of
// one emotion) as a named glTF animation of morph-target weights. Without --rig the file
// is mien's generated FACS head; with --rig the user's .gltf/.glb is kept whole (every
// node, mesh, skin, material, texture, animation, extra and extension) and the variants
// are added as animations on each of its meshes whose targets they drive. Each animation
// is one loop cycle of the runtime's preview (mien::sample_preview: neutral, the keys
// cosine-eased, the hold, back to neutral) baked one key per frame at the bank's fps, the
// control weights mapped onto the rig's targets by the runtime's RigMap (--map: user rows).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "map_file.hpp"
#include "open_bank.hpp"
#include "mien/emotion.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/quoted.hpp"
#include "mien/tools/preview.hpp"

namespace mien::cli {
namespace {

constexpr const char* kExportGltfUsage =
    "usage: mien-evolver export gltf --bank FILE [--rig R.glb|R.gltf [--map MAP.txt]] [--emotion EMOTION] -o OUT.glb\n"
    "  every variant of the bank (or of --emotion only) as a glTF animation of morph-target\n"
    "  weights, named '<emotion>/<index> <variant id>', e.g. 'anger/0 anger-proto-1': emotions\n"
    "  in the order happiness sadness anger fear surprise disgust, variants in bank order (index\n"
    "  as in `render --variant`); a game finds an emotion's animations by the prefix 'anger/'.\n"
    "  --rig   your rig, kept whole: every node, mesh, skin, material, texture, UV set, extra,\n"
    "          extension and animation of it is written back (buffers and images inside the\n"
    "          .glb), the variants added as animations with one channel on every node whose\n"
    "          mesh has targets they drive (head, teeth, eyes... move together); default:\n"
    "          mien's generated FACS head\n"
    "  --map   control->target table for rigs with other names: lines 'CONTROL TARGET [WEIGHT]'\n"
    "          (as `render --map`); a rig onto which no control maps is refused\n"
    "  Each animation is one loop of the runtime's preview at the bank's timing: frame 0\n"
    "  neutral, key i at frame (i+1) x frames_per_key, the last key held hold_frames, back to\n"
    "  neutral over one key interval; one LINEAR keyframe per frame at the bank's fps, so\n"
    "  every frame time shows exactly the runtime's cosine-eased weights. Bank controls reach\n"
    "  the rig's targets through the runtime's RigMap (FACS or ARKit names, --map rows);\n"
    "  controls that drive no target are listed on stderr.\n";

// The glTF output holds 4-byte floats; refuse timings that would make a file larger than
// the loader reads back (a bank's frames_per_key and hold_frames go up to 65535).
constexpr std::uintmax_t kMaxOutputBytes = rig::gltf_limits::kFileBytes;

struct Selected {
  Emotion emotion;
  std::size_t index;
};

// "RIG: no control of the bank maps onto its N morph targets "a", "b", ... (K more); ..."
// with the names quoted and the list cut after about 400 characters.
std::string nothing_maps(const std::string& rig, const std::vector<std::string>& names) {
  std::string list;
  std::size_t shown = 0;
  for (; shown < names.size() && list.size() < 400; ++shown) list += (shown ? ", " : "") + mien::quoted(names[shown], 40);
  if (shown < names.size()) list += ", ... (" + std::to_string(names.size() - shown) + " more)";
  return rig + ": no control of the bank maps onto its " + std::to_string(names.size()) + " morph target" +
         (names.size() == 1 ? "" : "s") + " " + list +
         "; name them in a --map FILE (lines 'CONTROL TARGET [WEIGHT]')";
}

}  // namespace

int export_gltf(std::vector<std::string> words) {
  const Args args(with_short_out(std::move(words)), {"help"});
  if (args.has("help")) {
    std::fputs(kExportGltfUsage, stdout);
    return 0;
  }
  args.allow_only({"bank", "rig", "map", "emotion", "out", "help"});
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  const auto bank_path = args.get("bank");
  if (!bank_path) throw UsageError("no bank (--bank FILE)");
  const auto out = args.get("out");
  if (!out) throw UsageError("no output file (-o OUT.glb)");
  std::optional<Emotion> only;
  if (auto e = args.get("emotion")) {
    only = parse_emotion(*e);
    if (!only || *only == Emotion::Neutral)
      throw UsageError("unknown emotion '" + *e + "' (happiness, sadness, anger, fear, surprise, disgust)");
  }

  const OpenedBank opened = open_bank(*bank_path);
  const Bank& bank = opened.bank;
  std::vector<Selected> chosen;
  for (Emotion e : kBasicEmotions)
    if (!only || e == *only)
      for (std::size_t i = 0; i < bank.variant_count(e); ++i) chosen.push_back({e, i});
  if (chosen.empty())
    throw Failure(*bank_path + ": the bank has no " + (only ? std::string(name_of(*only)) + " " : std::string()) +
                  "variants");

  rig::Rig loaded;
  const rig::Rig* rig = &rig::default_rig();
  if (auto r = args.get("rig")) {
    try {
      loaded = rig::load_gltf(*r);
    } catch (const rig::RigError& e) {
      throw Failure(e.what());
    }
    rig = &loaded;
  }
  if (rig->targets.empty()) throw Failure(rig->name + ": the rig has no morph targets to animate");
  const std::vector<std::string> names = rig->target_names();
  const std::vector<std::string_view> views(names.begin(), names.end());
  const auto map_rows = args.get("map") ? read_map(*args.get("map"))
                                         : std::vector<std::tuple<std::string, std::string, float>>{};
  std::vector<MappingRow> rows;
  for (const auto& [from, to, w] : map_rows) rows.push_back({from, to, w});
  RigMapOptions map_options;
  map_options.user = rows;
  const auto map = RigMap::build(bank, views, map_options);
  if (!map) throw Failure(rig->name + ": cannot map the bank's controls to its targets: " + std::string(map.error().what()));
  if (map->entries().empty()) throw Failure(nothing_maps(rig->name, names));
  if (!map->unmapped_controls().empty()) {
    std::fprintf(stderr, "mien-evolver export gltf: warning: %zu bank controls drive nothing on %s:",
                 map->unmapped_controls().size(), rig->name.c_str());
    for (auto c : map->unmapped_controls())
      std::fprintf(stderr, " %.*s", static_cast<int>(bank.control(c).size()), bank.control(c).data());
    std::fprintf(stderr, "\n");
  }

  // One loop cycle in whole frames: key_count key intervals, the hold, the way back.
  const Timing& timing = bank.timing();
  const std::size_t C = bank.control_count(), T = names.size();
  auto frames_of = [&](const VariantView& v) {
    return (std::size_t(v.key_count) + 1) * timing.frames_per_key + timing.hold_frames;
  };
  std::uintmax_t floats = 0;
  for (const auto& s : chosen) floats += (frames_of(bank.variant(s.emotion, s.index)) + 1) * (T + 1);
  if (floats * sizeof(float) > kMaxOutputBytes)
    throw Failure(*bank_path + ": the animations would take more than " + std::to_string(kMaxOutputBytes) +
                  " bytes (timing " + std::to_string(timing.frames_per_key) + " frames per key, hold " +
                  std::to_string(timing.hold_frames) + ")");

  std::vector<rig::MorphAnimation> anims;
  anims.reserve(chosen.size());
  std::vector<float> keys, cw(C), tw(T);
  float shortest = 0.0f, longest = 0.0f;
  for (const auto& s : chosen) {
    const VariantView v = bank.variant(s.emotion, s.index);
    keys.assign(std::size_t(v.key_count) * C, 0.0f);
    for (std::size_t k = 0; k < v.key_count; ++k)
      for (std::size_t c = 0; c < C; ++c) keys[k * C + c] = v.weight(k, c, C);
    rig::MorphAnimation a;
    a.name = std::string(name_of(s.emotion)) + "/" + std::to_string(s.index) + " " + std::string(v.id);
    const std::size_t n = frames_of(v);
    a.times.reserve(n + 1);
    a.weights.reserve((n + 1) * T);
    for (std::size_t f = 0; f <= n; ++f) {
      const float t = static_cast<float>(f) / timing.fps;
      // The last frame ends the cycle, the instant the looping preview is back at its
      // frame 0 (sampled at 0 so it is exactly neutral, not neutral up to rounding).
      mien::sample_preview(keys, v.key_count, C, timing, f == n ? 0.0f : t, true, cw);
      map->apply(cw, tw);
      a.times.push_back(t);
      a.weights.insert(a.weights.end(), tw.begin(), tw.end());
    }
    shortest = anims.empty() ? a.times.back() : std::min(shortest, a.times.back());
    longest = std::max(longest, a.times.back());
    anims.push_back(std::move(a));
  }

  // The bytes: the default head as mien writes it, or the user's file with the animations added.
  std::vector<std::uint8_t> glb;
  rig::AnimatedFile added;
  try {
    if (rig == &loaded) {
      std::vector<bool> driven(T, true);
      for (auto t : map->undriven_targets()) driven[t] = false;
      added = rig::glb_with_animations(*args.get("rig"), loaded, driven, anims);
      glb = std::move(added.glb);
    } else {
      glb = rig::glb_bytes(*rig, anims);
    }
    rig::write_glb_bytes(glb, *out);
  } catch (const rig::RigError& e) {
    throw Failure(e.what());
  }
  char buf[64];
  if (longest > shortest) std::snprintf(buf, sizeof buf, "%.2f-%.2f s", double(shortest), double(longest));
  else std::snprintf(buf, sizeof buf, "%.2f s", double(longest));
  std::printf("wrote %s: %zu animations on %s (%zu morph targets), %g fps, %s each\n", out->c_str(), anims.size(),
              rig->name.c_str(), T, double(timing.fps), buf);
  if (rig == &loaded) {
    std::string meshes;
    for (const auto& m : added.meshes) meshes += (meshes.empty() ? "" : ", ") + m;
    std::printf("  the file kept whole; each animation drives %s (%zu weights channel%s)\n", meshes.c_str(),
                added.channels, added.channels == 1 ? "" : "s");
  }
  return 0;
}

}  // namespace mien::cli
