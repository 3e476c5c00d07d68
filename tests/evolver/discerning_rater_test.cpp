// discerning_rater_test.cpp — the discerning simulated user: it wants its own variant of
// one credible face (not the plain prototype, not another credible face, certainly not
// a random one), its wanted face is plausible, it marks down implausible faces and
// twitchy motion, complains about near-duplicates, rates the best of a poor eight
// relatively, answers the same question the same way, and its spec is parsed strictly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/credible_faces.hpp"
#include "mien/evolver/discerning_rater.hpp"
#include "mien/evolver/plausibility.hpp"

using namespace mien;
using namespace mien::evolver;

namespace {

using Keys = std::vector<std::vector<float>>;

const std::vector<std::string>& ctl() { return default_controls(); }

// A smooth ramp from neutral to `face`, reaching it at key `reach` (1-based) of `keys`.
Keys ramp(const std::vector<float>& face, int keys = 5, int reach = 3) {
  Keys out;
  for (int k = 1; k <= keys; ++k) {
    const float f = std::min(1.0f, static_cast<float>(k) / static_cast<float>(reach));
    std::vector<float> key(face.size());
    for (std::size_t i = 0; i < face.size(); ++i) key[i] = face[i] * f;
    out.push_back(std::move(key));
  }
  return out;
}

DiscerningRater user(Emotion e, std::uint64_t seed, double noise = 0.0,
                     double duplicates = kDistinctVisible) {
  DiscerningOptions o;
  o.seed = seed;
  o.noise = noise;
  o.duplicate_distance = duplicates;
  return DiscerningRater(e, ctl(), o);
}

RateRequest request(Emotion e, int generation, const std::vector<Keys>& cands) {
  RateRequest r;
  r.emotion = e;
  r.generation = generation;
  r.controls = ctl();
  int i = 0;
  for (const auto& k : cands) r.candidates.push_back({"c" + std::to_string(++i), k});
  return r;
}

std::set<int> active(const std::vector<float>& face) {
  std::set<int> s;
  for (std::size_t i = 0; i < face.size(); ++i)
    if (face[i] > 0) s.insert(static_cast<int>(i));
  return s;
}

// The credible face a user's wanted face was derived from: one whose every AU is in
// it at the credible level × [0.6, 1.25] (clamped to [0.25, 1]), with at most one AU
// beyond them, at 0.2-0.45 (the personal extra). Of several (a closed smile plus a
// lips-part extra is also a broad smile), the one with most AUs; null when none fits.
const CredibleFace* derived_from(const DiscerningRater& u, Emotion e) {
  const auto& w = u.wanted();
  const CredibleFace* best = nullptr;
  for (const auto* f : credible_faces(e)) {
    bool fits = true;
    std::set<int> own;
    for (const auto& [au, level] : f->aus) {
      const int i = au_index(ctl(), au);
      if (i < 0) continue;
      own.insert(i);
      const float v = w[static_cast<std::size_t>(i)];
      const float lo = std::clamp(level * 0.6f, 0.25f, 1.0f), hi = std::clamp(level * 1.25f, 0.25f, 1.0f);
      fits = fits && v >= lo - 1e-5f && v <= hi + 1e-5f;
    }
    int extras = 0;
    for (int i : active(w))
      if (!own.count(i)) {
        ++extras;
        const float v = w[static_cast<std::size_t>(i)];
        fits = fits && v >= 0.2f - 1e-5f && v <= 0.45f + 1e-5f;
      }
    if (fits && extras <= 1 && (!best || f->aus.size() > best->aus.size())) best = f;
  }
  return best;
}

// A random animation as the GA's first generation shows it: the emotion's target AUs
// and three other AUs, every key drawn uniformly.
Keys random_animation(Emotion e, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  auto evolving = target_indices(ctl(), e);
  std::uniform_int_distribution<int> au(0, 32);  // the 33 AUs of the default controls
  for (int j = 0; j < 3; ++j) evolving.push_back(au(rng));
  Keys keys(5, std::vector<float>(ctl().size(), 0.0f));
  for (auto& k : keys)
    for (int i : evolving) k[static_cast<std::size_t>(i)] = u01(rng);
  return keys;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

int rating_alone(DiscerningRater& u, Emotion e, const Keys& k) {
  return u.rate(request(e, 1, {k})).ratings.at(0);
}

constexpr int kSeeds = 50;

}  // namespace

TEST(DiscerningRater, DeterministicPerSeedAndResumeSafe) {
  for (Emotion e : kBasicEmotions) {
    auto a = user(e, 11, -1), b = user(e, 11, -1);
    EXPECT_EQ(a.wanted(), b.wanted()) << name_of(e);
    EXPECT_EQ(a.name(), "discerning:seed=11");
  }
  // Different users want different variants.
  std::set<std::vector<float>> wants;
  for (std::uint64_t s = 1; s <= 10; ++s) wants.insert(user(Emotion::Happiness, s).wanted());
  EXPECT_GE(wants.size(), 8u);

  const Emotion e = Emotion::Anger;
  auto a = user(e, 5, -1);  // the user's own noise: the answers are noisy, and still repeatable
  std::mt19937_64 rng(3);
  std::vector<Keys> eight;
  for (int i = 0; i < 8; ++i) eight.push_back(random_animation(e, rng));
  eight[0] = ramp(a.wanted());
  const auto req = request(e, 4, eight);
  const auto first = a.rate(req);
  // Other generations in between, then the same question again (as after a resume),
  // and the same question to a fresh user of the same seed.
  (void)a.rate(request(e, 5, {eight[1], eight[2]}));
  (void)a.rate(request(e, 6, {eight[0], eight[0]}));
  EXPECT_EQ(a.rate(req).ratings, first.ratings);
  EXPECT_EQ(user(e, 5, -1).rate(req).ratings, first.ratings);
  // The noise is really there: other generations of the same eight are answered differently.
  bool differs = false;
  for (int g = 7; g < 17 && !differs; ++g) differs = a.rate(request(e, g, eight)).ratings != first.ratings;
  EXPECT_TRUE(differs) << "noise is drawn per generation";
}

TEST(DiscerningRater, WantedFaceIsACleanVariantOfACredibleFace) {
  int with_extra = 0, total = 0;
  for (Emotion e : kBasicEmotions) {
    for (std::uint64_t s = 1; s <= kSeeds; ++s) {
      const auto u = user(e, s);
      const auto& w = u.wanted();
      ASSERT_EQ(w.size(), ctl().size());
      EXPECT_TRUE(violations(ctl(), w, e).empty()) << name_of(e) << " seed " << s;
      for (Emotion c : kBasicEmotions) EXPECT_EQ(w[static_cast<std::size_t>(composite_index(ctl(), c))], 0.0f);
      for (float v : w) {
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, 1.0f);
      }
      const auto* f = derived_from(u, e);
      ASSERT_NE(f, nullptr) << name_of(e) << " seed " << s << ": not a variant of a credible face";
      if (active(w).size() > active(to_weights(*f, ctl())).size()) ++with_extra;
      ++total;
    }
  }
  // Drawn with probability 0.6 (among the AUs not in the face that violate nothing).
  EXPECT_GT(with_extra, total * 45 / 100) << "a personal extra is common";
  EXPECT_LT(with_extra, total * 75 / 100) << "but not universal";
}

