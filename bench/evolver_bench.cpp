// evolver_bench.cpp — the evolver's hot paths: one `seed`-strategy generation
// (surrogate scoring of every gene, choosing the shown, tournament selection,
// crossover, mutation) at n_p = 100 and n_p = 10,000, one `mien`-strategy generation
// (breeding with repair and rendering, surrogate scoring of each apex, the designer
// model's prediction for every member and the diverse eight) at n_p = 2,000 and 10,000,
// one surrogate forward pass, and training one surrogate on the 1,000-sample starter set.
// Run: build/<dir>/bench/mien_bench_evolver (figures in docs/BENCHMARKS.md, "Evolver").
#include <benchmark/benchmark.h>

#include <ctime>
#include <map>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/mien_population.hpp"
#include "mien/evolver/population.hpp"
#include "mien/evolver/samples.hpp"
#include "mien/evolver/surrogate.hpp"

using namespace mien;
using namespace mien::evolver;

namespace {

Surrogate& anger_net() {
  static Surrogate net =
      Surrogate::train(Emotion::Anger, starter_samples(Emotion::Anger, default_controls()), 39, {}, nullptr);
  return net;
}

// One full generation: score the (new) children, pick the n_s shown, give them
// ratings, breed the next generation.
void BM_Generation(benchmark::State& state) {
  GaParams p;
  p.emotion = Emotion::Anger;
  p.population = static_cast<int>(state.range(0));
  p.p_mutation = 0.01;
  p.seed = 7;
  Population pop(p, default_controls());
  Surrogate& net = anger_net();
  int rating = 1;
  for (auto _ : state) {
    pop.score(&net);
    for (auto i : pop.shown()) pop.rate(i, rating);
    rating = rating % 10 + 1;
    pop.next_generation();
    benchmark::DoNotOptimize(pop.members().data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["genes_scored_per_gen"] = static_cast<double>(state.range(0) * p.genes);
}
BENCHMARK(BM_Generation)->Arg(100)->Arg(10000)->Unit(benchmark::kMillisecond);

// One `mien` generation as the Session runs it: next_generation() (breed n_p children,
// each repaired against the plausibility table and rendered), score() with the trained
// surrogate, shown() (the designer model's prediction for every member, then the eight
// by expected improvement within the trust region, with the diversity threshold).
// The state is generation 4: three rounds of score / shown / rate the eight (2..8) /
// next_generation have put three rated eights into the archive, so the model is
// fitted on 24 ratings and the parents are the best of them.
//
// The timed loop runs successive generations of that population without rating them:
// the archive, and with it the model, the parents and the mutation step, stays as in
// generation 4, so every iteration is one full generation from the same state (only
// the generation number, which seeds the breeding stream, moves on). Rating in the
// loop would grow the model by 8 ratings per iteration. Timing each iteration from a
// copy of the state (PauseTiming around the copy) was tried and not kept: freeing
// the previous copy lets glibc return the heap's top to the system, so each timed
// generation page-faults its 10,000 children's memory back in (~2,600 minor faults at
// n_p 10,000 against ~290 here), a cost a running Session, whose heap stays the same
// size from one generation to the next, does not pay.
// The counters split the time by phase (process CPU time from std::clock, mean per
// iteration, in ms).
const MienPopulation& mien_generation4(int population) {
  static std::map<int, MienPopulation> states;
  auto it = states.find(population);
  if (it != states.end()) return it->second;
  GaParams p;
  p.strategy = Strategy::Mien;
  p.emotion = Emotion::Anger;
  p.population = population;
  p.seed = 7;
  MienPopulation pop(p, default_controls());
  Surrogate& net = anger_net();
  for (int round = 0; round < 3; ++round) {
    pop.score(&net);
    const auto shown = pop.shown();
    for (std::size_t k = 0; k < shown.size(); ++k) pop.rate(shown[k], 2 + static_cast<int>((k + round) % 7));
    pop.next_generation();
  }
  return states.emplace(population, std::move(pop)).first->second;
}

void BM_MienGeneration(benchmark::State& state) {
  MienPopulation pop = mien_generation4(static_cast<int>(state.range(0)));
  Surrogate& net = anger_net();
  double breed_ticks = 0, score_ticks = 0, shown_ticks = 0;
  for (auto _ : state) {
    const std::clock_t t0 = std::clock();
    pop.next_generation();
    const std::clock_t t1 = std::clock();
    pop.score(&net);
    const std::clock_t t2 = std::clock();
    const auto shown = pop.shown();
    const std::clock_t t3 = std::clock();
    benchmark::DoNotOptimize(shown.data());
    breed_ticks += static_cast<double>(t1 - t0);
    score_ticks += static_cast<double>(t2 - t1);
    shown_ticks += static_cast<double>(t3 - t2);
  }
  const double to_ms = 1e3 / CLOCKS_PER_SEC / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["breed_ms"] = breed_ticks * to_ms;
  state.counters["score_ms"] = score_ticks * to_ms;
  state.counters["shown_ms"] = shown_ticks * to_ms;
  state.counters["model_ratings"] = static_cast<double>(pop.model().size());
}
BENCHMARK(BM_MienGeneration)->Arg(2000)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_ScoreOneGene(benchmark::State& state) {
  Surrogate& net = anger_net();
  const auto samples = starter_samples(Emotion::Anger, default_controls());
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(net.score(samples[i].w));
    i = (i + 1) % samples.size();
  }
}
BENCHMARK(BM_ScoreOneGene);

void BM_TrainSurrogate1000(benchmark::State& state) {
  const auto samples = starter_samples(Emotion::Fear, default_controls());
  int epochs = 0;
  for (auto _ : state) {
    SurrogateReport r;
    Surrogate net = Surrogate::train(Emotion::Fear, samples, 39, {}, &r);
    epochs = r.epochs;
    benchmark::DoNotOptimize(net.valid());
  }
  state.counters["epochs"] = epochs;
}
BENCHMARK(BM_TrainSurrogate1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
