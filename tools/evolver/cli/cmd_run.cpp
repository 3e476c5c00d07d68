// cli/cmd_run.cpp — `mien-evolver run`: one interactive-GA run (the `mien` strategy
// by default, or the dissertation's `seed`) against a rater (a simulated user or an external command), recorded in the project
// store as it goes, with one progress line per generation and, when it converges,
// its best variant(s) added to a bank. `--resume RUN` continues an interrupted run.
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "args.hpp"
#include "commands.hpp"
#include "run_one.hpp"
#include "signal_stop.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/bank_export.hpp"
#include "mien/evolver/command_rater.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/discerning_rater.hpp"
#include "mien/evolver/session.hpp"
#include "mien/evolver/project_lock.hpp"
#include "mien/evolver/start_faces.hpp"
#include "mien/evolver/sim_rater.hpp"
#include "mien/evolver/store.hpp"
#include "mien/evolver/surrogate_for_run.hpp"

namespace mien::cli {

namespace {

constexpr const char* kRunHelp = R"(usage: mien-evolver run --emotion E (--rater sim[:seed=N,...] | --rater-cmd 'PROGRAM')
                        --project P [--bank OUT.mienbank] [parameters]
       mien-evolver run --resume RUN --project P (--rater ... | --rater-cmd ...) [--bank ...]

Evolves variants of one emotion: the surrogate scores the whole population, the rater
rates the n_s shown each generation, and the run ends when the rater is satisfied,
aborts, or the generation limit is reached. Everything is recorded in the project
database P as it happens. One writer per project: while a studio or another run has P
open, run refuses to start and names it (pid, command, since when).

strategy:
  --strategy mien|seed   mien (default): starts around the emotion's credible FACS faces
                         (and the bank's variants and your samples), evolves natural motion,
                         repairs contradictory AUs, learns your ratings as it goes and shows
                         eight distinct faces. seed: the dissertation's IGA exactly.
rater:
  --rater discerning[:k=v,...]  simulated discerning designer; keys: seed, threshold (8),
                         patience (20), noise, duplicates (0.25)
  --rater sim[:k=v,...]  the dissertation-replay simulated user; keys: seed, threshold (own: 6..8),
                         patience (5), noise, tolerance (1.0), samples (0/1), retrain (0/1)
  --rater-cmd 'PROGRAM'  external program speaking JSON lines on stdin/stdout
  --rater-timeout S      seconds a command rater has to take each request and reply
                         (default: no limit)
parameters (defaults are the dissertation's; mien ignores the seed-only ones marked *):
  --population N (mien 2000, seed 100)  --genes N (5)  --random-controls N (5)*  --shown N (8)
  --tournament N (8)*  --p-crossover X (0.8)*  --p-mutation X (0.001)*  --elites N (2)*
  --generations N (20)  --seed N (1)  --evolve AU1,AU2,...  --lock AU51,AU52,...
  --no-surrogate  --fitness-scale raw|normalized|rated-first (raw)*
  --surrogate-score sum|count (sum)*  --mutation-same-value*  --no-clone-ratings*
output:
  --bank FILE      add the converged run's best variant to this bank (atomic write)
  --top-k N        add up to N mutually distinct rated variants (default 1)
  --min-rating N   never add a variant rated below N (default 1)
  --json FILE      write the run's result as JSON
)";

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// An int option; a value an int cannot hold is refused, not wrapped (the parameters'
// own limits are GaParams::validate's).
int int_opt(const Args& a, const char* name, int fallback) {
  auto v = a.integer(name);
  if (v && (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max()))
    throw UsageError(std::string("--") + name + " " + std::to_string(*v) + " is out of range");
  return v ? static_cast<int>(*v) : fallback;
}

}  // namespace

int cmd_run(std::vector<std::string> words) {
  Args a(std::move(words), {"help", "no-surrogate", "mutation-same-value", "no-clone-ratings"});
  if (a.has("help")) {
    std::fputs(kRunHelp, stdout);
    return 0;
  }
  a.allow_only({"help", "no-surrogate", "mutation-same-value", "no-clone-ratings", "emotion", "rater",
                "rater-cmd", "rater-timeout", "project", "bank", "top-k", "min-rating", "json", "resume", "population",
                "genes", "random-controls", "shown", "tournament", "p-crossover", "p-mutation", "elites",
                "generations", "seed", "evolve", "lock", "fitness-scale", "surrogate-score", "strategy"});
  const auto project = a.get("project");
  if (!project) throw UsageError("--project is required (the project database, created if missing)");
  if (a.has("rater") == a.has("rater-cmd")) throw UsageError("give exactly one of --rater and --rater-cmd");

  // Ctrl-C stops the run where it is (within a fraction of a second), resumable.
  SignalStop signals("run");
  // One writer per project (a studio or another run on it is refused, naming it).
  const evolver::ProjectLock lock(*project);
  evolver::Store store(*project);
  RunOutput output;
  output.bank = a.get_or("bank", "");
  output.json = a.get_or("json", "");
  output.export_options.top_k = int_opt(a, "top-k", 1);
  if (output.export_options.top_k < 1) throw UsageError("--top-k must be >= 1");
  output.export_options.min_rating = int_opt(a, "min-rating", 1);
  if (output.export_options.min_rating < 1 || output.export_options.min_rating > 10)
    throw UsageError("--min-rating must be 1..10");

  const RaterFactory make_rater = [&](Emotion e, const std::vector<std::string>& controls)
      -> std::unique_ptr<evolver::Rater> {
    if (auto spec = a.get("rater")) {
      try {
        if (spec->rfind("discerning", 0) == 0)
          return std::make_unique<evolver::DiscerningRater>(e, controls, evolver::parse_discerning_spec(*spec));
        return std::make_unique<evolver::SimRater>(e, controls, evolver::parse_sim_spec(*spec));
      } catch (const std::invalid_argument& ex) {
        throw UsageError(std::string("--rater: ") + ex.what());
      }
    }
    return std::make_unique<evolver::CommandRater>(*a.get("rater-cmd"), a.number("rater-timeout").value_or(0),
                                                   signals.token());  // Ctrl-C ends a wait for it
  };

  if (auto resume = a.get("resume")) {
    run_resumed(store, *project, *resume, make_rater, output, &signals);
    return 0;
  }
  evolver::RunSettings settings;
  auto& g = settings.ga;
  const std::string em = a.get_or("emotion", "");
  if (em.empty()) throw UsageError("--emotion is required");
  if (!evolver::parse_emotion_name(em, g.emotion) || g.emotion == Emotion::Neutral)
    throw UsageError("unknown emotion '" + em + "'");
  if (auto v = a.get("strategy"); v && !evolver::parse_strategy(*v, g.strategy))
    throw UsageError("--strategy is mien or seed");
  if (!a.has("strategy")) g.strategy = evolver::Strategy::Mien;
  g.population = int_opt(a, "population", g.strategy == evolver::Strategy::Mien ? evolver::kMienDefaultPopulation
                                                                                 : g.population);
  g.genes = int_opt(a, "genes", g.genes);
  g.random_controls = int_opt(a, "random-controls", g.random_controls);
  g.shown = int_opt(a, "shown", g.shown);
  g.tournament = int_opt(a, "tournament", g.tournament);
  g.elites = int_opt(a, "elites", g.elites);
  g.max_generations = int_opt(a, "generations", g.max_generations);
  if (auto v = a.number("p-crossover")) g.p_crossover = *v;
  if (auto v = a.number("p-mutation")) g.p_mutation = *v;
  if (auto v = a.integer("seed")) g.seed = static_cast<std::uint64_t>(*v);
  if (auto v = a.get("evolve")) g.evolve = split_list(*v);
  if (auto v = a.get("lock")) g.lock = split_list(*v);
  g.use_surrogate = !a.has("no-surrogate");
  g.mutation_same_value = a.has("mutation-same-value");
  g.clones_keep_rating = !a.has("no-clone-ratings");
  if (auto v = a.get("fitness-scale"); v && !evolver::parse_fitness_scale(*v, g.scale))
    throw UsageError("--fitness-scale is raw, normalized or rated-first");
  if (auto v = a.get("surrogate-score"); v && !evolver::parse_surrogate_score(*v, g.surrogate_score))
    throw UsageError("--surrogate-score is sum or count");
  try {
    g.validate();
    (void)evolver::choose_evolving_set(g, evolver::default_controls());
  } catch (const std::invalid_argument& ex) {
    throw UsageError(ex.what());
  }
  settings.controls = evolver::default_controls();
  run_new(store, *project, std::move(settings), make_rater, output, &signals);
  return 0;
}

}  // namespace mien::cli