TEST(DiscerningRater, OwnFaceSatisfiesPrototypeIsMiddlingOthersWorse) {
  for (Emotion e : kBasicEmotions) {
    int own_ok = 0, proto_mid = 0;
    std::vector<double> q_own, q_proto, q_other, q_random;
    std::mt19937_64 rng(static_cast<std::uint64_t>(e) * 101);
    for (std::uint64_t s = 1; s <= kSeeds; ++s) {
      auto u = user(e, s);
      const double own = u.quality(ramp(u.wanted()));
      q_own.push_back(own);
      if (rating_alone(u, e, ramp(u.wanted())) >= u.threshold()) ++own_ok;
      const auto* f = derived_from(u, e);
      ASSERT_NE(f, nullptr);
      const auto plain = ramp(to_weights(*f, ctl()));
      const double qp = u.quality(plain);
      q_proto.push_back(qp);
      EXPECT_LT(qp, own) << name_of(e) << " seed " << s << ": the own variant beats the plain prototype";
      // Rated beside the user's own face (so that the best of the eight is good and the
      // prototype gets its absolute rating), duplicates aside.
      auto lenient = user(e, s, 0.0, 0.0);
      const int rp = lenient.rate(request(e, 1, {ramp(u.wanted()), plain})).ratings[1];
      if (rp >= 3 && rp <= 7) ++proto_mid;
      for (const auto* g : credible_faces(e))
        if (g != f) q_other.push_back(u.quality(ramp(to_weights(*g, ctl()))));
      q_random.push_back(u.quality(random_animation(e, rng)));
    }
    EXPECT_GE(own_ok, kSeeds * 9 / 10) << name_of(e) << ": its own face satisfies the user";
    EXPECT_GT(median(q_own), 0.85) << name_of(e);
    EXPECT_GT(proto_mid, kSeeds * 55 / 100) << name_of(e) << ": the plain prototype is mostly a 3-7";
    EXPECT_GT(median(q_proto), 0.3) << name_of(e);
    EXPECT_LT(median(q_proto), 0.7) << name_of(e);
    if (!q_other.empty()) {
      EXPECT_LT(median(q_other), median(q_proto)) << name_of(e) << ": another credible face is worse";
    }
    EXPECT_LT(mean(q_random), 0.1) << name_of(e) << ": a random face is no expression";
  }
}

