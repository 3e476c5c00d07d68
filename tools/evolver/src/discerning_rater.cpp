// discerning_rater.cpp — the discerning simulated user (see discerning_rater.hpp).
//
// The model, in the order a designer looks at a candidate:
//  1. The face at its strongest (apex_pose: per AU the maximum over the keys, composites
//     folded in) against the face it wants: d = Σ w_i (apex_i − wanted_i)², w_i = 1 for
//     the AUs of its wanted face (the personal extra included) and 0.6 for every other
//     AU (movement nobody asked for is noticed); match = exp(−d / kShapeTolerance).
//  2. Realism: every plausibility rule (plausibility.hpp) broken in any key, each rule
//     counted once: × 0.35 per anatomical pair, × 0.25 per AU that contradicts the
//     emotion (an open-mouth sadness is not sadness).
//  3. Timing: the first key whose total activation reaches 90% of the animation's
//     strongest, as a fraction (k+1)/n of the n keys after the neutral start, against the
//     user's preferred onset; × (0.75 + 0.25·exp(−(Δ/0.35)²)) — timing matters, less
//     than shape.
//  4. Twitches: a key-to-key change of any AU above 0.55 (from the neutral start on) is
//     a snap, × 0.7; an AU that goes up, down and up again (or down, up, down), each
//     leg more than 0.15, is a twitch, × 0.75.
// quality = match × realism × timing × twitch, in [0,1].
//
// Rating an eight: absolute a = 1 + 9q; relative r = max(a, 1 + 3.5·q/q_max) (a person
// gives the best of a poor eight a 4-5, not a 1); a candidate whose apex lies within
// duplicate_distance of an earlier one in the eight, as a viewer sees it (VisibleMeasure,
// apex.hpp), loses 1.5 ("I already saw this") and the eight counts as one complaint;
// then noise N(0, σ), fixed per (seed, generation, candidate id) so that a question asked again after a resume gets the same
// answer; rounded and clamped to 1..10.
#include "mien/evolver/discerning_rater.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/credible_faces.hpp"
#include "mien/evolver/face_facts.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/evolver/random.hpp"
#include "mien/evolver/rater_options.hpp"

