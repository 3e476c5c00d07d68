// samples/minimal_game/main.cpp — the smallest game loop on mien's runtime, to copy:
// load a bank file into an aligned buffer, open it, make one Expresser with the living
// face on, and step it at a fixed 60 Hz for four seconds: anger from the start,
// happiness from halfway. Every few frames it prints the time, the emotion shown and a
// few control weights by name. Links mien::runtime only. README.md walks through it.
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/mien.hpp"

namespace {

// The whole file in 8-byte-aligned memory (what Bank::open needs; a pak or mmap works
// the same). Returns false with a one-line message in `error`.
bool read_aligned(const char* path, std::vector<std::uint64_t>& blob, std::size_t& size, std::string& error) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) {
    error = std::string(path) + ": cannot open (" + std::strerror(errno) + ")";
    return false;
  }
  size = static_cast<std::size_t>(in.tellg());
  blob.assign((size + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t), 0);
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(blob.data()), static_cast<std::streamsize>(size))) {
    error = std::string(path) + ": read failed";
    return false;
  }
  return true;
}

// The controls this sample prints: brow lowerer (anger), lip corner puller and cheek
// raiser (happiness), upper lid raiser, eyes closed (blinks).
constexpr const char* kShown[] = {"AU4", "AU12", "AU6", "AU5", "AU43"};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mien-minimal-game BANK.mienbank\n");
    return 2;
  }

  // --- set-up, once -----------------------------------------------------------------
  std::vector<std::uint64_t> blob;  // must outlive the Bank: the Bank reads it in place
  std::size_t size = 0;
  std::string error;
  if (!read_aligned(argv[1], blob, size, error)) {
    std::fprintf(stderr, "mien-minimal-game: %s\n", error.c_str());
    return 1;
  }
  auto bank = mien::Bank::open(blob.data(), size);  // verified once, zero-copy
  if (!bank) {
    std::fprintf(stderr, "mien-minimal-game: %s: %.*s\n", argv[1], static_cast<int>(bank.error().what().size()),
                 bank.error().what().data());
    return 1;
  }
  std::printf("bank %s: %zu controls, %zu variants\n", argv[1], bank->control_count(), bank->total_variants());

  int shown[sizeof kShown / sizeof kShown[0]];
  for (std::size_t i = 0; i < std::size(kShown); ++i) shown[i] = bank->find_control(kShown[i]);  // -1: absent

  mien::ExpresserOptions options;
  options.seed = 42;                      // this agent's seed: same seed, same face
  options.after_play = mien::AfterPlay::Hold;
  options.liveliness.enabled = true;      // blinks, glances, breathing
  auto face = mien::LayeredExpresser::create(bank.value(), options);
  if (!face) {
    std::fprintf(stderr, "mien-minimal-game: %.*s\n", static_cast<int>(face.error().what().size()),
                 face.error().what().data());
    return 1;
  }

  // Game code asks for an emotion; the result says which variant plays, or why none.
  auto express = [&](mien::Emotion e, float intensity) {
    const mien::ExpressResult r = face->express(e, intensity);
    const std::string_view name = mien::name_of(e);
    if (r.status == mien::ExpressStatus::NoVariant) {
      std::printf("express %.*s %.2f -> the bank has no variant: the face relaxes\n", static_cast<int>(name.size()),
                  name.data(), double(intensity));
      return;
    }
    const mien::VariantView v = bank->variant(r.emotion, static_cast<std::size_t>(r.variant));
    std::printf("express %.*s %.2f -> variant %d (%.*s)\n", static_cast<int>(name.size()), name.data(),
                double(intensity), r.variant, static_cast<int>(v.id.size()), v.id.data());
  };

  // --- the game loop: fixed 60 Hz steps for 4 s -------------------------------------
  constexpr int kHz = 60, kFrames = 4 * kHz;
  constexpr float kDt = 1.0f / kHz;
  express(mien::Emotion::Anger, 0.8f);
  for (int frame = 1; frame <= kFrames; ++frame) {
    if (frame == kFrames / 2) express(mien::Emotion::Happiness, 0.7f);
    face->update(kDt);                                   // no allocation, no I/O
    const std::span<const float> w = face->weights();   // one weight per bank control
    if (frame % 15 != 0) continue;                       // print four times a second
    const std::string_view e = mien::name_of(face->emotion());
    std::printf("%5.2f s  %-9.*s", double(frame) * double(kDt), static_cast<int>(e.size()), e.data());
    for (std::size_t i = 0; i < std::size(kShown); ++i)
      if (shown[i] >= 0) std::printf(" %s=%.3f", kShown[i], double(w[static_cast<std::size_t>(shown[i])]));
    std::printf("  blinks %u\n", face->liveliness().blinks);
  }
  return 0;
}