TEST(DiscerningRater, OpenMouthSadnessIsNotSadness) {
  const int jaw = au_index(ctl(), 26);
  ASSERT_GE(jaw, 0);
  int much_lower = 0;
  for (std::uint64_t s = 1; s <= kSeeds; ++s) {
    auto u = user(Emotion::Sadness, s);
    auto open = u.wanted();
    open[static_cast<std::size_t>(jaw)] = 0.8f;
    EXPECT_FALSE(violations(ctl(), open, Emotion::Sadness).empty()) << "the table knows a jaw drop contradicts sadness";
    const auto reply = u.rate(request(Emotion::Sadness, 1, {ramp(u.wanted()), ramp(open)}));
    if (reply.ratings[1] <= reply.ratings[0] - 4) ++much_lower;
    EXPECT_LT(u.quality(ramp(open)), 0.3 * u.quality(ramp(u.wanted())));
    // Even a slight jaw drop, just over the table's threshold and a small change of
    // shape, is marked down as a contradiction, not as a small difference.
    auto ajar = u.wanted();
    ajar[static_cast<std::size_t>(jaw)] = 0.35f;
    EXPECT_LT(u.quality(ramp(ajar)), 0.3 * u.quality(ramp(u.wanted()))) << "seed " << s;
  }
  EXPECT_GE(much_lower, kSeeds * 9 / 10);
}

