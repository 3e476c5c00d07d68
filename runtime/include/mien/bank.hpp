// mien/bank.hpp — a variant bank opened zero-copy: the blob stays the caller's, the
// Bank is a small immutable handle onto it, verified once when opened (FlatBuffers
// structure, file identifier, checksum, format version, bank rules). Safe to share
// between any number of agents and threads; it must not outlive the blob.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "mien/emotion.hpp"
#include "mien/limits.hpp"
#include "mien/result.hpp"

namespace mien {

// The format version this runtime reads (schemas/bank.fbs `format_version`).
inline constexpr std::uint32_t kBankFormatVersion = 1;

struct Timing {
  float fps = 24.0f;
  std::uint16_t frames_per_key = 4;
  std::uint16_t hold_frames = 8;

  float key_seconds() const noexcept { return static_cast<float>(frames_per_key) / fps; }
  float hold_seconds() const noexcept { return static_cast<float>(hold_frames) / fps; }
};

struct Provenance {
  std::string_view strategy;    // "seed", "mien", "manual", "prototype", ...
  bool manual = false;
  std::string_view parameters;  // JSON object text
  std::uint64_t seed = 0;
  std::uint32_t generation = 0;
  std::string_view run_id;
  std::string_view rater;
  std::int64_t created_unix = 0;
};

// One variant, as stored. `keys` points into the blob: key k's quantised weight of
// control c is keys[k * control_count + c], weight = value / 65535.
struct VariantView {
  std::string_view id;
  const std::uint16_t* keys = nullptr;
  std::uint16_t key_count = 0;
  float natural_intensity = 1.0f;
  float rating = 0.0f;           // 1..10, 0 = unrated
  float surrogate_score = -1.0f; // < 0 = not scored
  Provenance provenance;

  float weight(std::size_t key, std::size_t control, std::size_t control_count) const noexcept {
    return static_cast<float>(keys[key * control_count + control]) * (1.0f / 65535.0f);
  }
};

class Bank {
 public:
  Bank() = default;  // an empty handle: no controls, no variants

  // Verifies and opens `blob`, which must stay alive and unchanged while the Bank is
  // used. Never crashes on bad input: empty, truncated, foreign, corrupt or altered
  // blobs give an Error saying what is wrong.
  static Result<Bank> open(std::span<const std::byte> blob) noexcept;
  static Result<Bank> open(const void* data, std::size_t size) noexcept;

  std::uint32_t format_version() const noexcept { return version_; }
  std::string_view name() const noexcept;
  std::size_t control_count() const noexcept { return control_count_; }
  std::string_view control(std::size_t i) const noexcept;  // "" when out of range
  int find_control(std::string_view name) const noexcept;  // exact match, or -1
  const Timing& timing() const noexcept { return timing_; }

  std::size_t variant_count(Emotion e) const noexcept;
  std::size_t total_variants() const noexcept;
  // Precondition: i < variant_count(e); otherwise an empty view.
  VariantView variant(Emotion e, std::size_t i) const noexcept;

  std::span<const std::byte> blob() const noexcept { return {data_, size_}; }

 private:
  const std::byte* data_ = nullptr;
  std::size_t size_ = 0;
  const void* root_ = nullptr;                         // const fb::Bank*
  std::array<const void*, kEmotionCount> emotions_{};  // const fb::EmotionVariants* or null
  std::uint32_t version_ = 0;
  std::uint16_t control_count_ = 0;
  Timing timing_{};
};

}  // namespace mien
