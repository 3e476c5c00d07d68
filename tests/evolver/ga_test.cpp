// ga_test.cpp — the `seed` strategy's genome, operators and generation cycle behave as
// the dissertation describes (chapter 3): cuts only between genes, the mutation rule,
// subjective priority in tournaments, elites keep ratings, children have none, and a
// run is reproducible from its seed.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/genome.hpp"
#include "mien/evolver/operators.hpp"
#include "mien/evolver/population.hpp"

using namespace mien;
using namespace mien::evolver;

namespace {

Chromosome filled(std::uint64_t id, int genes, int controls, float base) {
  Chromosome c;
  c.id = id;
  c.genes = genes;
  c.controls = controls;
  c.w.resize(static_cast<std::size_t>(genes) * controls);
  for (int g = 0; g < genes; ++g)
    for (int k = 0; k < controls; ++k) c.gene(g)[static_cast<std::size_t>(k)] = base + g * 0.01f + k * 0.0001f;
  return c;
}

// Scores a gene by its weight of one control: a transparent stand-in surrogate.
struct ControlScorer : GeneScorer {
  int control;
  explicit ControlScorer(int c) : control(c) {}
  float score(std::span<const float> gene) override { return gene[static_cast<std::size_t>(control)]; }
};

}  // namespace

TEST(EvolvingSet, DefaultIsTable5PlusRandomOthers) {
  GaParams p;
  p.emotion = Emotion::Anger;
  p.random_controls = 5;
  const auto& ctl = default_controls();
  const auto set = choose_evolving_set(p, ctl);
  const auto targets = target_indices(ctl, Emotion::Anger);
  ASSERT_EQ(set.size(), targets.size() + 5);
  for (int t : targets) EXPECT_NE(std::find(set.begin(), set.end(), t), set.end());
  EXPECT_EQ(set, choose_evolving_set(p, ctl)) << "same seed, same set";
  p.seed = 99;
  bool differs = false;
  for (std::uint64_t s = 2; s < 20 && !differs; ++s) {
    p.seed = s;
    differs = choose_evolving_set(p, ctl) != set;
  }
  EXPECT_TRUE(differs) << "the random others depend on the seed";
}

TEST(EvolvingSet, ExplicitListAndLock) {
  GaParams p;
  p.evolve = {"AU12", "AU6", "AU25"};
  p.lock = {"AU25"};
  const auto& ctl = default_controls();
  const auto set = choose_evolving_set(p, ctl);
  EXPECT_EQ(set, (std::vector<int>{control_index(ctl, "AU6"), control_index(ctl, "AU12")}));
  p.evolve = {"AU99"};
  EXPECT_THROW(choose_evolving_set(p, ctl), std::invalid_argument);
  GaParams q;
  q.emotion = Emotion::Happiness;
  q.random_controls = 0;
  q.lock = {"AU6"};
  EXPECT_EQ(choose_evolving_set(q, ctl), (std::vector<int>{control_index(ctl, "AU12")}));
}

TEST(Genome, RandomChromosomeTouchesOnlyEvolvingControls) {
  Rng rng(7);
  const std::vector<int> ev = {2, 5, 30};
  const auto c = random_chromosome(1, 5, 39, ev, rng);
  for (int g = 0; g < 5; ++g)
    for (int k = 0; k < 39; ++k) {
      const float v = c.gene(g)[static_cast<std::size_t>(k)];
      if (std::find(ev.begin(), ev.end(), k) == ev.end()) EXPECT_EQ(v, 0.0f);
      else EXPECT_TRUE(v >= 0.0f && v <= 1.0f);
    }
  EXPECT_FALSE(c.rated());
}

