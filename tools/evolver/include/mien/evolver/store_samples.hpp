// mien/evolver/store_samples.hpp — the project store's face samples (the positive and
// negative faces of each emotion with their source) and trained surrogates
// (store_samples.cpp; tables `samples`, `surrogates`).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/emotion.hpp"
#include "mien/evolver/records.hpp"
#include "mien/evolver/samples.hpp"
#include "mien/evolver/store_base.hpp"
#include "mien/evolver/surrogate.hpp"

namespace mien::evolver {

class SampleStore : public virtual StoreBase {
 public:
  // Inserts the synthetic starter set for `e` unless the emotion already has one.
  // Returns the number inserted.
  int ensure_starter(Emotion e, const std::vector<std::string>& controls, const StarterOptions& opt = {});
  std::vector<FaceSample> samples(Emotion e);
  void add_sample(Emotion e, const FaceSample& s);

 protected:
  SampleStore() = default;
};

class SurrogateStore : public virtual StoreBase {
 public:
  std::int64_t save_surrogate(Emotion e, const Surrogate& net, const nlohmann::json& report);
  std::optional<StoredSurrogate> latest_surrogate(Emotion e);
  std::optional<StoredSurrogate> surrogate(std::int64_t id);

 protected:
  SurrogateStore() = default;
};

}  // namespace mien::evolver
