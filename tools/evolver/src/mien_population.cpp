// mien_population.cpp — the `mien` strategy (see mien_population.hpp).
#include "mien/evolver/mien_population.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "mien/bank/facs_targets.hpp"
#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/credible_faces.hpp"
#include "mien/evolver/face_facts.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/facs.hpp"

namespace mien::evolver {

namespace {

// Share of each generation's children by origin (the rest recombine the best three).
constexpr double kFreshShare = 0.25;      // new credible starts: exploration
constexpr double kMutateBestShare = 0.25; // the best-rated motion, mutated
constexpr double kSigmaMin = 0.05, kSigmaSpan = 0.15;  // mutation s.d.: kSigmaMin + kSigmaSpan × (10 − best)/9
constexpr double kAddAu = 0.25;           // a mutation adds one AU ...
constexpr double kAddExtra = 0.7;         // ... mostly one of the emotion's plausible extras
constexpr double kFreshExtra = 0.5;       // a fresh start gets one plausible extra
constexpr int kExploit = 1;               // shown by the model's mean; the rest by expected improvement
constexpr int kOutsideShown = 1;          // shown from outside the trust region (exploration)
constexpr float kProbeStep = 0.2f;        // probes of the best: one AU ± this
// trust radius: (kTrustMin + kTrustSpan × (10 − best)/9) × kDistinctVisible
constexpr double kTrustMin = 0.6, kTrustSpan = 0.8;
constexpr int kParents = 3;               // the best-rated motions recombined
constexpr float kTimingFeatureScale = 1.0f;  // weight of the onset in the model's input

// The trust region's radius around the best-rated faces, as a viewer sees them
// (VisibleMeasure, in units of kDistinctVisible): wide while the best rating is poor,
// narrow once the designer is close — but never so narrow that it cannot hold eight
// visibly different faces.
double trust_radius(double best_rating) {
  return (kTrustMin + kTrustSpan * std::clamp((10.0 - best_rating) / 9.0, 0.0, 1.0)) * kDistinctVisible;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

std::vector<int> mien_evolving_set(const GaParams& p, const std::vector<std::string>& controls,
                                   const std::vector<StartFace>& start) {
  std::vector<int> set;
  if (!p.evolve.empty()) {
    set = control_indices(p.evolve, controls);
  } else {
    set = target_indices(controls, p.emotion);
    for (const auto* f : credible_faces(p.emotion))
      for (const auto& [au, level] : f->aus)
        if (int i = au_index(controls, au); i >= 0) set.push_back(i);
    for (int au : plausible_extra_aus(p.emotion))
      if (int i = au_index(controls, au); i >= 0) set.push_back(i);
    // The designer's own faces (bank variants, samples) may move other AUs too.
    for (const auto& f : start)
      for (std::size_t i = 0; i < f.w.size() && i < controls.size(); ++i)
        if (f.w[i] > 0.05f) set.push_back(static_cast<int>(i));
  }
  // Composites never evolve under mien: they move a whole prototype at once.
  std::erase_if(set, [&](int i) { return facs::parse_composite(controls[static_cast<std::size_t>(i)]).has_value(); });
  finish_evolving_set(set, p, controls);
  return set;
}

double gauss(Rng& rng, double sd) { return std::normal_distribution<double>(0.0, sd)(rng); }

}  // namespace

void MienPopulation::set_up() {
  params_.validate();
  evolving_ = mien_evolving_set(params_, controls_, start_);
  visible_ = &visible_measure(controls_);
  for (int au : facs::target_aus(params_.emotion)) keep_aus_.push_back(au);
  for (int au : facs::composite_aus(params_.emotion)) keep_aus_.push_back(au);
  for (int au : signature_.aus()) keep_aus_.push_back(au);
  for (const auto& c : controls_) regions_.push_back(region_of(c));
  for (int au : plausible_extra_aus(params_.emotion))
    if (int i = au_index(controls_, au); i >= 0 && contains(evolving_, i)) extras_.push_back(i);
}

MienPopulation::MienPopulation(GaParams params, std::vector<std::string> controls, std::vector<StartFace> start)
    : params_(std::move(params)),
      controls_(std::move(controls)),
      start_(std::move(start)),
      checker_(controls_, params_.emotion),
      signature_(controls_, params_.emotion) {
  set_up();
  for (const auto& s : start_)
    if (s.w.size() != controls_.size()) throw std::invalid_argument("a start face has the wrong number of weights");
  Rng rng = derive_rng(params_.seed, {kTagMienInit});
  members_.reserve(static_cast<std::size_t>(params_.population));
  // The credible faces themselves, at their table levels, come first: generation 1
  // shows each of them once, so the first eight tells which face the designer means.
  for (const auto* f : credible_faces(params_.emotion)) {
    if (members_.size() + 1 >= static_cast<std::size_t>(params_.population)) break;
    Motion m;
    m.apex = to_weights(*f, controls_);
    members_.push_back(child_of(m));
  }
  plain_ = members_.size();
  while (members_.size() < static_cast<std::size_t>(params_.population)) members_.push_back(fresh(rng));
  feats_ = features_of(members_, {}, "making the first generation");
}

MienPopulation::MienPopulation(GaParams params, std::vector<std::string> controls, std::vector<StartFace> start,
                               int generation, std::vector<Chromosome> members, std::vector<Chromosome> archive,
                               std::uint64_t next_id, const RunStop& stop)
    : params_(std::move(params)),
      controls_(std::move(controls)),
      start_(std::move(start)),
      checker_(controls_, params_.emotion),
      signature_(controls_, params_.emotion) {
  set_up();
  generation_ = generation;
  next_id_ = next_id;
  members_ = std::move(members);
  if (generation_ == 1)  // as the first constructor laid them out
    plain_ = std::min(credible_faces(params_.emotion).size(),
                      static_cast<std::size_t>(std::max(0, params_.population - 1)));
  archive_ = std::move(archive);
  const std::size_t flat = controls_.size() + 2 + kRegionCount;
  for (const auto* list : {&members_, &archive_})
    for (std::size_t i = 0; i < list->size(); ++i) {
      stop.check(i, "restoring");
      const auto& m = (*list)[i];
      if (m.genes != params_.genes || m.controls != static_cast<int>(controls_.size()) ||
          m.w.size() != static_cast<std::size_t>(m.genes) * controls_.size() || m.motion.size() != flat)
        throw std::invalid_argument("restored mien population does not match the run's genes/controls");
    }
  feats_ = features_of(members_, stop, "restoring");
  archive_feats_ = features_of(archive_, stop, "restoring");
  archive_changed();
}

std::vector<MienPopulation::Features> MienPopulation::features_of(const std::vector<Chromosome>& members,
                                                                  const RunStop& stop, std::string_view where) const {
  std::vector<Features> out;
  out.reserve(members.size());
  for (std::size_t i = 0; i < members.size(); ++i) {
    stop.check(i, where);
    out.push_back(features(members[i]));
  }
  return out;
}

void MienPopulation::archive_changed() {
  ranked_.resize(archive_.size());
  std::iota(ranked_.begin(), ranked_.end(), std::size_t{0});
  std::stable_sort(ranked_.begin(), ranked_.end(), [&](std::size_t a, std::size_t b) {
    const Chromosome &ca = archive_[a], &cb = archive_[b];
    return ca.rating != cb.rating ? ca.rating > cb.rating : ca.id > cb.id;
  });
}

Chromosome MienPopulation::child_of(const Motion& src) {
  Motion m = src;
  for (std::size_t i = 0; i < m.apex.size(); ++i)
    if (!contains(evolving_, static_cast<int>(i))) m.apex[i] = 0.0f;
  m.clamp();
  checker_.repair(m.apex, keep_aus_);
  // The emotion's signature at a readable level in the rendered keys (the apex times
  // each region's sampled peak envelope), raised among the evolving AUs by an
  // alternative that breaks no plausibility rule where there is one; then the table
  // once more in case the raise met a rule no alternative avoids.
  const auto env = peak_envelope(m, params_.genes, regions_);
  if (signature_.repair(m.apex, evolving_, &checker_, env) > 0) checker_.repair(m.apex, keep_aus_);
  Chromosome c;
  c.id = next_id_++;
  c.genes = params_.genes;
  c.controls = static_cast<int>(controls_.size());
  c.w.assign(static_cast<std::size_t>(c.genes) * controls_.size(), 0.0f);
  render(m, c.genes, regions_, c.w);

  c.motion = m.flatten();
  return c;
}

Chromosome MienPopulation::fresh(Rng& rng) {
  Motion m;
  m.apex.assign(controls_.size(), 0.0f);
  const auto faces = credible_faces(params_.emotion);
  const bool from_start = !start_.empty() && (faces.empty() || uniform01(rng) < 0.35);
  if (from_start) {
    m.apex = start_[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(start_.size()) - 1))].w;
  } else {
    if (faces.empty()) throw std::invalid_argument("no credible face for the emotion");
    m.apex = to_weights(*faces[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(faces.size()) - 1))],
                        controls_);
  }
  // Personal variation: an overall intensity and each AU's own level.
  const float intensity = uniformf(rng, 0.6f, 1.15f);
  for (float& a : m.apex) {
    if (a <= 0.0f) continue;
    a *= intensity * uniformf(rng, 0.8f, 1.2f);
    if (a < 0.1f) a = 0.0f;
  }
  // Sometimes one plausible extra AU.
  if (!extras_.empty() && uniform01(rng) < kFreshExtra) {
    const int i = extras_[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(extras_.size()) - 1))];
    auto& a = m.apex[static_cast<std::size_t>(i)];
    if (a <= 0.0f) a = uniformf(rng, 0.15f, 0.4f);
  }
  m.onset = uniformf(rng, 0.4f, 0.75f);
  m.settle = uniformf(rng, 0.8f, 1.0f);
  for (float& l : m.lead) l = uniform01(rng) < 0.5 ? uniformf(rng, 0.0f, 0.12f) : 0.0f;
  return child_of(m);
}

