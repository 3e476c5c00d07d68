// cli/run_one.cpp — one evolver run as the CLI shows it (see run_one.hpp).
#include "run_one.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "args.hpp"
#include "mien/evolver/start_faces.hpp"
#include "mien/evolver/surrogate_for_run.hpp"
#include "mien/tools/write_file.hpp"

namespace mien::cli {
namespace {

// The one form of a run stopped mid-way (a rater's refusal, timeout or death, or any
// other failure after the run was stored): what happened, and how to go on.
std::string saved_in(const std::string& run_id, const std::string& project) {
  return "run " + run_id + " is saved in " + project + " (continue it with --resume " + run_id + ")";
}

Failure stopped(const std::string& what, const evolver::Session& session, const std::string& project) {
  return Failure(what + "; " + saved_in(session.run_id(), project));
}

evolver::RunStop stop_of(SignalStop* signals) { return signals ? evolver::RunStop(signals->token()) : evolver::RunStop(); }

// The bank export a `run --bank` promises, as stored in the project before the run can
// converge (ExportStore::set_pending_export): a kill between convergence and the bank write
// leaves it there, and `--resume` finishes it.
evolver::PendingExport pending_spec(const RunOutput& output) {
  evolver::PendingExport p;
  p.bank = std::filesystem::absolute(output.bank).string();
  p.top_k = output.export_options.top_k;
  p.min_rating = output.export_options.min_rating;
  p.min_distance = output.export_options.min_distance;
  p.bank_name = output.export_options.bank_name;
  return p;
}

RunOutput with_pending(RunOutput output, const evolver::PendingExport& spec) {
  output.bank = spec.bank;
  output.export_options.top_k = spec.top_k;
  output.export_options.min_rating = spec.min_rating;
  output.export_options.min_distance = spec.min_distance;
  output.export_options.bank_name = spec.bank_name;
  return output;
}

// Test seam: MIEN_EVOLVER_TEST_KILL_AT_EXPORT=before ends the process as a kill would,
// after the run is stored converged and just before the bank write.
void test_kill_at(std::string_view when) {
  const char* v = std::getenv("MIEN_EVOLVER_TEST_KILL_AT_EXPORT");
  if (v && when == v) std::_Exit(137);
}

// Adds a converged run's variants to output.bank (skipping ids an interrupted export
// already wrote), then clears the run's pending export.
void export_run(evolver::Store& store, const std::string& project, const std::string& run_id,
                const evolver::RunSettings& settings, const evolver::RunOutcome& out, const std::string& rater,
                const RunOutput& output) {
  auto options = output.export_options;
  options.skip_existing = true;  // ids name the run: only an interrupted export of it has them
  std::vector<std::string> ids;
  test_kill_at("before");
  try {
    ids = evolver::export_to_bank(output.bank, settings, out, rater, options);
  } catch (const std::exception& ex) {
    throw Failure(std::string(ex.what()) + "; run " + run_id + " is converged in " + project +
                  " (finish the export with --resume " + run_id + ")");
  }
  store.clear_pending_export(run_id);
  for (const auto& id : ids) std::printf("added %s to %s\n", id.c_str(), output.bank.c_str());
}

void write_json(const RunOutput& output, const evolver::RunOutcome& out) {
  if (output.json.empty()) return;
  write_file_atomic(output.json, out.to_json().dump(2) + '\n');  // mien/tools/write_file.hpp
}

evolver::RunOutcome finish(evolver::Session& session, evolver::Store& store, evolver::Rater& rater,
                           const evolver::RunSettings& settings, const std::string& project,
                           const RunOutput& output, SignalStop* signals) {
  evolver::RunOutcome out;
  if (signals) signals->set_last_words("stopped while writing the project; " + saved_in(session.run_id(), project));
  try {
    out = session.run([](const evolver::GenerationReport& r) {
      std::printf("gen %2d  subjective best %2d mean %5.2f  |  surrogate best %5.2f mean %5.2f  |  distinct %.2f (visible %.3f)  %s%s\n",
                  r.generation, r.best_subjective, r.mean_subjective, r.best_surrogate, r.mean_surrogate,
                  r.min_distance, r.min_visible, evolver::to_string(r.decision), r.retrained ? " (retrained)" : "");
      std::fflush(stdout);
    }, stop_of(signals));
  } catch (const std::exception& ex) {
    throw stopped(ex.what(), session, project);
  }

  std::printf("result: %s after %d generation%s, %d ratings, satisfaction %d", evolver::to_string(out.status),
              out.generations, out.generations == 1 ? "" : "s", out.ratings, out.satisfaction);
  if (out.best) std::printf(", best %s (generation %d, rated %d)", out.best->id.c_str(), out.best->generation, out.best->rating);
  std::printf("\n");

  if (!output.bank.empty()) {
    if (out.status == evolver::RunStatus::Converged) {
      std::fflush(stdout);
      export_run(store, project, session.run_id(), settings, out, rater.name(), output);
    } else {
      store.clear_pending_export(session.run_id());
      std::printf("not converged: nothing added to %s\n", output.bank.c_str());
    }
  }
  write_json(output, out);
  return out;
}

}  // namespace

evolver::RunOutcome run_new(evolver::Store& store, const std::string& project, evolver::RunSettings settings,
                            const RaterFactory& make_rater, const RunOutput& output, SignalStop* signals) {
  const auto& g = settings.ga;
  const std::string em(name_of(g.emotion));
  evolver::Surrogate net;
  std::int64_t net_id = 0;
  if (g.use_surrogate) {
    evolver::SurrogateReport rep;
    auto s = evolver::surrogate_for_run(store, g.emotion, settings.controls, settings.train, &rep);
    net = std::move(s.net);
    net_id = s.id;
    if (rep.test_samples > 0)
      std::printf("trained the %s surrogate: TPR %.3f FPR %.3f AUC %.3f (held-out %d)\n",
                  em.c_str(), rep.test.confusion.tpr(), rep.test.confusion.fpr(), rep.test.auc, rep.test_samples);
  }
  if (g.strategy == evolver::Strategy::Mien) {
    try {
      settings.start = evolver::start_faces(g.emotion, settings.controls, output.bank, store.samples(g.emotion));
    } catch (const std::exception& ex) {
      throw Failure(ex.what());
    }
  }
  const auto rater = make_rater(g.emotion, settings.controls);
  evolver::Session session(settings, *rater, &store, std::move(net), net_id);
  if (g.strategy == evolver::Strategy::Mien)
    std::printf("run %s: %s, strategy mien, population %d, genes %d, %zu start faces from bank and samples, rater %s\n",
                session.run_id().c_str(), em.c_str(), g.population, g.genes, settings.start.size(),
                rater->name().c_str());
  else
    std::printf("run %s: %s, strategy seed, population %d, genes %d, n_r %d, tournament %d, rater %s\n",
                session.run_id().c_str(), em.c_str(), g.population, g.genes, g.random_controls,
                g.tournament, rater->name().c_str());
  std::fflush(stdout);
  if (!output.bank.empty()) store.set_pending_export(session.run_id(), pending_spec(output));
  return finish(session, store, *rater, settings, project, output, signals);
}

evolver::RunOutcome run_resumed(evolver::Store& store, const std::string& project, const std::string& run_id,
                                const RaterFactory& make_rater, const RunOutput& output, SignalStop* signals) {
  auto rec = store.run(run_id);
  if (!rec) throw Failure(project + ": no run '" + run_id + "'");
  const auto settings = evolver::RunSettings::from_json(rec->params);
  const auto pending = store.pending_export(run_id);
  if (rec->status == evolver::RunStatus::Converged && pending) {
    // Killed between convergence and the bank write: finish that export, nothing else.
    const auto out = evolver::RunOutcome::from_stored(*rec, store.rated(run_id));
    const auto promised = with_pending(output, *pending);
    std::printf("run %s converged; finishing its export to %s\n", run_id.c_str(), promised.bank.c_str());
    export_run(store, project, run_id, settings, out, rec->rater, promised);
    write_json(output, out);
    return out;
  }
  // The bank given now replaces the one promised before; without one, the promise holds.
  RunOutput effective = output;
  if (!output.bank.empty()) {
    if (rec->status == evolver::RunStatus::Running) store.set_pending_export(run_id, pending_spec(output));
  } else if (pending) {
    effective = with_pending(output, *pending);
  }
  const auto rater = make_rater(settings.ga.emotion, settings.controls);
  if (signals) signals->set_last_words("stopped while reading the project; " + saved_in(run_id, project));
  auto session = [&] {
    try {
      return evolver::Session::resume(store, run_id, *rater, stop_of(signals));
    } catch (const evolver::Stopped& ex) {
      throw Failure(ex.what() + ("; " + saved_in(run_id, project)));
    }
  }();
  std::printf("resuming run %s (%s) in %s\n", run_id.c_str(), std::string(name_of(settings.ga.emotion)).c_str(),
              project.c_str());
  std::fflush(stdout);
  return finish(session, store, *rater, settings, project, effective, signals);
}

}  // namespace mien::cli
