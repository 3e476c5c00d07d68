// tests/runtime/test_banks.hpp — small banks for the runtime's tests, made with the
// bank writer, plus an aligned owning blob (Bank::open wants 8-byte alignment).
#pragma once

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "mien/bank.hpp"
#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"

namespace mien::test {

// Owns bytes at an 8-byte-aligned address.
class Blob {
 public:
  Blob() = default;
  explicit Blob(const std::vector<std::uint8_t>& bytes) : size_(bytes.size()) {
    words_.assign((bytes.size() + 7) / 8 + 1, 0);
    if (!bytes.empty()) std::memcpy(words_.data(), bytes.data(), bytes.size());
  }
  const std::byte* data() const { return reinterpret_cast<const std::byte*>(words_.data()); }
  std::byte* data() { return reinterpret_cast<std::byte*>(words_.data()); }
  std::size_t size() const { return size_; }
  void resize(std::size_t n) { size_ = n; }
  Result<Bank> open() const { return Bank::open(data(), size_); }

 private:
  std::vector<std::uint64_t> words_;
  std::size_t size_ = 0;
};

// A bank with `variants` variants of each listed emotion over `controls` controls,
// keyframes filled by f(variant, key, control).
template <class F>
bank::BankSpec make_spec(std::vector<Emotion> emotions, int variants, int keys, std::size_t controls, F f) {
  bank::BankSpec spec;
  spec.name = "test";
  spec.controls = bank::default_controls();
  spec.controls.resize(controls);
  for (Emotion e : emotions)
    for (int v = 0; v < variants; ++v) {
      bank::VariantSpec vs;
      vs.id = std::string(name_of(e)) + "-" + std::to_string(v);
      for (int k = 0; k < keys; ++k) {
        std::vector<float> key(controls);
        for (std::size_t c = 0; c < controls; ++c) key[c] = f(v, k, c);
        vs.keyframes.push_back(key);
      }
      spec.emotions[e].push_back(vs);
    }
  return spec;
}

inline Blob prototype_blob(std::uint64_t seed = 7, int variants = 4) {
  bank::PrototypeOptions o;
  o.seed = seed;
  o.variants_per_emotion = variants;
  return Blob(bank::write_bank(bank::prototype_bank(o)));
}

}  // namespace mien::test
