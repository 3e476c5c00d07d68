// tests/fuzz/make_seeds.cpp — writes the fuzz targets' seed corpora (run by the build):
// valid and near-valid inputs for each target, made with the project's own writers so
// the seeds follow the formats as they are. Usage: mien_fuzz_make_seeds OUT_DIR RULES_TXT GREETING_BML
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/rig.hpp"

namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

void put(const fs::path& dir, const std::string& name, const Bytes& bytes) {
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error((dir / name).string() + ": cannot write");
}
void put(const fs::path& dir, const std::string& name, const std::string& text) {
  put(dir, name, Bytes(text.begin(), text.end()));
}

// fuzz_bank's input: an 8-byte header (bit 0 of byte 0: re-seal) then the blob.
Bytes bank_input(const Bytes& blob, std::uint8_t flags, std::uint8_t extra) {
  Bytes b = {flags, extra, static_cast<std::uint8_t>(extra * 7), 200, 40, 17, 0, 0};
  b.insert(b.end(), blob.begin(), blob.end());
  return b;
}

void bank_seeds(const fs::path& dir) {
  mien::bank::PrototypeOptions all;
  all.variants_per_emotion = 2;
  all.keys = 3;
  put(dir, "prototypes-6x2", bank_input(mien::bank::write_bank(mien::bank::prototype_bank(all)), 0, 128));
  put(dir, "prototypes-6x2-reseal", bank_input(mien::bank::write_bank(mien::bank::prototype_bank(all)), 1, 60));
  mien::bank::PrototypeOptions one;
  one.variants_per_emotion = 1;
  one.keys = 1;
  one.emotions = {mien::Emotion::Anger};
  put(dir, "anger-1", bank_input(mien::bank::write_bank(mien::bank::prototype_bank(one)), 3, 255));
  // A small hand-made bank with ARKit-style and composite control names.
  mien::bank::BankSpec spec;
  spec.name = "fuzz";
  spec.controls = {"AU1", "AU12", "Happiness", "browDown_L", "AU26"};
  spec.timing = {30.0f, 2, 3};
  mien::bank::VariantSpec v;
  v.id = "h1";
  v.keyframes = {{0.1f, 0.9f, 0.5f, 0.0f, 1.0f}, {1.0f, 0.0f, 0.25f, 0.75f, 0.5f}};
  v.natural_intensity = 0.8f;
  v.rating = 7;
  spec.emotions[mien::Emotion::Happiness] = {v};
  v.id = "s1";
  spec.emotions[mien::Emotion::Surprise] = {v};
  put(dir, "small-names", bank_input(mien::bank::write_bank(spec), 1, 9));
}

// A 4-vertex, 2-triangle rig with two targets (one sparse, one with normals).
mien::rig::Rig tiny_rig() {
  mien::rig::Rig r;
  r.name = "tiny";
  r.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  r.normals.assign(4, {0, 0, 1});
  r.colors.assign(4, {0.8f, 0.6f, 0.5f});
  r.triangles = {0, 1, 2, 1, 3, 2};
  r.targets.push_back({"jawOpen", {1, 3}, {{0, -0.1f, 0}, {0, -0.2f, 0}}, {}});
  r.targets.push_back({"AU12", {0, 1, 2, 3}, {{0, 0, 0.1f}, {0, 0, 0.1f}, {0, 0, 0.1f}, {0, 0, 0.1f}},
                       {{0, 0.1f, 0}, {0, 0.1f, 0}, {0, 0.1f, 0}, {0, 0.1f, 0}}});
  return r;
}

std::string base64(const Bytes& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t(in[i]) << 16) | (i + 1 < in.size() ? std::uint32_t(in[i + 1]) << 8 : 0) |
                            (i + 2 < in.size() ? std::uint32_t(in[i + 2]) : 0);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < in.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

std::uint32_t le32(const Bytes& b, std::size_t at) {
  return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
         std::uint32_t(b[at + 3]) << 24;
}

void gltf_seeds(const fs::path& dir) {
  const Bytes glb = mien::rig::glb_bytes(tiny_rig());
  put(dir, "tiny.glb", glb);
  // The same rig as a .gltf: the JSON chunk with the BIN chunk as a data: URI.
  const std::uint32_t json_len = le32(glb, 12);
  nlohmann::json j = nlohmann::json::parse(glb.begin() + 20, glb.begin() + 20 + json_len);
  const std::size_t bin_at = 20 + json_len;
  const std::uint32_t bin_len = le32(glb, bin_at);
  const Bytes bin(glb.begin() + static_cast<long>(bin_at + 8), glb.begin() + static_cast<long>(bin_at + 8 + bin_len));
  j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
  put(dir, "tiny.gltf", j.dump(1));
  // Node trees: a child with a transform, and a scene-less file.
  nlohmann::json nodes = j;
  nodes["nodes"] = nlohmann::json::array(
      {{{"children", {1}}, {"translation", {0, 1, 0}}}, {{"mesh", 0}, {"scale", {2, 2, 2}}}});
  nodes["scenes"] = nlohmann::json::array({{{"nodes", {0}}}});
  nodes["scene"] = 0;
  put(dir, "tree.gltf", nodes.dump());
  nodes.erase("scenes");
  nodes.erase("scene");
  put(dir, "no-scene.gltf", nodes.dump());
}

