// genome.cpp — evolving-set choice and random chromosomes (see genome.hpp).
#include "mien/evolver/genome.hpp"

#include <algorithm>
#include <stdexcept>

#include "mien/evolver/controls.hpp"

namespace mien::evolver {

std::vector<std::vector<float>> Chromosome::keyframes() const {
  std::vector<std::vector<float>> k;
  for (int g = 0; g < genes; ++g) {
    auto s = gene(g);
    k.emplace_back(s.begin(), s.end());
  }
  return k;
}

namespace {
bool is_composite(const std::vector<std::string>& controls, int i) {
  for (Emotion e : kBasicEmotions)
    if (composite_index(controls, e) == i) return true;
  return false;
}
}  // namespace

std::vector<int> control_indices(const std::vector<std::string>& names, const std::vector<std::string>& controls) {
  std::vector<int> out;
  for (const auto& name : names) {
    const int i = control_index(controls, name);
    if (i < 0) throw std::invalid_argument("unknown control '" + name + "'");
    out.push_back(i);
  }
  return out;
}

void finish_evolving_set(std::vector<int>& set, const GaParams& params, const std::vector<std::string>& controls) {
  for (int i : control_indices(params.lock, controls)) std::erase(set, i);
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  if (set.empty()) throw std::invalid_argument("the evolving set is empty");
}

std::vector<int> choose_evolving_set(const GaParams& params, const std::vector<std::string>& controls) {
  const std::vector<int> locked = control_indices(params.lock, controls);
  auto is_locked = [&](int i) { return std::find(locked.begin(), locked.end(), i) != locked.end(); };

  std::vector<int> set;
  if (!params.evolve.empty()) {
    set = control_indices(params.evolve, controls);
  } else {
    set = target_indices(controls, params.emotion);
    std::vector<int> rest;
    for (int i = 0; i < static_cast<int>(controls.size()); ++i)
      if (std::find(set.begin(), set.end(), i) == set.end() && !is_locked(i) &&
          (params.random_composites || !is_composite(controls, i)))
        rest.push_back(i);
    Rng rng = derive_rng(params.seed, {kTagEvolvingSet});
    const int take = std::min<int>(params.random_controls, static_cast<int>(rest.size()));
    for (int k = 0; k < take; ++k) {  // partial Fisher-Yates: a seeded sample of `take`
      const int j = uniform_int(rng, k, static_cast<int>(rest.size()) - 1);
      std::swap(rest[static_cast<std::size_t>(k)], rest[static_cast<std::size_t>(j)]);
      set.push_back(rest[static_cast<std::size_t>(k)]);
    }
  }
  finish_evolving_set(set, params, controls);
  return set;
}

Chromosome random_chromosome(std::uint64_t id, int genes, int controls,
                             std::span<const int> evolving, Rng& rng) {
  Chromosome c;
  c.id = id;
  c.genes = genes;
  c.controls = controls;
  c.w.assign(static_cast<std::size_t>(genes) * controls, 0.0f);
  for (int g = 0; g < genes; ++g)
    for (int i : evolving) c.gene(g)[static_cast<std::size_t>(i)] = uniformf(rng, 0.0f, 1.0f);
  return c;
}

}  // namespace mien::evolver
