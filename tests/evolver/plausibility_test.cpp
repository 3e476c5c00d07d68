// plausibility_test.cpp — the compiled-in FACS tables (plausibility rules and credible
// faces): they parse, name only AUs of the default head, agree with each other and
// with the Table-5 / EMFACS facts of facs.hpp; violations() and repair() on planted
// faces; parse errors name the bad row and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "mien/bank/facs_targets.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/credible_faces.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/evolver/signature.hpp"
#include "mien/facs.hpp"

namespace mien::evolver {
namespace {

using Kind = PlausibilityRule::Kind;

const std::vector<std::string>& controls() { return default_controls(); }

std::vector<float> face_of(std::initializer_list<std::pair<int, float>> aus) {
  std::vector<float> w(controls().size(), 0.0f);
  for (const auto& [au, level] : aus) {
    const int i = au_index(controls(), au);
    EXPECT_GE(i, 0) << "AU" << au;
    if (i >= 0) w[static_cast<std::size_t>(i)] = level;
  }
  return w;
}

float at(const std::vector<float>& face, int au) { return face[static_cast<std::size_t>(au_index(controls(), au))]; }

bool contains(std::span<const int> s, int au) { return std::find(s.begin(), s.end(), au) != s.end(); }

std::string expect_invalid(const std::string& text) {
  try {
    parse_plausibility(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

std::string expect_invalid_face(const std::string& text) {
  try {
    parse_credible_faces(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(Plausibility, EmbeddedTablesParse) {
  ASSERT_NO_THROW(plausibility_rules());
  ASSERT_NO_THROW(credible_faces());
  EXPECT_GE(plausibility_rules().size(), 40u);
  int pairs = 0, emotions = 0;
  for (const auto& r : plausibility_rules()) {
    (r.kind == Kind::Pair ? pairs : emotions)++;
    EXPECT_FALSE(r.source.empty());
    EXPECT_FALSE(r.why.empty());
    EXPECT_GT(r.threshold, 0.0f);
    EXPECT_LE(r.threshold, 1.0f);
  }
  EXPECT_GE(pairs, 13);
  EXPECT_GE(emotions, 30);
  // Parsed once: the same storage every call.
  EXPECT_EQ(plausibility_rules().data(), plausibility_rules().data());
  EXPECT_EQ(credible_faces().data(), credible_faces().data());
}

TEST(Plausibility, EverySourceIsOneOfTheReferences) {
  const std::vector<std::string> refs = {
      "FACS manual (Ekman, Friesen & Hager 2002)", "EMFACS (Friesen & Ekman 1983)",
      "Matsumoto & Ekman 2008 (the dissertation's Table 5)",
      "Smith 2012, the dissertation (ch. 4: head and eye turns read as glances)"};
  for (const auto& r : plausibility_rules())
    EXPECT_NE(std::find(refs.begin(), refs.end(), r.source), refs.end()) << r.source;
  for (const auto& f : credible_faces())
    EXPECT_TRUE(f.source.rfind("EMFACS (Friesen & Ekman 1983)", 0) == 0 ||
                f.source.rfind("Matsumoto & Ekman 2008 (the dissertation's Table 5)", 0) == 0)
        << f.name << ": " << f.source;
}

TEST(Plausibility, EveryRowNamesAUsOfTheDefaultControls) {
  for (const auto& r : plausibility_rules()) {
    EXPECT_GE(au_index(controls(), r.a), 0) << "AU" << r.a;
    if (r.kind == Kind::Pair) {
      EXPECT_GE(au_index(controls(), r.b), 0) << "AU" << r.b;
      EXPECT_NE(r.a, r.b);
    } else {
      EXPECT_NE(r.emotion, Emotion::Neutral);
    }
  }
  for (const auto& f : credible_faces())
    for (const auto& [au, level] : f.aus) EXPECT_GE(au_index(controls(), au), 0) << f.name << " AU" << au;
}

TEST(Plausibility, RequiredRowsArePresent) {
  const auto has_pair = [](int a, int b) {
    for (const auto& r : plausibility_rules())
      if (r.kind == Kind::Pair && ((r.a == a && r.b == b) || (r.a == b && r.b == a))) return true;
    return false;
  };
  for (auto [a, b] : std::vector<std::pair<int, int>>{{24, 25}, {24, 26}, {24, 27}, {5, 43}, {5, 41}, {61, 62},
                                                       {63, 64}, {51, 52}, {12, 15}, {18, 20}, {28, 25}, {23, 27},
                                                       {22, 24}})
    EXPECT_TRUE(has_pair(a, b)) << "AU" << a << " vs AU" << b;
  const auto has_row = [](Emotion e, int au) {
    for (const auto& r : plausibility_rules())
      if (r.kind == Kind::Emotion && r.emotion == e && r.a == au) return true;
    return false;
  };
  const std::vector<std::pair<Emotion, std::vector<int>>> required = {
      {Emotion::Sadness, {26, 27, 12, 13, 5, 2}},   {Emotion::Anger, {12, 13, 1, 2, 43, 15}},
      {Emotion::Fear, {43, 41, 12, 9}},             {Emotion::Surprise, {43, 41, 4, 9, 24, 7}},
      {Emotion::Happiness, {15, 4, 1, 20, 41}},     {Emotion::Disgust, {1, 2, 5, 12, 27, 43}}};
  for (const auto& [e, aus] : required)
    for (int au : aus) EXPECT_TRUE(has_row(e, au)) << name_of(e) << " AU" << au;
  for (const auto& r : plausibility_rules())
    if (r.kind == Kind::Pair && ((r.a == 12 && r.b == 15) || (r.a == 15 && r.b == 12))) {
      EXPECT_FLOAT_EQ(r.threshold, 0.5f);
    }
}

// An emotion row may not call an AU of the emotion's own Table-5 targets or EMFACS
// prototype contradicting, unless it only fires at clear strength (threshold > 0.5).
TEST(Plausibility, NoEmotionRowContradictsItsOwnTargetsOrPrototype) {
  for (const auto& r : plausibility_rules()) {
    if (r.kind != Kind::Emotion) continue;
    const bool own = contains(facs::target_aus(r.emotion), r.a) || contains(facs::composite_aus(r.emotion), r.a);
    if (own) {
      EXPECT_GT(r.threshold, 0.5f) << name_of(r.emotion) << " AU" << r.a << ": " << r.why;
    }
  }
}

TEST(Plausibility, EveryCredibleFaceIsClean) {
  for (Emotion e : kBasicEmotions) {
    const auto faces = credible_faces(e);
    EXPECT_GE(faces.size(), 3u) << name_of(e);
    EXPECT_LE(faces.size(), 5u) << name_of(e);
    bool has_prototype = false;
    for (const CredibleFace* f : faces) {
      EXPECT_EQ(f->emotion, e);
      ASSERT_FALSE(f->aus.empty()) << f->name;
      EXPECT_TRUE(std::is_sorted(f->aus.begin(), f->aus.end())) << f->name;
      std::vector<int> aus;
      for (const auto& [au, level] : f->aus) {
        aus.push_back(au);
        EXPECT_GE(level, 0.4f) << f->name << " AU" << au;
        EXPECT_LE(level, 0.9f) << f->name << " AU" << au;
      }
      const auto proto = facs::composite_aus(e);
      has_prototype = has_prototype || std::vector<int>(proto.begin(), proto.end()) == aus;
      const auto w = to_weights(*f, controls());
      for (const auto& v : violations(controls(), w, e)) ADD_FAILURE() << f->name << ": " << v.describe();
      // Clean under the pair rows alone as well (Neutral: pairs only).
      EXPECT_TRUE(violations(controls(), w, Emotion::Neutral).empty()) << f->name;
    }
    EXPECT_TRUE(has_prototype) << name_of(e) << " lacks its EMFACS prototype";
  }
}

TEST(Plausibility, EveryCompositeAtFullStrengthIsClean) {
  for (Emotion e : kBasicEmotions) {
    std::vector<float> w(controls().size(), 0.0f);
    w[static_cast<std::size_t>(composite_index(controls(), e))] = 1.0f;
    for (const auto& v : violations(controls(), w, e)) ADD_FAILURE() << name_of(e) << ": " << v.describe();
  }
}

TEST(Plausibility, ToWeightsPlacesLevelsAndDropsMissingAUs) {
  CredibleFace f;
  f.emotion = Emotion::Happiness;
  f.aus = {{6, 0.6f}, {12, 0.8f}};
  const auto w = to_weights(f, controls());
  EXPECT_FLOAT_EQ(at(w, 6), 0.6f);
  EXPECT_FLOAT_EQ(at(w, 12), 0.8f);
  EXPECT_FLOAT_EQ(std::accumulate(w.begin(), w.end(), 0.0f), 1.4f);
  const std::vector<std::string> small = {"AU12", "AU1"};
  EXPECT_EQ(to_weights(f, small), (std::vector<float>{0.8f, 0.0f}));
}

TEST(Plausibility, FindsPressedLipsThatPartAndAnOpenMouthSadness) {
  auto face = face_of({{1, 0.6f}, {4, 0.5f}, {15, 0.6f}, {24, 1.0f}, {25, 0.97f}, {27, 0.92f}});
  const auto neutral = violations(controls(), face, Emotion::Neutral);
  ASSERT_EQ(neutral.size(), 2u);
  std::set<int> seconds;
  for (const auto& v : neutral) {
    EXPECT_EQ(v.rule->kind, Kind::Pair);
    EXPECT_TRUE(v.rule->a == 24 || v.rule->b == 24);
    seconds.insert(v.rule->a == 24 ? v.rule->b : v.rule->a);
  }
  EXPECT_EQ(seconds, (std::set<int>{25, 27}));
  const auto sad = violations(controls(), face, Emotion::Sadness);
  ASSERT_EQ(sad.size(), 3u) << "the two pairs and the open mouth (AU27) of a sadness";
  bool open_mouth = false;
  for (const auto& v : sad) open_mouth = open_mouth || (v.rule->kind == Kind::Emotion && v.rule->a == 27);
  EXPECT_TRUE(open_mouth);
  // The same face read as fear: only the pairs (no fear row names these AUs).
  EXPECT_EQ(violations(controls(), face, Emotion::Fear).size(), 2u);
}

TEST(Plausibility, DescribeNamesBothAUsTheirLevelsTheReasonAndTheSource) {
  const auto face = face_of({{24, 1.0f}, {25, 0.97f}});
  const auto v = violations(controls(), face, Emotion::Neutral);
  ASSERT_EQ(v.size(), 1u);
  const std::string d = v[0].describe();
  EXPECT_EQ(d.rfind("AU24 lip pressor 1.00 with AU25 lips part 0.97 \u2014 pressed lips cannot part", 0), 0u) << d;
  EXPECT_NE(d.find("(FACS manual (Ekman, Friesen & Hager 2002))"), std::string::npos) << d;
  const auto sad = violations(controls(), face_of({{1, 0.6f}, {15, 0.6f}, {26, 0.8f}}), Emotion::Sadness);
  ASSERT_EQ(sad.size(), 1u);
  const std::string s = sad[0].describe();
  EXPECT_EQ(s.rfind("AU26 jaw drop 0.80 contradicts sadness \u2014 ", 0), 0u) << s;
  EXPECT_NE(s.find("(EMFACS (Friesen & Ekman 1983))"), std::string::npos) << s;
}

TEST(Plausibility, ThresholdsAreStrictAndCompositesCount) {
  // At the threshold is not above it.
  EXPECT_TRUE(violations(controls(), face_of({{24, 0.3f}, {25, 0.9f}}), Emotion::Neutral).empty());
  // AU12 with AU15 at 0.45 each: a miserable smile, not a contradiction; at 0.6 it is.
  EXPECT_TRUE(violations(controls(), face_of({{12, 0.45f}, {15, 0.45f}}), Emotion::Neutral).empty());
  EXPECT_EQ(violations(controls(), face_of({{12, 0.6f}, {15, 0.6f}}), Emotion::Neutral).size(), 1u);
  // The Surprise composite drives AU26: with pressed lips it violates AU24/AU26.
  auto w = face_of({{24, 0.8f}});
  w[static_cast<std::size_t>(composite_index(controls(), Emotion::Surprise))] = 0.7f;
  const auto v = violations(controls(), w, Emotion::Neutral);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_FLOAT_EQ(v[0].b, 0.7f);
  // A rig without AU25 cannot violate AU24/AU25.
  const std::vector<std::string> rig = {"AU24", "AU12"};
  const std::vector<float> f = {1.0f, 0.9f};
  EXPECT_TRUE(violations(rig, f, Emotion::Neutral).empty());
  EXPECT_THROW(violations(rig, std::vector<float>{1.0f}, Emotion::Neutral), std::invalid_argument);
}

TEST(Plausibility, RepairZeroesTheWeakerOrTheUnkeptAndKeepsTheRest) {
  const auto original = face_of({{1, 0.6f}, {4, 0.5f}, {15, 0.6f}, {24, 1.0f}, {25, 0.97f}, {27, 0.92f}});
  // No keep: the weaker of each pair goes (AU25, AU27); AU24 stays.
  auto face = original;
  EXPECT_EQ(repair(controls(), face, Emotion::Neutral), 2);
  EXPECT_TRUE(violations(controls(), face, Emotion::Neutral).empty());
  EXPECT_FLOAT_EQ(at(face, 24), 1.0f);
  EXPECT_FLOAT_EQ(at(face, 25), 0.0f);
  EXPECT_FLOAT_EQ(at(face, 27), 0.0f);
  // Keep the open mouth: the pressor goes instead, one weight.
  face = original;
  const int keep[] = {25, 27};
  EXPECT_EQ(repair(controls(), face, Emotion::Neutral, keep), 1);
  EXPECT_TRUE(violations(controls(), face, Emotion::Neutral).empty());
  EXPECT_FLOAT_EQ(at(face, 24), 0.0f);
  EXPECT_FLOAT_EQ(at(face, 25), 0.97f);
  EXPECT_FLOAT_EQ(at(face, 27), 0.92f);
  // As sadness, kept around its prototype: the open mouth contradicts sadness and goes
  // first (emotion rows first); AU24 against AU25 then keeps AU24 (the stronger).
  face = original;
  const int proto[] = {1, 4, 15};
  EXPECT_EQ(repair(controls(), face, Emotion::Sadness, proto), 2);
  EXPECT_TRUE(violations(controls(), face, Emotion::Sadness).empty());
  EXPECT_FLOAT_EQ(at(face, 27), 0.0f);
  EXPECT_FLOAT_EQ(at(face, 25), 0.0f);
  EXPECT_FLOAT_EQ(at(face, 24), 1.0f);
  for (int au : proto) EXPECT_FLOAT_EQ(at(face, au), at(original, au)) << "AU" << au;
}

TEST(Plausibility, RepairLeavesACleanFaceAndCompositesAlone) {
  for (const auto& f : credible_faces()) {
    auto w = to_weights(f, controls());
    const auto before = w;
    EXPECT_EQ(repair(controls(), w, f.emotion), 0) << f.name;
    EXPECT_EQ(w, before) << f.name;
  }
  // The Surprise composite drives AU26 against pressed lips: AU24 goes, the composite stays.
  auto w = face_of({{24, 0.4f}});
  const auto sc = static_cast<std::size_t>(composite_index(controls(), Emotion::Surprise));
  w[sc] = 0.9f;
  EXPECT_EQ(repair(controls(), w, Emotion::Neutral), 1);
  EXPECT_FLOAT_EQ(w[sc], 0.9f);
  EXPECT_FLOAT_EQ(at(w, 24), 0.0f);
  EXPECT_TRUE(violations(controls(), w, Emotion::Neutral).empty());
  // A violation only composites make is left (composites are not evolved): Fear's AU4
  // contradicts surprise, and no AU weight can undo it.
  std::vector<float> c(controls().size(), 0.0f);
  c[static_cast<std::size_t>(composite_index(controls(), Emotion::Fear))] = 0.8f;
  const auto before = c;
  EXPECT_EQ(repair(controls(), c, Emotion::Surprise), 0);
  EXPECT_EQ(c, before);
}

TEST(Plausibility, RepairIsBoundedOnAFaceFullOfContradictions) {
  std::vector<float> w(controls().size(), 1.0f);
  const int n = repair(controls(), w, Emotion::Anger);
  EXPECT_GT(n, 0);
  EXPECT_LE(n, static_cast<int>(controls().size()));
  // Only composite-made violations can remain; with the composites off, none.
  auto aus_only = std::vector<float>(controls().size(), 1.0f);
  for (Emotion e : kBasicEmotions) aus_only[static_cast<std::size_t>(composite_index(controls(), e))] = 0.0f;
  repair(controls(), aus_only, Emotion::Anger);
  EXPECT_TRUE(violations(controls(), aus_only, Emotion::Anger).empty());
}

TEST(Plausibility, ParseErrorsNameTheRowAndField) {
  const std::string ok_row =
      R"({"kind": "pair", "a": "AU24", "b": "AU25", "threshold": 0.3, "source": "FACS manual", "why": "x"})";
  EXPECT_EQ(parse_plausibility(R"({"rules": [)" + ok_row + "]}").size(), 1u);
  const auto rows = [&](const std::string& second) { return R"({"rules": [)" + ok_row + ", " + second + "]}"; };
  std::string e = expect_invalid(rows(
      R"({"kind": "pair", "a": "AU24", "b": "AU99", "threshold": 0.3, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("'b'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown AU 'AU99'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "Anger", "b": "AU25", "threshold": 0.3, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'a': unknown AU 'Anger'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU5", "b": "AU43", "threshold": 1.5, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'threshold'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU5", "b": "AU43", "threshold": 0, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'threshold'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU5", "b": "AU43", "threshold": "high", "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'threshold'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU5", "b": "AU43", "threshold": 0.3, "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'source': missing"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU5", "b": "AU43", "threshold": 0.3, "source": "", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'source'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "emotion", "emotion": "boredom", "a": "AU26", "threshold": 0.3, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'emotion': unknown emotion 'boredom'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "emotion", "emotion": "neutral", "a": "AU26", "threshold": 0.3, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'emotion'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "triple", "a": "AU26", "threshold": 0.3, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'kind': unknown kind 'triple'"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU25", "b": "AU24", "threshold": 0.4, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'a': duplicates"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU5", "b": "AU43", "treshold": 0.3, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'treshold': unknown field"), std::string::npos) << e;
  e = expect_invalid(rows(R"({"kind": "pair", "a": "AU5", "threshold": 0.3, "source": "s", "why": "w"})"));
  EXPECT_NE(e.find("rules[1]: 'b': missing"), std::string::npos) << e;
  e = expect_invalid(R"({"rules": [)");
  EXPECT_NE(e.find("not JSON"), std::string::npos) << e;
  e = expect_invalid(R"({"rows": []})");
  EXPECT_NE(e.find("\"rules\""), std::string::npos) << e;
}

TEST(CredibleFaces, ParseErrorsNameTheFaceAndField) {
  const std::string ok = R"({"emotion": "happiness", "name": "smile", "aus": {"AU12": 0.8, "AU6": 0.7}, "source": "EMFACS"})";
  const auto faces = parse_credible_faces(R"({"faces": [)" + ok + "]}");
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_EQ(faces[0].aus, (std::vector<std::pair<int, float>>{{6, 0.7f}, {12, 0.8f}})) << "ascending AU";
  const auto with = [&](const std::string& second) { return R"({"faces": [)" + ok + ", " + second + "]}"; };
  std::string e = expect_invalid_face(with(R"({"emotion": "glee", "name": "n", "aus": {"AU12": 0.8}, "source": "s"})"));
  EXPECT_NE(e.find("faces[1]: 'emotion': unknown emotion 'glee'"), std::string::npos) << e;
  e = expect_invalid_face(with(R"({"emotion": "anger", "name": "n", "aus": {"AU99": 0.8}, "source": "s"})"));
  EXPECT_NE(e.find("faces[1]: 'aus': unknown AU 'AU99'"), std::string::npos) << e;
  e = expect_invalid_face(with(R"({"emotion": "anger", "name": "n", "aus": {"AU4": 1.2}, "source": "s"})"));
  EXPECT_NE(e.find("faces[1]: 'aus': AU4 must be in (0, 1]"), std::string::npos) << e;
  e = expect_invalid_face(with(R"({"emotion": "anger", "name": "n", "aus": {}, "source": "s"})"));
  EXPECT_NE(e.find("faces[1]: 'aus'"), std::string::npos) << e;
  e = expect_invalid_face(with(R"({"emotion": "anger", "name": "n", "aus": {"AU4": 0.5}})"));
  EXPECT_NE(e.find("faces[1]: 'source': missing"), std::string::npos) << e;
  e = expect_invalid_face(with(R"({"emotion": "happiness", "name": "smile", "aus": {"AU12": 0.5}, "source": "s"})"));
  EXPECT_NE(e.find("faces[1]: 'name'"), std::string::npos) << e;
}

}  // namespace
}  // namespace mien::evolver

// --- each emotion's signature (signature.hpp, data/signatures.tsv) ---

namespace {

using mien::evolver::face_of;  // a face of these AUs at these weights (above)

using mien::evolver::at;  // the weight of AU `au` in a face (above)

}  // namespace

TEST(Signature, EveryBasicEmotionHasOneCitedFromEmfacsAndTable5) {
  const auto table = mien::evolver::signature_table();
  ASSERT_FALSE(table.empty());
  for (mien::Emotion e : mien::kBasicEmotions) {
    const mien::evolver::SignatureChecker s(mien::evolver::default_controls(), e);
    EXPECT_FALSE(s.aus().empty()) << mien::name_of(e);
    EXPECT_FALSE(s.carries(std::vector<float>(mien::evolver::default_controls().size(), 0.0f)))
        << "a neutral face does not read as " << mien::name_of(e);
  }
  for (const auto& c : table) {
    EXPECT_NE(c.source.find("EMFACS"), std::string::npos) << c.describe();
    EXPECT_NE(c.source.find("Table 5"), std::string::npos) << c.describe();
  }
  const mien::evolver::SignatureChecker neutral(mien::evolver::default_controls(), mien::Emotion::Neutral);
  EXPECT_TRUE(neutral.carries(std::vector<float>(mien::evolver::default_controls().size(), 0.0f)));
}

TEST(Signature, EveryCredibleFaceAndEveryPrototypeCarriesItsEmotionsSignature) {
  const auto& controls = mien::evolver::default_controls();
  for (mien::Emotion e : mien::kBasicEmotions) {
    const mien::evolver::SignatureChecker s(controls, e);
    for (const auto* f : mien::evolver::credible_faces(e)) {
      const auto w = mien::evolver::to_weights(*f, controls);
      EXPECT_TRUE(s.carries(w)) << mien::name_of(e) << " " << f->name;
    }
    std::vector<float> proto(controls.size(), 0.0f);
    for (int au : mien::facs::composite_aus(e)) proto[static_cast<std::size_t>(mien::evolver::au_index(controls, au))] = 1;
    EXPECT_TRUE(s.carries(proto)) << mien::name_of(e) << " prototype";
  }
}

TEST(Signature, AFaintDisgustAndABrowOnlyAngerMissTheirClauses) {
  using mien::Emotion;
  const auto& controls = mien::evolver::default_controls();
  const mien::evolver::SignatureChecker disgust(controls, Emotion::Disgust), anger(controls, Emotion::Anger),
      happy(controls, Emotion::Happiness);
  auto faint = face_of({{9, 0.2f}, {16, 0.5f}});
  auto missed = disgust.missing(faint);
  ASSERT_EQ(missed.size(), 1u);
  EXPECT_EQ(missed[0]->describe(), "AU9|AU10 >= 0.40");
  EXPECT_TRUE(disgust.carries(face_of({{10, 0.4f}})));
  EXPECT_FALSE(anger.carries(face_of({{4, 0.7f}})));
  EXPECT_TRUE(anger.carries(face_of({{4, 0.7f}, {24, 0.5f}})));
  EXPECT_FALSE(anger.carries(face_of({{5, 0.6f}, {7, 0.6f}}))) << "no lowered brow, no anger";
  EXPECT_FALSE(happy.carries(face_of({{6, 0.8f}}))) << "a cheek raise alone is no smile";
  // Repair raises the strongest alternative to the clause's level.
  EXPECT_EQ(disgust.repair(faint), 1);
  EXPECT_NEAR(at(faint, 9), 0.4f, 1e-4);
  EXPECT_EQ(at(faint, 10), 0.0f);
  EXPECT_TRUE(disgust.carries(faint));
}

TEST(Signature, RepairPrefersAnAlternativeThatBreaksNoPlausibilityRuleAndStaysInTheAllowedSet) {
  using mien::Emotion;
  const auto& controls = mien::evolver::default_controls();
  const mien::evolver::SignatureChecker anger(controls, Emotion::Anger);
  // A table where pressed lips and parted lips contradict from 0.2 on.
  mien::evolver::PlausibilityRule rule;
  rule.a = 24;
  rule.b = 25;
  rule.threshold = 0.2f;
  rule.source = "test";
  rule.why = "pressed lips cannot part";
  const std::vector<mien::evolver::PlausibilityRule> rules{rule};
  const mien::evolver::PlausibilityChecker table(controls, Emotion::Anger, rules);
  // Brow lowered, lips parted, a trace of AU24: raising AU24 would press parted lips.
  const auto start = face_of({{4, 0.7f}, {24, 0.1f}, {25, 0.6f}});
  auto blind = start;
  anger.repair(blind);
  EXPECT_NEAR(at(blind, 24), 0.3f, 1e-4) << "without the table: the strongest alternative";
  auto careful = start;
  EXPECT_EQ(anger.repair(careful, {}, &table), 1);
  EXPECT_TRUE(anger.carries(careful));
  EXPECT_TRUE(table.violations(careful).empty());
  EXPECT_FLOAT_EQ(at(careful, 24), 0.1f);
  // Only allowed controls are raised; a clause with none stays missed.
  auto only7 = face_of({{4, 0.7f}});
  const std::vector<int> allowed{mien::evolver::au_index(controls, 7)};
  EXPECT_EQ(anger.repair(only7, allowed), 1);
  EXPECT_NEAR(at(only7, 7), 0.3f, 1e-4);
  auto none = face_of({{5, 0.5f}});
  EXPECT_EQ(anger.repair(none, allowed), 0) << "AU4 is not allowed";
  EXPECT_FALSE(anger.carries(none));
}

TEST(Signature, FearReadsByItsBrowOrByItsEyesAndMouthAndRepairTakesTheNearerForm) {
  const auto& controls = mien::evolver::default_controls();
  const mien::evolver::SignatureChecker fear(controls, mien::Emotion::Fear);
  EXPECT_TRUE(fear.carries(face_of({{5, 0.6f}, {20, 0.5f}, {25, 0.5f}})));
  EXPECT_TRUE(fear.carries(face_of({{1, 0.6f}, {2, 0.5f}, {4, 0.4f}})));
  EXPECT_FALSE(fear.carries(face_of({{1, 0.6f}, {2, 0.5f}}))) << "1+2 alone is surprise's brow";
  auto eyes = face_of({{5, 0.7f}, {20, 0.1f}});
  fear.repair(eyes);
  EXPECT_NEAR(at(eyes, 20), 0.3f, 1e-4);
  EXPECT_EQ(at(eyes, 1), 0.0f) << "the nearer form: one raise, not two";
}

TEST(Signature, ParseErrorsNameTheLine) {
  using mien::evolver::parse_signatures;
  const std::string head = "emotion\tform\tany_of\tlevel\tsource\n";
  EXPECT_EQ(parse_signatures(head + "anger\tf\tAU4|AU7\t0.3\tEMFACS\n").at(0).any_of, (std::vector<int>{4, 7}));
  const auto fails = [&](const std::string& row, const std::string& says) {
    try {
      parse_signatures(head + "# comment\n" + row);
      ADD_FAILURE() << "accepted: " << row;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  fails("grief\tf\tAU4\t0.3\tx\n", "unknown emotion");
  fails("anger\tf\tAU4|AX7\t0.3\tx\n", "unknown AU");
  fails("anger\tf\tAU4\t1.5\tx\n", "level");
  fails("anger\tf\tAU4\t0.3\n", "5 tab-separated");
  fails("anger\tf\tAU4\t0.3\t\n", "no source");
}