void MienPopulation::mutate(Motion& m, double sigma, Rng& rng) const {
  for (int i : evolving_) {
    auto& a = m.apex[static_cast<std::size_t>(i)];
    if (a <= 0.0f || uniform01(rng) >= 0.6) continue;
    a = static_cast<float>(a + gauss(rng, sigma));
    if (a < 0.08f) a = 0.0f;
  }
  if (uniform01(rng) < kAddAu) {  // one more AU: mostly a plausible extra, else any of the set
    std::vector<int> off;
    const bool extra = !extras_.empty() && uniform01(rng) < kAddExtra;
    for (int i : extra ? extras_ : evolving_)
      if (m.apex[static_cast<std::size_t>(i)] <= 0.0f) off.push_back(i);
    if (!off.empty())
      m.apex[static_cast<std::size_t>(off[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(off.size()) - 1))])] =
          uniformf(rng, 0.15f, 0.4f);
  } else if (uniform01(rng) < 0.08) {  // one AU less: the weakest that is not core
    int weakest = -1;
    for (int i : evolving_) {
      const float a = m.apex[static_cast<std::size_t>(i)];
      const auto au = facs::parse_au(controls_[static_cast<std::size_t>(i)]);
      if (a <= 0.0f || (au && contains(keep_aus_, *au))) continue;
      if (weakest < 0 || a < m.apex[static_cast<std::size_t>(weakest)]) weakest = i;
    }
    if (weakest >= 0) m.apex[static_cast<std::size_t>(weakest)] = 0.0f;
  }
  m.onset = static_cast<float>(m.onset + gauss(rng, 0.06));
  m.settle = static_cast<float>(m.settle + gauss(rng, 0.04));
  for (float& l : m.lead)
    if (uniform01(rng) < 0.3) l = static_cast<float>(l + gauss(rng, 0.04));
}