TEST(Crossover, CutsOnlyBetweenGenesAndSwapsOneSegment) {
  for (int trial = 0; trial < 200; ++trial) {
    Rng rng(static_cast<std::uint64_t>(trial));
    Chromosome a = filled(1, 5, 39, 0.1f), b = filled(2, 5, 39, 0.6f);
    a.rating = 7;
    b.rating = 3;
    const Chromosome a0 = a, b0 = b;
    ASSERT_TRUE(crossover_two_point(a, b, rng));
    std::vector<bool> from_b;
    for (int g = 0; g < 5; ++g) {
      const bool whole_a = std::equal(a.gene(g).begin(), a.gene(g).end(), a0.gene(g).begin());
      const bool whole_b = std::equal(a.gene(g).begin(), a.gene(g).end(), b0.gene(g).begin());
      ASSERT_TRUE(whole_a || whole_b) << "gene " << g << " was cut inside";
      from_b.push_back(whole_b);
      // The partner got the complement.
      const bool partner_ok = whole_b ? std::equal(b.gene(g).begin(), b.gene(g).end(), a0.gene(g).begin())
                                      : std::equal(b.gene(g).begin(), b.gene(g).end(), b0.gene(g).begin());
      ASSERT_TRUE(partner_ok);
    }
    // Exactly one contiguous swapped segment, never touching gene 0 (cuts in 1..n-1).
    EXPECT_FALSE(from_b[0]);
    const int swapped = static_cast<int>(std::count(from_b.begin(), from_b.end(), true));
    EXPECT_GE(swapped, 1);
    EXPECT_LE(swapped, 3);
    int runs = 0;
    for (int g = 0; g < 5; ++g)
      if (from_b[static_cast<std::size_t>(g)] && (g == 0 || !from_b[static_cast<std::size_t>(g - 1)])) ++runs;
    EXPECT_EQ(runs, 1);
    EXPECT_FALSE(a.rated());
    EXPECT_FALSE(b.rated());
  }
}

TEST(Crossover, OneGeneChromosomesCannotBeCut) {
  Rng rng(1);
  Chromosome a = filled(1, 1, 39, 0.1f), b = filled(2, 1, 39, 0.6f);
  a.rating = 5;
  EXPECT_FALSE(crossover_two_point(a, b, rng));
  EXPECT_EQ(a.rating, 5);
}

TEST(Mutation, RedrawsOneEvolvingControlInAllGenes) {
  const std::vector<int> ev = {3, 9, 20};
  int mutated_runs = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Rng rng(static_cast<std::uint64_t>(trial) + 1000);
    Chromosome c = filled(1, 5, 39, 0.2f);
    c.rating = 9;
    c.surrogate = 4.0f;
    const Chromosome before = c;
    // p_m = 0.2 per gene: P(no mutation) = 0.8^5, several trials mutate exactly once.
    const int n = mutate(c, 0.2, ev, false, rng);
    if (n == 0) {
      EXPECT_EQ(c.w, before.w);
      EXPECT_EQ(c.rating, 9);
      continue;
    }
    EXPECT_FALSE(c.rated());
    EXPECT_LT(c.surrogate, 0.0f);
    std::set<int> changed;
    for (int g = 0; g < 5; ++g)
      for (int k = 0; k < 39; ++k)
        if (c.gene(g)[static_cast<std::size_t>(k)] != before.gene(g)[static_cast<std::size_t>(k)]) changed.insert(k);
    for (int k : changed) EXPECT_NE(std::find(ev.begin(), ev.end(), k), ev.end()) << "control " << k << " is not evolving";
    if (n == 1) {
      ++mutated_runs;
      ASSERT_EQ(changed.size(), 1u);
      const int k = *changed.begin();
      for (int g = 0; g < 5; ++g) EXPECT_NE(c.gene(g)[static_cast<std::size_t>(k)], before.gene(g)[static_cast<std::size_t>(k)])
          << "a mutation re-draws the control in every gene";
    }
  }
  EXPECT_GT(mutated_runs, 10);
}

TEST(Mutation, SameValueOptionWritesOneValueIntoAllGenes) {
  Rng rng(5);
  const std::vector<int> ev = {4};
  Chromosome c = filled(1, 5, 39, 0.2f);
  ASSERT_EQ(mutate(c, 1.0, ev, true, rng), 5);
  for (int g = 1; g < 5; ++g) EXPECT_EQ(c.gene(g)[4], c.gene(0)[4]);
}

TEST(Mutation, ZeroProbabilityNeverMutates) {
  Rng rng(5);
  const std::vector<int> ev = {4};
  Chromosome c = filled(1, 5, 39, 0.2f);
  const auto before = c.w;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(mutate(c, 0.0, ev, false, rng), 0);
  EXPECT_EQ(c.w, before);
}

