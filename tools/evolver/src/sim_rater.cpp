// sim_rater.cpp — the simulated users (see sim_rater.hpp).
#include "mien/evolver/sim_rater.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/face_facts.hpp"
#include "mien/evolver/random.hpp"
#include "mien/evolver/rater_options.hpp"
#include "mien/facs.hpp"

namespace mien::evolver {

SimRater::SimRater(Emotion emotion, std::vector<std::string> controls, SimUserOptions options)
    : emotion_(emotion), controls_(std::move(controls)), opt_(options) {
  const std::size_t n = controls_.size();
  wanted_.assign(n, 0.0f);
  weight_.assign(n, 0.35f);
  core_.assign(n, false);  // unwanted movement anywhere is noticed, less than the core
  Rng rng = derive_rng(opt_.seed, {kTagSimUser, static_cast<std::uint64_t>(emotion)});
  noise_sd_ = opt_.noise >= 0 ? opt_.noise : 0.4 + 0.5 * uniform01(rng);
  threshold_ = uniform_int(rng, 6, 8);  // drawn always, so the rest of the user is the same
  if (opt_.threshold > 0) threshold_ = opt_.threshold;
  const auto set = [&](int idx, float v, float care) {
    if (idx < 0) return;
    wanted_[static_cast<std::size_t>(idx)] = v;
    weight_[static_cast<std::size_t>(idx)] = care;
    core_[static_cast<std::size_t>(idx)] = true;
  };
  // The core: the emotion's Table-5 AUs (the ones the GA evolves), one of each "or"
  // pair for sure and the other only maybe, each at the user's own intensity.
  for (int i : target_indices(controls_, emotion)) set(i, uniformf(rng, 0.45f, 0.95f), 1.0f);
  for (const auto& [a, b] : alternative_aus(emotion)) {
    const int drop = uniform01(rng) < 0.5 ? a : b;
    set(au_index(controls_, drop), uniform01(rng) < 0.5 ? 0.0f : uniformf(rng, 0.15f, 0.6f), 0.8f);
  }
  // The personal touch: one or two plausible extras and maybe one more control.
  const auto extras = plausible_extra_aus(emotion);
  const int k = uniform_int(rng, 1, 2);
  for (int j = 0; j < k && !extras.empty(); ++j)
    set(au_index(controls_, extras[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(extras.size()) - 1))]),
        uniformf(rng, 0.2f, 0.5f), 0.8f);
  if (uniform01(rng) < 0.5) {
    static constexpr int touches[] = {14, 17, 38, 51, 52, 61, 62, 63, 64, 41};
    set(au_index(controls_, touches[uniform_int(rng, 0, 9)]), uniformf(rng, 0.2f, 0.45f), 0.6f);
  }
  // Composites are judged through the AUs they drive (effective face), never directly.
  for (Emotion e : kBasicEmotions) {
    const int c = composite_index(controls_, e);
    if (c >= 0) weight_[static_cast<std::size_t>(c)] = 0.0f;
  }
}

std::string SimRater::name() const { return "sim:seed=" + std::to_string(opt_.seed); }

double SimRater::quality(const std::vector<std::vector<float>>& keyframes) const {
  if (keyframes.empty()) return 0.0;
  double best = 0, sum = 0, realism = 1.0;
  std::vector<float> prev(controls_.size(), 0.0f);  // playback starts from neutral
  double worst_jump = 0;
  for (const auto& key : keyframes) {
    const auto eff = effective_face(controls_, key.data());
    // Distance to the wanted face: the mean squared error over the controls the user
    // cares about (scaled so that being 0.25 off everywhere costs 0.25), plus every
    // other movement, which is noticed whatever the emotion's size.
    double core = 0, core_w = 0, elsewhere = 0, total = 0;
    for (std::size_t i = 0; i < eff.size(); ++i) {
      const double diff = eff[i] - wanted_[i];
      if (core_[i]) {
        core += weight_[i] * diff * diff;
        core_w += weight_[i];
      } else {
        elsewhere += weight_[i] * eff[i] * eff[i];
      }
      total += eff[i];
      worst_jump = std::max(worst_jump, static_cast<double>(std::fabs(eff[i] - prev[i])));
    }
    const double d = (core_w > 0 ? 4.0 * core / core_w : 0.0) + elsewhere;
    prev = eff;
    auto at = [&](int au) {
      const int i = au_index(controls_, au);
      return i < 0 ? 0.0f : eff[static_cast<std::size_t>(i)];
    };
    // Realism of this key: implausible pairs, AUs contradicting the emotion, exaggeration.
    double real = 1.0;
    for (const auto& [a, b] : implausible_pairs())
      if (at(a) > 0.35f && at(b) > 0.35f) real *= 0.6;
    for (int au : conflicting_aus(emotion_))
      if (at(au) > 0.4f) real *= 1.0 - 0.3 * at(au);
    if (total > 6.0) real *= 0.85;  // grossly exaggerated
    const double match = std::exp(-d / opt_.tolerance) * real;
    best = std::max(best, match);
    sum += match;
  }
  const double mean = sum / static_cast<double>(keyframes.size());
  if (worst_jump > 0.9) realism *= 0.9;  // a snap, not a movement
  return std::clamp((0.5 * best + 0.5 * mean) * realism, 0.0, 1.0);
}

RateReply SimRater::rate(const RateRequest& request) {
  RateReply reply;
  int best = 0;
  for (const auto& c : request.candidates) {
    // Noise from (seed, generation, candidate): the same question gets the same answer,
    // so a resumed run matches an uninterrupted one.
    Rng rng = derive_rng(opt_.seed, {kTagSimNoise, static_cast<std::uint64_t>(request.generation),
                                     fnv1a(c.id)});
    const double q = quality(c.keyframes);
    const double raw = 1.0 + 9.0 * q + std::normal_distribution<double>(0.0, noise_sd_)(rng);
    const int r = std::clamp(static_cast<int>(std::lround(raw)), 1, 10);
    reply.ratings.push_back(r);
    best = std::max(best, r);
    if (opt_.add_samples && !c.keyframes.empty()) {
      if (r >= threshold_) reply.add_positive.push_back({c.id, static_cast<int>(c.keyframes.size()) - 1});
      else if (r <= 2) reply.add_negative.push_back({c.id, 0});
    }
  }
  best_so_far_ = std::max(best_so_far_, best);
  if (best >= threshold_) reply.decision = Decision::Satisfied;
  else if (request.generation >= opt_.patience) reply.decision = Decision::Abort;
  reply.retrain = opt_.retrain && (!reply.add_positive.empty() || !reply.add_negative.empty());
  return reply;
}

SimUserOptions parse_sim_spec(const std::string& spec) {
  SimUserOptions o;
  const RaterOption options[] = {
      {.name = "seed", .field = &o.seed},
      {.name = "threshold", .field = &o.threshold, .min = 0, .max = 10, .note = "0: the user's own, drawn in 6..8"},
      {.name = "patience", .field = &o.patience, .min = 1},
      {.name = "noise", .field = &o.noise, .note = "< 0: the user's own"},
      {.name = "tolerance", .field = &o.tolerance, .min = 0, .min_exclusive = true},
      {.name = "samples", .field = &o.add_samples},
      {.name = "retrain", .field = &o.retrain},
  };
  parse_rater_options(spec, "sim", options);
  return o;
}

}  // namespace mien::evolver
