// cli/cmd_train.cpp — `mien-evolver train`: trains the surrogate of one emotion (or
// all six) on the project's face samples (or the synthetic starter set) and prints
// the dissertation's Tables 15-21 style report: samples, confusion matrix, TPR, FPR,
// MSE, ROC points and AUC on the held-out 20%.
#include <cstdio>
#include <fstream>
#include <memory>

#include "args.hpp"
#include "commands.hpp"
#include "mien/tools/write_file.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/project_lock.hpp"
#include "mien/evolver/store.hpp"
#include "mien/evolver/surrogate.hpp"

namespace mien::cli {

namespace {

constexpr const char* kTrainHelp = R"(usage: mien-evolver train --emotion E|all [options]

Trains one FANN classifier per emotion (inputs: all rig controls, 30 hidden, 1 output,
sigmoid, RPROP, to MSE 0.001 or the epoch cap) on an 80/20 split and prints the
held-out report (confusion matrix, TPR, FPR, ROC, AUC).

  --emotion E|all    anger, disgust, fear, happiness, sadness, surprise, or all
  --project P        train on P's face samples (starter set added if missing) and
                     store the trained surrogates in P; without it the synthetic
                     starter set is used and nothing is saved. With --project it
                     writes P, so it is refused while a studio or run has P open
  --seed N           split and initial weights (default 1)
  --hidden N         hidden neurons (default 30)
  --epochs N         epoch cap (default 600)
  --mse X            target training MSE (default 0.001)
  --roc              print the ROC points too
  --json FILE        also write the reports as JSON
)";

void print_report(const evolver::SurrogateReport& r, bool roc) {
  const auto& c = r.test.confusion;
  std::printf("Neural network: %s\n", std::string(name_of(r.emotion)).c_str());
  std::printf("  training samples   %5d  (%d positive)\n", r.train_samples, r.train_positives);
  std::printf("  testing samples    %5d  (%d positive)\n", r.test_samples, r.test_positives);
  std::printf("  false positive     %5d\n  false negative     %5d\n", c.fp, c.fn);
  std::printf("  true negative      %5d\n  true positive      %5d\n", c.tn, c.tp);
  std::printf("  true positive rate %7.3f\n  false positive rate%7.3f\n", c.tpr(), c.fpr());
  std::printf("  AUC                %7.3f\n", r.test.auc);
  std::printf("  training MSE       %9.5f  after %d epochs;  test MSE %.5f\n", r.train_mse, r.epochs, r.test.mse);
  if (roc) {
    std::printf("  ROC (threshold: TPR/FPR):");
    for (const auto& p : r.test.roc) std::printf(" %.2f:%.3f/%.3f", p.threshold, p.tpr, p.fpr);
    std::printf("\n");
  }
}

}  // namespace

int cmd_train(std::vector<std::string> words) {
  Args a(std::move(words), {"help", "roc"});
  if (a.has("help")) {
    std::fputs(kTrainHelp, stdout);
    return 0;
  }
  a.allow_only({"help", "roc", "emotion", "project", "seed", "hidden", "epochs", "mse", "json"});
  const std::string which = a.get_or("emotion", "");
  if (which.empty()) throw UsageError("--emotion is required (an emotion or 'all')");
  std::vector<Emotion> emotions;
  if (which == "all") {
    emotions.assign(kBasicEmotions.begin(), kBasicEmotions.end());
  } else {
    Emotion e{};
    if (!evolver::parse_emotion_name(which, e) || e == Emotion::Neutral)
      throw UsageError("unknown emotion '" + which + "'");
    emotions.push_back(e);
  }
  evolver::TrainOptions opt;
  if (auto v = a.integer("seed")) opt.seed = static_cast<std::uint64_t>(*v);
  if (auto v = a.integer("hidden")) opt.hidden = static_cast<int>(*v);
  if (auto v = a.integer("epochs")) opt.max_epochs = static_cast<int>(*v);
  if (auto v = a.number("mse")) opt.desired_mse = *v;
  if (opt.hidden < 1 || opt.max_epochs < 1) throw UsageError("--hidden and --epochs must be >= 1");

  const auto& controls = evolver::default_controls();
  std::unique_ptr<evolver::ProjectLock> lock;  // one writer per project
  std::unique_ptr<evolver::Store> store;
  if (auto p = a.get("project")) {
    lock = std::make_unique<evolver::ProjectLock>(*p);
    store = std::make_unique<evolver::Store>(*p);
  }

  nlohmann::json all = nlohmann::json::array();
  for (Emotion e : emotions) {
    std::vector<evolver::FaceSample> samples;
    if (store) {
      store->ensure_starter(e, controls);
      samples = store->samples(e);
    } else {
      samples = evolver::starter_samples(e, controls);
    }
    evolver::SurrogateReport rep;
    evolver::Surrogate net;
    try {
      net = evolver::Surrogate::train(e, samples, static_cast<int>(controls.size()), opt, &rep);
    } catch (const std::invalid_argument& ex) {
      throw Failure(ex.what());
    }
    print_report(rep, a.has("roc"));
    auto j = rep.to_json();
    j["train_options"] = opt.to_json();
    if (store) {
      const auto id = store->save_surrogate(e, net, j);
      std::printf("  saved as surrogate %lld in %s\n", static_cast<long long>(id), store->path().c_str());
    }
    std::printf("\n");
    all.push_back(j);
  }
  if (auto path = a.get("json")) {
    write_file_atomic(*path, all.dump(2) + '\n');  // mien/tools/write_file.hpp
  }
  return 0;
}

}  // namespace mien::cli
