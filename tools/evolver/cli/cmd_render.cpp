// cli/cmd_render.cpp — `mien-evolver render`: draws a rig (the default FACS head unless
// --rig names a .gltf/.glb) posed by FACS controls, an EMFACS prototype, a contact sheet
// of prototypes or keyframes, or an animated GIF of a bank variant / keyframe list.
// Control weights reach the rig's morph targets through the runtime's RigMap, so FACS
// codes work on ARKit-named rigs too; names of the rig's own targets work directly.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <tuple>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "args.hpp"
#include "commands.hpp"
#include "map_file.hpp"
#include "open_bank.hpp"
#include "mien/expresser.hpp"
#include "mien/bank/writer.hpp"
#include "mien/emotion.hpp"
#include "mien/evolver/apex.hpp"
#include "mien/facs.hpp"
#include "mien/tools/preview.hpp"
#include "mien/tools/quoted.hpp"
#include "mien/rig/brows.hpp"
#include "mien/rig/eyes.hpp"
#include "mien/rig/gif.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig/render.hpp"
#include "mien/rig/sheet.hpp"
#include "mien/rig_map.hpp"

namespace mien::cli {
namespace {

// Bounds on what one render command does (docs/reliability.md, hostile-2 item 8): the
// renderer needs ~200 bytes a pixel, so a single image is at most 2048 px (0.83 GB), a
// sheet's cells and a GIF's frames at most 1024 px each; a GIF's frames times their
// pixels at most 1800 frames at 320 px (a minute at 30 fps; a few minutes of rendering).
constexpr long long kMaxImageSize = 2048;
constexpr long long kMaxSheetOrGifSize = 1024;
constexpr long long kMaxGifPixels = 1800LL * 320 * 320;

constexpr const char* kRenderUsage =
    "usage: mien-evolver render [--rig R.glb [--map MAP.txt] [--eyes auto|none|EYES.json]] -o OUT (--pose AU12=1,AU6=0.8 | --prototype EMOTION |\n"
    "         --sheet | --gif | --mix [LIST]) [--size PIXELS] [--yaw DEGREES]\n"
    "         [--bank FILE --emotion EMOTION [--variant N]] [--keys 'AU12=1;AU12=0.5,AU6=1']\n"
    "  --pose       weights of FACS controls (AU codes, composites) or of the rig's own targets\n"
    "  --prototype  one EMFACS prototype: happiness sadness anger fear surprise disgust\n"
    "  --sheet      contact sheet: neutral + six prototypes, or the keyframes of --bank/--keys;\n"
    "               --bank without --emotion: every variant of the bank at its apex (rating)\n"
    "  --gif        animated GIF of a bank variant (--bank, --emotion, --variant) or of --keys\n"
    "               (bank timing: 24 fps, a key every 4 frames, last key held 8 frames, then\n"
    "               back to neutral over one key interval: one loop of the runtime's preview)\n"
    "  --map        control->target table for rigs with other names: lines 'CONTROL TARGET [WEIGHT]'\n"
    "  --mix LIST   mixed emotions through the runtime (needs --bank): per 'PRIMARY+MIXED' (default\n"
    "               surprise+happiness,anger+disgust,sadness+happiness) the primary alone, the mixed\n"
    "               emotion alone and both (express + blend at --intensity, default 0.8), 3 s in\n"
    "  --eyes       eyeballs for rigs without visible ones (ARKit rigs): auto (default: R.eyes.json\n"
    "               beside the rig if present, else found from the eye region), none, or a sidecar\n"
    "               {\"eyes\": [{\"side\": \"left\", \"centre\": [x,y,z], \"radius\": r}, ...]}\n"
    "  the default rig is mien's generated FACS head.\n";

// The composite control's code for an emotion ("Happiness", ...).
std::string composite_code(Emotion e) {
  for (const auto& c : facs::kDefaultControls)
    if (c.au == 0 && c.composite == e) return std::string(c.code);
  return {};
}

// Maps control weights (in `controls` order) to the rig's target weights.
class Poser {
 public:
  // `map_rows`: a user table (control, target, weight) that replaces the built-in rules
  // for the controls it names.
  Poser(const rig::Rig& r, std::vector<std::string> controls,
        const std::vector<std::tuple<std::string, std::string, float>>& map_rows)
      : rig_(r), controls_(std::move(controls)) {
    names_ = rig_.target_names();
    std::vector<std::string_view> c(controls_.begin(), controls_.end()), t(names_.begin(), names_.end());
    std::vector<MappingRow> rows;
    for (const auto& [from, to, w] : map_rows) rows.push_back({from, to, w});
    RigMapOptions opt;
    opt.user = rows;
    auto built = RigMap::build(c, t, opt);
    if (!built) throw Failure(rig_.name + ": cannot map controls to targets: " + std::string(built.error().what()));
    map_ = std::make_unique<RigMap>(built.value());
  }

