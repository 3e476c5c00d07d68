// bank.cpp — opening a bank: size and identifier checks, FlatBuffers verification,
// the CRC-32 integrity check, then the bank rules a reader relies on. After open()
// every accessor may trust the buffer.
#include "mien/bank.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "mien/checksum.hpp"
#include "mien/schema/bank_generated.h"

namespace mien {
namespace {

static_assert(std::endian::native == std::endian::little,
              "mien reads quantised keyframes in place; big-endian hosts are not supported");
static_assert(static_cast<int>(fb::Emotion::Disgust) == static_cast<int>(Emotion::Disgust));
static_assert(static_cast<int>(fb::Emotion::MAX) + 1 == static_cast<int>(kEmotionCount));

constexpr std::size_t kHeaderBytes = 8;  // root offset + file identifier

const fb::Bank* root_of(const void* p) { return static_cast<const fb::Bank*>(p); }
const fb::EmotionVariants* emo_of(const void* p) { return static_cast<const fb::EmotionVariants*>(p); }

std::uint32_t read_u32(const std::byte* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Reads the root table's byte_size field by hand, with every read bounds-checked, so
// a truncated blob can be told from a damaged one before the verifier runs.
// Returns 0 when the field cannot be located inside the blob.
std::uint64_t declared_size(const std::byte* data, std::size_t size) {
  const std::uint32_t root = read_u32(data);
  if (root < kHeaderBytes || std::uint64_t{root} + 4 > size) return 0;
  std::int32_t soff;
  std::memcpy(&soff, data + root, sizeof soff);
  const std::int64_t vt = std::int64_t{root} - soff;
  if (vt < 0 || vt + 4 > static_cast<std::int64_t>(size)) return 0;
  std::uint16_t vt_size;
  std::memcpy(&vt_size, data + vt, sizeof vt_size);
  const std::int64_t slot = fb::Bank::VT_BYTE_SIZE;
  if (slot + 2 > vt_size || vt + slot + 2 > static_cast<std::int64_t>(size)) return 0;
  std::uint16_t field;
  std::memcpy(&field, data + vt + slot, sizeof field);
  if (field == 0 || std::uint64_t{root} + field + 4 > size) return 0;
  return read_u32(data + root + field);
}

Status check_rules(const fb::Bank& b) {
  const auto* controls = b.controls();
  if (!controls || controls->size() == 0) return make_error(Errc::Invalid, "bank has no controls");
  if (controls->size() > kMaxControls)
    return make_error(Errc::CapacityExceeded, "bank has %u controls; the runtime holds at most %zu",
                      controls->size(), kMaxControls);
  for (flatbuffers::uoffset_t i = 0; i < controls->size(); ++i) {
    const auto* n = controls->Get(i);
    if (n->size() == 0) return make_error(Errc::Invalid, "control %u has an empty name", i);
    // A name is matched against rig targets and quoted in messages: no control characters
    // (a line break would split a message, a NUL end it early).
    for (const char ch : n->string_view())
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
        return make_error(Errc::Invalid, "control %u's name holds a control character (byte 0x%02x)", i,
                          static_cast<unsigned>(static_cast<unsigned char>(ch)));
    for (flatbuffers::uoffset_t j = 0; j < i; ++j)
      if (n->string_view() == controls->Get(j)->string_view())
        return make_error(Errc::Invalid, "control '%s' appears twice", n->c_str());
  }
  const auto* timing = b.timing();
  if (!timing) return make_error(Errc::Invalid, "bank has no timing");
  if (!std::isfinite(timing->fps()) || timing->fps() < 1.0f || timing->fps() > 1000.0f)
    return make_error(Errc::Invalid, "timing fps %g is not in [1, 1000]", double(timing->fps()));
  if (timing->frames_per_key() == 0 || timing->frames_per_key() > kMaxFramesPerKey)
    return make_error(Errc::Invalid, "timing frames_per_key %u is not in [1, %u]", unsigned(timing->frames_per_key()),
                      kMaxFramesPerKey);
  if (timing->hold_frames() > kMaxHoldFrames)
    return make_error(Errc::Invalid, "timing hold_frames %u is more than %u", unsigned(timing->hold_frames()),
                      kMaxHoldFrames);
  if (float(timing->frames_per_key()) / timing->fps() > kMaxKeySeconds)
    return make_error(Errc::Invalid, "timing: %u frames per key at %g fps is more than %g s from key to key",
                      unsigned(timing->frames_per_key()), double(timing->fps()), double(kMaxKeySeconds));
  if (float(timing->hold_frames()) / timing->fps() > kMaxHoldSeconds)
    return make_error(Errc::Invalid, "timing: a hold of %u frames at %g fps is more than %g s",
                      unsigned(timing->hold_frames()), double(timing->fps()), double(kMaxHoldSeconds));
  const auto* emotions = b.emotions();
  bool seen[kEmotionCount] = {};
  if (emotions) {
    for (const auto* ev : *emotions) {
      const auto e = static_cast<unsigned>(ev->emotion());
      if (e == 0 || e >= kEmotionCount)
        return make_error(Errc::Invalid, "emotion value %u is not one of the six basic emotions", e);
      const char* ename = name_of(static_cast<Emotion>(e)).data();
      if (seen[e]) return make_error(Errc::Invalid, "emotion '%s' is listed twice", ename);
      seen[e] = true;
      const auto* vs = ev->variants();
      if (!vs || vs->size() == 0) return make_error(Errc::Invalid, "emotion '%s' has no variants", ename);
      if (vs->size() > kMaxVariantsPerEmotion)
        return make_error(Errc::CapacityExceeded, "emotion '%s' has %u variants; at most %zu are allowed", ename,
                          vs->size(), kMaxVariantsPerEmotion);
      for (flatbuffers::uoffset_t i = 0; i < vs->size(); ++i) {
        const auto* v = vs->Get(i);
        const unsigned k = v->key_count();
        if (k == 0 || k > kMaxKeys)
          return make_error(Errc::Invalid, "%s variant %u has %u keyframes (1..%zu allowed)", ename, i, k, kMaxKeys);
        const auto* keys = v->keyframes();
        const std::size_t want = std::size_t{k} * controls->size();
        if (!keys || keys->size() != want)
          return make_error(Errc::Invalid, "%s variant %u has %u keyframe weights, expected %zu", ename, i,
                            keys ? keys->size() : 0u, want);
        const float n = v->natural_intensity();
        if (!std::isfinite(n) || n <= 0.0f || n > 1.0f)
          return make_error(Errc::Invalid, "%s variant %u natural intensity %g is not in (0,1]", ename, i, double(n));
        const float r = v->rating();
        if (!std::isfinite(r) || (r != 0.0f && (r < 1.0f || r > 10.0f)))
          return make_error(Errc::Invalid, "%s variant %u rating %g is not 0 or 1..10", ename, i, double(r));
        if (!std::isfinite(v->surrogate_score()))
          return make_error(Errc::Invalid, "%s variant %u surrogate score is not finite", ename, i);
      }
    }
  }
  return {};
}

}  // namespace

Result<Bank> Bank::open(const void* data, std::size_t size) noexcept {
  if (data == nullptr || size == 0) return make_error(Errc::Empty, "blob is empty (0 bytes)");
  if (reinterpret_cast<std::uintptr_t>(data) % 8 != 0)
    return make_error(Errc::InvalidArgument, "blob must be 8-byte aligned (it is at an odd address)");
  const auto* bytes = static_cast<const std::byte*>(data);
  if (size < kHeaderBytes)
    return make_error(Errc::Truncated, "blob is %zu bytes, shorter than any bank (header alone is %zu)", size,
                      kHeaderBytes);
  if (!flatbuffers::BufferHasIdentifier(data, fb::BankIdentifier())) {
    char id[5] = {};
    for (int i = 0; i < 4; ++i) {
      const char c = static_cast<char>(bytes[4 + i]);
      id[i] = (c >= 0x20 && c < 0x7f) ? c : '?';
    }
    return make_error(Errc::Foreign, "not a mien bank: file identifier is '%s', expected '%s'", id,
                      fb::BankIdentifier());
  }
  if (size >= FLATBUFFERS_MAX_BUFFER_SIZE)
    return make_error(Errc::CapacityExceeded, "blob is %zu bytes; banks are smaller than 2 GiB", size);
  const std::uint64_t declared = declared_size(bytes, size);
  if (declared > size)
    return make_error(Errc::Truncated, "blob is truncated: %zu bytes of the %llu the bank declares", size,
                      static_cast<unsigned long long>(declared));
  const std::size_t used = declared >= kHeaderBytes ? static_cast<std::size_t>(declared) : size;
  flatbuffers::Verifier verifier(reinterpret_cast<const std::uint8_t*>(data), used);
  if (!fb::VerifyBankBuffer(verifier)) {
    if (declared == 0)
      return make_error(Errc::Corrupt, "blob is damaged or truncated: its root table cannot be read");
    return make_error(Errc::Corrupt, "blob is damaged: FlatBuffers verification failed (an offset, size or "
                                     "alignment is out of range)");
  }
  const fb::Bank* root = fb::GetBank(data);
  const auto* crc_field = reinterpret_cast<const std::byte*>(
      reinterpret_cast<const flatbuffers::Table*>(root)->GetAddressOf(fb::Bank::VT_CHECKSUM));
  if (declared == 0 || crc_field == nullptr)
    return make_error(Errc::Corrupt, "bank has no size or checksum field (not written by a mien bank writer)");
  const std::size_t at = static_cast<std::size_t>(crc_field - bytes);
  const std::byte zeros[4] = {};
  std::uint32_t crc = crc32({bytes, at});
  crc = crc32({zeros, 4}, crc);
  crc = crc32({bytes + at + 4, used - at - 4}, crc);
  if (crc != root->checksum())
    return make_error(Errc::ChecksumMismatch,
                      "checksum mismatch: stored %08x, computed %08x (the bank was altered or damaged)",
                      root->checksum(), crc);
  if (root->format_version() != kBankFormatVersion)
    return make_error(Errc::UnsupportedVersion, "bank format version %u; this runtime reads version %u",
                      root->format_version(), kBankFormatVersion);
  if (const Status rules = check_rules(*root); !rules) return rules.error();

  Bank bank;
  bank.data_ = bytes;
  bank.size_ = used;
  bank.root_ = root;
  bank.version_ = root->format_version();
  bank.control_count_ = static_cast<std::uint16_t>(root->controls()->size());
  const auto* t = root->timing();
  bank.timing_ = Timing{t->fps(), t->frames_per_key(), t->hold_frames()};
  if (root->emotions())
    for (const auto* ev : *root->emotions()) bank.emotions_[static_cast<std::size_t>(ev->emotion())] = ev;
  return bank;
}

Result<Bank> Bank::open(std::span<const std::byte> blob) noexcept { return open(blob.data(), blob.size()); }

std::string_view Bank::name() const noexcept {
  if (!root_) return {};
  const auto* n = root_of(root_)->name();
  return n ? n->string_view() : std::string_view{};
}

std::string_view Bank::control(std::size_t i) const noexcept {
  if (!root_ || i >= control_count_) return {};
  return root_of(root_)->controls()->Get(static_cast<flatbuffers::uoffset_t>(i))->string_view();
}

int Bank::find_control(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < control_count_; ++i)
    if (control(i) == name) return static_cast<int>(i);
  return -1;
}

std::size_t Bank::variant_count(Emotion e) const noexcept {
  const auto i = index_of(e);
  if (i >= kEmotionCount || !emotions_[i]) return 0;
  return emo_of(emotions_[i])->variants()->size();
}

std::size_t Bank::total_variants() const noexcept {
  std::size_t n = 0;
  for (Emotion e : kBasicEmotions) n += variant_count(e);
  return n;
}

VariantView Bank::variant(Emotion e, std::size_t i) const noexcept {
  if (i >= variant_count(e)) return {};
  const auto* v = emo_of(emotions_[index_of(e)])->variants()->Get(static_cast<flatbuffers::uoffset_t>(i));
  VariantView out;
  if (v->id()) out.id = v->id()->string_view();
  out.keys = v->keyframes()->data();
  out.key_count = v->key_count();
  out.natural_intensity = v->natural_intensity();
  out.rating = v->rating();
  out.surrogate_score = v->surrogate_score();
  if (const auto* p = v->provenance()) {
    auto sv = [](const flatbuffers::String* s) { return s ? s->string_view() : std::string_view{}; };
    out.provenance.strategy = sv(p->strategy());
    out.provenance.manual = p->manual();
    out.provenance.parameters = sv(p->parameters());
    out.provenance.seed = p->seed();
    out.provenance.generation = p->generation();
    out.provenance.run_id = sv(p->run_id());
    out.provenance.rater = sv(p->rater());
    out.provenance.created_unix = p->created_unix();
  }
  return out;
}

}  // namespace mien
