// mien/evolver/surrogate_for_run.hpp — the surrogate a new run starts with, from a
// project: reused from the store while it is current, else trained on the project's
// samples and stored. Beside the surrogate, not in the store: it trains a network, and
// surrogate.hpp stays free of the store (the store keeps surrogates, so it includes it).
#pragma once

#include <string>
#include <vector>

#include "mien/emotion.hpp"
#include "mien/evolver/records.hpp"
#include "mien/evolver/store.hpp"
#include "mien/evolver/surrogate.hpp"

namespace mien::evolver {

// The surrogate a new run of `e` over `controls` starts with: the emotion's latest stored
// network when it takes that many inputs and was trained on every sample the project
// has, else one trained (with `train`) on the project's samples and stored; the
// synthetic starter set is added first if the emotion has none. `trained` is filled only
// when it trained. Throws StoreError, or std::invalid_argument when the samples cannot
// train a network.
StoredSurrogate surrogate_for_run(Store& store, Emotion e, const std::vector<std::string>& controls,
                                  const TrainOptions& train, SurrogateReport* trained = nullptr);

}  // namespace mien::evolver