void rules_seeds(const fs::path& dir, const fs::path& rules_txt) {
  std::ifstream in(rules_txt, std::ios::binary);
  const std::string shipped((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (shipped.empty()) throw std::runtime_error(rules_txt.string() + ": cannot read the shipped rules");
  put(dir, "shipped", shipped + std::string(1, '\0') + "You look lovely today!");
  put(dir, "small",
      "[settings]\nhalf_life = 2\nthreshold = 0.1\n[event insult]\nanger = +0.8\nhappiness = -0.4\n"
      "[rule]\nmatch = rip off | scam\nreply = I beg your pardon?\nevent = insult\nemotion = anger 0.7\n"
      "[default]\nreply = Hm.\n" + std::string(1, '\0') + "what a RIP-OFF");
}

void bml_seeds(const fs::path& dir, const fs::path& greeting_bml) {
  std::ifstream in(greeting_bml, std::ios::binary);
  const std::string shipped((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (shipped.empty()) throw std::runtime_error(greeting_bml.string() + ": cannot read the shipped BML");
  put(dir, "greeting", shipped);
  const std::string head =
      R"(<bml id="b1" xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:mien="urn:mien:bml:1">)";
  put(dir, "lexemes", head + R"(
  <faceLexeme id="f1" lexeme="RAISE_BROWS" amount="0.8" start="0.2" attackPeak="0.5" relax="1.5" end="2"/>
  <faceLexeme id="f2" lexeme="RAISE_LEFT_MOUTH_CORNER" start="f1:attackPeak" end="f1:end+0.5"/>
  <faceLexeme lexeme="CLOSE_EYES" amount="0.4" start="f2:relax-0.2"/>
</bml>)");
  put(dir, "facs-sides", head + R"(
  <faceFacs id="a" au="12" side="LEFT" amount="0.3" start="0" end="1"/>
  <faceFacs id="b" au="12" side="RIGHT" amount="0.6" start="a:attackPeak" relax="a:end" end="b1:a:end+0.3"/>
  <faceFacs au="26" start="b:end"/>
</bml>)");
  put(dir, "emotions", head + R"(
  <mien:emotion id="e1" emotion="happiness" intensity="0.7" start="0.1" end="2"/>
  <mien:emotion id="e2" emotion="anger" amount="0.5" mode="blend" start="e1:attackPeak" attackPeak="e1:attackPeak+0.2" end="e1:end"/>
  <mien:emotion emotion="sad" mode="blend" start="e2:relax" end="3.5"/>
</bml>
<bml id="b2"><faceFacs au="4" end="0.5"/></bml>)");
  put(dir, "cycle", head + R"(<faceFacs id="a" au="1" start="b:end"/><faceFacs id="b" au="2" start="a:end"/></bml>)");
  // The partial realizer: speech marks as sync points, gaze, head, blink, a SmartBody act.
  put(dir, "speech_gaze_head", head + R"(<speech id="s"><text>Hi <sync id="m"/>there</text></speech>
<gaze target="door" start="s:m" offsetAngle="10" offsetDirection="UPLEFT"/><head lexeme="NOD" repetition="2" start="s:end"/>
<mien:blink start="s:m+0.1"/><gesture lexeme="BEAT"/></bml>)");
  put(dir, "act", R"(<?xml version="1.0"?><act><participant id="x"/><bml><speech id="sp" type="application/ssml+xml"><mark name="T0"/>hello<mark name="T1"/></speech>
<head type="SHAKE" ready="sp:T0" relax="sp:T1" repeats="0.5"/><face type="facs" au="2" ready="sp:T0" relax="sp:T1"/><sbm:animation stroke="sp:T0"/></bml></act>)");
}

void rater_seeds(const fs::path& dir) {
  // Byte 0 picks the request: (shape >> 3) % 4 + 1 candidates, (shape >> 5) % 3 + 1 keys.
  const auto seed = [&](const std::string& name, std::uint8_t shape, const std::string& line) {
    put(dir, name, std::string(1, static_cast<char>(shape)) + line);
  };
  seed("two", 8 | 64, R"({"ratings":[7,3],"decision":"continue"})");
  seed("samples", 16 | 32,
       R"({"ratings":[10,1,5],"decision":"satisfied","add_positive":[{"id":"c1","key":1}],)"
       R"("add_negative":[{"id":"c3","key":0}],"retrain":true,"extra":{"x":[1,2]}})");
  seed("abort", 0, R"({"ratings":[],"decision":"abort"})");
  seed("bad-range", 0, R"({"ratings":[11],"decision":"continue"})");
}

void studio_seeds(const fs::path& dir) {
  put(dir, "run", R"({"strategy":"mien","emotion":"anger","population":40,"genes":5,"random_controls":5,)"
                  R"("tournament":3,"p_crossover":0.8,"p_mutation":0.05,"elites":1,"max_generations":20,)"
                  R"("seed":7,"evolve":["AU4","AU5"],"lock":["AU51"],"use_surrogate":true})");
  put(dir, "seed-run", R"({"strategy":"seed","emotion":"happiness"})");
  put(dir, "rate", R"({"rating":7,"key":0,"also":["c1","c2"],"name":"x","emotion":"fear"})");
  std::string keys = R"({"emotion":"sadness","keyframes":[)";
  for (int k = 0; k < 2; ++k) {
    keys += k ? ",[" : "[";
    for (int c = 0; c < 39; ++c) keys += (c ? "," : "") + std::to_string((c * 7 % 10) / 10.0);
    keys += "]";
  }
  put(dir, "keyframes", keys + "]}");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: mien_fuzz_make_seeds OUT_DIR RULES_TXT GREETING_BML\n";
    return 2;
  }
  try {
    const fs::path out = argv[1];
    bank_seeds(out / "bank");
    gltf_seeds(out / "gltf");
    rules_seeds(out / "rules", argv[2]);
    bml_seeds(out / "bml", argv[3]);
    rater_seeds(out / "rater_reply");
    studio_seeds(out / "studio_fields");
  } catch (const std::exception& e) {
    std::cerr << "mien_fuzz_make_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
