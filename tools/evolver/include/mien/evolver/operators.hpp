// mien/evolver/operators.hpp — the `seed` strategy's GA operators, each as the
// dissertation describes it (chapter 3, Table 6): fitness with subjective priority,
// tournament selection, two-point crossover cutting only between genes, and the
// "one control re-drawn in all genes" mutation.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "mien/evolver/genome.hpp"
#include "mien/evolver/params.hpp"
#include "mien/evolver/random.hpp"

namespace mien::evolver {

// The fitness a chromosome competes with: its subjective rating where it has one,
// else its surrogate score (0 when unscored), on the axis `scale` chooses.
double fitness(const Chromosome& c, FitnessScale scale);

// Strict "a beats b": higher fitness wins; on equal fitness the one
// whose fitness is subjective wins (the dissertation's tie rule). RatedFirst: a rated
// chromosome beats any unrated one, then fitness decides.
bool beats(const Chromosome& a, const Chromosome& b, FitnessScale scale);

// Which contestants a selection has drawn: one stamp per member, renewed per selection,
// so repeated tournaments over one population draw in O(size) without allocating.
class TournamentScratch {
 public:
  void reset(std::size_t population);  // a new selection (O(population) only on a new size)
  bool drawn(int i) const { return stamp_[static_cast<std::size_t>(i)] == epoch_; }
  void mark(int i) { stamp_[static_cast<std::size_t>(i)] = epoch_; }

 private:
  std::vector<std::uint32_t> stamp_;
  std::uint32_t epoch_ = 0;
};

// Tournament selection: `size` distinct contestants drawn uniformly (all of them when
// size >= population; Floyd's algorithm, O(size) per selection); returns the index of
// the winner under beats(). Among contestants that compare equal the first drawn wins,
// which is a random one. Without a scratch one is made (O(population)); breeding passes
// its own.
std::size_t tournament(std::span<const Chromosome> pop, int size, FitnessScale scale, Rng& rng,
                       TournamentScratch& scratch);
std::size_t tournament(std::span<const Chromosome> pop, int size, FitnessScale scale, Rng& rng);

// Two-point crossover with cut points between genes only: cuts a < b are drawn from
// 1..n-1 (one cut, 1..n-1, when n == 2; nothing when n == 1) and the genes in [a, b)
// are swapped. Returns whether anything was exchanged. Children lose their ratings
// and surrogate scores when something was exchanged.
bool crossover_two_point(Chromosome& x, Chromosome& y, Rng& rng);

// Mutation as the dissertation words it: each gene is a chance, with probability
// p_m, that the chromosome mutates; a mutation picks one control of the evolving set
// at random and re-draws it in all genes (one value for all when same_value, else
// one draw per gene). Returns the number of mutations; a mutated chromosome loses its
// rating and surrogate score.
int mutate(Chromosome& c, double p_m, std::span<const int> evolving, bool same_value, Rng& rng);

// Indices of `pop` ordered best first under beats(); chromosomes that compare equal
// appear in a random (seeded) order.
std::vector<std::size_t> rank(std::span<const Chromosome> pop, FitnessScale scale, Rng& rng);

}  // namespace mien::evolver