MienPopulation::Features MienPopulation::features(const Chromosome& c) const {
  Features f;
  f.apex.assign(evolving_.size(), 0.0f);
  double peak_total = 0;
  std::vector<double> totals(static_cast<std::size_t>(c.genes), 0.0);
  for (int g = 0; g < c.genes; ++g) {
    const auto key = c.gene(g);
    for (std::size_t k = 0; k < evolving_.size(); ++k) {
      const float v = key[static_cast<std::size_t>(evolving_[k])];
      f.apex[k] = std::max(f.apex[k], v);
      totals[static_cast<std::size_t>(g)] += v;
    }
    peak_total = std::max(peak_total, totals[static_cast<std::size_t>(g)]);
  }
  // Timing as the viewer sees it: the first key reaching 90% of the peak activation.
  int reach = c.genes;
  for (int g = 0; g < c.genes; ++g)
    if (totals[static_cast<std::size_t>(g)] >= 0.9 * peak_total) {
      reach = g + 1;
      break;
    }
  f.look = visible_->project(f.apex, evolving_);
  f.x = f.apex;
  f.x.push_back(kTimingFeatureScale * static_cast<float>(reach) / static_cast<float>(std::max(1, c.genes)));
  return f;
}

float MienPopulation::prior(const Chromosome& c) const {
  return c.surrogate < 0 ? 0.0f : c.surrogate / static_cast<float>(std::max(1, c.genes));
}