TEST(DiscerningRater, AnatomicalContradictionsAreMarkedDown) {
  // Pressed lips that part (AU24 with AU25): every anger user, its own face plus lips
  // parted just over the threshold, against the same face with a plausible touch of
  // the same size elsewhere (AU38, nostrils) — similar shape cost, only one violates.
  const int lips = au_index(ctl(), 25), press = au_index(ctl(), 24), nose = au_index(ctl(), 38);
  int lower = 0, n = 0;
  for (std::uint64_t s = 1; s <= kSeeds; ++s) {
    auto u = user(Emotion::Anger, s);
    auto pressed = u.wanted();
    if (pressed[static_cast<std::size_t>(lips)] > 0 || pressed[static_cast<std::size_t>(nose)] > 0) continue;
    pressed[static_cast<std::size_t>(press)] = std::max(pressed[static_cast<std::size_t>(press)], 0.5f);
    auto parted = pressed, flared = pressed;
    parted[static_cast<std::size_t>(lips)] = 0.35f;
    flared[static_cast<std::size_t>(nose)] = 0.35f;
    ASSERT_FALSE(violations(ctl(), parted, Emotion::Anger).empty());
    ++n;
    if (u.quality(ramp(parted)) < 0.5 * u.quality(ramp(flared))) ++lower;
  }
  ASSERT_GT(n, kSeeds / 3);
  EXPECT_EQ(lower, n) << "pressed lips cannot part";
}

TEST(DiscerningRater, TwitchyMotionIsWorseThanASmoothRamp) {
  for (Emotion e : kBasicEmotions) {
    for (std::uint64_t s = 1; s <= 20; ++s) {
      auto u = user(e, s);
      const auto& w = u.wanted();
      const std::vector<float> zero(w.size(), 0.0f);
      const auto smooth = ramp(w);
      const Keys twitchy = {zero, w, zero, w, w};  // 0 -> apex -> 0 -> apex: the same apex
      ASSERT_EQ(apex_pose(ctl(), smooth), apex_pose(ctl(), twitchy));
      EXPECT_LT(u.quality(twitchy), 0.9 * u.quality(smooth)) << name_of(e) << " seed " << s;
      // One AU going up, down and up again by more than 0.15 is already a twitch.
      auto wobble = smooth;
      const auto i = static_cast<std::size_t>(*active(w).begin());
      wobble[2][i] = w[i];
      wobble[3][i] = std::max(0.0f, w[i] - 0.2f);
      wobble[4][i] = w[i];
      EXPECT_LT(u.quality(wobble), 0.8 * u.quality(smooth)) << name_of(e) << " seed " << s;
      // And so it is rated: the twitch costs rating points.
      EXPECT_GT(rating_alone(u, e, smooth), rating_alone(u, e, twitchy)) << name_of(e) << " seed " << s;
    }
  }
}

TEST(DiscerningRater, TimingIsPersonalButMattersLessThanShape) {
  int early = 0, late = 0;
  for (std::uint64_t s = 1; s <= kSeeds; ++s) {
    auto u = user(Emotion::Surprise, s);
    // Ten keys: the apex reached at 30% or at 80% of the animation.
    const double qe = u.quality(ramp(u.wanted(), 10, 3)), ql = u.quality(ramp(u.wanted(), 10, 8));
    (qe > ql ? early : late) += 1;
    EXPECT_GT(std::min(qe, ql), 0.7 * std::max(qe, ql)) << "timing costs at most a quarter";
  }
  EXPECT_GT(early, 5) << "some users like a quick onset";
  EXPECT_GT(late, 5) << "others a slow one";
}

TEST(DiscerningRater, NearDuplicateEightsAreComplainedAbout) {
  const Emotion e = Emotion::Fear;
  auto u = user(e, 7);
  const auto k = ramp(u.wanted());
  EXPECT_EQ(u.complaints(), 0);
  const auto same = u.rate(request(e, 1, std::vector<Keys>(8, k)));
  EXPECT_EQ(u.complaints(), 1) << "one complaint per eight";
  for (int i = 1; i < 8; ++i) EXPECT_LT(same.ratings[i], same.ratings[0]) << "I already saw this";
  // Almost the same (0.05 on one AU) is still a duplicate; a diverse eight is not.
  auto near = k;
  for (auto& key : near) key[static_cast<std::size_t>(*active(u.wanted()).begin())] += 0.05f;
  std::mt19937_64 rng(9);
  std::vector<Keys> diverse = {k};
  for (int i = 1; i < 8; ++i) diverse.push_back(random_animation(e, rng));
  (void)u.rate(request(e, 2, diverse));
  EXPECT_EQ(u.complaints(), 1) << "no duplicates, no complaint";
  diverse[5] = near;
  const auto r = u.rate(request(e, 3, diverse));
  EXPECT_EQ(u.complaints(), 2);
  EXPECT_LT(r.ratings[5], r.ratings[0]);

  DiscerningOptions off;
  off.noise = 0;
  off.duplicate_distance = 0;
  DiscerningRater lenient(e, ctl(), off);
  const auto l = lenient.rate(request(e, 1, std::vector<Keys>(8, ramp(lenient.wanted()))));
  EXPECT_EQ(lenient.complaints(), 0);
  for (int x : l.ratings) EXPECT_EQ(x, l.ratings[0]) << "duplicates=0 turns complaints off";
}

