// main.cpp — mien-eca-demo: a rule-based conversational agent whose face is driven
// by the mien runtime. With no arguments it plays the shipped conversation and
// writes an animated GIF of the face (with the dialogue under it) and a transcript.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "conversation.hpp"
#include "mien/bank/writer.hpp"
#include "mien/rig/gif.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig/render.hpp"
#include "mien/rig/sheet.hpp"
#include "mien/tools/write_file.hpp"
#include "rules.hpp"

namespace fs = std::filesystem;
using namespace mien;
using mien::eca::FrameSink;
using mien::eca::Rules;
using mien::eca::Turn;

namespace {

const char* const kDefaultRules =
#include "default_rules.inc"
    ;
const char* const kDefaultScript =
#include "default_script.inc"
    ;

constexpr const char* kUsage =
    "usage: mien-eca-demo [options]\n"
    "  (no options)       play the shipped conversation; write OUT/conversation.gif, OUT/conversation_sheet.png\n"
    "                     (one still per turn) and OUT/transcript.txt\n"
    "  --interactive      chat in the terminal; the face is rendered to OUT/face.png after every reply\n"
    "  --rules FILE       dialogue rules (default: the shipped data/rules.txt)\n"
    "  --script FILE      conversation to play (default: the shipped data/conversation.txt)\n"
    "  --bml FILE         instead of a conversation, perform the BML blocks of FILE one after another as a\n"
    "                     partial realizer: faceLexeme, faceFacs, face/faceShift, gaze/gazeShift (targets\n"
    "                     camera, user, listener), head NOD/SHAKE/TILT, speech, blink, mien:emotion play;\n"
    "                     anything else is skipped with a warning; BML feedback goes to stdout;\n"
    "                     write OUT/performance.gif\n"
    "  --bank FILE        variant bank (default: the bank built with the sample)\n"
    "  --rig FILE         any .gltf/.glb with morph targets (default: mien's FACS head)\n"
    "  --map FILE         control->target table for rigs with other names: lines 'CONTROL TARGET [WEIGHT]'\n"
    "  --out DIR          output folder (default: eca_demo_out)\n"
    "  --seed N           runtime seed (default 1); --size PX face size (default 240)\n";

struct Options {
  std::string rules_path, script_path, bank_path = MIEN_ECA_DEFAULT_BANK, rig_path, map_path, bml_path;
  fs::path out = "eca_demo_out";
  std::uint64_t seed = 1;
  int size = 240;
  bool interactive = false;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Options parse_args(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (a == "--interactive") o.interactive = true;
    else if (a == "--rules") o.rules_path = value();
    else if (a == "--script") o.script_path = value();
    else if (a == "--bml") o.bml_path = value();
    else if (a == "--bank") o.bank_path = value();
    else if (a == "--rig") o.rig_path = value();
    else if (a == "--map") o.map_path = value();
    else if (a == "--out") o.out = value();
    else if (a == "--seed") o.seed = std::stoull(value());
    else if (a == "--size") {
      o.size = std::stoi(value());
      if (o.size < 64 || o.size > 2048) throw std::invalid_argument("--size must be in 64..2048");
    } else throw std::invalid_argument("unknown option " + a + " (see --help)");
  }
  return o;
}

// "CONTROL TARGET [WEIGHT]" per line; '#' comments.
std::vector<std::pair<std::string, std::pair<std::string, float>>> read_map(const std::string& path) {
  std::vector<std::pair<std::string, std::pair<std::string, float>>> rows;
  std::istringstream in(read_text(path));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (const auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ls(line);
    std::string from, to, extra;
    float w = 1.0f;
    if (!(ls >> from)) continue;
    if (!(ls >> to)) throw std::runtime_error(path + ":" + std::to_string(n) + ": want 'CONTROL TARGET [WEIGHT]'");
    if (!(ls >> w)) w = 1.0f;
    if (ls >> extra) throw std::runtime_error(path + ":" + std::to_string(n) + ": extra text '" + extra + "'");
    rows.push_back({from, {to, w}});
  }
  return rows;
}

// Face above, dialogue below: what the GIF shows.
class Film {
 public:
  Film(const rig::Rig& rig, const RigMap& map, int size) : rig_(rig), map_(map), size_(size) {
    targets_.resize(map.target_count());
    opts_.width = opts_.height = size;
    opts_.supersample = 2;
  }