void MienPopulation::score(GeneScorer* scorer, const RunStop& stop) {
  const bool use = params_.use_surrogate && scorer != nullptr;
  std::vector<float> apex(controls_.size());
  shown_.reset();
  for (std::size_t m = 0; m < members_.size(); ++m) {
    stop.check(m, "scoring");
    auto& c = members_[m];
    if (c.surrogate >= 0.0f) continue;
    if (!use) {
      c.surrogate = 0.0f;
      continue;
    }
    // The classifier judges the apex (the face at its strongest); on the seed
    // strategy's 0..n scale so figures compare.
    std::fill(apex.begin(), apex.end(), 0.0f);
    for (std::size_t k = 0; k < evolving_.size(); ++k)
      apex[static_cast<std::size_t>(evolving_[k])] = feats_[m].apex[k];
    c.surrogate = scorer->score(apex) * static_cast<float>(c.genes);
  }
  shown_.reset();
}

void MienPopulation::fit(bool with_current) const {
  const int want = with_current ? 1 : 0;
  if (model_state_ == want) return;
  std::vector<Observation> obs;
  auto add = [&](const Chromosome& c, const Features& f) {
    if (!c.rated()) return;
    obs.push_back({f.x, prior(c), static_cast<float>(c.rating), c.rated_in > 0 ? c.rated_in : generation_});
  };
  for (std::size_t i = 0; i < archive_.size(); ++i) add(archive_[i], archive_feats_[i]);
  if (with_current)
    for (std::size_t i = 0; i < members_.size(); ++i) add(members_[i], feats_[i]);
  model_.fit(std::move(obs));
  model_state_ = want;
}

const DesignerModel& MienPopulation::model() const {
  fit(true);
  return model_;
}

Prediction MienPopulation::predict(const Chromosome& c) const {
  fit(true);
  return model_.predict(features(c).x, prior(c));
}

