// writer.cpp — BankSpec <-> blob, and files. The blob is finished in two passes: the
// builder writes byte_size and checksum as zero placeholders (forced present), then
// both are patched in place: byte_size first, then the CRC-32 over the buffer with
// the checksum field taken as zero (what mien::Bank::open recomputes).
#include "mien/bank/writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include "mien/bank.hpp"
#include "mien/checksum.hpp"
#include "mien/facs.hpp"
#include "mien/limits.hpp"
#include "mien/schema/bank_generated.h"
#include "mien/tools/write_file.hpp"

namespace mien::bank {
namespace {

std::string emotion_label(Emotion e) { return std::string(name_of(e)); }

void validate(const BankSpec& spec) {
  if (spec.controls.empty()) throw BankError("bank has no controls");
  if (spec.controls.size() > kMaxControls)
    throw BankError("bank has " + std::to_string(spec.controls.size()) + " controls; at most " +
                    std::to_string(kMaxControls) + " are allowed");
  std::set<std::string> names;
  for (const auto& c : spec.controls) {
    if (c.empty()) throw BankError("a control has an empty name");
    for (const char ch : c)  // as Bank::open refuses them
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
        throw BankError("control " + std::to_string(&c - spec.controls.data()) + "'s name holds a control character");
    if (!names.insert(c).second) throw BankError("control '" + c + "' appears twice");
  }
  if (!(spec.timing.fps >= 1.0f && spec.timing.fps <= 1000.0f)) throw BankError("timing fps must be in [1, 1000]");
  if (spec.timing.frames_per_key == 0 || spec.timing.frames_per_key > kMaxFramesPerKey)
    throw BankError("timing frames_per_key must be in [1, " + std::to_string(kMaxFramesPerKey) + "]");
  if (spec.timing.hold_frames > kMaxHoldFrames)
    throw BankError("timing hold_frames must be at most " + std::to_string(kMaxHoldFrames));
  if (float(spec.timing.frames_per_key) / spec.timing.fps > kMaxKeySeconds)
    throw BankError("timing: frames_per_key / fps must be at most " + std::to_string(int(kMaxKeySeconds)) + " s");
  if (float(spec.timing.hold_frames) / spec.timing.fps > kMaxHoldSeconds)
    throw BankError("timing: hold_frames / fps must be at most " + std::to_string(int(kMaxHoldSeconds)) + " s");
  std::set<std::string> ids;
  for (const auto& [emotion, variants] : spec.emotions) {
    const std::string en = emotion_label(emotion);
    if (emotion == Emotion::Neutral || index_of(emotion) >= kEmotionCount)
      throw BankError("variants must belong to one of the six basic emotions, not '" + en + "'");
    if (variants.empty()) throw BankError("emotion '" + en + "' is listed with no variants");
    if (variants.size() > kMaxVariantsPerEmotion)
      throw BankError("emotion '" + en + "' has more than " + std::to_string(kMaxVariantsPerEmotion) + " variants");
    for (const auto& v : variants) {
      const std::string where = en + " variant '" + v.id + "'";
      if (v.id.empty()) throw BankError("an " + en + " variant has no id");
      if (!ids.insert(v.id).second) throw BankError("variant id '" + v.id + "' is used twice");
      if (v.keyframes.empty() || v.keyframes.size() > kMaxKeys)
        throw BankError(where + " has " + std::to_string(v.keyframes.size()) + " keyframes (1.." +
                        std::to_string(kMaxKeys) + " allowed)");
      for (std::size_t k = 0; k < v.keyframes.size(); ++k) {
        if (v.keyframes[k].size() != spec.controls.size())
          throw BankError(where + " keyframe " + std::to_string(k) + " has " +
                          std::to_string(v.keyframes[k].size()) + " weights, expected " +
                          std::to_string(spec.controls.size()));
        for (float w : v.keyframes[k])
          if (!std::isfinite(w) || w < -1e-3f || w > 1.0f + 1e-3f)
            throw BankError(where + " keyframe " + std::to_string(k) + " has weight " + std::to_string(w) +
                            " outside [0,1]");
      }
      if (!(v.natural_intensity > 0.0f && v.natural_intensity <= 1.0f))
        throw BankError(where + " natural intensity must be in (0,1]");
      if (!std::isfinite(v.rating) || (v.rating != 0.0f && (v.rating < 1.0f || v.rating > 10.0f)))
        throw BankError(where + " rating must be 0 (unrated) or 1..10");
      if (!std::isfinite(v.surrogate_score)) throw BankError(where + " surrogate score is not finite");
    }
  }
}

}  // namespace

std::uint16_t quantize(float w) {
  const float c = w < 0.0f ? 0.0f : (w > 1.0f ? 1.0f : w);
  return static_cast<std::uint16_t>(std::lround(c * 65535.0f));
}

float dequantize(std::uint16_t q) { return static_cast<float>(q) * (1.0f / 65535.0f); }

std::vector<std::string> default_controls() {
  std::vector<std::string> out;
  for (const auto& c : facs::kDefaultControls) out.emplace_back(c.code);
  return out;
}

std::vector<std::uint8_t> write_bank(const BankSpec& spec) {
  validate(spec);
  flatbuffers::FlatBufferBuilder fbb(4096);
  std::vector<flatbuffers::Offset<flatbuffers::String>> control_names;
  for (const auto& c : spec.controls) control_names.push_back(fbb.CreateString(c));
  const auto controls = fbb.CreateVector(control_names);
  std::vector<flatbuffers::Offset<fb::EmotionVariants>> emotions;
  for (const auto& [emotion, variants] : spec.emotions) {
    std::vector<flatbuffers::Offset<fb::Variant>> vs;
    for (const auto& v : variants) {
      std::vector<std::uint16_t> q;
      q.reserve(v.keyframes.size() * spec.controls.size());
      for (const auto& key : v.keyframes)
        for (float w : key) q.push_back(quantize(w));
      const auto& p = v.provenance;
      const auto prov = fb::CreateProvenanceDirect(fbb, p.strategy.c_str(), p.manual, p.parameters_json.c_str(),
                                                   p.seed, p.generation, p.run_id.c_str(), p.rater.c_str(),
                                                   p.created_unix);
      vs.push_back(fb::CreateVariantDirect(fbb, v.id.c_str(), static_cast<std::uint16_t>(v.keyframes.size()), &q,
                                           v.natural_intensity, v.rating, v.surrogate_score, prov));
    }
    emotions.push_back(fb::CreateEmotionVariantsDirect(fbb, static_cast<fb::Emotion>(emotion), &vs));
  }
  const auto emotions_vec = fbb.CreateVector(emotions);
  const auto name = fbb.CreateString(spec.name);
  const fb::Timing timing(spec.timing.fps, spec.timing.frames_per_key, spec.timing.hold_frames);
  fb::BankBuilder bb(fbb);
  bb.add_format_version(kBankFormatVersion);
  bb.add_name(name);
  bb.add_controls(controls);
  bb.add_timing(&timing);
  bb.add_emotions(emotions_vec);
  fbb.ForceDefaults(true);  // the two placeholders must exist to be patched
  bb.add_byte_size(0);
  bb.add_checksum(0);
  fbb.ForceDefaults(false);
  fbb.Finish(bb.Finish(), fb::BankIdentifier());

  std::vector<std::uint8_t> out(fbb.GetBufferPointer(), fbb.GetBufferPointer() + fbb.GetSize());
  seal(out);
  return out;
}

void seal(std::span<std::uint8_t> blob) {
  flatbuffers::Verifier verifier(blob.data(), blob.size());
  if (blob.size() < 8 || !fb::BankBufferHasIdentifier(blob.data()) || !fb::VerifyBankBuffer(verifier))
    throw BankError("seal: not a well-formed bank buffer");
  fb::Bank* root = fb::GetMutableBank(blob.data());
  const auto* table = reinterpret_cast<const flatbuffers::Table*>(root);
  // mutate_* also "succeeds" on an absent field holding its default: require presence.
  if (!table->GetAddressOf(fb::Bank::VT_BYTE_SIZE) || !table->GetAddressOf(fb::Bank::VT_CHECKSUM))
    throw BankError("seal: the bank has no byte_size/checksum fields to patch");
  root->mutate_byte_size(static_cast<std::uint32_t>(blob.size()));
  root->mutate_checksum(0);
  const auto* bytes = reinterpret_cast<const std::byte*>(blob.data());
  const auto* field = reinterpret_cast<const std::byte*>(table->GetAddressOf(fb::Bank::VT_CHECKSUM));
  const std::size_t at = static_cast<std::size_t>(field - bytes);
  if (at + 4 > blob.size()) throw BankError("seal: checksum field out of range");
  const std::byte zeros[4] = {};
  std::uint32_t crc = crc32({bytes, at});
  crc = crc32({zeros, 4}, crc);
  crc = crc32({bytes + at + 4, blob.size() - at - 4}, crc);
  root->mutate_checksum(crc);
}

BankSpec read_bank(std::span<const std::uint8_t> blob, const std::string& what) {
  std::vector<std::uint8_t> aligned(blob.begin(), blob.end());
  const auto opened = mien::Bank::open(aligned.data(), aligned.size());
  if (!opened) throw BankError(what + ": " + std::string(opened.error().what()));
  const mien::Bank& b = opened.value();
  BankSpec spec;
  spec.name = std::string(b.name());
  for (std::size_t i = 0; i < b.control_count(); ++i) spec.controls.emplace_back(b.control(i));
  spec.timing = TimingSpec{b.timing().fps, b.timing().frames_per_key, b.timing().hold_frames};
  const std::size_t C = b.control_count();
  for (Emotion e : kBasicEmotions) {
    for (std::size_t i = 0; i < b.variant_count(e); ++i) {
      const VariantView v = b.variant(e, i);
      VariantSpec vs;
      vs.id = std::string(v.id);
      for (std::size_t k = 0; k < v.key_count; ++k) {
        std::vector<float> key(C);
        for (std::size_t c = 0; c < C; ++c) key[c] = v.weight(k, c, C);
        vs.keyframes.push_back(std::move(key));
      }
      vs.natural_intensity = v.natural_intensity;
      vs.rating = v.rating;
      vs.surrogate_score = v.surrogate_score;
      const auto& p = v.provenance;
      vs.provenance = ProvenanceSpec{std::string(p.strategy), p.manual, std::string(p.parameters), p.seed,
                                     p.generation, std::string(p.run_id), std::string(p.rater), p.created_unix};
      spec.emotions[e].push_back(std::move(vs));
    }
  }
  return spec;
}

std::vector<std::uint8_t> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BankError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw BankError(path.string() + ": read error");
  return bytes;
}

void save_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
  try {
    write_file_atomic(path, bytes.data(), bytes.size());  // mien/tools/write_file.hpp
  } catch (const FileWriteError& e) {
    throw BankError(e.what());
  }
}

BankSpec load_bank(const std::filesystem::path& path) {
  const auto bytes = read_file(path);
  return read_bank(bytes, path.string());
}

void save_bank(const std::filesystem::path& path, const BankSpec& spec) {
  const auto bytes = write_bank(spec);
  save_file_atomic(path, bytes);
}

}  // namespace mien::bank