  rig::Image frame(std::span<const float> controls, const Turn* turn) {
    map_.apply(controls, targets_);
    const rig::Image face = rig::render(rig_, targets_, opts_);
    rig::Image out(size_, size_ + kCaption, 250, 250, 250);
    rig::blit(out, face, 0, 0);
    if (turn) {
      int y = size_ + 4;
      y = text(out, y, "you: " + turn->user, 60, 60, 60);
      y = text(out, y, "mira: " + turn->reply, 20, 40, 120);
      std::string face_line = turn->emotion == Emotion::Neutral
                                  ? std::string("[neutral")
                                  : "[" + std::string(name_of(turn->emotion)) + " " + percent(turn->intensity) +
                                        ", variant " + std::to_string(turn->variant);
      if (turn->also != Emotion::Neutral)
        face_line += " + " + std::string(name_of(turn->also)) + " " + percent(turn->also_intensity);
      text(out, y, face_line + "]", 140, 60, 40);
    }
    return out;
  }

  int width() const { return size_; }
  int height() const { return size_ + kCaption; }

  std::vector<rig::Image> frames;   // kept until written (the conversation's GIF)
  rig::GifWriter* stream = nullptr; // else frames go straight to this writer (a BML performance)

 private:
  static constexpr int kCaption = 60;
  static std::string percent(float x) { return std::to_string(static_cast<int>(x * 100 + 0.5f)) + "%"; }
  // Word-wrapped text; returns the next line's y.
  int text(rig::Image& img, int y, const std::string& s, unsigned char r, unsigned char g, unsigned char b) {
    std::istringstream words(s);
    std::string word, line;
    auto flush = [&] {
      if (line.empty()) return;
      rig::draw_text(img, 6, y, line, 1, r, g, b);
      y += 11;
      line.clear();
    };
    while (words >> word) {
      const std::string next = line.empty() ? word : line + " " + word;
      if (rig::text_width(next, 1) > size_ - 12) flush();
      line = line.empty() ? word : line + " " + word;
    }
    flush();
    return y;
  }

