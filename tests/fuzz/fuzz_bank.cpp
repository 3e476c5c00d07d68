// tests/fuzz/fuzz_bank.cpp — libFuzzer target for what a game runs on a bank it was
// handed: Bank::open, then every variant through sample_preview, Expressers playing each
// emotion (update and update_all), a RigMap built on the bank's controls and applied,
// and the CPU deformer driven by the mapped weights. Input: an 8-byte header (options,
// intensity, time steps) then the blob; header bit 0 re-seals the blob first (size and
// CRC-32 patched, as the bank writer does) so mutations get past the checksum.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "fuzz_check.hpp"
#include "mien/bank.hpp"
#include "mien/bank/writer.hpp"
#include "mien/deformer.hpp"
#include "mien/expresser.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"

namespace {

using mien::fuzz::expect;
using mien::fuzz::expect_one_line;
using mien::fuzz::expect_unit_weights;

constexpr std::size_t kHeader = 8;
constexpr std::size_t kVertices = 4;

// Rig target names the fuzzed controls are matched against: ARKit spellings in both
// side conventions, a prefixed name, FACS codes and a composite.
constexpr std::array<std::string_view, 12> kRigNames = {
    "browDownLeft", "browDown_R", "jawOpen", "mouthSmile_L", "mouthSmileRight", "eyeBlinkLeft",
    "cheekPuff", "blendShape1.mouthFunnel", "AU12", "AU1", "Happiness", "eyeLookUp.L"};

void check_refusal(const mien::Error& e, const char* what) {
  expect_one_line(e.what(), what);
  const auto code = static_cast<int>(e.code);
  expect(code >= static_cast<int>(mien::Errc::Empty) && code <= static_cast<int>(mien::Errc::InvalidArgument),
         "an error code is one of Errc's");
  expect(!mien::errc_name(e.code).empty(), "every error code has a name");
}

void check_variants(const mien::Bank& bank, float t_unit) {
  const std::size_t n = bank.control_count();
  std::vector<float> keys;
  std::array<float, mien::kMaxControls> out{};
  const mien::Timing t = bank.timing();
  expect(t.frames_per_key >= 1 && t.frames_per_key <= mien::kMaxFramesPerKey && t.hold_frames <= mien::kMaxHoldFrames &&
             t.key_seconds() <= mien::kMaxKeySeconds && t.hold_seconds() <= mien::kMaxHoldSeconds,
         "an opened bank's timing is within the bounds of limits.hpp");
  for (mien::Emotion e : mien::kAllEmotions) {
    const std::size_t count = bank.variant_count(e);
    expect(e != mien::Emotion::Neutral || count == 0, "an opened bank has no Neutral variants");
    for (std::size_t i = 0; i < count && i < 8; ++i) {
      const mien::VariantView v = bank.variant(e, i);
      expect(v.key_count >= 1 && v.key_count <= mien::kMaxKeys, "an opened bank's variants have 1..64 keys");
      expect(v.natural_intensity > 0.0f && v.natural_intensity <= 1.0f, "natural intensity in (0, 1]");
      expect(v.rating == 0.0f || (v.rating >= 1.0f && v.rating <= 10.0f), "a rating is 0 or 1..10");
      expect(std::isfinite(v.surrogate_score), "a surrogate score is finite");
      keys.resize(static_cast<std::size_t>(v.key_count) * n);
      for (std::size_t k = 0; k < v.key_count; ++k)
        for (std::size_t c = 0; c < n; ++c) keys[k * n + c] = v.weight(k, c, n);
      const float cycle = mien::preview_cycle_seconds(v.key_count, bank.timing());
      expect(std::isfinite(cycle) && cycle > 0.0f, "a preview cycle is finite and positive");
      for (float t : {0.0f, t_unit * cycle, 0.5f * cycle, cycle, 3.7f * cycle + t_unit}) {
        for (bool loop : {true, false}) {
          mien::sample_preview(keys, v.key_count, n, bank.timing(), t, loop, {out.data(), n});
          expect_unit_weights({out.data(), n}, "sample_preview");
        }
      }
    }
  }
}

void play(const mien::Bank& bank, mien::fuzz::Bytes& in, std::span<float> last_weights) {
  mien::ExpresserOptions options;
  const unsigned char flags = in.byte();
  options.seed = flags;
  options.after_play = static_cast<mien::AfterPlay>((flags >> 1) % 3);
  options.transition_seconds = (flags & 0x8) ? 0.0f : 0.25f;
  auto made = mien::Expresser::create(bank, options);
  if (!made) {
    check_refusal(made.error(), "Expresser::create");
    return;
  }
  std::array<mien::Expresser, 2> agents = {made.value(), made.value()};
  const float intensity = in.unit() * 1.2f - 0.1f;  // a little outside [0, 1] too
  const float dt = 0.001f + in.unit() * 0.2f;
  const int steps = 1 + in.byte() % 48;
  for (mien::Emotion e : mien::kAllEmotions) {
    const auto r = agents[0].express(e, intensity);
    expect(r.status != mien::ExpressStatus::NoVariant || bank.variant_count(e) == 0 ||
               e == mien::Emotion::Neutral,
           "NoVariant only for an emotion the bank lacks");
    agents[1].express(e, 1.0f - intensity);
    for (int s = 0; s < steps; ++s) {
      agents[0].update(dt);
      expect(agents[0].weights().size() == bank.control_count(), "one weight per control");
      expect_unit_weights(agents[0].weights(), "Expresser::update");
      mien::update_all(agents, dt * 0.5f);
      expect_unit_weights(agents[1].weights(), "update_all");
    }
  }
  std::copy(agents[0].weights().begin(), agents[0].weights().end(), last_weights.begin());
}

void map_and_deform(const mien::Bank& bank, std::span<const float> control_weights) {
  std::vector<std::string_view> names(kRigNames.begin(), kRigNames.end());
  for (std::size_t c = 0; c < bank.control_count(); ++c) names.push_back(bank.control(c));
  auto built = mien::RigMap::build(bank, names);
  if (!built) {
    check_refusal(built.error(), "RigMap::build");
    return;
  }
  const mien::RigMap& map = built.value();
  expect(map.control_count() == bank.control_count() && map.target_count() == names.size(),
         "a RigMap has the bank's controls and the rig's targets");
  for (const auto& entry : map.entries())
    expect(entry.control < map.control_count() && entry.target < map.target_count() &&
               std::isfinite(entry.weight),
           "RigMap entries are in range and finite");
  std::vector<float> target_weights(names.size(), -1.0f);
  map.apply(control_weights, target_weights);
  expect_unit_weights(target_weights, "RigMap::apply");

  // A 4-vertex mesh; target t moves vertex t % 4 by one unit along x.
  const std::array<glm::vec3, kVertices> base = {glm::vec3(0), glm::vec3(1), glm::vec3(2), glm::vec3(3)};
  std::vector<std::uint32_t> indices(names.size());
  std::vector<glm::vec3> deltas(names.size(), glm::vec3(1, 0, 0));
  std::vector<mien::MorphTargetView> views(names.size());
  for (std::size_t t = 0; t < names.size(); ++t) {
    indices[t] = static_cast<std::uint32_t>(t % kVertices);
    views[t].indices = {&indices[t], 1};
    views[t].position_deltas = {&deltas[t], 1};
  }
  expect(mien::validate_morph_targets(views, kVertices).ok(), "in-range targets validate");
  std::array<glm::vec3, kVertices> out{};
  mien::DeformJob job;
  job.base_positions = base;
  job.targets = views;
  job.weights = target_weights;
  job.out_positions = out;
  expect(mien::deform(job).ok(), "a consistent deform job succeeds");
  for (std::size_t v = 0; v < kVertices; ++v) {
    expect(std::isfinite(out[v].x) && out[v].x >= base[v].x, "deformed positions are finite");
    expect(out[v].x <= base[v].x + static_cast<float>(names.size()), "deltas scale by weights <= 1");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const unsigned char* data, std::size_t size) {
  if (size < kHeader) return 0;
  mien::fuzz::Bytes header(data, kHeader);
  const bool reseal = header.byte() & 1;
  std::vector<std::uint8_t> bytes(data + kHeader, data + size);
  if (reseal) {
    try {
      mien::bank::seal(bytes);
    } catch (const mien::bank::BankError& e) {
      expect_one_line(e.what(), "bank::seal");
    }
  }
  // Bank::open wants 8-byte alignment: copy into words.
  std::vector<std::uint64_t> words((bytes.size() + 7) / 8 + 1, 0);
  if (!bytes.empty()) std::memcpy(words.data(), bytes.data(), bytes.size());
  const auto opened = mien::Bank::open(words.data(), bytes.size());
  if (!opened) {
    check_refusal(opened.error(), "Bank::open");
    return 0;
  }
  const mien::Bank& bank = opened.value();
  expect(bank.control_count() <= mien::kMaxControls, "at most 64 controls");
  check_variants(bank, header.unit());
  std::array<float, mien::kMaxControls> weights{};
  play(bank, header, weights);
  map_and_deform(bank, {weights.data(), bank.control_count()});
  return 0;
}