namespace mien::evolver {

namespace {

// --- the user's own variant (drawn once per seed and emotion) ---
constexpr double kLevelScaleLo = 0.6, kLevelScaleHi = 1.25;  // own level = credible level × U[lo, hi]
constexpr float kLevelMin = 0.25f, kLevelMax = 1.0f;          // ... clamped: never a trace, never beyond full
constexpr double kExtraChance = 0.6;                          // a personal extra AU this often
constexpr float kExtraLo = 0.2f, kExtraHi = 0.45f;            // ... at this level
constexpr double kOnsetLo = 0.35, kOnsetHi = 0.7;             // preferred onset (fraction of the keys)
constexpr double kNoiseLo = 0.3, kNoiseHi = 0.7;              // own rating noise s.d.

// --- judging one candidate ---
constexpr double kOtherAuCare = 0.6;      // weight of AUs outside the wanted face
// Shape tolerance: match = exp(−d / 0.16). Measured (default controls, seeds 1-100 per
// emotion, noise 0, each face shown as a smooth ramp reaching it at key 3 of 5):
//   own wanted face       q median 0.98-0.99 (p10 ≥ 0.91): rated 10, ≥ 8 for every seed;
//   plain credible face   q median 0.42-0.53 (p10 0.21-0.27, p90 0.74-0.86): rated 5-6,
//     3-7 for 65-86% of users (those whose own levels happen to sit near the credible
//     ones give it an 8: a designer may like the prototype);
//   other credible faces  q median 0.004-0.10: rated 1-2;
//   random animation      q mean < 0.001 (max 0.01).
// 0.18 put the plain face's median at 0.46-0.57 and 0.14 at 0.37-0.49; 0.16 centres it
// in the 0.35-0.65 ("a 4-6, not my variant") the model aims for.
constexpr double kShapeTolerance = 0.16;
constexpr double kPairViolation = 0.35;     // × per anatomical contradiction (each rule once)
constexpr double kEmotionViolation = 0.25;  // × per AU contradicting the emotion (each rule once)
constexpr double kOnsetReached = 0.9;       // "at the apex": 90% of the strongest key's activation
constexpr double kTimingWidth = 0.35;       // Δ onset of 0.35 costs e^-1 of the timing part
constexpr double kTimingFloor = 0.75;       // timing scales quality by at least this
constexpr double kSnapJump = 0.55;          // a key-to-key change above this is a snap
constexpr double kSnapFactor = 0.7;
constexpr double kTwitchLeg = 0.15;         // legs of an up-down-up longer than this
constexpr double kTwitchFactor = 0.75;

// --- rating an eight ---
constexpr double kRelativeSpan = 3.5;       // the best of an eight gets at least 1 + 3.5
constexpr double kDuplicatePenalty = 1.5;

// Number of monotone legs of one AU's track after the neutral start (0), counting only
// moves of more than kTwitchLeg away from the running extreme (a zigzag filter): 1 for a
// ramp, 2 for up-and-back, 3 or more for up-down-up (and, as AUs never go below 0,
// for every down-up-down, which needs an up first).
int legs(const std::vector<float>& track) {
  int n = 0, dir = 0;
  double ext = 0;
  for (float xf : track) {
    const double x = xf;
    if (dir == 0) {
      if (x > kTwitchLeg) { dir = 1; ext = x; n = 1; }
    } else if (dir > 0) {
      if (x > ext) ext = x;
      else if (ext - x > kTwitchLeg) { dir = -1; ext = x; ++n; }
    } else {
      if (x < ext) ext = x;
      else if (x - ext > kTwitchLeg) { dir = 1; ext = x; ++n; }
    }
  }
  return n;
}

}  // namespace

DiscerningRater::DiscerningRater(Emotion emotion, std::vector<std::string> controls, DiscerningOptions options)
    : emotion_(emotion), controls_(std::move(controls)), checker_(controls_, emotion_), opt_(options) {
  const std::size_t n = controls_.size();
  wanted_.assign(n, 0.0f);
  care_.assign(n, static_cast<float>(kOtherAuCare));
  for (Emotion e : kBasicEmotions) {  // composites read 0 in the face as seen
    const int c = composite_index(controls_, e);
    if (c >= 0) care_[static_cast<std::size_t>(c)] = 0.0f;
  }
  // Every draw happens whatever the options, so a user is the same person whether or
  // not its noise is overridden.
  Rng rng = derive_rng(opt_.seed, {kTagDiscerning, 0, static_cast<std::uint64_t>(emotion)});
  const auto faces = credible_faces(emotion);
  std::vector<int> keep;  // AU numbers the wanted face is built around
  if (!faces.empty()) {
    const CredibleFace& f = *faces[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(faces.size()) - 1))];
    for (const auto& [au, level] : f.aus) {
      const float own = std::clamp(level * uniformf(rng, static_cast<float>(kLevelScaleLo), static_cast<float>(kLevelScaleHi)),
                                   kLevelMin, kLevelMax);
      const int i = au_index(controls_, au);
      if (i < 0) continue;
      wanted_[static_cast<std::size_t>(i)] = own;
      care_[static_cast<std::size_t>(i)] = 1.0f;
      keep.push_back(au);
    }
  }
  const bool extra = uniform01(rng) < kExtraChance;
  const double extra_pick = uniform01(rng);
  const float extra_level = uniformf(rng, kExtraLo, kExtraHi);
  onset_ = kOnsetLo + (kOnsetHi - kOnsetLo) * uniform01(rng);
  const double own_noise = kNoiseLo + (kNoiseHi - kNoiseLo) * uniform01(rng);
  noise_sd_ = opt_.noise >= 0 ? opt_.noise : own_noise;
  // The credible faces are clean by construction; at the user's own levels they stay
  // so, but should a level push one over a threshold the face is repaired around its AUs.
  checker_.repair(wanted_, keep);
  // The personal extra: one of the AUs that plausibly accompany the emotion, among those
  // not in the face already and breaking no plausibility rule with it.
  if (extra) {
    std::vector<std::size_t> fits;
    for (int au : plausible_extra_aus(emotion_)) {
      const int i = au_index(controls_, au);
      if (i < 0 || wanted_[static_cast<std::size_t>(i)] > 0.0f) continue;
      auto with = wanted_;
      with[static_cast<std::size_t>(i)] = extra_level;
      if (checker_.violations(with).empty()) fits.push_back(static_cast<std::size_t>(i));
    }
    if (!fits.empty()) {
      const auto i = fits[std::min(fits.size() - 1, static_cast<std::size_t>(extra_pick * static_cast<double>(fits.size())))];
      wanted_[i] = extra_level;
      care_[i] = 1.0f;
    }
  }
  wanted_look_ = visible_measure(checker_.controls()).project(wanted_);
}

std::string DiscerningRater::name() const { return "discerning:seed=" + std::to_string(opt_.seed); }

