// mien/evolver/genome.hpp — the `seed` strategy's genome: a chromosome of n genes,
// gene i being the whole face (one weight per rig control) of keyframe i, plus the
// evolving set (which controls may be non-neutral) and the chromosome's fitness
// bookkeeping (subjective rating, surrogate score).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mien/evolver/params.hpp"
#include "mien/evolver/random.hpp"

namespace mien::evolver {

struct Chromosome {
  std::uint64_t id = 0;        // unique within a run; carried over with the chromosome
  int genes = 0;               // n
  int controls = 0;            // weights per gene
  std::vector<float> w;        // gene-major: w[g * controls + c]
  int rating = 0;              // subjective rating 1..10, 0 = none
  int rated_in = 0;            // `mien` archive: the generation whose eight it was rated in
  float surrogate = -1.0f;     // surrogate fitness 0..n, < 0 = not scored yet
  std::vector<float> motion;   // the `mien` strategy's genome (motion.hpp) that w was
                               // rendered from; empty under `seed`

  bool rated() const { return rating > 0; }
  std::span<float> gene(int g) { return {w.data() + static_cast<std::size_t>(g) * controls, static_cast<std::size_t>(controls)}; }
  std::span<const float> gene(int g) const { return {w.data() + static_cast<std::size_t>(g) * controls, static_cast<std::size_t>(controls)}; }
  std::vector<std::vector<float>> keyframes() const;
  // "c<id>": the id raters, stores and banks use.
  std::string name() const { return "c" + std::to_string(id); }
};

// The controls that evolve in a run, as ascending control indices. Default: the
// emotion's Table-5 target AUs plus n_r others drawn at random (seeded) from the rest
// (composites only when params.random_composites);
// with params.evolve set, exactly that list; params.lock removes controls either way.
// Throws std::invalid_argument for unknown control names or an empty set.
std::vector<int> choose_evolving_set(const GaParams& params, const std::vector<std::string>& controls);

// The indices of the control `names` in `controls`, in order; throws
// std::invalid_argument("unknown control 'X'") for a name the rig lacks.
std::vector<int> control_indices(const std::vector<std::string>& names, const std::vector<std::string>& controls);

// The last step of every strategy's evolving set: removes params.lock, sorts, drops
// duplicates; throws std::invalid_argument for an unknown locked control or an empty set.
void finish_evolving_set(std::vector<int>& set, const GaParams& params, const std::vector<std::string>& controls);

// A chromosome with the evolving controls of every gene drawn uniformly in [0,1] and
// every other control neutral (0).
Chromosome random_chromosome(std::uint64_t id, int genes, int controls,
                             std::span<const int> evolving, Rng& rng);

}  // namespace mien::evolver