TEST(Tournament, SubjectiveWinsATieAndRawScaleComparesDirectly) {
  Chromosome rated = filled(1, 5, 39, 0.1f), unrated = filled(2, 5, 39, 0.1f);
  rated.rating = 4;
  unrated.surrogate = 4.0f;
  EXPECT_TRUE(beats(rated, unrated, FitnessScale::Raw));
  EXPECT_FALSE(beats(unrated, rated, FitnessScale::Raw));
  unrated.surrogate = 4.5f;
  EXPECT_TRUE(beats(unrated, rated, FitnessScale::Raw)) << "a higher surrogate beats a lower rating";
  // Normalized: 8/10 == 4/5.
  rated.rating = 8;
  unrated.surrogate = 4.0f;
  EXPECT_TRUE(beats(rated, unrated, FitnessScale::Normalized));
  EXPECT_FALSE(beats(unrated, rated, FitnessScale::Normalized));
  // RatedFirst: any rating outranks any surrogate.
  rated.rating = 1;
  unrated.surrogate = 5.0f;
  EXPECT_TRUE(beats(rated, unrated, FitnessScale::RatedFirst));

  // In a tournament of the whole population the tie goes to the rated one every time.
  std::vector<Chromosome> pop = {unrated, rated};
  pop[0].surrogate = 4.0f;
  pop[1].rating = 4;
  for (std::uint64_t s = 0; s < 50; ++s) {
    Rng rng(s);
    EXPECT_EQ(tournament(pop, 2, FitnessScale::Raw, rng), 1u);
  }
}

TEST(Tournament, LargerTournamentsSelectBetterOnAverage) {
  std::vector<Chromosome> pop;
  for (int i = 0; i < 100; ++i) {
    pop.push_back(filled(static_cast<std::uint64_t>(i), 5, 39, 0.0f));
    pop.back().surrogate = static_cast<float>(i) / 20.0f;
  }
  auto mean_winner = [&](int size) {
    Rng rng(42);
    double sum = 0;
    for (int k = 0; k < 2000; ++k) sum += pop[tournament(pop, size, FitnessScale::Raw, rng)].surrogate;
    return sum / 2000;
  };
  const double m2 = mean_winner(2), m4 = mean_winner(4), m8 = mean_winner(8);
  EXPECT_LT(m2, m4);
  EXPECT_LT(m4, m8);
  EXPECT_EQ(mean_winner(100), pop.back().surrogate) << "a tournament of everyone picks the best";
}

namespace {
// The tournament as it was before selections became O(k): Floyd's draws with a linear
// "already drawn?" search, then the first drawn of the best wins.
std::size_t quadratic_tournament(std::span<const Chromosome> pop, int size, FitnessScale scale, Rng& rng) {
  const int n = static_cast<int>(pop.size());
  const int k = std::clamp(size, 1, n);
  std::vector<int> picked;
  for (int j = n - k; j < n; ++j) {
    const int t = uniform_int(rng, 0, j);
    picked.push_back(std::find(picked.begin(), picked.end(), t) == picked.end() ? t : j);
  }
  std::size_t best = static_cast<std::size_t>(picked[0]);
  for (std::size_t i = 1; i < picked.size(); ++i)
    if (beats(pop[static_cast<std::size_t>(picked[i])], pop[best], scale)) best = static_cast<std::size_t>(picked[i]);
  return best;
}
}  // namespace

TEST(Tournament, SameWinnersAsTheQuadraticSearchForEverySeed) {
  // Exact equivalence: for a fixed seed the O(k) selection draws the same contestants
  // and picks the same winner, ties included (few distinct fitnesses, some rated), so
  // stored runs and the Table 29 replay do not move.
  std::vector<Chromosome> pop;
  for (int i = 0; i < 300; ++i) {
    pop.push_back(filled(static_cast<std::uint64_t>(i), 2, 3, 0.0f));
    pop.back().surrogate = static_cast<float>(i % 7);
    if (i % 11 == 0) pop.back().rating = 1 + i % 10;
  }
  TournamentScratch scratch;
  for (int size : {1, 2, 8, 37, 150, 299, 300, 1000}) {
    for (FitnessScale scale : {FitnessScale::Raw, FitnessScale::Normalized, FitnessScale::RatedFirst}) {
      Rng a(static_cast<std::uint64_t>(size) * 31 + static_cast<std::uint64_t>(scale)), b = a, c = a;
      for (int k = 0; k < 200; ++k) {
        const auto want = quadratic_tournament(pop, size, scale, a);
        ASSERT_EQ(tournament(pop, size, scale, b, scratch), want) << "size " << size << ", selection " << k;
        ASSERT_EQ(tournament(pop, size, scale, c), want) << "size " << size << ", selection " << k;
      }
      EXPECT_EQ(a(), b()) << "the same number of draws";
    }
  }
}

