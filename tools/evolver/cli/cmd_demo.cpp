// cli/cmd_demo.cpp — `mien-evolver demo`, the quick start without a browser: evolve a
// small bank (anger, happiness, sadness) with the `mien` strategy and simulated
// discerning designers, run by run as `run` does (run_one.hpp), then play it through the
// runtime as a game would (play.hpp).
#include <cstdio>
#include <memory>

#include "args.hpp"
#include "commands.hpp"
#include "play.hpp"
#include "run_one.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/discerning_rater.hpp"
#include "mien/evolver/params.hpp"
#include "mien/evolver/project_lock.hpp"
#include "mien/mien.hpp"

namespace mien::cli {

int cmd_demo(std::vector<std::string> words) {
  const Args a(words);
  a.allow_only({"out", "project", "seed"});
  const std::string out = a.get_or("out", "mien-demo.mienbank");
  const std::string project = a.get_or("project", "mien-demo.db");
  const long long seed0 = a.integer("seed").value_or(1);
  // One writer per project: a demo already writing this project is not wiped under it.
  const evolver::ProjectLock lock(project);
  // A fresh demo each time: the project database and the bank are the demo's own.
  for (const std::string& f : {out, project, project + "-wal", project + "-shm"}) std::remove(f.c_str());
  std::printf("== evolving variants with the mien strategy (population %d, surrogate-screened, a model of each\n"
              "   designer's ratings choosing the eight shown), rated by simulated discerning designers\n",
              evolver::kMienDefaultPopulation);
  evolver::Store store(project);
  RunOutput output;
  output.bank = out;
  output.export_options.top_k = 3;
  output.export_options.min_rating = 6;
  for (const Emotion emotion : {Emotion::Anger, Emotion::Happiness, Emotion::Sadness}) {
    std::size_t have = 0;
    for (long long seed = seed0; have < 3 && seed < seed0 + 20; ++seed) {
      evolver::RunSettings settings;
      auto& g = settings.ga;
      g.strategy = evolver::Strategy::Mien;
      g.emotion = emotion;
      g.population = evolver::kMienDefaultPopulation;
      g.seed = static_cast<std::uint64_t>(seed);
      g.lock = {"AU51", "AU52", "AU61", "AU62", "AU63", "AU64"};  // head and eye turns, as advised
      g.validate();
      settings.controls = evolver::default_controls();
      const auto spec = "discerning:seed=" + std::to_string(seed);
      run_new(store, project, std::move(settings),
              [&](Emotion e, const std::vector<std::string>& controls) -> std::unique_ptr<evolver::Rater> {
                return std::make_unique<evolver::DiscerningRater>(e, controls, evolver::parse_discerning_spec(spec));
              },
              output);
      std::vector<std::uint8_t> bytes;
      try {
        bytes = bank::read_file(out);
      } catch (const bank::BankError&) {
        continue;  // nothing converged yet
      }
      const auto b = Bank::open(bytes.data(), bytes.size());
      if (b) have = b.value().variant_count(emotion);
    }
    if (have < 2)
      throw Failure("the simulated users accepted fewer than 2 " + std::string(name_of(emotion)) + " variants");
  }
  std::printf("\n== playing %s through the runtime, as a game would (anger asked three times)\n", out.c_str());
  return play(out, parse_steps("happiness,anger,anger,anger,sadness:0.5,neutral", 0.8f), 1.2f, 30.0f, 9,
              static_cast<std::uint64_t>(seed0));
}

}  // namespace mien::cli
