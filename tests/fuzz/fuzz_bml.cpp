// tests/fuzz/fuzz_bml.cpp — libFuzzer target for the ECA sample's BML parser and player
// (samples/eca_demo/src/bml.cpp, bml_player.cpp): any bytes either parse into blocks
// whose behaviours keep their promises (amounts in [0, 1], AU 1..99, known lexemes,
// start <= attackPeak <= relax <= end within the limit, speech marks inside their speech)
// with every warning one line naming the source, or are refused with one BmlError line
// starting with the source name; any other exception traps. Parsed blocks are played for
// a few seconds on an Expresser over a prototype bank, every weight in [0, 1], every
// feedback line one line, the block's end reported once.
// The same bytes (the first 128) are also spoken by the text-timed Speech layer: mouth
// weights in [0, 1], no other control written, per-frame change within its speed limit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "bml.hpp"
#include "bml_player.hpp"
#include "fuzz_check.hpp"
#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "mien/regions.hpp"
#include "speech.hpp"

namespace {

using mien::fuzz::expect;
using mien::fuzz::expect_one_line;

struct Face {
  std::vector<std::uint64_t> words;
  mien::Bank bank;
  Face() {
    mien::bank::PrototypeOptions o;
    o.variants_per_emotion = 2;
    o.keys = 3;
    const auto blob = mien::bank::write_bank(mien::bank::prototype_bank(o));
    words.assign(blob.size() / 8 + 1, 0);
    std::memcpy(words.data(), blob.data(), blob.size());
    auto opened = mien::Bank::open(words.data(), blob.size());
    if (!opened.ok()) mien::fuzz::broken("the prototype bank opens");
    bank = opened.value();
  }
};

const Face& face() {
  static const Face f;
  return f;
}

void check_block(const mien::eca::BmlBlock& b) {
  expect(!b.id.empty(), "a block has an id");
  for (const auto& w : b.warnings) {
    expect_one_line(w.text(), "a BML warning");
    expect(w.text().rfind("fuzz.bml:", 0) == 0 && w.line >= 1, "a BML warning names the source and a line");
  }
  for (const auto& x : b.behaviours) {
    expect(x.amount >= 0.0f && x.amount <= 1.0f, "amounts are in [0, 1]");
    const auto& t = x.times;
    expect(std::isfinite(t.start) && std::isfinite(t.end), "times are finite");
    expect(t.start >= 0.0f && t.start <= t.attack_peak && t.attack_peak <= t.relax && t.relax <= t.end,
           "start <= attackPeak <= relax <= end");
    expect(t.end <= mien::eca::kMaxBmlTime + 1.0f, "times are within the limit");
    if (x.kind == mien::eca::BehaviourKind::Facs) expect(x.au >= 1 && x.au <= 99, "au in 1..99");
    if (x.kind == mien::eca::BehaviourKind::Lexeme) expect(mien::eca::find_lexeme(x.lexeme) != nullptr, "known lexeme");
    if (x.kind == mien::eca::BehaviourKind::Emotion) expect(x.emotion != mien::Emotion::Neutral, "a basic emotion");
    if (x.kind == mien::eca::BehaviourKind::Speech) expect(!x.text.empty(), "a speech has text");
    for (const auto& m : x.marks)
      expect(m.time >= t.start - 1e-4f && m.time <= t.end + 1e-4f, "a speech mark is within its speech");
    if (x.kind == mien::eca::BehaviourKind::Gaze)
      expect(std::isfinite(x.yaw) && std::isfinite(x.pitch), "gaze angles are finite");
  }
}

void play(const mien::eca::BmlBlock& b) {
  auto made = mien::LayeredExpresser::create(face().bank);
  if (!made.ok()) mien::fuzz::broken("an Expresser binds to the prototype bank");
  mien::LayeredExpresser expresser = made.value();
  mien::eca::BmlPlayer player(b, expresser, face().bank, [](const mien::eca::FaceBehaviour& s, float late) {
    expect(!s.text.empty() && late >= 0.0f, "speech is said with text, on time or late");
  });
  for (const std::string& w : player.warnings()) expect_one_line(w, "BmlPlayer warning");
  const float dt = 1.0f / 30.0f;
  for (int k = 0; k <= 120; ++k) {  // four seconds
    player.advance(static_cast<float>(k) * dt);
    expresser.update(dt);
    mien::fuzz::expect_unit_weights(expresser.weights(), "the BML player's expresser");
  }
  player.advance(mien::eca::kMaxBmlTime * 2.0f);  // everything left at once
  expresser.update(0.5f);
  mien::fuzz::expect_unit_weights(expresser.weights(), "the BML player's expresser after the end");
  expect(player.done(), "every event is issued by the end");
  std::size_t ends = 0;
  for (const auto& f : player.feedback()) {
    expect_one_line(f.text(), "BML feedback");
    ends += f.kind == mien::eca::BmlFeedback::Kind::BlockEnd;
  }
  expect(ends == 1, "a block's end is reported once");
}

void speak(std::string_view text) {
  const mien::Bank& bank = face().bank;
  mien::eca::Speech speech(bank);
  // 8..40 characters a second, from byte 0 (slower rates only cost more samples).
  const float rate = text.empty() ? 13.0f : 8.0f + static_cast<float>(static_cast<unsigned char>(text[0]) % 33);
  speech.start(text.substr(0, 128), rate);
  expect(std::isfinite(speech.duration()) && speech.duration() >= 0.0f, "speech has a finite duration");
  static const std::vector<bool> is_mouth = [&] {
    std::vector<bool> m;
    for (std::size_t c = 0; c < bank.control_count(); ++c)
      m.push_back(mien::classify_control(bank.control(c)).region == mien::Region::Mouth);
    return m;
  }();
  std::vector<float> prev(bank.control_count(), 0.0f), now(bank.control_count(), -1.0f);
  const float dt = 1.0f / 30.0f;
  for (int k = 0; k <= 150 && static_cast<float>(k) * dt <= speech.duration() + dt; ++k) {  // at most 5 s
    std::fill(now.begin(), now.end(), -1.0f);
    speech.mouth(static_cast<float>(k) * dt, now);
    for (std::size_t c = 0; c < now.size(); ++c) {
      if (!is_mouth[c]) {
        expect(now[c] == -1.0f, "speech writes only mouth controls");
        continue;
      }
      expect(std::isfinite(now[c]) && now[c] >= 0.0f && now[c] <= 1.0f, "speech weights are in [0, 1]");
      if (k > 0)
        expect(std::fabs(now[c] - prev[c]) <= mien::eca::Speech::kMaxSpeed * dt + 1e-4f,
               "speech moves a control at most kMaxSpeed per second");
      prev[c] = now[c];
    }
  }
  std::fill(now.begin(), now.end(), -1.0f);
  speech.mouth(speech.duration() + 0.01f, now);
  for (std::size_t c : speech.mouth_controls()) expect(now[c] == 0.0f, "the mouth is at rest after speech");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  speak(text);
  std::vector<mien::eca::BmlBlock> blocks;
  try {
    mien::eca::BmlOptions options;
    options.scene.targets = {{"camera", 0.0f, 0.0f}, {"door", 30.0f, -10.0f}};
    blocks = mien::eca::parse_bml(text, "fuzz.bml", options);
  } catch (const mien::eca::BmlError& e) {
    expect_one_line(e.what(), "parse_bml");
    expect(std::strncmp(e.what(), "fuzz.bml:", 9) == 0, "a BML error names the source");
    expect(e.line >= 1, "a BML error has a line");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: parse_bml threw something other than BmlError: %s\n", e.what());
    __builtin_trap();
  }
  expect(!blocks.empty(), "a parsed document has a block");
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    check_block(blocks[i]);
    if (i < 4) play(blocks[i]);  // the first few: playing costs more than parsing
  }
  return 0;
}
