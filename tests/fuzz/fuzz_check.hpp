// tests/fuzz/fuzz_check.hpp — what every fuzz target asserts: a broken promise traps (so
// libFuzzer records the input as a crash), and a refusal is one non-empty line.
#pragma once

#include <cmath>
#include <cstdio>
#include <span>
#include <string_view>

namespace mien::fuzz {

// Traps with a short note on stderr; libFuzzer then saves the input as crash-<sha1>.
[[noreturn]] inline void broken(const char* promise) {
  std::fprintf(stderr, "fuzz: broken promise: %s\n", promise);
  __builtin_trap();
}

inline void expect(bool ok, const char* promise) {
  if (!ok) broken(promise);
}

// A refusal's message: non-empty, one line (no newline, no carriage return).
inline void expect_one_line(std::string_view message, const char* what) {
  if (message.empty() || message.find_first_of("\r\n") != std::string_view::npos) {
    std::fprintf(stderr, "fuzz: %s gave a message that is not one line: [%.*s]\n", what,
                 static_cast<int>(message.size()), message.data());
    __builtin_trap();
  }
}

// Every weight finite and in [0, 1].
inline void expect_unit_weights(std::span<const float> w, const char* what) {
  for (float x : w)
    if (!std::isfinite(x) || x < 0.0f || x > 1.0f) {
      std::fprintf(stderr, "fuzz: %s gave weight %g\n", what, static_cast<double>(x));
      __builtin_trap();
    }
}

// Reads fuzz bytes front to back; past the end every read gives 0.
class Bytes {
 public:
  Bytes(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  unsigned char byte() { return at_ < size_ ? data_[at_++] : 0; }
  float unit() { return static_cast<float>(byte()) / 255.0f; }  // in [0, 1]
  std::span<const unsigned char> rest() const { return {data_ + at_, size_ - at_}; }

 private:
  const unsigned char* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace mien::fuzz
