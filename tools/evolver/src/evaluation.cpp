// evaluation.cpp — the participant evaluation's design, presentation order and answer
// checks (mien/evolver/evaluation.hpp).
#include "mien/evolver/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "mien/evolver/random.hpp"

namespace mien::evolver::evaluation {

namespace {

// Random-stream tags of this module (random.hpp's StreamTag values are the evolver's).
constexpr std::uint64_t kTagDraw = 0x65'76'61'6c'01;   // which candidates a design uses
constexpr std::uint64_t kTagOrder = 0x65'76'61'6c'02;  // a participant's presentation

// `n` distinct entries of `pool` at random.
std::vector<std::string> draw(const std::vector<std::string>& pool, int n, Rng& rng) {
  std::vector<std::string> v = pool;
  std::shuffle(v.begin(), v.end(), rng);
  v.resize(static_cast<std::size_t>(n));
  return v;
}

const std::vector<std::string>& pool_of(const std::map<Emotion, std::vector<std::string>>& m, Emotion e) {
  static const std::vector<std::string> none;
  const auto it = m.find(e);
  return it == m.end() ? none : it->second;
}

void require(const std::vector<std::string>& pool, int n, Emotion e, Source s) {
  std::vector<std::string> distinct = pool;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() != pool.size())
    throw std::invalid_argument("the " + std::string(name_of(s)) + " " + std::string(mien::name_of(e)) +
                                " candidates name a variant twice");
  if (static_cast<int>(pool.size()) < n)
    throw std::invalid_argument("the study needs " + std::to_string(n) + " " + std::string(name_of(s)) + " " +
                                std::string(mien::name_of(e)) + " variants; there are " +
                                std::to_string(pool.size()));
}

}  // namespace

std::string_view name_of(Source s) { return s == Source::Evolved ? "evolved" : "manual"; }

std::string_view name_of(Scale s) {
  switch (s) {
    case Scale::Intensity: return "intensity";
    case Scale::Naturalness: return "naturalness";
    case Scale::Sincerity: return "sincerity";
    case Scale::Credibility: return "credibility";
  }
  return "?";
}

std::size_t choice_of(std::optional<Emotion> identified) {
  if (!identified) return kNoneOfTheAbove;
  const auto it = std::find(kChoiceEmotions.begin(), kChoiceEmotions.end(), *identified);
  return it == kChoiceEmotions.end() ? kNoneOfTheAbove : static_cast<std::size_t>(it - kChoiceEmotions.begin());
}

Design compose(const Candidates& candidates, const DesignOptions& o) {
  if (o.rated_per_emotion_and_source < 0 || o.pairs_per_emotion < 0)
    throw std::invalid_argument("the numbers of rated animations and pairs must be >= 0");
  if (o.emotions.empty()) throw std::invalid_argument("the study has no emotions");
  Rng rng = derive_rng(o.seed, {kTagDraw});
  Design d;
  for (Emotion e : o.emotions) {
    if (e == Emotion::Neutral) throw std::invalid_argument("neutral is not an emotion a study asks about");
    const auto& evolved = pool_of(candidates.evolved, e);
    const auto& manual = pool_of(candidates.manual, e);
    const int need = std::max(o.rated_per_emotion_and_source, o.pairs_per_emotion);
    require(evolved, need, e, Source::Evolved);
    require(manual, need, e, Source::Manual);
    for (const auto& id : draw(evolved, o.rated_per_emotion_and_source, rng)) d.rated.push_back({e, Source::Evolved, id});
    for (const auto& id : draw(manual, o.rated_per_emotion_and_source, rng)) d.rated.push_back({e, Source::Manual, id});
    const auto pe = draw(evolved, o.pairs_per_emotion, rng);
    const auto pm = draw(manual, o.pairs_per_emotion, rng);
    for (std::size_t i = 0; i < pe.size(); ++i) d.pairs.push_back({e, pe[i], pm[i]});
  }
  return d;
}

Presentation present(const Design& design, std::uint64_t study_seed, int participant) {
  Rng rng = derive_rng(study_seed, {kTagOrder, static_cast<std::uint64_t>(participant)});
  Presentation p;
  p.rated_order.resize(design.rated.size());
  std::iota(p.rated_order.begin(), p.rated_order.end(), 0);
  std::shuffle(p.rated_order.begin(), p.rated_order.end(), rng);
  p.pair_order.resize(design.pairs.size());
  std::iota(p.pair_order.begin(), p.pair_order.end(), 0);
  std::shuffle(p.pair_order.begin(), p.pair_order.end(), rng);
  p.evolved_left.assign(design.pairs.size(), false);
  std::fill(p.evolved_left.begin(), p.evolved_left.begin() + static_cast<long>(design.pairs.size() / 2), true);
  std::shuffle(p.evolved_left.begin(), p.evolved_left.end(), rng);
  return p;
}

void check(const Design& design, const Rating& r) {
  if (r.stimulus < 0 || r.stimulus >= static_cast<int>(design.rated.size()))
    throw std::invalid_argument("rating of animation " + std::to_string(r.stimulus) + ": the study has " +
                                std::to_string(design.rated.size()));
  for (std::size_t s = 0; s < kScaleCount; ++s)
    if (r.scale[s] < 1 || r.scale[s] > 7)
      throw std::invalid_argument(std::string(name_of(static_cast<Scale>(s))) + " " + std::to_string(r.scale[s]) +
                                  " is outside 1..7");
  if (!std::isfinite(r.reaction_seconds) || r.reaction_seconds < 0)
    throw std::invalid_argument("the reaction time must be a finite number of seconds >= 0");
  if (r.identified == Emotion::Neutral) throw std::invalid_argument("neutral is not one of the choices");
}

std::vector<TrainingLabel> training_labels(const Design& design, const std::vector<Rating>& ratings) {
  std::vector<TrainingLabel> out;
  for (const Rating& r : ratings) {
    check(design, r);
    const Emotion intended = design.rated[static_cast<std::size_t>(r.stimulus)].emotion;
    const bool right = r.identified == intended;
    if (right && r.scale[static_cast<std::size_t>(Scale::Credibility)] < kCredibleForTraining) continue;
    out.push_back({r.participant, r.stimulus, intended, right});
  }
  return out;
}

void check(const Design& design, const Preference& p) {
  if (p.pair < 0 || p.pair >= static_cast<int>(design.pairs.size()))
    throw std::invalid_argument("choice in pair " + std::to_string(p.pair) + ": the study has " +
                                std::to_string(design.pairs.size()));
}

}  // namespace mien::evolver::evaluation
