// export_gltf_test.cpp — `mien-evolver export gltf` as a user calls it: every variant of
// a bank becomes a named glTF animation whose baked frames are the runtime's preview
// (sample_preview through RigMap::apply) at every frame time, neutral first and last;
// the Khronos validator reports no errors and no warnings; three.js in Chromium plays
// the file as the runtime previews it (browser/export_gltf.test.mjs, fed by this test),
// and so does Blender's own importer (blender/import_export.py);
// bad input is refused with one line naming the file. Also the writer's own checks.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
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
#include "mien/rig/image.hpp"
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
  // Writes out.glb (the default head) and, with ../shared, facecap_mien.glb (Face Cap kept
  // whole), and expected.json: what the runtime shows at chosen times of two variants
  // (key frames, the hold, the way back and, for the default head, times between frames),
  // for a consumer to compare with what it plays (three.js in Chromium, Blender).
  void write_exports_and_expected() const {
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
    nlohmann::json expected = {{"fps", timing.fps},
                               {"glb", "out.glb"},
                               {"targets", names},
                               {"animations", bank.total_variants()},
                               {"durations", durations},
                               {"checks", checks}};
    // A real rig too, when ../shared has it: Face Cap's 4 meshes and its own 4 clips kept,
    // its head playing a variant at its key frames, the hold and the way back (on frames:
    // the baked values themselves).
    const fs::path facecap = kShared / "assets/facecap/facecap_decoded.glb";
    if (fs::exists(facecap)) {
      ASSERT_EQ(export_to("--rig \"" + facecap.string() + "\"", dir_ / "facecap_mien.glb").code, 0);
      const auto fc_names = mien::rig::load_gltf(facecap).target_names();
      const mien::RigMap fc_map = rig_map(bank, fc_names);
      const nlohmann::json in = split_glb(read_bytes(facecap)).json;
      std::vector<std::string> own;
      for (const auto& a : in["animations"]) own.push_back(a["name"]);
      nlohmann::json fc_checks = nlohmann::json::array();
      const mien::VariantView v = bank.variant(mien::Emotion::Happiness, 0);
      const std::string name = "happiness/0 " + std::string(v.id);
      for (double frame : {0.0, 4.0, 8.0, 13.0, 20.0, 26.0}) {
        const float t = static_cast<float>(frame / timing.fps);
        const auto w = runtime_weights(bank, fc_map, mien::Emotion::Happiness, 0, t);
        fc_checks.push_back({{"animation", name}, {"time", t}, {"runtime", w}, {"lerp", w},
                             {"tolerance_runtime", 1e-5}, {"tolerance_lerp", 1e-5}});
      }
      expected["rig"] = {{"glb", "facecap_mien.glb"},
                         {"targets", fc_names},
                         {"animations", own.size() + bank.total_variants()},
                         {"own_animations", own},
                         {"meshes", in["meshes"].size()},
                         {"durations", {{name, mien::preview_cycle_seconds(v.key_count, timing)}}},
                         {"checks", fc_checks}};
    }
    std::ofstream(dir_ / "expected.json") << expected.dump(1);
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

  // Face Cap's head (mesh 2) holds the targets; the file's own 4 animations come first
  const Glb g = split_glb(read_bytes(dir_ / "arkit.glb"));
  EXPECT_EQ(g.json["meshes"][2]["extras"]["targetNames"].get<std::vector<std::string>>(), names);
  const auto& all = g.json["animations"];
  ASSERT_EQ(all.size(), 4 + rb.bank.total_variants());
  // surprise/1: the animation after happiness, sadness, anger and fear (2 each) and surprise/0
  const auto& an = all[4 + 9];
  ASSERT_EQ(an["name"].get<std::string>().rfind("surprise/1 ", 0), 0u) << an["name"];
  ASSERT_EQ(an["channels"].size(), 1u);
  EXPECT_EQ(g.json["nodes"][an["channels"][0]["target"]["node"].get<std::size_t>()]["mesh"], 2);
  const auto& sampler = an["samplers"][an["channels"][0]["sampler"].get<std::size_t>()];
  const auto times = scalars(g, sampler["input"]), weights = scalars(g, sampler["output"]);
  for (std::size_t f : {3u, 8u, 17u, 27u}) {
    const auto want = runtime_weights(rb.bank, map, mien::Emotion::Surprise, 1, times.at(f));
    for (std::size_t t = 0; t < names.size(); ++t)
      EXPECT_NEAR(weights.at(f * names.size() + t), want[t], 1e-6) << "frame " << f << " " << names[t];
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
// (expected.json), then runs browser/export_gltf.test.mjs on them; with ../shared, an
// export onto Face Cap too (its meshes and own clips there, its head playing a variant).
TEST_F(ExportGltf, ChromiumPlaysTheExportInThreeJsAsTheRuntimePreviews) {
  for (const char* m : {"three", "playwright-core"})
    if (!fs::exists(kSource / "node_modules" / m)) FAIL() << m << " is not installed: run `npm ci` in " << kSource;
  ASSERT_NO_FATAL_FAILURE(write_exports_and_expected());

  const std::string cmd = "cd \"" + kSource.string() + "\" && MIEN_EXPORT_GLTF_DIR=\"" + dir_.string() +
                          "\" node --test tests/evolver/browser/export_gltf.test.mjs > \"" +
                          (dir_ / "browser.txt").string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = text(dir_ / "browser.txt");
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << log;
  EXPECT_NE(log.find("# pass 1\n"), std::string::npos) << "the browser test ran and passed (not skipped):\n" << log;
  EXPECT_NE(log.find("# skipped 0\n"), std::string::npos) << log;
}

// Blender's own glTF importer (Debian's blender, `blender -b`) on the same files:
// blender/import_export.py checks the shape keys are the targets, every variant an action
// of LINEAR keys, each giving the runtime's weights on the baked frames; with ../shared,
// Face Cap's meshes and own animations kept too.
TEST_F(ExportGltf, BlenderImportsTheExportAsShapeKeyActionsThatPlayTheRuntimePreview) {
  if (std::system("blender --version > /dev/null 2>&1") != 0)
    FAIL() << "blender is not installed: run .ci/install-deps (Debian's blender and python3-numpy)";
  ASSERT_NO_FATAL_FAILURE(write_exports_and_expected());
  const fs::path log = dir_ / "blender.txt";
  const std::string cmd = "blender -b --factory-startup --python-exit-code 1 -P \"" +
                          (kSource / "tests/evolver/blender/import_export.py").string() + "\" -- \"" + dir_.string() +
                          "\" > \"" + log.string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string out = text(log);
  EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << out;
  // every check of expected.json, every target: none skipped
  const nlohmann::json expected = nlohmann::json::parse(text(dir_ / "expected.json"));
  const auto weights = [](const nlohmann::json& spec) { return spec["checks"].size() * spec["targets"].size(); };
  const std::size_t variants = RuntimeBank(bank_).bank.total_variants();
  EXPECT_NE(out.find("blender: out.glb: " + std::to_string(variants) + " actions, " + std::to_string(weights(expected)) +
                     " weights as the runtime shows them"),
            std::string::npos)
      << out;
  if (expected.contains("rig")) {
    EXPECT_NE(out.find("blender: facecap_mien.glb: " + std::to_string(expected["rig"]["animations"].get<std::size_t>()) +
                       " actions, " + std::to_string(weights(expected["rig"])) + " weights"),
              std::string::npos)
        << out;
  }
  if (const auto end = out.rfind(" weights checked"); end != std::string::npos)  // the totals line
    std::printf("%s\n", out.substr(out.rfind('\n', end) + 1, end - out.rfind('\n', end) - 1 + 16).c_str());
}

// ---- --rig: the user's file kept whole, the variants added ----

// A glTF file's JSON and its buffers' bytes (a .glb's binary chunk, or the files a .gltf names).
struct GltfFile {
  nlohmann::json json;
  std::vector<std::vector<std::uint8_t>> buffers;
  fs::path dir;
};

GltfFile read_gltf(const fs::path& p) {
  GltfFile f;
  f.dir = p.parent_path();
  const auto bytes = read_bytes(p);
  if (p.extension() == ".glb") {
    Glb g = split_glb(bytes);
    f.json = std::move(g.json);
    f.buffers.push_back(std::move(g.bin));
  } else {
    f.json = nlohmann::json::parse(bytes.begin(), bytes.end());
    for (const auto& b : f.json.value("buffers", nlohmann::json::array()))
      f.buffers.push_back(read_bytes(f.dir / b["uri"].get<std::string>()));
  }
  return f;
}

std::vector<std::uint8_t> view_bytes(const GltfFile& f, std::size_t v) {
  const auto& bv = f.json["bufferViews"][v];
  const auto& buf = f.buffers.at(bv.value("buffer", std::size_t(0)));
  const std::size_t off = bv.value("byteOffset", std::size_t(0)), n = bv["byteLength"];
  if (off + n > buf.size()) return {};
  return {buf.begin() + static_cast<std::ptrdiff_t>(off), buf.begin() + static_cast<std::ptrdiff_t>(off + n)};
}

constexpr std::string_view kBase64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<std::uint8_t>& b) {
  std::string out;
  for (std::size_t i = 0; i < b.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, b.size() - i);
    std::uint32_t v = std::uint32_t(b[i]) << 16;
    if (n > 1) v |= std::uint32_t(b[i + 1]) << 8;
    if (n > 2) v |= b[i + 2];
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kBase64[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> unbase64(std::string_view s) {
  std::vector<std::uint8_t> out;
  std::uint32_t v = 0;
  int bits = 0;
  for (char c : s) {
    const auto p = kBase64.find(c);
    if (p == std::string_view::npos) break;  // '=' ends it
    v = v << 6 | static_cast<std::uint32_t>(p);
    if ((bits += 6) >= 8) out.push_back(static_cast<std::uint8_t>(v >> (bits -= 8)));
  }
  return out;
}

std::vector<std::uint8_t> image_bytes(const GltfFile& f, std::size_t i) {
  const auto& im = f.json["images"][i];
  if (im.contains("bufferView")) return view_bytes(f, im["bufferView"]);
  const std::string uri = im["uri"];
  if (uri.rfind("data:", 0) == 0) return unbase64(std::string_view(uri).substr(uri.find(',') + 1));
  return read_bytes(f.dir / uri);
}

// A mesh's target names as the loader names them (extras.targetNames, else "target<k>").
std::vector<std::string> mesh_targets(const nlohmann::json& mesh) {
  std::vector<std::string> names;
  const std::size_t n = mesh["primitives"][0].value("targets", nlohmann::json::array()).size();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& tn = mesh.value("extras", nlohmann::json::object()).value("targetNames", nlohmann::json::array());
    names.push_back(k < tn.size() && tn[k].is_string() ? tn[k].get<std::string>() : "target" + std::to_string(k));
  }
  return names;
}

// A copy of a glTF JSON with the values the specification gives as defaults written out
// where they are left out (accessor and sparse byteOffset 0, normalized false, bufferView
// byteOffset 0, primitive mode 4 = TRIANGLES, sampler wrapS/wrapT 10497 = REPEAT; glTF 2.0,
// 5.1, 5.11, 5.24, 5.26), so that files meaning the same compare equal whichever way
// a writer spells them (tinygltf writes some defaults and leaves others out).
nlohmann::json with_defaults(nlohmann::json j) {
  if (j.contains("accessors"))
    for (auto& a : j["accessors"]) {
      if (!a.contains("byteOffset")) a["byteOffset"] = 0;
      if (!a.contains("normalized")) a["normalized"] = false;
      if (a.contains("sparse"))
        for (const char* part : {"indices", "values"})
          if (!a["sparse"][part].contains("byteOffset")) a["sparse"][part]["byteOffset"] = 0;
    }
  if (j.contains("bufferViews"))
    for (auto& v : j["bufferViews"])
      if (!v.contains("byteOffset")) v["byteOffset"] = 0;
  if (j.contains("meshes"))
    for (auto& m : j["meshes"])
      for (auto& p : m["primitives"])
        if (!p.contains("mode")) p["mode"] = 4;
  if (j.contains("samplers"))
    for (auto& s : j["samplers"])
      for (const char* w : {"wrapS", "wrapT"})
        if (!s.contains(w)) s[w] = 10497;
  return j;
}

// Everything of `in` is in `out` as it was: the same JSON for the nodes (names, hierarchy,
// transforms, extras), meshes (primitives, attributes with every TEXCOORD set, targets,
// target names), materials, textures, samplers, skins, cameras, scenes, the extension lists
// and the accessors; every bufferView and image with the same bytes; the file's own
// animations first and unchanged; one buffer, the .glb's binary chunk.
void expect_kept_whole(const GltfFile& in, const GltfFile& out) {
  const nlohmann::json i = with_defaults(in.json), o = with_defaults(out.json);
  for (const char* key : {"asset", "nodes", "meshes", "materials", "textures", "samplers", "skins", "cameras", "scenes",
                          "scene", "extensionsUsed", "extensionsRequired", "extensions", "extras"})
    EXPECT_EQ(o.value(key, nlohmann::json()), i.value(key, nlohmann::json())) << key << " kept";
  const auto& ia = i["accessors"];
  ASSERT_GE(o["accessors"].size(), ia.size());
  for (std::size_t a = 0; a < ia.size(); ++a) EXPECT_EQ(o["accessors"][a], ia[a]) << "accessor " << a << " kept";
  const auto& iv = in.json["bufferViews"];
  ASSERT_GE(out.json["bufferViews"].size(), iv.size());
  for (std::size_t v = 0; v < iv.size(); ++v) {
    // (tinygltf adds a missing `target` hint from the view's use: only the file's own is compared)
    for (const char* key : {"byteLength", "byteStride", "target", "name", "extras"}) {
      if (std::string_view(key) != "target" || iv[v].contains(key)) {
        EXPECT_EQ(out.json["bufferViews"][v].value(key, nlohmann::json()), iv[v].value(key, nlohmann::json()))
            << "bufferView " << v << " " << key;
      }
    }
    EXPECT_TRUE(view_bytes(out, v) == view_bytes(in, v)) << "bufferView " << v << " holds the same bytes";
  }
  const auto images = in.json.value("images", nlohmann::json::array());
  ASSERT_EQ(out.json.value("images", nlohmann::json::array()).size(), images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(out.json["images"][i].value("name", ""), images[i].value("name", ""));
    if (images[i].contains("mimeType")) {
      EXPECT_EQ(out.json["images"][i]["mimeType"], images[i]["mimeType"]);
    }
    EXPECT_FALSE(out.json["images"][i].contains("uri")) << "image " << i << " is inside the .glb";
    const auto b = image_bytes(in, i);
    EXPECT_FALSE(b.empty());
    EXPECT_TRUE(image_bytes(out, i) == b) << "image " << i << " holds the same bytes";
  }
  const auto anims = in.json.value("animations", nlohmann::json::array());
  ASSERT_GE(out.json.value("animations", nlohmann::json::array()).size(), anims.size());
  for (std::size_t a = 0; a < anims.size(); ++a) EXPECT_EQ(out.json["animations"][a], anims[a]) << "animation " << a;
  ASSERT_EQ(out.json["buffers"].size(), 1u);
  EXPECT_FALSE(out.json["buffers"][0].contains("uri")) << "one buffer, the .glb's binary chunk";
}

// The animations added after the file's own: one per variant, in bank order, each with one
// LINEAR "weights" channel on every node whose mesh has a target the map drives, whose
// values follow that mesh's own targets by name and equal the runtime's weights at every
// frame (exactly 0 first and last). Returns the meshes animated.
std::set<std::size_t> expect_variants_on_every_mesh(const GltfFile& in, const Glb& out, const mien::Bank& bank,
                                                    const mien::RigMap& map, const std::vector<std::string>& rig_names) {
  std::vector<bool> driven(rig_names.size(), true);
  for (auto t : map.undriven_targets()) driven[t] = false;
  std::set<std::size_t> meshes;
  std::map<std::size_t, std::vector<int>> slots;  // mesh -> rig target of each of its targets
  for (std::size_t m = 0; m < in.json["meshes"].size(); ++m)
    for (const auto& n : mesh_targets(in.json["meshes"][m])) {
      const auto it = std::find(rig_names.begin(), rig_names.end(), n);
      const int t = it == rig_names.end() ? -1 : static_cast<int>(it - rig_names.begin());
      slots[m].push_back(t);
      if (t >= 0 && driven[static_cast<std::size_t>(t)]) meshes.insert(m);
    }
  std::set<int> want_nodes;
  for (std::size_t n = 0; n < in.json["nodes"].size(); ++n)
    if (meshes.count(in.json["nodes"][n].value("mesh", std::size_t(-1)))) want_nodes.insert(static_cast<int>(n));
  EXPECT_FALSE(want_nodes.empty());

  const std::size_t own = in.json.value("animations", nlohmann::json::array()).size();
  const auto& all = out.json["animations"];
  EXPECT_EQ(all.size(), own + bank.total_variants());
  std::size_t a = own;
  for (mien::Emotion e : mien::kBasicEmotions)
    for (std::size_t i = 0; i < bank.variant_count(e) && a < all.size(); ++i, ++a) {
      const auto& an = all[a];
      EXPECT_EQ(an["name"], std::string(mien::name_of(e)) + "/" + std::to_string(i) + " " +
                                std::string(bank.variant(e, i).id));
      std::set<int> nodes;
      for (const auto& ch : an["channels"]) {
        EXPECT_EQ(ch["target"]["path"], "weights");
        const int node = ch["target"]["node"];
        nodes.insert(node);
        const auto& s = an["samplers"][ch["sampler"].get<std::size_t>()];
        EXPECT_EQ(s.value("interpolation", "LINEAR"), "LINEAR");
        const auto times = scalars(out, s["input"]);
        const auto w = scalars(out, s["output"]);
        const std::vector<int>& slot = slots[in.json["nodes"][static_cast<std::size_t>(node)]["mesh"]];
        EXPECT_EQ(times.size(), cycle_frames(bank.variant(e, i).key_count, bank.timing()));
        if (w.size() != times.size() * slot.size()) {
          ADD_FAILURE() << an["name"] << " node " << node << ": " << w.size() << " weights for " << times.size()
                        << " times x " << slot.size() << " targets";
          continue;
        }
        for (std::size_t f = 0; f < times.size(); ++f) {
          const auto rt = runtime_weights(bank, map, e, i, times[f]);
          for (std::size_t k = 0; k < slot.size(); ++k) {
            const float want = slot[k] < 0 || f == 0 || f + 1 == times.size() ? 0.0f : rt[static_cast<std::size_t>(slot[k])];
            EXPECT_NEAR(w[f * slot.size() + k], want, 1e-6) << an["name"] << " node " << node << " frame " << f;
          }
        }
      }
      EXPECT_EQ(nodes, want_nodes) << an["name"] << ": a channel on every node whose mesh has the targets";
    }
  return meshes;
}

// Runs the Khronos validator on `file`; returns its summary line and output.
std::string validate(const fs::path& file, const fs::path& log, int* status) {
  const std::string cmd = "node \"" + (kSource / "tools/rig/validate_gltf.mjs").string() + "\" \"" + file.string() +
                          "\" > \"" + log.string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return text(log);
}

// The real rigs: Face Cap (13 nodes: head, eyes and teeth meshes, UVs, 4 animations of its
// own) and ICT-FaceKit (sparse targets) come back whole with the variants added on the
// mesh that has the targets; the validator finds no error in either.
TEST_F(ExportGltf, RealRigsAreKeptWholeAndTheVariantsAnimateTheirMorphMeshes) {
  if (!fs::exists(kSource / "node_modules/gltf-validator"))
    FAIL() << "gltf-validator is not installed: run `npm ci` in " << kSource;
  const RuntimeBank rb(bank_);
  int tried = 0;
  for (const char* name : {"facecap/facecap_decoded.glb", "ict-facekit/ict_facekit_expressions.glb"}) {
    const fs::path rig = kShared / "assets" / name;
    if (!fs::exists(rig)) continue;
    ++tried;
    SCOPED_TRACE(rig.string());
    const fs::path out = dir_ / (rig.stem().string() + "_mien.glb");
    const CliRun r = export_to("--rig \"" + rig.string() + "\"", out);
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("the file kept whole; each animation drives mesh"), std::string::npos) << r.out;
    const GltfFile in = read_gltf(rig), got = read_gltf(out);
    expect_kept_whole(in, got);
    const auto names = mien::rig::load_gltf(rig).target_names();
    const auto meshes = expect_variants_on_every_mesh(in, split_glb(read_bytes(out)), rb.bank, rig_map(rb.bank, names), names);
    EXPECT_EQ(meshes.size(), 1u) << "one mesh of each has morph targets";
    int status = -1;
    const std::string log = validate(out, dir_ / "validator.txt", &status);
    EXPECT_EQ(status, 0) << log;
    EXPECT_NE(log.find(": 0 errors,"), std::string::npos) << log;
  }
  if (tried == 0) GTEST_SKIP() << "../shared/assets has neither facecap nor ict-facekit";
}

// Several meshes sharing target names (Face Cap with a second morph mesh under its teeth
// node holding 6 of the head's targets in reverse order, plus a node's extras, a material
// extension and a PNG texture from a data: URI): each variant animates both meshes, each
// by its own target names, and the image comes inside the .glb with the same bytes.
TEST_F(ExportGltf, MeshesSharingTargetNamesAreAllAnimatedByEachVariant) {
  const fs::path facecap = kShared / "assets/facecap/facecap_decoded.glb";
  if (!fs::exists(facecap)) GTEST_SKIP() << facecap << " is absent";
  Glb g = split_glb(read_bytes(facecap));
  nlohmann::json second = g.json["meshes"][2];
  const auto head_names = mesh_targets(second);
  nlohmann::json targets = nlohmann::json::array(), names = nlohmann::json::array();
  for (const char* n : {"jawOpen", "mouthSmile_L", "mouthSmile_R", "mouthFunnel", "eyeBlink_L", "tongueOut"}) {
    const auto it = std::find(head_names.begin(), head_names.end(), n);
    ASSERT_NE(it, head_names.end()) << n;
    targets.insert(targets.begin(), second["primitives"][0]["targets"][static_cast<std::size_t>(it - head_names.begin())]);
    names.insert(names.begin(), n);
  }
  second["name"] = "inner mouth";
  second["primitives"][0]["targets"] = targets;
  second["extras"]["targetNames"] = names;
  second["weights"] = std::vector<double>(names.size(), 0.0);
  g.json["meshes"].push_back(second);
  nlohmann::json node = g.json["nodes"][3];
  node["mesh"] = g.json["meshes"].size() - 1;
  node["name"] = "inner mouth";
  node["extras"] = {{"kept", "yes"}, {"n", 3}};
  g.json["nodes"].push_back(node);
  g.json["nodes"][9]["children"].push_back(g.json["nodes"].size() - 1);
  g.json["materials"][0]["emissiveFactor"] = {0.1, 0.0, 0.0};
  g.json["materials"][0]["extensions"]["KHR_materials_emissive_strength"] = {{"emissiveStrength", 2.0}};
  // a texture from a data: URI (a 3x2 PNG), on the head's TEXCOORD_0
  mien::rig::Image png(3, 2, 200, 150, 120);
  png.at(1, 1)[0] = 10;
  mien::rig::write_png(png, dir_ / "skin.png");
  const auto png_bytes = read_bytes(dir_ / "skin.png");
  ASSERT_EQ(unbase64(base64(png_bytes)), png_bytes);
  g.json["images"] = {{{"name", "skin"}, {"uri", "data:image/png;base64," + base64(png_bytes)}}};
  g.json["samplers"] = {{{"magFilter", 9729}}};
  g.json["textures"] = {{{"source", 0}, {"sampler", 0}}};
  g.json["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  g.json["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  const fs::path rig = dir_ / "two_morph_meshes.glb";
  mien::rig::test::write_bytes(rig, join_glb(g));

  const fs::path out = dir_ / "two_mien.glb";
  const CliRun r = export_to("--rig \"" + rig.string() + "\"", out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("mesh 2, mesh 4 \"inner mouth\" (2 weights channels)"), std::string::npos) << r.out;
  const GltfFile in = read_gltf(rig), got = read_gltf(out);
  expect_kept_whole(in, got);
  ASSERT_EQ(got.json["images"].size(), 1u);
  EXPECT_EQ(got.json["images"][0]["mimeType"], "image/png") << "told by its signature";
  EXPECT_TRUE(image_bytes(got, 0) == png_bytes);
  const RuntimeBank rb(bank_);
  const auto rig_names = mien::rig::load_gltf(rig).target_names();
  const auto meshes = expect_variants_on_every_mesh(in, split_glb(read_bytes(out)), rb.bank, rig_map(rb.bank, rig_names), rig_names);
  EXPECT_EQ(meshes, (std::set<std::size_t>{2, 4}));
  if (fs::exists(kSource / "node_modules/gltf-validator")) {
    int status = -1;
    const std::string log = validate(out, dir_ / "validator.txt", &status);
    EXPECT_EQ(status, 0) << log;
    EXPECT_NE(log.find(": 0 errors, 0 warnings,"), std::string::npos) << log;
  }
}

// --map as render takes it: a rig with its own names (Khronos MorphStressTest: "Key 1" ...
// "Key 8", three textures in PNG files beside it, three animations of its own) is driven by
// the rows and comes back whole, its images inside the .glb; a bad row is refused by line.
TEST_F(ExportGltf, MapFileDrivesARigWithOtherNamesAndItsTexturesComeInside) {
  const fs::path rig = kShared / "assets/MorphStressTest/MorphStressTest.gltf";
  if (!fs::exists(rig)) GTEST_SKIP() << rig << " is absent";
  std::ofstream(dir_ / "keys.map") << "# MorphStressTest's keys\nAU12 Key1\nAU26 Key2 0.5\nAU4 Key3\n";
  const fs::path out = dir_ / "stress.glb";
  const CliRun r = export_to("--rig \"" + rig.string() + "\" --map \"" + (dir_ / "keys.map").string() + "\"", out);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const GltfFile in = read_gltf(rig), got = read_gltf(out);
  expect_kept_whole(in, got);
  EXPECT_EQ(got.json["images"].size(), 3u);
  const RuntimeBank rb(bank_);
  const auto names = mien::rig::load_gltf(rig).target_names();
  const std::vector<std::string_view> views(names.begin(), names.end());
  const std::vector<mien::MappingRow> rows = {{"AU12", "Key1", 1.0f}, {"AU26", "Key2", 0.5f}, {"AU4", "Key3", 1.0f}};
  mien::RigMapOptions opt;
  opt.user = rows;
  const auto map = mien::RigMap::build(rb.bank, views, opt);
  ASSERT_TRUE(map);
  EXPECT_EQ(map->undriven_targets().size(), names.size() - 3);
  EXPECT_EQ(expect_variants_on_every_mesh(in, split_glb(read_bytes(out)), rb.bank, map.value(), names).size(), 1u);
  if (fs::exists(kSource / "node_modules/gltf-validator")) {
    int status = -1;
    const std::string log = validate(out, dir_ / "validator.txt", &status);
    EXPECT_EQ(status, 0) << log;
    EXPECT_NE(log.find(": 0 errors,"), std::string::npos) << log;
  }

  std::ofstream(dir_ / "bad.map") << "AU12 Key1\nAU26\n";
  const CliRun bad = export_to("--rig \"" + rig.string() + "\" --map \"" + (dir_ / "bad.map").string() + "\"", dir_ / "bad.glb");
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(lines(bad.err), 1u) << bad.err;
  EXPECT_NE(bad.err.find((dir_ / "bad.map").string() + ":2: expected 'CONTROL TARGET [WEIGHT]'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad.glb"));
}

// A rig onto which no control maps (Khronos SimpleMorph and AnimatedMorphCube: unnamed
// targets, "target0" and "target1" as the loader names them) is refused in one line listing its target names, and nothing is written.
TEST_F(ExportGltf, ARigOntoWhichNoControlMapsIsRefusedListingItsTargetNames) {
  struct Case {
    const char* rig;
    std::string says;
  };
  int tried = 0;
  for (const Case& c : {Case{"SimpleMorph/SimpleMorph.gltf", "its 2 morph targets \"target0\", \"target1\";"},
                        Case{"AnimatedMorphCube/AnimatedMorphCube.gltf", "its 2 morph targets \"target0\", \"target1\";"}}) {
    const fs::path rig = kShared / "assets" / c.rig;
    if (!fs::exists(rig)) continue;
    ++tried;
    const fs::path out = dir_ / "none.glb";
    const CliRun r = export_to("--rig \"" + rig.string() + "\"", out);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(rig.filename().string() + ": no control of the bank maps onto " + c.says), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("--map FILE"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
  if (tried == 0) GTEST_SKIP() << "../shared/assets has neither SimpleMorph nor AnimatedMorphCube";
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
