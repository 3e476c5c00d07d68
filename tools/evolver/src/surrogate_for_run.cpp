// surrogate_for_run.cpp — a new run's surrogate, reused or trained (see surrogate_for_run.hpp).
#include "mien/evolver/surrogate_for_run.hpp"

#include <cstddef>
#include <utility>

namespace mien::evolver {

StoredSurrogate surrogate_for_run(Store& store, Emotion e, const std::vector<std::string>& controls,
                                  const TrainOptions& train, SurrogateReport* trained) {
  store.ensure_starter(e, controls);
  auto stored = store.latest_surrogate(e);
  auto samples = store.samples(e);
  // The latest surrogate serves while it was trained on every sample the project has;
  // samples added since (a rater's additions, a `mien` run's rated candidates) retrain it.
  const auto trained_on = [](const nlohmann::json& r) {
    return r.value("train_samples", 0) + r.value("test_samples", 0);
  };
  if (stored && stored->net.inputs() == static_cast<int>(controls.size()) &&
      static_cast<std::size_t>(trained_on(stored->report)) >= samples.size())
    return std::move(*stored);
  SurrogateReport rep;
  StoredSurrogate out;
  out.net = Surrogate::train(e, samples, static_cast<int>(controls.size()), train, &rep);
  out.report = rep.to_json();
  out.id = store.save_surrogate(e, out.net, out.report);
  if (trained) *trained = rep;
  return out;
}

}  // namespace mien::evolver