TEST(DiscerningRater, TheBestOfAPoorEightStillGetsAThreeToFive) {
  for (Emotion e : kBasicEmotions) {
    int best_ok = 0;
    for (std::uint64_t s = 1; s <= kSeeds; ++s) {
      auto u = user(e, s, -1);  // with the user's own noise
      auto exact = user(e, s, 0);
      std::mt19937_64 rng(s * 31 + static_cast<std::uint64_t>(e));
      std::vector<Keys> eight;
      double q_max = 0;
      for (int i = 0; i < 8; ++i) {
        eight.push_back(random_animation(e, rng));
        q_max = std::max(q_max, u.quality(eight.back()));
      }
      const auto req = request(e, 1, eight);
      const auto r = u.rate(req).ratings;
      const int best = *std::max_element(r.begin(), r.end());
      if (best >= 3) ++best_ok;
      EXPECT_LT(best, u.threshold()) << "a poor eight is no success";
      const auto rx = exact.rate(req).ratings;
      const int best_x = *std::max_element(rx.begin(), rx.end());
      EXPECT_GE(best_x, 4) << name_of(e) << " seed " << s;
      EXPECT_GT(best_x, std::lround(1 + 9 * q_max)) << "relative, not absolute";
    }
    EXPECT_GE(best_ok, kSeeds * 9 / 10) << name_of(e);
  }
}

TEST(DiscerningRater, SatisfiedAtThresholdAbortsAfterPatience) {
  const Emotion e = Emotion::Disgust;
  DiscerningOptions o;
  o.seed = 2;
  o.noise = 0;
  o.patience = 3;
  DiscerningRater u(e, ctl(), o);
  EXPECT_EQ(u.threshold(), 8);
  const Keys neutral(5, std::vector<float>(ctl().size(), 0.0f));
  std::mt19937_64 rng(1);
  const auto poor = random_animation(e, rng);
  EXPECT_EQ(u.rate(request(e, 1, {ramp(u.wanted()), poor})).decision, Decision::Satisfied);
  EXPECT_EQ(u.rate(request(e, 2, {poor, neutral})).decision, Decision::Continue);
  const auto last = u.rate(request(e, 3, {poor, neutral}));
  EXPECT_EQ(last.decision, Decision::Abort) << "patience 3";
  EXPECT_TRUE(last.add_positive.empty());
  EXPECT_TRUE(last.add_negative.empty());
  EXPECT_FALSE(last.retrain);
  for (int r : last.ratings) {
    EXPECT_GE(r, 1);
    EXPECT_LE(r, 10);
  }
  EXPECT_NO_THROW(check_reply(request(e, 3, {poor, neutral}), last));
}

