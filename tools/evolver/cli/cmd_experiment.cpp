// cli/cmd_experiment.cpp — `mien-evolver experiment`: compares strategies (`mien`,
// `seed`) with N discerning simulated designers per emotion (the default), or, with
// --table29, replays the dissertation's parameter study (Table 29 rows plus the
// surrogate switched off) with its simulated users beside the dissertation's figures;
// CSV and JSON on request.
#include <cstdio>
#include <algorithm>
#include <fstream>
#include <sstream>

#include "args.hpp"
#include "commands.hpp"
#include "mien/tools/write_file.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/experiment.hpp"

namespace mien::cli {

namespace {
constexpr const char* kExperimentHelp = R"(usage: mien-evolver experiment [--strategy mien|seed|seed,mien] [options]
       mien-evolver experiment --table29 [options]

Strategy comparison (default): N simulated discerning designers per emotion run each
strategy (the same N users for every strategy); prints per emotion and strategy the
convergence within the generation limit, median and 90th-percentile ratings to
converge, satisfaction, and how often the eight shown were all distinct.

  --strategy LIST   mien (default), seed, or seed,mien
  --user U          discerning (default) or classic (the Table 29 user)
  --runs N          users per emotion and strategy (default 100)
  --population N    mien's population (default 2000; seed uses the dissertation's 100)
  --markdown FILE   also write the table as Markdown (docs/EXPERIMENTS.md)
  --look X          discerning users judge the shape by what a viewer sees, tolerance X
                    face heights (e.g. 0.04); default 0: by AU weights

--table29: the dissertation's Table 29 (population 20/100, n_r 3/5/7, tournament
4/6/8, per emotion) and the same final rows with the surrogate off, `seed` strategy,
classic simulated users.

  --runs N          simulated users per row (default 10, like the dissertation)
  --tolerance X     users' tolerance (sim option, default 1.0)
  --fitness-scale S raw (default), normalized or rated-first

Both:
  --seed N          first user seed (default 1)
  --jobs N          worker threads (default 2)
  --threshold N     users' satisfaction threshold (default: discerning 8; classic each user's own, 6..8)
  --patience N      generations before a user gives up (default: discerning 20, classic 5)
  --generations N   generation limit (default 20)
  --emotion E       only this emotion
  --csv FILE        also write the table as CSV
  --json FILE       also write rows and surrogate reports as JSON
)";
}  // namespace