  const std::vector<std::string>& controls() const { return controls_; }

  int control_index(std::string_view name) const {
    for (std::size_t i = 0; i < controls_.size(); ++i)
      if (eq(controls_[i], name)) return static_cast<int>(i);
    return -1;
  }

  // "AU12=1,AU6=0.8" (a bare name means weight 1) -> target weights.
  std::vector<float> parse(const std::string& text) const {
    std::vector<float> cw(controls_.size(), 0.0f), direct(names_.size(), 0.0f);
    std::size_t pos = 0;
    while (pos <= text.size()) {
      std::size_t end = text.find(',', pos);
      if (end == std::string::npos) end = text.size();
      std::string item = text.substr(pos, end - pos);
      pos = end + 1;
      item.erase(0, item.find_first_not_of(' '));
      item.erase(item.find_last_not_of(' ') + 1);
      if (item.empty()) continue;
      const std::size_t eqp = item.find('=');
      const std::string name = item.substr(0, eqp);
      float w = 1.0f;
      if (eqp != std::string::npos) {
        char* e = nullptr;
        const std::string v = item.substr(eqp + 1);
        w = std::strtof(v.c_str(), &e);
        if (v.empty() || *e != '\0' || !std::isfinite(w)) throw UsageError("bad weight in '" + item + "'");
      }
      if (const int c = control_index(name); c >= 0) {
        cw[static_cast<std::size_t>(c)] = w;
      } else if (const int t = rig_.target_index(name); t >= 0) {
        direct[static_cast<std::size_t>(t)] = w;
      } else {
        throw UsageError("'" + name + "' is neither a control (AU code or composite) nor a target of " + rig_.name);
      }
    }
    std::vector<float> tw = from_controls(cw);
    for (std::size_t i = 0; i < tw.size(); ++i) tw[i] = std::clamp(tw[i] + direct[i], 0.0f, 1.0f);
    return tw;
  }

  std::vector<float> from_controls(const std::vector<float>& control_weights) const {
    std::vector<float> tw(names_.size(), 0.0f);
    map_->apply(control_weights, tw);
    return tw;
  }

  std::vector<float> prototype(Emotion e) const {
    std::vector<float> cw(controls_.size(), 0.0f);
    const int c = control_index(composite_code(e));
    if (c >= 0) cw[static_cast<std::size_t>(c)] = 1.0f;
    return from_controls(cw);
  }

 private:
  static bool eq(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
    return true;
  }
  const rig::Rig& rig_;
  std::vector<std::string> controls_;
  std::vector<std::string> names_;
  std::unique_ptr<RigMap> map_;
};

std::vector<std::string> default_control_names() {
  std::vector<std::string> v;
  for (const auto& c : facs::kDefaultControls) v.emplace_back(c.code);
  return v;
}

Emotion parse_emotion_arg(const std::string& s) {
  auto e = parse_emotion(s);
  if (!e || *e == Emotion::Neutral) throw UsageError("unknown emotion '" + s + "'");
  return *e;
}

constexpr const char* kDefaultMixes = "surprise+happiness,anger+disgust,sadness+happiness";

// "surprise+happiness,anger+disgust" -> pairs; UsageError when malformed.
std::vector<std::pair<Emotion, Emotion>> parse_mixes(const std::string& list) {
  std::vector<std::pair<Emotion, Emotion>> out;
  std::istringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto plus = item.find('+');
    if (plus == std::string::npos) throw UsageError("--mix wants PRIMARY+MIXED items, got '" + item + "'");
    out.emplace_back(parse_emotion_arg(item.substr(0, plus)), parse_emotion_arg(item.substr(plus + 1)));
  }
  if (out.empty()) throw UsageError("--mix: no PRIMARY+MIXED item");
  return out;
}

// The weights an Expresser shows 3 s after express(primary) and, if `mixed`, blend(mixed);
// `mixed_only` relaxes the primary right away so the mixed emotion shows alone (the same
// picks as the mix: the same seed and the same calls in the same order).
std::vector<float> runtime_pose(const Bank& bank, Emotion primary, std::optional<Emotion> mixed, bool mixed_only,
                                float intensity) {
  auto made = LayeredExpresser::create(bank, {.seed = 1});
  if (!made) throw Failure(std::string(made.error().what()));
  LayeredExpresser x = made.value();
  if (x.express(primary, intensity).status == ExpressStatus::NoVariant)
    throw Failure("the bank has no " + std::string(name_of(primary)) + " variant");
  if (mixed && x.blend(*mixed, intensity).status == ExpressStatus::NoVariant)
    throw Failure("the bank has no " + std::string(name_of(*mixed)) + " variant");
  if (mixed_only) x.express(Emotion::Neutral, 0.0f);
  for (int f = 0; f < 180; ++f) x.update(1.0f / 60.0f);
  return {x.weights().begin(), x.weights().end()};
}

}  // namespace

