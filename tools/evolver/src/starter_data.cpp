// starter_data.cpp — the deterministic synthetic starter training set (see samples.hpp).
#include "mien/evolver/samples.hpp"

#include <algorithm>
#include <cmath>

#include "mien/bank/facs_targets.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/face_facts.hpp"
#include "mien/evolver/random.hpp"
#include "mien/facs.hpp"

namespace mien::evolver {

namespace {

struct Maker {
  Emotion e;
  const std::vector<std::string>& controls;
  Rng& rng;

  std::vector<float> blank() const { return std::vector<float>(controls.size(), 0.0f); }
  void set(std::vector<float>& f, int au, float v) const {
    const int i = au_index(controls, au);
    if (i >= 0) f[static_cast<std::size_t>(i)] = std::clamp(v, 0.0f, 1.0f);
  }
  float get(const std::vector<float>& f, int au) const {
    const int i = au_index(controls, au);
    return i >= 0 ? f[static_cast<std::size_t>(i)] : 0.0f;
  }

  // A credible face of emotion `em`: its prototype AUs at varied intensities (each AU
  // its own level around an overall intensity), sometimes through the composite.
  std::vector<float> prototype(Emotion em) const {
    auto f = blank();
    const float intensity = uniformf(rng, 0.35f, 1.0f);
    const int comp = composite_index(controls, em);
    const auto proto = facs::composite_aus(em);
    if (comp >= 0 && uniform01(rng) < 0.2) {
      f[static_cast<std::size_t>(comp)] = std::clamp(intensity * uniformf(rng, 0.85f, 1.1f), 0.0f, 1.0f);
      for (int au : proto)
        if (uniform01(rng) < 0.3) set(f, au, uniformf(rng, 0.0f, 0.3f));
    } else if (uniform01(rng) < 0.5) {
      // EMFACS form: the prototype AUs, then some of the other Table-5 AUs.
      for (int au : proto) set(f, au, std::max(0.25f, intensity * uniformf(rng, 0.5f, 1.5f)));
      for (int au : facs::target_aus(em)) {
        if (std::find(proto.begin(), proto.end(), au) != proto.end()) continue;
        if (uniform01(rng) < 0.6) set(f, au, uniformf(rng, 0.0f, 1.0f));
      }
    } else {
      // Table-5 form: every target AU, one of each "or" pair (the other maybe too).
      for (int au : facs::target_aus(em)) set(f, au, std::max(0.25f, intensity * uniformf(rng, 0.5f, 1.5f)));
      for (const auto& [a, b] : alternative_aus(em)) {
        const int drop = uniform01(rng) < 0.5 ? a : b;
        set(f, drop, uniform01(rng) < 0.5 ? 0.0f : uniformf(rng, 0.0f, 0.6f));
      }
    }
    const auto extras = plausible_extra_aus(em);
    const int k = uniform_int(rng, 0, 2);
    for (int j = 0; j < k && !extras.empty(); ++j)
      set(f, extras[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(extras.size()) - 1))],
          uniformf(rng, 0.05f, 0.4f));
    // Small harmless movement elsewhere (a glance, a slight head turn, a lip part):
    // up to three other AUs that neither contradict the emotion nor pair implausibly.
    const int m = uniform_int(rng, 0, 3);
    for (int j = 0; j < m; ++j) {
      const auto pool = random_movement_aus();
      const int au = pool[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(pool.size()) - 1))];
      const auto bad = conflicting_aus(em);
      if (std::find(bad.begin(), bad.end(), au) != bad.end()) continue;
      bool paired = false;
      for (const auto& [a, b] : implausible_pairs())
        if ((au == a && get(f, b) > 0.0f) || (au == b && get(f, a) > 0.0f)) paired = true;
      if (!paired && get(f, au) == 0.0f) set(f, au, uniformf(rng, 0.0f, 0.45f));
    }
    return f;
  }

  // The emotion's prototype too faint to read (intensity 0.05-0.25).
  std::vector<float> faint() const {
    auto f = blank();
    const float intensity = uniformf(rng, 0.05f, 0.25f);
    for (int au : facs::composite_aus(e)) set(f, au, intensity * uniformf(rng, 0.8f, 1.2f));
    return f;
  }

  // The emotion's prototype with at least half of its AUs missing (e.g. a smile
  // without the cheeks is not read as happiness when AU12 is the one missing).
  std::vector<float> partial() const {
    auto f = prototype(e);
    const auto proto = facs::composite_aus(e);
    std::vector<int> order(proto.begin(), proto.end());
    std::shuffle(order.begin(), order.end(), rng);
    const std::size_t drop = std::max<std::size_t>(1, (order.size() + 1) / 2);
    for (std::size_t k = 0; k < drop && k < order.size(); ++k) set(f, order[k], 0.0f);
    const int comp = composite_index(controls, e);
    if (comp >= 0) f[static_cast<std::size_t>(comp)] = 0.0f;
    return f;
  }

  std::vector<float> near_neutral() const {
    auto f = blank();
    const int k = uniform_int(rng, 0, 5);
    for (int j = 0; j < k; ++j)
      f[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(f.size()) - 1))] = uniformf(rng, 0.0f, 0.15f);
    return f;
  }

  std::vector<float> random_face() const {
    auto f = blank();
    const int k = uniform_int(rng, 3, 12);
    for (int j = 0; j < k; ++j)
      f[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(f.size()) - 1))] = uniformf(rng, 0.0f, 1.0f);
    return f;
  }

  std::vector<float> implausible() const {
    auto f = prototype(e);
    if (uniform01(rng) < 0.5) {
      const auto pairs = implausible_pairs();
      const auto& p = pairs[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(pairs.size()) - 1))];
      set(f, p.first, uniformf(rng, 0.6f, 1.0f));
      set(f, p.second, uniformf(rng, 0.6f, 1.0f));
    } else {
      const auto bad = conflicting_aus(e);
      const int k = uniform_int(rng, 1, 2);
      for (int j = 0; j < k && !bad.empty(); ++j)
        set(f, bad[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(bad.size()) - 1))],
            uniformf(rng, 0.6f, 1.0f));
      if (e == Emotion::Happiness && uniform01(rng) < 0.5) {  // the classic: AU1+AU4 maxed
        set(f, 1, 1.0f);
        set(f, 4, 1.0f);
      }
    }
    return f;
  }

  // The FACS reading of a face for emotion e: its EMFACS prototype AUs or its Table-5
  // AUs (one of each "or" pair) all visible (>= 0.25),
  // nothing contradicting it or implausible (> 0.35), not much else moving (other AUs
  // at most 0.7 each and 2.0 in sum; plausible extras count half).
  bool plausible(const std::vector<float>& f) const {
    const auto eff = effective_face(controls, f.data());
    auto at = [&](int au) {
      const int i = au_index(controls, au);
      return i < 0 ? 0.0f : eff[static_cast<std::size_t>(i)];
    };
    bool emfacs = true, table5 = true;
    for (int au : facs::composite_aus(e)) emfacs = emfacs && at(au) >= 0.25f;
    for (int au : facs::target_aus(e)) {
      bool alt_ok = false;
      for (const auto& [a, b] : alternative_aus(e))
        if ((au == a && at(b) >= 0.25f) || (au == b && at(a) >= 0.25f)) alt_ok = true;
      table5 = table5 && (at(au) >= 0.25f || alt_ok);
    }
    if (!emfacs && !table5) return false;
    for (int au : conflicting_aus(e))
      if (at(au) > 0.35f) return false;
    for (const auto& [a, b] : implausible_pairs())
      if (at(a) > 0.35f && at(b) > 0.35f) return false;
    const auto targets = facs::target_aus(e);
    const auto extras = plausible_extra_aus(e);
    float sum = 0;
    for (const auto& c : facs::kDefaultControls) {
      if (c.au == 0) continue;
      if (std::find(targets.begin(), targets.end(), c.au) != targets.end()) continue;
      const float v = at(c.au);
      const bool extra = std::find(extras.begin(), extras.end(), c.au) != extras.end();
      if (v > (extra ? 0.85f : 0.7f)) return false;
      sum += extra ? 0.5f * v : v;
    }
    return sum <= 2.0f;
  }

  // A face as the GA makes them: the target AUs anywhere in [0,1] plus 1-5 other AUs
  // anywhere in [0,1], labelled by plausible().
  FaceSample ga_like() const {
    auto f = blank();
    for (int i : target_indices(controls, e)) f[static_cast<std::size_t>(i)] = uniformf(rng, 0.0f, 1.0f);
    const int k = uniform_int(rng, 1, 5);
    for (int j = 0; j < k; ++j) {
      const auto pool = random_movement_aus();
      const int au = pool[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(pool.size()) - 1))];
      set(f, au, uniformf(rng, 0.0f, uniform01(rng) < 0.5 ? 0.4f : 1.0f));
    }
    const bool ok = plausible(f);
    return {f, ok, ok ? "starter:ga-like:plausible" : "starter:ga-like:implausible"};
  }

  // What an unconstrained GA individual looks like: the target AUs anywhere in [0,1]
  // and several strong random other controls.
  std::vector<float> random_extras() const {
    auto f = blank();
    const auto targets = target_indices(controls, e);
    for (int i : targets) f[static_cast<std::size_t>(i)] = uniformf(rng, 0.0f, 1.0f);
    std::vector<int> others;
    for (int i = 0; i < static_cast<int>(controls.size()); ++i) {
      if (std::find(targets.begin(), targets.end(), i) != targets.end()) continue;
      others.push_back(i);
    }
    const int k = uniform_int(rng, 3, 7);
    for (int j = 0; j < k && !others.empty(); ++j)
      f[static_cast<std::size_t>(others[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(others.size()) - 1))])] =
          uniformf(rng, 0.6f, 1.0f);
    return f;
  }
};

}  // namespace