namespace {

template <class Result>
void write_outputs(const Args& a, const Result& result) {
  if (auto p = a.get("csv")) {
    write_file_atomic(*p, result.to_csv());  // mien/tools/write_file.hpp
  }
  if (auto p = a.get("json")) {
    write_file_atomic(*p, result.to_json().dump(2) + '\n');
  }
}

int table29(const Args& a) {
  evolver::StudyOptions opt;
  if (auto v = a.integer("runs")) opt.runs = static_cast<int>(*v);
  if (auto v = a.integer("seed")) opt.seed = static_cast<std::uint64_t>(*v);
  if (auto v = a.integer("jobs")) opt.jobs = static_cast<int>(*v);
  if (auto v = a.integer("threshold")) opt.user.threshold = static_cast<int>(*v);
  if (auto v = a.integer("patience")) opt.user.patience = static_cast<int>(*v);
  if (auto v = a.integer("generations")) opt.max_generations = static_cast<int>(*v);
  if (auto v = a.number("tolerance")) opt.user.tolerance = *v;
  if (!(opt.user.tolerance > 0)) throw UsageError("--tolerance must be > 0");
  if (auto v = a.get("fitness-scale"); v && !evolver::parse_fitness_scale(*v, opt.scale))
    throw UsageError("--fitness-scale is raw, normalized or rated-first");
  if (opt.runs < 1 || opt.jobs < 1 || opt.max_generations < 1 || opt.user.patience < 1 ||
      opt.user.threshold < 0 || opt.user.threshold > 10)
    throw UsageError("--runs, --jobs, --generations, --patience must be >= 1 and --threshold 1..10");
  auto rows = evolver::table29_rows();
  if (auto em = a.get("emotion")) {
    Emotion e{};
    if (!evolver::parse_emotion_name(*em, e) || e == Emotion::Neutral) throw UsageError("unknown emotion '" + *em + "'");
    std::erase_if(rows, [&](const evolver::StudyRow& r) { return r.emotion != e; });
  }
  std::fprintf(stderr, "experiment: %zu rows x %d simulated users...\n", rows.size(), opt.runs);
  const auto result = evolver::run_study(opt, rows);
  std::fputs(result.to_table().c_str(), stdout);
  write_outputs(a, result);
  return 0;
}

int comparison(const Args& a) {
  evolver::ComparisonOptions opt;
  opt.strategies = {evolver::Strategy::Mien};
  if (auto v = a.get("strategy")) {
    opt.strategies.clear();
    std::stringstream ss(*v);
    for (std::string item; std::getline(ss, item, ',');) {
      evolver::Strategy st{};
      if (!evolver::parse_strategy(item, st)) throw UsageError("--strategy takes mien, seed or seed,mien");
      if (std::find(opt.strategies.begin(), opt.strategies.end(), st) == opt.strategies.end()) opt.strategies.push_back(st);
    }
    if (opt.strategies.empty()) throw UsageError("--strategy takes mien, seed or seed,mien");
  }
  if (auto v = a.get("user")) {
    if (*v == "discerning") opt.user = evolver::UserModel::Discerning;
    else if (*v == "classic") opt.user = evolver::UserModel::Classic;
    else throw UsageError("--user is discerning or classic");
  }
  if (auto v = a.integer("runs")) opt.runs = static_cast<int>(*v);
  if (auto v = a.integer("seed")) opt.seed = static_cast<std::uint64_t>(*v);
  if (auto v = a.integer("jobs")) opt.jobs = static_cast<int>(*v);
  if (auto v = a.integer("generations")) opt.max_generations = static_cast<int>(*v);
  if (auto v = a.integer("population")) opt.mien_population = static_cast<int>(*v);
  if (auto v = a.integer("threshold")) opt.discerning.threshold = opt.classic.threshold = static_cast<int>(*v);
  if (auto v = a.integer("patience")) opt.discerning.patience = opt.classic.patience = static_cast<int>(*v);
  if (auto v = a.number("look")) {
    if (!(*v >= 0)) throw UsageError("--look must be >= 0");
    opt.discerning.look = *v;
  }
  if (opt.runs < 1 || opt.jobs < 1 || opt.max_generations < 1 || opt.discerning.patience < 1 ||
      opt.discerning.threshold < 1 || opt.discerning.threshold > 10 || opt.mien_population < 8)
    throw UsageError("--runs, --jobs, --generations, --patience must be >= 1, --threshold 1..10, --population >= 8");
  if (auto em = a.get("emotion")) {
    Emotion e{};
    if (!evolver::parse_emotion_name(*em, e) || e == Emotion::Neutral) throw UsageError("unknown emotion '" + *em + "'");
    opt.emotions = {e};
  }
  const std::size_t emotions = opt.emotions.empty() ? kBasicEmotions.size() : 1;
  std::fprintf(stderr, "experiment: %zu strateg%s x %zu emotion%s x %d %s users...\n", opt.strategies.size(),
               opt.strategies.size() == 1 ? "y" : "ies", emotions, emotions == 1 ? "" : "s", opt.runs,
               opt.user == evolver::UserModel::Discerning ? "discerning" : "classic");
  const auto result = evolver::run_comparison(opt);
  std::fputs(result.to_table().c_str(), stdout);
  write_outputs(a, result);
  if (auto p = a.get("markdown")) {
    write_file_atomic(*p, result.to_markdown());
  }
  return 0;
}

}  // namespace

int cmd_experiment(std::vector<std::string> words) {
  Args a(std::move(words), {"help", "table29"});
  if (a.has("help")) {
    std::fputs(kExperimentHelp, stdout);
    return 0;
  }
  if (a.has("table29")) {
    a.allow_only({"help", "table29", "runs", "seed", "jobs", "threshold", "patience", "generations", "emotion", "csv",
                  "json", "tolerance", "fitness-scale"});
    return table29(a);
  }
  a.allow_only({"help", "strategy", "user", "runs", "seed", "jobs", "threshold", "patience", "generations", "emotion",
                "csv", "json", "markdown", "population", "look"});
  return comparison(a);
}

}  // namespace mien::cli