TEST(Population, ElitesKeepRatingsAndNewChildrenHaveNone) {
  GaParams p;
  p.emotion = Emotion::Happiness;
  p.population = 40;
  p.elites = 3;
  p.p_crossover = 1.0;  // every child is crossed, so every non-elite is new
  p.seed = 11;
  Population pop(p, default_controls());
  ControlScorer scorer(control_index(default_controls(), "AU12"));
  pop.score(&scorer);
  const auto shown = pop.shown();
  ASSERT_EQ(shown.size(), 8u);
  std::map<std::uint64_t, int> given;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const int r = 10 - static_cast<int>(k);
    pop.rate(shown[k], r);
    given[pop.members()[shown[k]].id] = r;
  }
  const auto before = pop.members();
  pop.next_generation();
  EXPECT_EQ(pop.generation(), 2);
  ASSERT_EQ(pop.members().size(), 40u);
  int carried = 0;
  for (std::size_t i = 0; i < pop.members().size(); ++i) {
    const auto& m = pop.members()[i];
    if (i < 3) {
      ASSERT_TRUE(given.count(m.id)) << "elites are the best rated";
      EXPECT_EQ(m.rating, given[m.id]) << "an elite keeps its rating";
      ++carried;
    } else {
      EXPECT_FALSE(m.rated()) << "a crossed child has no rating";
      EXPECT_LT(m.surrogate, 0.0f) << "and must be scored again";
      EXPECT_FALSE(given.count(m.id)) << "and a new id";
    }
  }
  EXPECT_EQ(carried, 3);
  // The elites are the three highest ratings: 10, 9, 8.
  EXPECT_EQ(pop.members()[0].rating, 10);
  EXPECT_EQ(pop.members()[1].rating, 9);
  EXPECT_EQ(pop.members()[2].rating, 8);
}

TEST(Population, ClonesKeepRatingOnlyWhenAsked) {
  GaParams p;
  p.emotion = Emotion::Happiness;
  p.population = 30;
  p.elites = 0;
  p.p_crossover = 0.0;
  p.p_mutation = 0.0;
  p.seed = 5;
  for (bool keep : {true, false}) {
    p.clones_keep_rating = keep;
    Population pop(p, default_controls());
    pop.score(nullptr);
    for (auto i : pop.shown()) pop.rate(i, 9);
    pop.next_generation();
    int rated = 0;
    for (const auto& m : pop.members()) rated += m.rated();
    if (keep) {
      EXPECT_GT(rated, 0) << "tournament winners are the rated ones and clones keep it";
    } else {
      EXPECT_EQ(rated, 0);
    }
  }
}

TEST(Population, ShownAreTheBestWithSubjectivePriority) {
  GaParams p;
  p.emotion = Emotion::Happiness;
  p.population = 50;
  p.seed = 3;
  Population pop(p, default_controls());
  ControlScorer scorer(control_index(default_controls(), "AU6"));
  pop.score(&scorer);
  auto& m = pop.members();
  m[17].rating = 10;  // raw: 10 > any surrogate (<= 5)
  const auto shown = pop.shown();
  EXPECT_EQ(shown.front(), 17u);
  for (std::size_t k = 2; k < shown.size(); ++k) EXPECT_GE(m[shown[k - 1]].surrogate, m[shown[k]].surrogate);
  const float last = m[shown.back()].surrogate;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (std::find(shown.begin(), shown.end(), i) == shown.end()) {
      EXPECT_LE(m[i].surrogate, last);
    }
}