std::vector<std::size_t> MienPopulation::shown(const RunStop& stop) const {
  if (shown_) return *shown_;
  stop.check("choosing the shown");
  fit(false);  // what the model knew before this generation was rated
  const std::size_t n = members_.size();
  const std::vector<Features>& feats = feats_;
  std::vector<double> mean(n), ei(n);
  const double best = model_.size() > 0 ? model_.best_rating() : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    stop.check(i, "choosing the shown");
    const auto p = model_.predict(feats[i].x, prior(members_[i]));
    mean[i] = p.mean;
    ei[i] = DesignerModel::expected_improvement(p, best);
  }
  // A trust region: once there are ratings, candidates are drawn from within
  // trust_radius() of the best-rated faces so far (the designer's variant lies near
  // what they liked, not anywhere the model is merely uncertain); the rest only when
  // the region cannot supply eight distinct faces.
  // The best-rated faces: the top kParents, as long as they are within a point of the best.
  std::vector<const Features*> anchors;
  for (std::size_t r = 0; r < ranked_.size() && r < static_cast<std::size_t>(kParents); ++r)
    if (archive_[ranked_[r]].rating + 1 >= archive_[ranked_.front()].rating)
      anchors.push_back(&archive_feats_[ranked_[r]]);
  const double radius = trust_radius(model_.best_rating());
  std::vector<bool> inside(n, anchors.empty());
  for (std::size_t i = 0; i < n && !anchors.empty(); ++i)
    for (const Features* a : anchors)
      if (VisibleMeasure::between(feats[i].look, a->look) <= radius) {
        inside[i] = true;
        break;
      }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return inside[a] != inside[b] ? static_cast<bool>(inside[a]) : ei[a] > ei[b];
  });

  const std::size_t want = std::min<std::size_t>(n, static_cast<std::size_t>(params_.shown));
  std::vector<std::size_t> picked;
  std::vector<bool> taken(n, false);
  auto far_enough = [&](std::size_t i, double thr) {
    for (auto j : picked)
      if (VisibleMeasure::between(feats[i].look, feats[j].look) < thr) return false;
    return true;
  };
  // The first shown is the model's best guess (exploitation); the others the highest
  // expected improvement, each visibly different (kDistinctVisible, apex.hpp) from those
  // already picked. Generation 1 shows every credible face as tabled that is visibly
  // different from those before it (a face type left out is one its designers never
  // see: anger's scowl with raised chin was, at twice the threshold), then fills up at
  // twice the threshold, to spread over the credible faces.
  double thr = kDistinctVisible * (generation_ == 1 ? 2.0 : 1.0);
  if (generation_ == 1 && model_.size() == 0)
    for (std::size_t i = 0; i < plain_ && i < n && picked.size() < want; ++i)
      if (far_enough(i, kDistinctVisible)) {
        picked.push_back(i);
        taken[i] = true;
      }
  if (model_.size() > 0 && want > 0) {
    std::vector<std::size_t> by_mean(n);
    std::iota(by_mean.begin(), by_mean.end(), std::size_t{0});
    std::stable_sort(by_mean.begin(), by_mean.end(), [&](std::size_t a, std::size_t b) { return mean[a] > mean[b]; });
    for (auto i : by_mean) {
      if (picked.size() >= std::min<std::size_t>(want, static_cast<std::size_t>(kExploit))) break;
      if (!far_enough(i, thr)) continue;
      picked.push_back(i);
      taken[i] = true;
    }
  }
  // One shown from outside the trust region (the highest expected improvement there):
  // the region follows the best-rated faces, so without it a designer whose first
  // ratings went to the wrong face form (fear's raised brows for one who wants its
  // wide eyes and stretched mouth) never again sees the fresh credible starts of
  // another form (docs/EXPERIMENTS.md, section 1c).
  if (model_.size() > 0 && !anchors.empty()) {
    std::vector<std::size_t> outside;
    for (std::size_t i = 0; i < n; ++i)
      if (!inside[i] && !taken[i]) outside.push_back(i);
    std::stable_sort(outside.begin(), outside.end(), [&](std::size_t a, std::size_t b) { return ei[a] > ei[b]; });
    int added = 0;
    for (auto i : outside) {
      if (added >= kOutsideShown || picked.size() >= want) break;
      if (!far_enough(i, thr)) continue;
      picked.push_back(i);
      taken[i] = true;
      ++added;
    }
  }
  while (picked.size() < want) {
    bool found = false;
    for (auto i : order) {
      if (taken[i] || !far_enough(i, thr)) continue;
      picked.push_back(i);
      taken[i] = true;
      found = true;
      break;
    }
    if (!found) thr = thr > 1e-4 ? thr * 0.7 : 0.0;  // the population is too alike: relax
  }
  shown_ = picked;
  return picked;
}

void MienPopulation::rate(std::size_t index, int rating) {
  if (index >= members_.size()) throw std::out_of_range("no such chromosome");
  if (rating < 1 || rating > 10) throw std::invalid_argument("rating must be 1..10");
  members_[index].rating = rating;
  model_state_ = -1;
}

