// evolver_bench.cpp — the evolver's hot paths: one `seed`-strategy generation
// (surrogate scoring of every gene, choosing the shown, tournament selection,
// crossover, mutation) at n_p = 100 and n_p = 10,000, one surrogate forward pass, and
// training one surrogate on the 1,000-sample starter set.
// Run: build/<dir>/bench/mien_bench_evolver (figures in docs/BENCHMARKS.md, "Evolver").
#include <benchmark/benchmark.h>

#include "mien/evolver/controls.hpp"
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