  const rig::Rig& rig_;
  const RigMap& map_;
  int size_;
  rig::RenderOptions opts_;
  std::vector<float> targets_;
};

int run(const Options& o) {
  const std::string rules_text = o.rules_path.empty() ? kDefaultRules : read_text(o.rules_path);
  const Rules rules = eca::parse_rules(rules_text, o.rules_path.empty() ? "rules.txt (built in)" : o.rules_path);
  const auto blob = bank::read_file(o.bank_path);
  std::vector<std::uint64_t> aligned(blob.size() / 8 + 1);
  std::memcpy(aligned.data(), blob.data(), blob.size());
  const auto opened = Bank::open(aligned.data(), blob.size());
  if (!opened) throw std::runtime_error(o.bank_path + ": " + std::string(opened.error().what()));
  const Bank& bank = opened.value();

  const rig::Rig rig = o.rig_path.empty() ? rig::default_rig() : rig::load_gltf(o.rig_path);
  const auto names = rig.target_names();
  const std::vector<std::string_view> views(names.begin(), names.end());
  std::vector<std::pair<std::string, std::pair<std::string, float>>> map_rows;
  std::vector<MappingRow> rows;
  if (!o.map_path.empty()) {
    map_rows = read_map(o.map_path);
    for (const auto& [from, to] : map_rows) rows.push_back({from, to.first, to.second});
  }
  const auto map = RigMap::build(bank, views, {.user = rows});
  if (!map) throw std::runtime_error(std::string("rig map: ") + map.error().message);
  if (!map->unmapped_controls().empty()) {
    std::fprintf(stderr, "mien-eca-demo: %zu bank controls drive nothing on this rig:",
                 map->unmapped_controls().size());
    for (auto c : map->unmapped_controls())
      std::fprintf(stderr, " %.*s", static_cast<int>(bank.control(c).size()), bank.control(c).data());
    std::fprintf(stderr, "\n");
  }

  fs::create_directories(o.out);
  eca::Agent agent(rules, bank, o.seed, 30.0f);
  Film film(rig, map.value(), o.size);
  int frame_no = 0;
  // One still per turn, taken kStillAt seconds into it (the expression near its apex,
  // the agent mid-sentence): the sheet of the run.
  constexpr double kStillAt = 0.9;
  std::vector<rig::Image> stills;
  std::vector<std::string> labels;
  const eca::Turn* last_turn = nullptr;
  double turn_start = 0;
  bool still_taken = false;
  auto take_still = [&](const eca::Frame& f) {
    stills.push_back(film.frame(f.weights, f.turn));
    std::string label = std::to_string(f.turn->number) + ": " +
                        (f.turn->emotion == Emotion::Neutral
                             ? std::string("neutral")
                             : std::string(name_of(f.turn->emotion)) + " v" + std::to_string(f.turn->variant));
    if (f.turn->also != Emotion::Neutral) label += " + " + std::string(name_of(f.turn->also));
    if (f.speaking) label += ", speaking";
    labels.push_back(label);
  };
  const FrameSink sink = [&](const eca::Frame& f) {
    if (f.turn != last_turn) turn_start = f.time, still_taken = false;
    last_turn = f.turn;
    if (f.turn && !still_taken && f.time - turn_start >= kStillAt) take_still(f), still_taken = true;
    if (frame_no++ % 3 == 0) {  // 10 fps GIF
      if (film.stream) film.stream->add(film.frame(f.weights, f.turn));
      else film.frames.push_back(film.frame(f.weights, f.turn));
    }
  };

  if (!o.bml_path.empty()) {
    // A BML performance: the blocks one after another, then a second of rest. The
    // agent's scene: where the gaze targets it knows are (degrees; the viewer ahead).
    eca::BmlOptions bml_options;
    bml_options.scene.targets = {{"camera", 0.0f, 0.0f}, {"user", 0.0f, 0.0f}, {"listener", 0.0f, 0.0f}};
    const auto blocks = eca::parse_bml(read_text(o.bml_path), o.bml_path, bml_options);
    float total = 1.0f;
    for (const auto& b : blocks) total += b.duration();
    agent.perform(blocks);
    std::fprintf(stderr, "mien-eca-demo: performing %zu BML block(s), %.1f s\n", blocks.size(), double(total));
    // The frames go to the GIF as they are made: a long performance needs one in memory.
    rig::GifWriter gif(o.out / "performance.gif", film.width(), film.height(), 10);
    film.stream = &gif;
    agent.play(total, sink);
    gif.finish();
    // BML feedback, as a realizer sends it: warnings, block and sync-point progress.
    for (const auto& f : agent.feedback()) std::printf("bml: %s\n", f.text().c_str());
    std::printf("wrote %s (%zu frames)\n", (o.out / "performance.gif").c_str(), gif.frames());
    return 0;
  }
  if (o.interactive) {
    std::printf("Mira the shopkeeper is listening (Ctrl-D to finish). Her face: %s\n",
                (o.out / "face.png").c_str());
    std::string line;
    while (std::printf("you> "), std::fflush(stdout), std::getline(std::cin, line)) {
      if (line.empty()) continue;
      const eca::Turn t = agent.say(line);
      std::printf("mira: %s   [%s%s]\n", t.reply.c_str(), std::string(name_of(t.emotion)).c_str(),
                  t.variant >= 0 ? (", variant " + std::to_string(t.variant)).c_str() : "");
      agent.play(eca::turn_seconds(t), sink);
      rig::write_png(film.frame(agent.weights(), agent.current()), o.out / "face.png");
    }
    std::printf("\n");
  } else {
    const std::string script_text = o.script_path.empty() ? kDefaultScript : read_text(o.script_path);
    const auto script =
        eca::parse_script(script_text, o.script_path.empty() ? "conversation.txt (built in)" : o.script_path);
    std::fprintf(stderr, "mien-eca-demo: playing %zu script lines", script.size());
    std::size_t said = 0;
    eca::run_script(agent, script, [&](const eca::Frame& f) {
      sink(f);
      if (f.turn && static_cast<std::size_t>(f.turn->number) != said) {
        said = static_cast<std::size_t>(f.turn->number);
        std::fprintf(stderr, ".");
      }
    });
    std::fprintf(stderr, "\n");
  }
  for (const auto& w : agent.warnings()) std::fprintf(stderr, "mien-eca-demo: %s\n", w.c_str());
  if (!stills.empty()) rig::write_png(rig::contact_sheet(stills, labels, 5), o.out / "conversation_sheet.png");
  const std::string transcript = eca::transcript({agent.turns().begin(), agent.turns().end()});
  mien::write_file_atomic(o.out / "transcript.txt", transcript);  // mien/tools/write_file.hpp
  if (!film.frames.empty()) rig::write_gif(o.out / "conversation.gif", film.frames, 10);
  std::printf("%s", o.interactive ? "" : transcript.c_str());
  std::printf("wrote %s (%zu frames), %s and %s\n", (o.out / "conversation.gif").c_str(), film.frames.size(),
              (o.out / "conversation_sheet.png").c_str(), (o.out / "transcript.txt").c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_args(argc, argv));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mien-eca-demo: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mien-eca-demo: %s\n", e.what());
    return 1;
  }
}
