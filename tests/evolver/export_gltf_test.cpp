// export_gltf_test.cpp — `mien-evolver export gltf` as a user calls it: every variant of
// a bank becomes a named glTF animation whose baked frames are the runtime's preview
// (sample_preview through RigMap::apply) at every frame time, neutral first and last;
// the Khronos validator reports no errors and no warnings; three.js in Chromium plays
// the file as the runtime previews it (browser/export_gltf.test.mjs, fed by this test);
// bad input is refused with one line naming the file. Also the writer's own checks.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "../bank/run_command.hpp"
#include "../rig/rig_test_util.hpp"
#include "mien/bank.hpp"
#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"

namespace {

namespace fs = std::filesystem;
using mien::rig::test::Glb;
using mien::rig::test::read_bytes;
using mien::rig::test::split_glb;

const fs::path kSource(MIEN_SOURCE_DIR);
const fs::path kShared(MIEN_SHARED_DIR);

struct CliRun {
  int code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

std::string text(const fs::path& p) {
  const auto b = read_bytes(p);
  return {b.begin(), b.end()};
}

// Runs mien-evolver with `args`.
CliRun run(const std::string& args) {
  const auto r = mien::test::run_command(std::string(MIEN_EVOLVER_EXE) + " " + args);
  return {r.exit_code, r.out, r.err};
}

std::size_t lines(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// The float values of a tightly packed SCALAR FLOAT accessor of the .glb.
std::vector<float> scalars(const Glb& g, int accessor) {
  const auto& a = g.json["accessors"][static_cast<std::size_t>(accessor)];
  EXPECT_EQ(a["type"], "SCALAR");
  EXPECT_EQ(a["componentType"], 5126);
  const auto& bv = g.json["bufferViews"][a["bufferView"].get<std::size_t>()];
  const std::size_t off = bv.value("byteOffset", std::size_t(0)) + a.value("byteOffset", std::size_t(0));
  const std::size_t n = a["count"];
  std::vector<float> v(n);
  if (off + n * sizeof(float) > g.bin.size()) {
    ADD_FAILURE() << "accessor " << accessor << " runs past the binary chunk";
    return {};
  }
  std::memcpy(v.data(), g.bin.data() + off, n * sizeof(float));
  return v;
}

// The bank as the runtime opens it (the bytes stay alive with it).
struct RuntimeBank {
  std::vector<std::uint8_t> bytes;
  mien::Bank bank;
  explicit RuntimeBank(const fs::path& p) : bytes(read_bytes(p)) {
    auto r = mien::Bank::open(bytes.data(), bytes.size());
    if (!r) throw std::runtime_error(p.string() + ": " + std::string(r.error().what()));
    bank = r.value();
  }
};

mien::RigMap rig_map(const mien::Bank& bank, const std::vector<std::string>& names) {
  const std::vector<std::string_view> views(names.begin(), names.end());
  auto m = mien::RigMap::build(bank, views);
  if (!m) throw std::runtime_error(std::string(m.error().what()));
  return m.value();
}

// The runtime's target weights of a variant at time t: its looping preview through the map.
std::vector<float> runtime_weights(const mien::Bank& bank, const mien::RigMap& map, mien::Emotion e, std::size_t i,
                                   float t) {
  const mien::VariantView v = bank.variant(e, i);
  const std::size_t C = bank.control_count();
  std::vector<float> keys(std::size_t(v.key_count) * C), cw(C), tw(map.target_count());
  for (std::size_t k = 0; k < v.key_count; ++k)
    for (std::size_t c = 0; c < C; ++c) keys[k * C + c] = v.weight(k, c, C);
  mien::sample_preview(keys, v.key_count, C, bank.timing(), t, true, cw);
  map.apply(cw, tw);
  return tw;
}

// Frames of one loop cycle of a variant with `keys` keys (frame 0 to the last, inclusive).
std::size_t cycle_frames(std::size_t keys, const mien::Timing& t) {
  return (keys + 1) * t.frames_per_key + t.hold_frames + 1;
}

struct Animation {
  std::string name;
  std::vector<float> times;
  std::vector<float> weights;  // frame-major
};

// The file's animations, each checked to be one LINEAR "weights" channel on the mesh's node.
std::vector<Animation> animations(const Glb& g) {
  std::vector<Animation> out;
  if (!g.json.contains("animations")) return out;
  int mesh_node = -1;
  for (std::size_t n = 0; n < g.json["nodes"].size(); ++n)
    if (g.json["nodes"][n].value("mesh", -1) == 0) mesh_node = static_cast<int>(n);
  for (const auto& a : g.json["animations"]) {
    EXPECT_EQ(a["channels"].size(), 1u) << a.dump();
    EXPECT_EQ(a["channels"][0]["target"]["path"], "weights");
    EXPECT_EQ(a["channels"][0]["target"]["node"], mesh_node);
    const auto& s = a["samplers"][a["channels"][0]["sampler"].get<std::size_t>()];
    EXPECT_EQ(s.value("interpolation", "LINEAR"), "LINEAR");
    out.push_back({a.value("name", ""), scalars(g, s["input"]), scalars(g, s["output"])});
  }
  return out;
}

class ExportGltf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = mien::rig::test::temp_dir("export_gltf");
    bank_ = dir_ / "protos.mienbank";
    const CliRun r = run("bank prototypes -o \"" + bank_.string() + "\" --seed 3 --variants 2");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  CliRun export_to(const std::string& extra, const fs::path& out) const {
    return run("export gltf --bank \"" + bank_.string() + "\" " + extra + " -o \"" + out.string() + "\"");
  }
  fs::path dir_, bank_;
};

TEST_F(ExportGltf, EveryVariantIsANamedAnimationThatPlaysTheRuntimePreviewAtEveryFrame) {
  const CliRun r = export_to("", dir_ / "out.glb");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("wrote " + (dir_ / "out.glb").string() + ": 12 animations"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "") << "the default head maps every default control";

  const RuntimeBank rb(bank_);
  const mien::Bank& bank = rb.bank;
  const auto& head = mien::rig::default_rig();
  const std::vector<std::string> names = head.target_names();
  const mien::RigMap map = rig_map(bank, names);
  const Glb g = split_glb(read_bytes(dir_ / "out.glb"));
  EXPECT_EQ(g.json["meshes"][0]["extras"]["targetNames"].get<std::vector<std::string>>(), names);
  const std::vector<Animation> anims = animations(g);
  ASSERT_EQ(anims.size(), bank.total_variants());

  const mien::Timing& timing = bank.timing();
  std::size_t a = 0;
  for (mien::Emotion e : mien::kBasicEmotions)
    for (std::size_t i = 0; i < bank.variant_count(e); ++i, ++a) {
      const mien::VariantView v = bank.variant(e, i);
      const Animation& an = anims[a];
      EXPECT_EQ(an.name, std::string(mien::name_of(e)) + "/" + std::to_string(i) + " " + std::string(v.id));
      const std::size_t n = cycle_frames(v.key_count, timing);
      ASSERT_EQ(an.times.size(), n) << an.name;
      ASSERT_EQ(an.weights.size(), n * names.size()) << an.name;
      EXPECT_NEAR(an.times.back(), mien::preview_cycle_seconds(v.key_count, timing), 1e-6) << an.name;
      float strongest = 0.0f;
      for (std::size_t f = 0; f < n; ++f) {
        EXPECT_FLOAT_EQ(an.times[f], static_cast<float>(f) / timing.fps) << an.name << " frame " << f;
        const auto want = runtime_weights(bank, map, e, i, an.times[f]);
        for (std::size_t t = 0; t < names.size(); ++t) {
          const float got = an.weights[f * names.size() + t];
          strongest = std::max(strongest, got);
          if (f == 0 || f + 1 == n) {
            EXPECT_EQ(got, 0.0f) << an.name << ": frame " << f << " is neutral, target " << names[t];
          } else {
            EXPECT_NEAR(got, want[t], 1e-6) << an.name << " frame " << f << " target " << names[t];
          }
        }
      }
      EXPECT_GT(strongest, 0.3f) << an.name << " shows the variant";
    }
}

TEST_F(ExportGltf, KhronosValidatorReportsNoErrorsAndNoWarnings) {
  if (!fs::exists(kSource / "node_modules/gltf-validator"))
    FAIL() << "gltf-validator is not installed: run `npm ci` in " << kSource;
  ASSERT_EQ(export_to("", dir_ / "out.glb").code, 0);
  const std::string cmd = "node \"" + (kSource / "tools/rig/validate_gltf.mjs").string() + "\" \"" +
                          (dir_ / "out.glb").string() + "\" > \"" + (dir_ / "log.txt").string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = text(dir_ / "log.txt");
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << log;
  EXPECT_NE(log.find(": 0 errors, 0 warnings,"), std::string::npos) << log;
}

TEST_F(ExportGltf, EmotionExportsThatEmotionsVariantsOnly) {
  const CliRun r = export_to("--emotion angry", dir_ / "anger.glb");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const RuntimeBank rb(bank_);
  const auto anims = animations(split_glb(read_bytes(dir_ / "anger.glb")));
  ASSERT_EQ(anims.size(), 2u);
  for (std::size_t i = 0; i < anims.size(); ++i)
    EXPECT_EQ(anims[i].name,
              "anger/" + std::to_string(i) + " " + std::string(rb.bank.variant(mien::Emotion::Anger, i).id));
}

// An ARKit-named rig: the runtime's AU -> ARKit table drives its targets, and the
// controls it cannot show are named on stderr while the export still succeeds.
TEST_F(ExportGltf, ArkitRigIsDrivenThroughTheRuntimesMapAndUnmappedControlsAreReported) {
  const fs::path rig = kShared / "assets/facecap/facecap_decoded.glb";
  if (!fs::exists(rig)) GTEST_SKIP() << rig << " is absent";
  const CliRun r = export_to("--rig \"" + rig.string() + "\"", dir_ / "arkit.glb");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const RuntimeBank rb(bank_);
  const auto loaded = mien::rig::load_gltf(rig);
  const auto names = loaded.target_names();
  const mien::RigMap map = rig_map(rb.bank, names);
  ASSERT_FALSE(map.unmapped_controls().empty());
  EXPECT_NE(r.err.find("warning: " + std::to_string(map.unmapped_controls().size()) + " bank controls drive nothing"),
            std::string::npos)
      << r.err;
  for (auto c : map.unmapped_controls())
    EXPECT_NE(r.err.find(" " + std::string(rb.bank.control(c))), std::string::npos) << r.err;

  const Glb g = split_glb(read_bytes(dir_ / "arkit.glb"));
  EXPECT_EQ(g.json["meshes"][0]["extras"]["targetNames"].get<std::vector<std::string>>(), names);
  const auto anims = animations(g);
  ASSERT_EQ(anims.size(), rb.bank.total_variants());
  // surprise/1: the animation after happiness, sadness, anger and fear (2 each) and surprise/0
  const Animation& an = anims[9];
  ASSERT_EQ(an.name.rfind("surprise/1 ", 0), 0u) << an.name;
  for (std::size_t f : {3u, 8u, 17u, 27u}) {
    const auto want = runtime_weights(rb.bank, map, mien::Emotion::Surprise, 1, an.times.at(f));
    for (std::size_t t = 0; t < names.size(); ++t)
      EXPECT_NEAR(an.weights.at(f * names.size() + t), want[t], 1e-6) << "frame " << f << " " << names[t];
  }
}

TEST_F(ExportGltf, BadInputIsRefusedWithOneLineNamingTheFile) {
  const fs::path out = dir_ / "x.glb";
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  std::ofstream(dir_ / "junk.mienbank") << "not a bank at all";
  std::ofstream(dir_ / "junk.glb") << "glTF but not really";
  {
    mien::bank::PrototypeOptions o;
    o.emotions = {mien::Emotion::Anger};
    o.variants_per_emotion = 1;
    mien::bank::save_bank(dir_ / "anger_only.mienbank", mien::bank::prototype_bank(o));
    // The slowest timing the format allows (240 frames a key at 60 fps, a 480-frame hold)
    // on 64 keys, 80 variants of each emotion: 15,601 frames a variant, about 1.3 GB of
    // weights on the default head's targets, beyond export's 1 GiB.
    mien::bank::BankSpec slow = mien::bank::prototype_bank({});
    slow.timing = {60.0f, 240, 480};
    for (auto& [emotion, variants] : slow.emotions) {
      const mien::bank::VariantSpec first = variants.at(0);
      variants.clear();
      for (int k = 0; k < 80; ++k) {
        mien::bank::VariantSpec v = first;
        v.id += "-slow" + std::to_string(k);
        v.keyframes.resize(64, first.keyframes.back());
        variants.push_back(v);
      }
    }
    mien::bank::save_bank(dir_ / "slow.mienbank", slow);
  }
  const std::string o = " -o \"" + out.string() + "\"";
  const std::string b = " --bank \"" + bank_.string() + "\"";
  const std::vector<Case> cases = {
      {"export gltf" + o, 2, "no bank"},
      {"export gltf" + b, 2, "no output file"},
      {"export gltf --bank \"" + (dir_ / "missing.mienbank").string() + "\"" + o, 1,
       (dir_ / "missing.mienbank").string()},
      {"export gltf --bank \"" + (dir_ / "junk.mienbank").string() + "\"" + o, 1, (dir_ / "junk.mienbank").string()},
      {"export gltf" + b + " --emotion grumpy" + o, 2, "unknown emotion 'grumpy'"},
      {"export gltf" + b + " --emotion neutral" + o, 2, "unknown emotion 'neutral'"},
      {"export gltf --bank \"" + (dir_ / "anger_only.mienbank").string() + "\" --emotion happiness" + o, 1,
       (dir_ / "anger_only.mienbank").string() + ": the bank has no happiness variants"},
      {"export gltf" + b + " --rig \"" + (dir_ / "junk.glb").string() + "\"" + o, 1, (dir_ / "junk.glb").string()},
      {"export gltf" + b + " --rig \"" + (dir_ / "none.glb").string() + "\"" + o, 1, (dir_ / "none.glb").string()},
      {"export gltf" + b + " -o \"" + (dir_ / "no/such/dir/x.glb").string() + "\"", 1,
       (dir_ / "no/such/dir/x.glb").string() + "\": cannot open for writing"},
      {"export gltf" + b + " --frobnicate 1" + o, 2, "unknown option --frobnicate"},
      {"export gltf --bank \"" + (dir_ / "slow.mienbank").string() + "\"" + o, 1,
       (dir_ / "slow.mienbank").string() + ": the animations would take more than 1073741824 bytes"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.out << r.err;
    EXPECT_EQ(r.out, "") << c.args;
    EXPECT_EQ(lines(r.err), 1u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
}

// three.js (GLTFLoader + AnimationMixer in Chromium) plays the file as the runtime
// previews it: this test writes the .glb and what the runtime shows at chosen times
// (expected.json), then runs browser/export_gltf.test.mjs on them.
TEST_F(ExportGltf, ChromiumPlaysTheExportInThreeJsAsTheRuntimePreviews) {
  for (const char* m : {"three", "playwright-core"})
    if (!fs::exists(kSource / "node_modules" / m)) FAIL() << m << " is not installed: run `npm ci` in " << kSource;
  ASSERT_EQ(export_to("", dir_ / "out.glb").code, 0);
  const RuntimeBank rb(bank_);
  const mien::Bank& bank = rb.bank;
  const auto names = mien::rig::default_rig().target_names();
  const mien::RigMap map = rig_map(bank, names);
  const mien::Timing& timing = bank.timing();
  // Between two baked frames glTF interpolates linearly where the runtime eases by a
  // cosine: a weight moving from a to b over one key (frames_per_key frames) along
  // (1 - cos(pi x)) / 2 differs from the chord of one frame by at most
  // |b - a| h^2 / 8 * max|e''| = |b - a| pi^2 / (16 frames_per_key^2), h = 1 / frames_per_key.
  const double between = std::numbers::pi * std::numbers::pi / (16.0 * timing.frames_per_key * timing.frames_per_key);
  nlohmann::json checks = nlohmann::json::array(), durations = nlohmann::json::object();
  const std::vector<std::pair<mien::Emotion, std::size_t>> picks = {{mien::Emotion::Happiness, 0},
                                                                    {mien::Emotion::Anger, 1}};
  for (const auto& [e, i] : picks) {
    const mien::VariantView v = bank.variant(e, i);
    const std::string name = std::string(mien::name_of(e)) + "/" + std::to_string(i) + " " + std::string(v.id);
    durations[name] = mien::preview_cycle_seconds(v.key_count, timing);
    const double last = static_cast<double>(cycle_frames(v.key_count, timing) - 1);
    // key frames (key i at (i+1) * frames_per_key), the hold, the way back, and between frames
    for (double frame : {0.0, 1.0, 4.0, 8.0, 13.0, 20.0, 26.0, 30.0, 1.5, 5.5, 14.25, 22.5, 29.5, last - 0.5}) {
      if (frame > last) continue;
      const float t = static_cast<float>(frame / timing.fps);
      const float t0 = static_cast<float>(std::floor(frame) / timing.fps);
      const float t1 = static_cast<float>(std::ceil(frame) / timing.fps);
      const auto w = runtime_weights(bank, map, e, i, t);
      const auto w0 = runtime_weights(bank, map, e, i, t0);
      const auto w1 = runtime_weights(bank, map, e, i, t1);
      const double x = frame - std::floor(frame);
      std::vector<double> lerp(w.size());
      for (std::size_t k = 0; k < w.size(); ++k) lerp[k] = w0[k] + (w1[k] - w0[k]) * x;
      const bool on_frame = x == 0.0;
      checks.push_back({{"animation", name},
                        {"time", t},
                        {"runtime", w},
                        {"lerp", lerp},
                        {"tolerance_runtime", on_frame ? 1e-5 : between + 1e-5},
                        {"tolerance_lerp", 1e-5}});
    }
  }
  const nlohmann::json expected = {{"glb", "out.glb"},
                                   {"targets", names},
                                   {"animations", bank.total_variants()},
                                   {"durations", durations},
                                   {"checks", checks}};
  std::ofstream(dir_ / "expected.json") << expected.dump(1);

  const std::string cmd = "cd \"" + kSource.string() + "\" && MIEN_EXPORT_GLTF_DIR=\"" + dir_.string() +
                          "\" node --test tests/evolver/browser/export_gltf.test.mjs > \"" +
                          (dir_ / "browser.txt").string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = text(dir_ / "browser.txt");
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << log;
  EXPECT_NE(log.find("# pass 1\n"), std::string::npos) << "the browser test ran and passed (not skipped):\n" << log;
  EXPECT_NE(log.find("# skipped 0\n"), std::string::npos) << log;
}

// The writer's own refusals (mien::rig::glb_bytes with animations).
TEST(MorphAnimationWriter, RefusesAnimationsItCannotWriteAndWritesNoneWhenGivenNone) {
  const auto& head = mien::rig::default_rig();
  EXPECT_FALSE(split_glb(mien::rig::glb_bytes(head)).json.contains("animations"));
  const std::size_t T = head.targets.size();
  auto refuses = [&](const mien::rig::MorphAnimation& a, const mien::rig::Rig& r, const std::string& says) {
    try {
      (void)mien::rig::glb_bytes(r, std::span(&a, 1));
      ADD_FAILURE() << "accepted: " << says;
    } catch (const mien::rig::RigError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("\"" + a.name + "\""), std::string::npos) << e.what();
    }
  };
  refuses({"backwards", {0.0f, 0.5f, 0.5f}, std::vector<float>(3 * T, 0.0f)}, head, "do not strictly increase");
  refuses({"short", {0.0f, 0.5f}, std::vector<float>(2 * T - 1, 0.0f)}, head, "weights for 2 times");
  refuses({"empty", {}, {}}, head, "no keyframe times");
  refuses({"nan", {0.0f}, std::vector<float>(T, std::nanf(""))}, head, "NaN");
  mien::rig::Rig bare = head;
  bare.targets.clear();
  refuses({"bare", {0.0f}, {}}, bare, "no morph targets");

  const mien::rig::MorphAnimation ok{"ok", {0.0f, 0.25f}, std::vector<float>(2 * T, 0.5f)};
  const Glb g = split_glb(mien::rig::glb_bytes(head, std::span(&ok, 1)));
  ASSERT_EQ(g.json["animations"].size(), 1u);
  EXPECT_EQ(g.json["animations"][0]["name"], "ok");
  const auto& in = g.json["accessors"][g.json["animations"][0]["samplers"][0]["input"].get<std::size_t>()];
  EXPECT_EQ(in["min"][0], 0.0);
  EXPECT_EQ(in["max"][0], 0.25);
}

}  // namespace