std::vector<FaceSample> starter_samples(Emotion e, const std::vector<std::string>& controls,
                                        const StarterOptions& options) {
  Rng rng = derive_rng(options.seed, {kTagStarter, static_cast<std::uint64_t>(e)});
  Maker m{e, controls, rng};
  std::vector<FaceSample> out;
  const int n = std::max(options.count, 2);
  out.reserve(static_cast<std::size_t>(n));
  // A fifth of the set are GA-like faces labelled by the FACS rules (mostly negative);
  // the prototype positives make up the requested positive fraction of the rest.
  const int ga_like = n / 5;
  for (int i = 0; i < ga_like; ++i) out.push_back(m.ga_like());
  const int rest = n - ga_like;
  const int proto_pos = std::clamp(static_cast<int>(std::lround(rest * options.positive_fraction)), 1, rest - 1);
  for (int i = 0; i < proto_pos; ++i) out.push_back({m.prototype(e), true, "starter:prototype"});
  std::vector<Emotion> others;
  for (Emotion o : kBasicEmotions)
    if (o != e) others.push_back(o);
  const int negatives = rest - proto_pos;
  for (int i = 0; i < negatives; ++i) {
    const double u = static_cast<double>(i) / negatives;  // fixed mixture proportions
    if (u < 0.30) {
      const Emotion o = others[static_cast<std::size_t>(i) % others.size()];
      out.push_back({m.prototype(o), false, "starter:other-emotion:" + std::string(name_of(o))});
    } else if (u < 0.40) {
      out.push_back({m.near_neutral(), false, "starter:near-neutral"});
    } else if (u < 0.45) {
      out.push_back({m.faint(), false, "starter:faint"});
    } else if (u < 0.55) {
      out.push_back({m.partial(), false, "starter:partial"});
    } else if (u < 0.70) {
      out.push_back({m.random_face(), false, "starter:random"});
    } else if (u < 0.85) {
      out.push_back({m.implausible(), false, "starter:implausible"});
    } else {
      out.push_back({m.random_extras(), false, "starter:random-extras"});
    }
  }
  return out;
}

}  // namespace mien::evolver