void MienPopulation::next_generation(const RunStop& stop) {
  stop.check("breeding");
  // A stopped breeding leaves the population as it was: the archive grows here and
  // ids are drawn, so both are put back before Stopped goes on.
  const std::size_t archived = archive_.size();
  const std::uint64_t next_id = next_id_;
  try {
    breed(stop);
  } catch (const Stopped&) {
    archive_.resize(archived);
    archive_feats_.resize(archived);
    archive_changed();
    next_id_ = next_id;
    model_state_ = -1;
    throw;
  }
}

void MienPopulation::breed(const RunStop& stop) {
  for (std::size_t i = 0; i < members_.size(); ++i)
    if (members_[i].rated()) {
      archive_.push_back(members_[i]);
      archive_.back().rated_in = generation_;
      archive_feats_.push_back(feats_[i]);
    }
  archive_changed();
  model_state_ = -1;
  // Parents: the best-rated motions so far, newest first among equals.
  std::vector<Motion> parents;
  for (std::size_t r = 0; r < ranked_.size() && parents.size() < static_cast<std::size_t>(kParents); ++r)
    parents.push_back(Motion::unflatten(archive_[ranked_[r]].motion, controls_.size()));
  const double best = ranked_.empty() ? 1.0 : archive_[ranked_.front()].rating;
  // Mutation step: wide while the ratings are poor, fine once the designer is close.
  const double sigma = kSigmaMin + kSigmaSpan * (10.0 - best) / 9.0;

  Rng rng = derive_rng(params_.seed, {kTagMienBreed, static_cast<std::uint64_t>(generation_)});
  std::vector<Chromosome> next;
  next.reserve(static_cast<std::size_t>(params_.population));
  // Probes of the best motion: one AU of it stronger or weaker by kProbeStep, or one
  // plausible extra AU added — a designed neighbourhood, pairwise distinct, so the
  // eight shown can step from the best in several directions at once and the model
  // learns which direction this designer wants.
  if (!parents.empty()) {
    const Motion& b = parents.front();
    const float step = kProbeStep;
    auto probe = [&](int i, float value) {
      if (next.size() >= static_cast<std::size_t>(params_.population)) return;
      Motion m = b;
      m.apex[static_cast<std::size_t>(i)] = std::clamp(value, 0.0f, 1.0f);
      next.push_back(child_of(m));
    };
    for (int i : evolving_) {
      const float a = b.apex[static_cast<std::size_t>(i)];
      if (a > 0.0f) {
        probe(i, a + step);
        probe(i, a - step);
      }
    }
    for (int i : extras_)
      if (b.apex[static_cast<std::size_t>(i)] <= 0.0f) probe(i, 0.3f);
  }
  while (next.size() < static_cast<std::size_t>(params_.population)) {
    stop.check(next.size(), "breeding");
    const double u = uniform01(rng);
    if (parents.empty() || u < kFreshShare) {
      next.push_back(fresh(rng));
      continue;
    }
    Motion m = parents.front();
    if (u >= kFreshShare + kMutateBestShare && parents.size() > 1) {
      // Intermediate recombination of two of the best: a blend of their apexes, each
      // timing field from one of them.
      const auto a = static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(parents.size()) - 1));
      auto b = static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(parents.size()) - 2));
      if (b >= a) ++b;
      const float alpha = uniformf(rng, 0.2f, 0.8f);
      m = parents[a];
      for (std::size_t i = 0; i < m.apex.size(); ++i) m.apex[i] = alpha * parents[a].apex[i] + (1 - alpha) * parents[b].apex[i];
      if (uniform01(rng) < 0.5) m.onset = parents[b].onset;
      if (uniform01(rng) < 0.5) m.settle = parents[b].settle;
      if (uniform01(rng) < 0.5) m.lead = parents[b].lead;
    }
    mutate(m, sigma, rng);
    next.push_back(child_of(m));
  }
  auto feats = features_of(next, stop, "breeding");
  members_ = std::move(next);
  feats_ = std::move(feats);
  shown_.reset();
  ++generation_;
}

GenerationStats MienPopulation::stats() const { return generation_stats(generation_, members_); }

}  // namespace mien::evolver
