// operators.cpp — selection, crossover and mutation of the `seed` strategy (see operators.hpp).
#include "mien/evolver/operators.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mien::evolver {

double fitness(const Chromosome& c, FitnessScale scale) {
  if (c.rated()) {
    return scale == FitnessScale::Normalized ? c.rating / 10.0 : static_cast<double>(c.rating);
  }
  const double s = c.surrogate < 0.0f ? 0.0 : static_cast<double>(c.surrogate);
  return scale == FitnessScale::Normalized && c.genes > 0 ? s / c.genes : s;
}

bool beats(const Chromosome& a, const Chromosome& b, FitnessScale scale) {
  if (scale == FitnessScale::RatedFirst && a.rated() != b.rated()) return a.rated();
  // Lexicographic on (fitness, rated): a strict weak ordering, safe for sorting.
  const double fa = fitness(a, scale), fb = fitness(b, scale);
  if (fa == fb) return a.rated() && !b.rated();
  return fa > fb;
}

void TournamentScratch::reset(std::size_t population) {
  if (stamp_.size() != population) {
    stamp_.assign(population, 0);
    epoch_ = 0;
  }
  if (++epoch_ == 0) {  // wrapped after 2^32 selections: start the stamps again
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    epoch_ = 1;
  }
}

std::size_t tournament(std::span<const Chromosome> pop, int size, FitnessScale scale, Rng& rng,
                       TournamentScratch& scratch) {
  const int n = static_cast<int>(pop.size());
  const int k = std::clamp(size, 1, n);
  // Floyd's algorithm: k distinct indices from k draws. "Already drawn?" is one look at
  // the scratch's stamp for this selection, so a selection is O(k), and the indices (and
  // so the winner) are exactly those of the linear search this replaces.
  scratch.reset(pop.size());
  std::size_t best = 0;
  bool first = true;
  for (int j = n - k; j < n; ++j) {
    const int t = uniform_int(rng, 0, j);
    const auto c = static_cast<std::size_t>(scratch.drawn(t) ? j : t);
    scratch.mark(static_cast<int>(c));
    // Contestants are compared in the order drawn: among equals the first drawn wins.
    if (first || beats(pop[c], pop[best], scale)) best = c;
    first = false;
  }
  return best;
}

std::size_t tournament(std::span<const Chromosome> pop, int size, FitnessScale scale, Rng& rng) {
  TournamentScratch scratch;
  return tournament(pop, size, scale, rng, scratch);
}

bool crossover_two_point(Chromosome& x, Chromosome& y, Rng& rng) {
  const int n = x.genes;
  if (n < 2 || y.genes != n || y.controls != x.controls) return false;
  int a = 0, b = 0;
  if (n == 2) {
    a = 1;
    b = 2;
  } else {
    a = uniform_int(rng, 1, n - 1);
    do { b = uniform_int(rng, 1, n - 1); } while (b == a);
    if (a > b) std::swap(a, b);
  }
  const std::size_t c = static_cast<std::size_t>(x.controls);
  std::swap_ranges(x.w.begin() + static_cast<std::ptrdiff_t>(a * c),
                   x.w.begin() + static_cast<std::ptrdiff_t>(b * c),
                   y.w.begin() + static_cast<std::ptrdiff_t>(a * c));
  for (Chromosome* ch : {&x, &y}) {
    ch->rating = 0;
    ch->surrogate = -1.0f;
  }
  return true;
}

int mutate(Chromosome& c, double p_m, std::span<const int> evolving, bool same_value, Rng& rng) {
  if (evolving.empty() || p_m <= 0.0) return 0;
  int count = 0;
  for (int g = 0; g < c.genes; ++g) {
    if (uniform01(rng) >= p_m) continue;
    ++count;
    const auto ctl = static_cast<std::size_t>(
        evolving[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(evolving.size()) - 1))]);
    const float v = uniformf(rng, 0.0f, 1.0f);
    for (int h = 0; h < c.genes; ++h) c.gene(h)[ctl] = same_value ? v : uniformf(rng, 0.0f, 1.0f);
  }
  if (count > 0) {
    c.rating = 0;
    c.surrogate = -1.0f;
  }
  return count;
}

std::vector<std::size_t> rank(std::span<const Chromosome> pop, FitnessScale scale, Rng& rng) {
  std::vector<std::size_t> idx(pop.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::shuffle(idx.begin(), idx.end(), rng);
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return beats(pop[a], pop[b], scale); });
  return idx;
}

}  // namespace mien::evolver