TEST(DiscerningRater, SpecParsing) {
  const auto o = parse_discerning_spec("discerning:seed=7,threshold=9,patience=4,noise=0.5,duplicates=0.3");
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.threshold, 9);
  EXPECT_EQ(o.patience, 4);
  EXPECT_EQ(o.noise, 0.5);
  EXPECT_EQ(o.duplicate_distance, 0.3);
  const auto d = parse_discerning_spec("discerning");
  EXPECT_EQ(d.seed, 1u);
  EXPECT_EQ(d.threshold, 8);
  EXPECT_EQ(d.patience, 20);
  EXPECT_LT(d.noise, 0);
  EXPECT_EQ(d.duplicate_distance, kDistinctVisible);
  EXPECT_EQ(parse_discerning_spec("discerning:seed=3").seed, 3u);
  const auto msg = [](const std::string& spec) {
    try {
      parse_discerning_spec(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(msg("discerning:seed=x").find("seed"), std::string::npos);
  EXPECT_NE(msg("discerning:seed=-1").find("seed"), std::string::npos);
  EXPECT_NE(msg("discerning:colour=blue").find("colour"), std::string::npos);
  EXPECT_NE(msg("discerning:tolerance=1").find("tolerance"), std::string::npos) << "a sim option is not a discerning one";
  EXPECT_NE(msg("discerning:threshold=11").find("threshold"), std::string::npos);
  EXPECT_NE(msg("discerning:threshold=0").find("threshold"), std::string::npos);
  EXPECT_NE(msg("discerning:patience=0").find("patience"), std::string::npos);
  EXPECT_NE(msg("discerning:duplicates=-0.1").find("duplicates"), std::string::npos);
  EXPECT_NE(msg("discerning:noise=0.5x").find("noise"), std::string::npos);
  EXPECT_NE(msg("discerning:seed").find("key=value"), std::string::npos);
  EXPECT_NE(msg("discerning:seed=1,").find("key=value"), std::string::npos);
  EXPECT_NE(msg("discerning:threshold=99999999999").find("out of range"), std::string::npos);
  EXPECT_NE(msg("discern").find("discerning"), std::string::npos);
  EXPECT_NE(msg("sim:seed=1").find("discerning"), std::string::npos);
}

TEST(DiscerningRater, LookJudgesTheShapeByWhatAViewerSees) {
  // look > 0: two faces a viewer cannot tell apart rate alike however far apart their
  // AU weights are; by AU weights (the default) they do not.
  const auto& vm = visible_measure(ctl());
  int alike_by_look = 0, alike_by_weights = 0, n = 0;
  for (std::uint64_t s = 1; s <= kSeeds; ++s) {
    DiscerningOptions o;
    o.seed = s;
    o.noise = 0;
    const DiscerningRater by_weights(Emotion::Anger, ctl(), o);
    o.look = 2 * kDistinctVisible;
    const DiscerningRater by_look(Emotion::Anger, ctl(), o);
    ASSERT_EQ(by_look.wanted(), by_weights.wanted()) << "the same person";
    auto other = by_look.wanted();
    const int au5 = au_index(ctl(), 5), au7 = au_index(ctl(), 7);
    for (int i : {au5, au7}) {  // the lids: AUs that barely move the mesh
      auto& v = other[static_cast<std::size_t>(i)];
      v = v > 0.5f ? v - 0.25f : v + 0.25f;
    }
    if (vm.distance(other, by_look.wanted()) >= kDistinctVisible) continue;
    ++n;
    const double own_look = by_look.quality(ramp(by_look.wanted())), own_w = by_weights.quality(ramp(by_look.wanted()));
    EXPECT_GT(own_look, 0.85) << "seed " << s << ": its own face satisfies it";
    alike_by_look += by_look.quality(ramp(other)) > 0.8 * own_look;
    alike_by_weights += by_weights.quality(ramp(other)) > 0.8 * own_w;
  }
  ASSERT_GT(n, kSeeds / 2);
  EXPECT_EQ(alike_by_look, n) << "what a viewer cannot see does not change the rating";
  EXPECT_LT(alike_by_weights, n / 2) << "by AU weights it does";
  EXPECT_EQ(parse_discerning_spec("discerning:look=0.04").look, 0.04);
  EXPECT_EQ(parse_discerning_spec("discerning").look, 0.0);
}
