// cli/cmd_experiment.cpp — `mien-evolver experiment`: replays the dissertation's
// parameter study (Table 29 rows plus the surrogate switched off) with N seeded
// simulated users per row and prints convergence rate, satisfaction, generations and
// ratings to convergence beside the dissertation's figures; CSV and JSON on request.
#include <cstdio>
#include <fstream>

#include "args.hpp"
#include "commands.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/experiment.hpp"

namespace mien::cli {

namespace {
constexpr const char* kHelp = R"(usage: mien-evolver experiment [options]

Runs every row of the dissertation's Table 29 (population 20/100, n_r 3/5/7,
tournament 4/6/8, per emotion) and the same final rows with the surrogate off,
each with N simulated users (the same N seeds in every row).

  --runs N          simulated users per row (default 10, like the dissertation)
  --seed N          first user seed (default 1)
  --jobs N          worker threads (default 2)
  --threshold N     users' satisfaction threshold (default: each user's own, 6..8)
  --patience N      generations before a user gives up (default 5)
  --generations N   generation limit (default 20)
  --tolerance X     users' tolerance (sim option, default 1.0)
  --fitness-scale S raw (default), normalized or rated-first
  --emotion E       only the rows of this emotion
  --csv FILE        also write the table as CSV
  --json FILE       also write rows and surrogate reports as JSON
)";
}  // namespace

int cmd_experiment(std::vector<std::string> words) {
  Args a(std::move(words), {"help"});
  if (a.has("help")) {
    std::fputs(kHelp, stdout);
    return 0;
  }
  a.allow_only({"help", "runs", "seed", "jobs", "threshold", "patience", "generations", "emotion", "csv", "json",
                "tolerance", "fitness-scale"});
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
  if (auto p = a.get("csv")) {
    std::ofstream f(*p);
    if (!(f << result.to_csv())) throw Failure(*p + ": cannot write the CSV");
  }
  if (auto p = a.get("json")) {
    std::ofstream f(*p);
    if (!(f << result.to_json().dump(2) << '\n')) throw Failure(*p + ": cannot write the JSON");
  }
  return 0;
}

}  // namespace mien::cli
