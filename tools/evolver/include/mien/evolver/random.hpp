// mien/evolver/random.hpp — the evolver's only source of randomness: std::mt19937_64
// streams derived from a run seed and a few tags (generation, purpose), so every step
// of a run is reproducible from its seed alone, and a resumed run draws exactly what
// an uninterrupted one would have.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <random>
#include <string_view>

namespace mien::evolver {

using Rng = std::mt19937_64;

// splitmix64 finaliser: a well-mixed 64-bit hash step.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// FNV-1a of a string: a stable hash (std::hash may differ between library versions).
constexpr std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return h;
}

// A stream for (seed, tags...): different tags give independent streams.
inline Rng derive_rng(std::uint64_t seed, std::initializer_list<std::uint64_t> tags) {
  std::uint64_t h = mix64(seed);
  for (auto t : tags) h = mix64(h ^ mix64(t + 0x632be59bd9b4e019ULL));
  return Rng(h);
}

inline double uniform01(Rng& r) { return std::uniform_real_distribution<double>(0.0, 1.0)(r); }
inline float uniformf(Rng& r, float lo, float hi) {
  return static_cast<float>(lo + (hi - lo) * uniform01(r));
}
inline int uniform_int(Rng& r, int lo, int hi) {  // inclusive
  return std::uniform_int_distribution<int>(lo, hi)(r);
}

// Stream purposes (tags).
enum StreamTag : std::uint64_t {
  kTagEvolvingSet = 1,
  kTagInit = 2,
  kTagRank = 3,
  kTagBreed = 4,
  kTagSurrogateWeights = 5,
  kTagSplit = 6,
  kTagStarter = 7,
  kTagSimUser = 8,
  kTagSimNoise = 9,
  kTagMienInit = 20,   // the mien strategy's first population
  kTagMienBreed = 21,  // its breeding of generation g
  kTagDiscerning = 10,
};

}  // namespace mien::evolver