int cmd_render(std::vector<std::string> words) {
  // "-o PATH" is accepted as well as --out PATH.
  std::optional<std::string> out;
  for (std::size_t i = 0; i < words.size(); ++i)
    if (words[i] == "-o") {
      if (i + 1 >= words.size()) throw UsageError("-o needs a file name");
      out = words[i + 1];
      words.erase(words.begin() + static_cast<std::ptrdiff_t>(i), words.begin() + static_cast<std::ptrdiff_t>(i) + 2);
      break;
    }
  const Args args(words, {"sheet", "gif", "help", "mix"});
  if (args.has("help")) {
    std::fputs(kRenderUsage, stdout);
    return 0;
  }
  args.allow_only({"rig", "map", "eyes", "pose", "prototype", "sheet", "gif", "size", "yaw", "bank", "emotion", "variant", "keys",
                   "out", "help", "mix", "intensity"});
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  if (!out) out = args.get("out");
  if (!out) throw UsageError("no output file (-o OUT.png / OUT.gif)");
  const int modes = int(args.get("pose").has_value()) + int(args.get("prototype").has_value() && !args.has("gif")) +
                    int(args.has("sheet")) + int(args.has("gif")) + int(args.has("mix"));
  if (modes != 1) throw UsageError("give exactly one of --pose, --prototype, --sheet, --gif, --mix");

  rig::Rig loaded;
  const rig::Rig* rig = &rig::default_rig();
  try {
    if (auto r = args.get("rig")) {
      loaded = rig::load_gltf(*r);
      rig = &loaded;
    }
    // Brows painted along the rig's brow targets where its skin shows none (mien::rig::find_brows).
    if (rig == &loaded) rig::add_brows(loaded, rig::find_brows(loaded));
    // Eyeballs (sclera, iris, pupil, turned by the eyeLook targets) where the rig shows none.
    const std::string eyes = args.get("eyes").value_or("auto");
    if (eyes != "none" && rig == &loaded) {
      const rig::EyePlacement placed =
          eyes == "auto" ? rig::find_eyes(loaded, *args.get("rig")) : rig::find_eyes(loaded, {}, eyes);
      rig::add_eyeballs(loaded, placed);
    } else if (eyes != "none" && eyes != "auto") {
      throw UsageError("--eyes needs --rig");
    }
  } catch (const rig::RigError& e) {
    throw Failure(e.what());
  }

  rig::RenderOptions ro;
  const bool many = args.has("sheet") || args.has("gif");
  const long long size = args.integer("size").value_or(many ? 320 : 512);
  const long long max_size = many ? kMaxSheetOrGifSize : kMaxImageSize;
  if (size < 16 || size > max_size)
    throw UsageError("--size must be 16.." + std::to_string(max_size) + (many ? " with --sheet or --gif" : ""));
  ro.width = ro.height = static_cast<int>(size);
  ro.yaw_deg = static_cast<float>(args.number("yaw").value_or(0.0));

  // Keyframes (control weights) and timing from a bank variant or a --keys list.
  std::vector<std::string> controls = default_control_names();
  std::vector<std::vector<float>> keys;
  mien::Timing timing;
  std::string anim_name;
  std::vector<std::string> key_labels;  // per key, when the sheet shows a whole bank
  if (args.has("mix")) {
    const auto b = args.get("bank");
    if (!b) throw UsageError("--mix needs --bank (the variants the runtime mixes)");
    const std::string list = args.get("mix").value_or("");
    const auto mixes = parse_mixes(list.empty() ? kDefaultMixes : list);
    const double intensity = args.number("intensity").value_or(0.8);
    if (!(intensity > 0.0 && intensity <= 1.0)) throw UsageError("--intensity must be in (0, 1]");
    const float i = static_cast<float>(intensity);
    const OpenedBank opened = open_bank(*b);
    std::vector<std::string> names;
    for (std::size_t c = 0; c < opened.bank.control_count(); ++c) names.emplace_back(opened.bank.control(c));
    const auto map_rows = args.get("map") ? read_map(*args.get("map"))
                                           : std::vector<std::tuple<std::string, std::string, float>>{};
    const Poser poser(*rig, names, map_rows);
    std::vector<rig::Image> cells;
    std::vector<std::string> labels;
    try {
      for (const auto& [a, m] : mixes) {
        cells.push_back(rig::render(*rig, poser.from_controls(runtime_pose(opened.bank, a, std::nullopt, false, i)), ro));
        labels.emplace_back(name_of(a));
        cells.push_back(rig::render(*rig, poser.from_controls(runtime_pose(opened.bank, a, m, true, i)), ro));
        labels.emplace_back(name_of(m));
        cells.push_back(rig::render(*rig, poser.from_controls(runtime_pose(opened.bank, a, m, false, i)), ro));
        labels.push_back(std::string(name_of(a)) + " + " + std::string(name_of(m)));
      }
      rig::write_png(rig::contact_sheet(cells, labels, 3), *out);
    } catch (const rig::RigError& e) {
      throw Failure(e.what());
    }
    std::printf("wrote %s\n", out->c_str());
    return 0;
  }
  if (auto b = args.get("bank")) {
    bank::BankSpec spec;
    try {
      spec = bank::load_bank(*b);
    } catch (const std::exception& e) {
      throw Failure(e.what());
    }
    const auto em = args.get("emotion");
    if (!em && args.has("sheet")) {
      // The whole bank on one sheet: every variant at its apex (its strongest key).
      controls = spec.controls;
      for (const auto& [emo, vars] : spec.emotions)
        for (std::size_t i = 0; i < vars.size(); ++i) {
          if (vars[i].keyframes.empty()) continue;
          keys.push_back(vars[i].keyframes[evolver::strongest_key(vars[i].keyframes)]);
          key_labels.push_back(std::string(name_of(emo)) + " " + std::to_string(i) + " (" +
                               std::to_string(static_cast<int>(vars[i].rating)) + ")");
        }
      if (keys.empty()) throw Failure(*b + ": the bank has no variants");
      anim_name = "bank";
    }
    if (!em && !args.has("sheet")) throw UsageError("--bank needs --emotion (or --sheet for the whole bank)");
    if (em) {
      const Emotion e = parse_emotion_arg(*em);
      auto it = spec.emotions.find(e);
      if (it == spec.emotions.end() || it->second.empty())
        throw Failure(*b + ": the bank has no " + std::string(name_of(e)) + " variants");
      const long long v = args.integer("variant").value_or(0);
      if (v < 0 || static_cast<std::size_t>(v) >= it->second.size())
        throw UsageError("--variant must be 0.." + std::to_string(it->second.size() - 1));
      const auto& var = it->second[static_cast<std::size_t>(v)];
      controls = spec.controls;
      keys = var.keyframes;
      timing = {spec.timing.fps, spec.timing.frames_per_key, spec.timing.hold_frames};
      anim_name = var.id;
    }
  }
  const auto map_rows = args.get("map") ? read_map(*args.get("map"))
                                         : std::vector<std::tuple<std::string, std::string, float>>{};
  const Poser poser(*rig, controls, map_rows);
  if (auto k = args.get("keys")) {
    if (args.get("bank")) throw UsageError("give --bank or --keys, not both");
    std::size_t pos = 0;
    while (pos <= k->size()) {
      std::size_t end = k->find(';', pos);
      if (end == std::string::npos) end = k->size();
      const std::string one = k->substr(pos, end - pos);
      pos = end + 1;
      // keys are stored as control weights; parse through a control-only pass
      std::vector<float> cw(controls.size(), 0.0f);
      std::size_t p = 0;
      while (p <= one.size()) {
        std::size_t e = one.find(',', p);
        if (e == std::string::npos) e = one.size();
        const std::string item = one.substr(p, e - p);
        p = e + 1;
        if (item.empty()) continue;
        const auto eqp = item.find('=');
        const int c = poser.control_index(item.substr(0, eqp));
        if (c < 0) throw UsageError("--keys: unknown control '" + item.substr(0, eqp) + "'");
        float w = 1.0f;
        if (eqp != std::string::npos) {
          char* e = nullptr;
          w = std::strtof(item.c_str() + eqp + 1, &e);
          if (e == item.c_str() + eqp + 1 || *e != '\0' || !std::isfinite(w))
            throw UsageError("--keys: bad weight in '" + item + "'");
        }
        cw[static_cast<std::size_t>(c)] = w;
      }
      keys.push_back(cw);
    }
    anim_name = "keys";
  }

  try {
    if (auto p = args.get("pose")) {
      rig::write_png(rig::render(*rig, poser.parse(*p), ro), *out);
    } else if (args.has("gif")) {
      if (keys.empty()) {
        const auto pr = args.get("prototype");
        if (!pr) throw UsageError("--gif needs --bank, --keys or --prototype");
        const Emotion e = parse_emotion_arg(*pr);
        std::vector<float> cw(controls.size(), 0.0f);
        const int c = poser.control_index(composite_code(e));
        if (c >= 0) cw[static_cast<std::size_t>(c)] = 1.0f;
        keys.push_back(cw);
      }
      // One loop cycle, sampled by the runtime's own preview timeline (the same
      // segments, easing and hold an Expresser plays): neutral, keys, hold, back.
      std::vector<float> flat;
      for (const auto& k : keys) flat.insert(flat.end(), k.begin(), k.end());
      const long long n_frames = std::lround(mien::preview_cycle_seconds(keys.size(), timing) * timing.fps);
      const long long max_frames = kMaxGifPixels / (static_cast<long long>(ro.width) * ro.height);
      if (n_frames > max_frames)
        throw Failure(mien::quoted(*out, 200) + ": one cycle is " + std::to_string(n_frames) + " frames, more than the " +
                      std::to_string(max_frames) + " a GIF of " + std::to_string(ro.width) +
                      " px may have (a smaller --size, fewer keys, or a --sheet)");
      // Frame by frame into the file (one frame in memory), each rendered at --size.
      std::vector<float> cw(controls.size());
      const int delay = std::max(2, static_cast<int>(std::lround(100.0 / std::max(1.0f, timing.fps))));
      rig::GifWriter gif(*out, ro.width, ro.height, delay);
      for (long long f = 0; f < std::max(1LL, n_frames); ++f) {
        mien::sample_preview(flat, keys.size(), controls.size(), timing, static_cast<float>(f) / timing.fps, true, cw);
        gif.add(rig::render(*rig, poser.from_controls(cw), ro));
        if (n_frames >= 300 && (f + 1) % (n_frames / 10) == 0)
          std::fprintf(stderr, "render: frame %lld of %lld\n", f + 1, n_frames);
      }
      gif.finish();
    } else if (args.has("sheet")) {
      std::vector<rig::Image> cells;
      std::vector<std::string> labels;
      if (!keys.empty()) {
        for (std::size_t i = 0; i < keys.size(); ++i) {
          cells.push_back(rig::render(*rig, poser.from_controls(keys[i]), ro));
          std::string label = i < key_labels.size() ? key_labels[i] : std::string();
          if (anim_name == "keys")  // name the key by its controls
            for (std::size_t c = 0; c < controls.size(); ++c)
              if (keys[i][c] != 0.0f) label += (label.empty() ? "" : "+") + controls[c];
          if (label.empty() || label.size() > 28) label = anim_name + " key " + std::to_string(i + 1);
          labels.push_back(label);
        }
      } else {
        cells.push_back(rig::render(*rig, {}, ro));
        labels.emplace_back("neutral");
        for (Emotion e : kBasicEmotions) {
          cells.push_back(rig::render(*rig, poser.prototype(e), ro));
          labels.emplace_back(name_of(e));
        }
      }
      rig::write_png(rig::contact_sheet(cells, labels, cells.size() == 7 ? 4 : 0), *out);
    } else {
      const Emotion e = parse_emotion_arg(*args.get("prototype"));
      rig::write_png(rig::render(*rig, poser.prototype(e), ro), *out);
    }
  } catch (const rig::RigError& e) {
    throw Failure(e.what());
  }
  std::printf("wrote %s\n", out->c_str());
  return 0;
}

}  // namespace mien::cli
