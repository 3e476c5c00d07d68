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

std::size_t tournament(std::span<const Chromosome> pop, int size, FitnessScale scale, Rng& rng) {
  const int n = static_cast<int>(pop.size());
  const int k = std::clamp(size, 1, n);
  // Draw k distinct indices (Floyd's algorithm keeps it O(k) without a shuffle of all).
  std::vector<int> picked;
  picked.reserve(static_cast<std::size_t>(k));
  for (int j = n - k; j < n; ++j) {
    const int t = uniform_int(rng, 0, j);
    if (std::find(picked.begin(), picked.end(), t) == picked.end()) picked.push_back(t);
    else picked.push_back(j);
  }
  std::size_t best = static_cast<std::size_t>(picked[0]);
  for (std::size_t i = 1; i < picked.size(); ++i) {
    const auto c = static_cast<std::size_t>(picked[i]);
    if (beats(pop[c], pop[best], scale)) best = c;
  }
  return best;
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
