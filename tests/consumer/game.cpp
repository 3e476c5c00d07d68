// tests/consumer/game.cpp — what a game does with the runtime: load a bank (its own
// I/O), open it, drive one agent for a second, print the strongest weight.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "mien/mien.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::uint64_t> aligned(raw.size() / 8 + 1);
  std::copy(raw.begin(), raw.end(), reinterpret_cast<char*>(aligned.data()));
  const auto bank = mien::Bank::open(aligned.data(), raw.size());
  if (!bank) {
    std::fprintf(stderr, "%s: %s\n", argv[1], bank.error().message);
    return 1;
  }
  auto face = mien::Expresser::create(bank.value()).value();
  face.express(mien::Emotion::Anger, 0.9f);
  for (int f = 0; f < 60; ++f) face.update(1.0f / 60.0f);
  std::size_t best = 0;
  for (std::size_t c = 0; c < face.weights().size(); ++c)
    if (face.weights()[c] > face.weights()[best]) best = c;
  const auto name = bank.value().control(best);
  std::printf("anger: strongest %.*s=%.2f\n", static_cast<int>(name.size()), name.data(),
              double(face.weights()[best]));
  return 0;
}
