// tests/capi/reference.cpp — the C++ API doing what samples/minimal_c does through the
// C API (main.c, mien_ctypes.py): express anger three times, print the weights after
// each second. The capi.* tests require the three outputs to be identical text.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "mien/mien.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: mien_capi_reference BANK.mienbank [SEED]\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), {}};
  if (!in.good() && !in.eof()) return 1;
  std::vector<std::uint64_t> aligned((bytes.size() + 7) / 8);  // 8-byte aligned copy
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(aligned.data()));
  auto bank = mien::Bank::open(aligned.data(), bytes.size());
  if (!bank) {
    std::fprintf(stderr, "reference: %s\n", bank.error().message);
    return 1;
  }
  mien::ExpresserOptions options;
  options.seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 7u;
  auto face = mien::Expresser::create(bank.value(), options);
  if (!face) return 1;
  const std::size_t count = bank->control_count();
  std::printf("mien %s (ABI %d): %zu controls, %zu anger variants, seed %llu\n", MIEN_VERSION_STRING, MIEN_ABI_VERSION, count,
              bank->variant_count(mien::Emotion::Anger), static_cast<unsigned long long>(options.seed));
  for (int take = 1; take <= 3; ++take) {
    const mien::ExpressResult r = face->express(mien::Emotion::Anger, 0.8f);
    for (int frame = 0; frame < 60; ++frame) face->update(1.0f / 60.0f);
    std::printf("anger #%d: variant %d\n", take, r.variant);
    for (std::size_t c = 0; c < count; ++c) {
      const auto name = bank->control(c);
      std::printf("  %.*s %.9g\n", static_cast<int>(name.size()), name.data(), static_cast<double>(face->weights()[c]));
    }
  }
  return 0;
}