TEST(Population, WithoutSurrogateEveryUnratedScoresZero) {
  GaParams p;
  p.emotion = Emotion::Sadness;
  p.population = 20;
  p.use_surrogate = false;
  Population pop(p, default_controls());
  ControlScorer scorer(0);
  pop.score(&scorer);
  for (const auto& c : pop.members()) EXPECT_EQ(c.surrogate, 0.0f);
}

TEST(Population, ReproducibleFromSeed) {
  auto run = [](std::uint64_t seed) {
    GaParams p;
    p.emotion = Emotion::Fear;
    p.population = 60;
    p.p_mutation = 0.05;
    p.seed = seed;
    Population pop(p, default_controls());
    ControlScorer scorer(control_index(default_controls(), "AU20"));
    for (int g = 0; g < 4; ++g) {
      pop.score(&scorer);
      int r = 1;
      for (auto i : pop.shown()) pop.rate(i, r++);
      pop.next_generation();
    }
    pop.score(&scorer);
    return pop.members();
  };
  const auto a = run(123), b = run(123), c = run(124);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].w, b[i].w);
    EXPECT_EQ(a[i].rating, b[i].rating);
    EXPECT_EQ(a[i].id, b[i].id);
  }
  bool differ = false;
  for (std::size_t i = 0; i < a.size(); ++i) differ |= a[i].w != c[i].w;
  EXPECT_TRUE(differ);
}

TEST(Population, RestoredSnapshotContinuesIdentically) {
  GaParams p;
  p.emotion = Emotion::Disgust;
  p.population = 30;
  p.p_mutation = 0.05;
  p.seed = 77;
  ControlScorer scorer(control_index(default_controls(), "AU10"));
  Population a(p, default_controls());
  a.score(&scorer);
  for (auto i : a.shown()) a.rate(i, 6);
  a.next_generation();
  Population b(p, default_controls(), a.generation(), a.members(), a.next_id());
  a.score(&scorer);
  b.score(&scorer);
  EXPECT_EQ(a.shown(), b.shown());
  a.next_generation();
  b.next_generation();
  for (std::size_t i = 0; i < a.members().size(); ++i) EXPECT_EQ(a.members()[i].w, b.members()[i].w);
}

TEST(Params, JsonRoundTripAndValidation) {
  GaParams p;
  p.emotion = Emotion::Surprise;
  p.population = 20;
  p.tournament = 4;
  p.scale = FitnessScale::Normalized;
  p.evolve = {"AU1", "AU2"};
  const auto q = GaParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  GaParams bad = p;
  bad.shown = 30;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_THROW(GaParams::from_json(nlohmann::json{{"population", "many"}}), std::invalid_argument);
  EXPECT_THROW(GaParams::from_json(nlohmann::json{{"emotion", "boredom"}}), std::invalid_argument);
}

TEST(Params, LimitsAreRefusedWithTheValueAndTheRange) {
  auto error_of = [](auto change) {
    GaParams p;
    change(p);
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of([](GaParams& p) { p.population = kMaxPopulation; p.genes = 5; }), "");
  EXPECT_NE(error_of([](GaParams& p) { p.population = kMaxPopulation + 1; }).find("population 100001 is not in 2..100000"),
            std::string::npos);
  EXPECT_NE(error_of([](GaParams& p) { p.genes = 65; }).find("genes 65 is not in 1..64"), std::string::npos);
  EXPECT_NE(error_of([](GaParams& p) { p.population = 40'000; p.genes = 64; }).find("population x genes 2560000"),
            std::string::npos);
  EXPECT_EQ(error_of([](GaParams& p) { p.tournament = kMaxTournament; }), "");
  EXPECT_NE(error_of([](GaParams& p) { p.tournament = 101; }).find("tournament size 101 is not in 1..100"),
            std::string::npos);
  EXPECT_NE(error_of([](GaParams& p) { p.max_generations = 1001; }).find("max generations 1001 is not in 1..1000"),
            std::string::npos);
  // A stored or sent value an int cannot hold is refused, not wrapped (4294967296 -> 0).
  try {
    GaParams::from_json(nlohmann::json{{"population", 4294967296LL + 100}});
    FAIL() << "population 4294967396 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("population 4294967396 is out of range"), std::string::npos) << e.what();
  }
}