double DiscerningRater::quality(const std::vector<std::vector<float>>& keyframes) const {
  if (keyframes.empty()) return 0.0;
  const std::size_t n = controls_.size();
  // 1. Shape of the apex.
  const auto apex = apex_pose(checker_.fold(), keyframes);  // throws on a wrongly sized key
  double match = 0;
  if (opt_.look > 0) {  // as a viewer sees it (DiscerningOptions::look)
    const double dv = VisibleMeasure::between(visible_measure(checker_.controls()).project(apex), wanted_look_);
    match = std::exp(-(dv * dv) / (opt_.look * opt_.look));
  } else {
    double d = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double diff = static_cast<double>(apex[i]) - wanted_[i];
      d += care_[i] * diff * diff;
    }
    match = std::exp(-d / kShapeTolerance);
  }

  // The face as seen, key by key, after the neutral start.
  std::vector<std::vector<float>> eff;
  eff.reserve(keyframes.size());
  for (const auto& key : keyframes) eff.push_back(checker_.fold().apply(key.data()));

  // 2. Realism: each broken rule once, whichever keys break it.
  std::set<const PlausibilityRule*> broken;
  for (const auto& key : keyframes)
    for (const auto& v : checker_.violations(key)) broken.insert(v.rule);
  double realism = 1.0;
  for (const auto* r : broken)
    realism *= r->kind == PlausibilityRule::Kind::Pair ? kPairViolation : kEmotionViolation;

  // 3. Timing: when the face reaches (90% of) its strongest.
  std::vector<double> total(eff.size(), 0.0);
  for (std::size_t k = 0; k < eff.size(); ++k)
    for (float v : eff[k]) total[k] += v;
  const double strongest = *std::max_element(total.begin(), total.end());
  double timing = 1.0;
  if (strongest > 0) {
    std::size_t k = 0;
    while (k + 1 < total.size() && total[k] < kOnsetReached * strongest) ++k;
    const double at = static_cast<double>(k + 1) / static_cast<double>(eff.size());
    const double z = (at - onset_) / kTimingWidth;
    timing = kTimingFloor + (1.0 - kTimingFloor) * std::exp(-z * z);
  }

  // 4. Twitches: snaps and up-down-up.
  double jump = 0;
  bool twitch = false;
  std::vector<float> track(eff.size());
  for (std::size_t i = 0; i < n; ++i) {
    float prev = 0.0f;
    for (std::size_t k = 0; k < eff.size(); ++k) {
      jump = std::max(jump, static_cast<double>(std::fabs(eff[k][i] - prev)));
      prev = eff[k][i];
      track[k] = eff[k][i];
    }
    if (!twitch && legs(track) >= 3) twitch = true;
  }
  double motion = 1.0;
  if (jump > kSnapJump) motion *= kSnapFactor;
  if (twitch) motion *= kTwitchFactor;

  return std::clamp(match * realism * timing * motion, 0.0, 1.0);
}

RateReply DiscerningRater::rate(const RateRequest& request) {
  RateReply reply;
  const std::size_t m = request.candidates.size();
  std::vector<double> q(m);
  std::vector<std::vector<float>> apex(m);
  double q_max = 0;
  for (std::size_t j = 0; j < m; ++j) {
    q[j] = quality(request.candidates[j].keyframes);
    apex[j] = visible_measure(checker_.controls()).project(apex_pose(checker_.fold(), request.candidates[j].keyframes));
    q_max = std::max(q_max, q[j]);
  }
  bool complained = false;
  int best = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const auto& c = request.candidates[j];
    double r = 1.0 + 9.0 * q[j];
    if (q_max > 0) r = std::max(r, 1.0 + kRelativeSpan * (q[j] / q_max));
    for (std::size_t i = 0; i < j; ++i)
      if (VisibleMeasure::between(apex[i], apex[j]) < opt_.duplicate_distance) {
        r -= kDuplicatePenalty;
        complained = true;
        break;
      }
    // Noise from (seed, generation, candidate): the same question gets the same answer,
    // so a resumed run matches an uninterrupted one.
    Rng rng = derive_rng(opt_.seed, {kTagDiscerning, 1, static_cast<std::uint64_t>(request.generation), fnv1a(c.id)});
    r += std::normal_distribution<double>(0.0, noise_sd_)(rng);
    const int rating = std::clamp(static_cast<int>(std::lround(r)), 1, 10);
    reply.ratings.push_back(rating);
    best = std::max(best, rating);
  }
  if (complained) ++complaints_;
  if (best >= opt_.threshold) reply.decision = Decision::Satisfied;
  else if (request.generation >= opt_.patience) reply.decision = Decision::Abort;
  return reply;
}

DiscerningOptions parse_discerning_spec(const std::string& spec) {
  DiscerningOptions o;
  const RaterOption options[] = {
      {.name = "seed", .field = &o.seed},
      {.name = "threshold", .field = &o.threshold, .min = 1, .max = 10},
      {.name = "patience", .field = &o.patience, .min = 1},
      {.name = "noise", .field = &o.noise, .note = "< 0: the user's own"},
      {.name = "duplicates", .field = &o.duplicate_distance, .min = 0, .note = "0: no complaints"},
      {.name = "look", .field = &o.look, .min = 0, .note = "0: judged by AU weights"},
  };
  parse_rater_options(spec, "discerning", options);
  return o;
}

}  // namespace mien::evolver
