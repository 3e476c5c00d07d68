// tests/runtime/rig_map_test.cpp — RigMap on a FACS-named rig, on ARKit rigs in both
// spellings (target lists as in the Face Cap and ICT-FaceKit heads), composites,
// user tables, and the unmapped / undriven reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include <sys/mman.h>
#include <unistd.h>

#include "mien/facs.hpp"
#include "mien/rig_map.hpp"

namespace mien {
namespace {

std::vector<std::string_view> default_controls() {
  std::vector<std::string_view> v;
  for (const auto& c : facs::kDefaultControls) v.push_back(c.code);
  return v;
}

// Face Cap's 52 targets ("_L"/"_R" spelling).
const std::vector<std::string_view> kFaceCap = {
    "browInnerUp", "browDown_L", "browDown_R", "browOuterUp_L", "browOuterUp_R", "eyeLookUp_L", "eyeLookUp_R",
    "eyeLookDown_L", "eyeLookDown_R", "eyeLookIn_L", "eyeLookIn_R", "eyeLookOut_L", "eyeLookOut_R", "eyeBlink_L",
    "eyeBlink_R", "eyeSquint_L", "eyeSquint_R", "eyeWide_L", "eyeWide_R", "cheekPuff", "cheekSquint_L",
    "cheekSquint_R", "noseSneer_L", "noseSneer_R", "jawOpen", "jawForward", "jawLeft", "jawRight", "mouthFunnel",
    "mouthPucker", "mouthLeft", "mouthRight", "mouthRollUpper", "mouthRollLower", "mouthShrugUpper",
    "mouthShrugLower", "mouthClose", "mouthSmile_L", "mouthSmile_R", "mouthFrown_L", "mouthFrown_R",
    "mouthDimple_L", "mouthDimple_R", "mouthUpperUp_L", "mouthUpperUp_R", "mouthLowerDown_L", "mouthLowerDown_R",
    "mouthPress_L", "mouthPress_R", "mouthStretch_L", "mouthStretch_R", "tongueOut"};

// Apple's own spelling ("Left"/"Right").
const std::vector<std::string_view> kArkitApple = {
    "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight", "cheekSquintLeft",
    "cheekSquintRight", "eyeBlinkLeft", "eyeBlinkRight", "eyeLookDownLeft", "eyeLookDownRight", "eyeLookInLeft",
    "eyeLookInRight", "eyeLookOutLeft", "eyeLookOutRight", "eyeLookUpLeft", "eyeLookUpRight", "eyeSquintLeft",
    "eyeSquintRight", "eyeWideLeft", "eyeWideRight", "jawOpen", "mouthSmileLeft", "mouthSmileRight",
    "mouthFrownLeft", "mouthFrownRight", "noseSneerLeft", "noseSneerRight", "mouthPressLeft", "mouthPressRight"};

int index(const std::vector<std::string_view>& v, std::string_view name) {
  return static_cast<int>(std::find(v.begin(), v.end(), name) - v.begin());
}

std::vector<float> drive(const RigMap& m, std::size_t controls, std::string_view control, float w) {
  std::vector<float> cw(controls, 0.0f);
  const auto names = default_controls();
  cw[static_cast<std::size_t>(index(names, control))] = w;
  std::vector<float> tw(m.target_count(), -1.0f);
  m.apply(cw, tw);
  return tw;
}

TEST(RigMap, FacsNamedRigMatchesExactly) {
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, controls);
  ASSERT_TRUE(r.ok()) << r.error().what();
  EXPECT_TRUE(r->unmapped_controls().empty());
  EXPECT_TRUE(r->undriven_targets().empty());
  for (std::size_t c = 0; c < controls.size(); ++c) EXPECT_EQ(r->match(c), MatchKind::Exact) << controls[c];
  const auto tw = drive(r.value(), controls.size(), "AU12", 0.7f);
  for (std::size_t t = 0; t < tw.size(); ++t) EXPECT_FLOAT_EQ(tw[t], controls[t] == "AU12" ? 0.7f : 0.0f);
}

TEST(RigMap, ArkitUnderscoreSpelling) {
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, kFaceCap);
  ASSERT_TRUE(r.ok()) << r.error().what();
  auto tw = drive(r.value(), controls.size(), "AU4", 1.0f);
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "browDown_L")], 1.0f);
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "browDown_R")], 1.0f);
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "browInnerUp")], 0.0f);
  tw = drive(r.value(), controls.size(), "AU61", 1.0f);  // eyes turn left
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "eyeLookOut_L")], 1.0f);
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "eyeLookIn_R")], 1.0f);
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "eyeLookIn_L")], 0.0f);
  EXPECT_EQ(r->match(static_cast<std::size_t>(index(controls, "AU12"))), MatchKind::Arkit);
  // Head turns, nods and tilts are bones, nostril dilation and the nasolabial deepener have no shape.
  std::vector<std::string_view> unmapped;
  for (auto c : r->unmapped_controls()) unmapped.push_back(controls[c]);
  EXPECT_EQ(unmapped, (std::vector<std::string_view>{"AU11", "AU38", "AU51", "AU52", "AU53", "AU54", "AU55", "AU56"}));
  // ARKit shapes no FACS control drives are reported too.
  std::vector<std::string_view> undriven;
  for (auto t : r->undriven_targets()) undriven.push_back(kFaceCap[t]);
  EXPECT_NE(std::find(undriven.begin(), undriven.end(), "tongueOut"), undriven.end());
  EXPECT_NE(std::find(undriven.begin(), undriven.end(), "jawLeft"), undriven.end());
  EXPECT_EQ(std::find(undriven.begin(), undriven.end(), "jawOpen"), undriven.end());
}

TEST(RigMap, ArkitAppleSpellingGivesTheSameMapping) {
  const auto controls = default_controls();
  const auto apple = RigMap::build(controls, kArkitApple);
  const auto facecap = RigMap::build(controls, kFaceCap);
  ASSERT_TRUE(apple.ok() && facecap.ok());
  for (std::string_view c : {"AU4", "AU12", "AU43", "AU61", "AU1", "Happiness"}) {
    const auto a = drive(apple.value(), controls.size(), c, 0.8f);
    const auto f = drive(facecap.value(), controls.size(), c, 0.8f);
    for (std::size_t t = 0; t < kArkitApple.size(); ++t) {
      // Rewrite Apple's "browDownLeft" as Face Cap's "browDown_L" and compare.
      std::string n(kArkitApple[t]);
      for (auto [from, to] : {std::pair{"Left", "_L"}, std::pair{"Right", "_R"}})
        if (n.size() > std::string(from).size() && n.ends_with(from)) n = n.substr(0, n.size() - std::string(from).size()) + to;
      const int ft = index(kFaceCap, n);
      ASSERT_LT(ft, static_cast<int>(kFaceCap.size())) << n;
      EXPECT_FLOAT_EQ(a[t], f[ft]) << c << " -> " << kArkitApple[t];
    }
  }
}

// The built-in table (runtime/data/arkit_map.tsv, compiled in) parses into rows whose
// targets are ARKit-52 base names, with finite gains and a reason each.
TEST(RigMap, BuiltInArkitTableIsValidData) {
  const std::vector<std::string_view> arkit52 = {
      "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight", "cheekPuff",
      "cheekSquintLeft", "cheekSquintRight", "eyeBlinkLeft", "eyeBlinkRight", "eyeLookDownLeft", "eyeLookDownRight",
      "eyeLookInLeft", "eyeLookInRight", "eyeLookOutLeft", "eyeLookOutRight", "eyeLookUpLeft", "eyeLookUpRight",
      "eyeSquintLeft", "eyeSquintRight", "eyeWideLeft", "eyeWideRight", "jawForward", "jawLeft", "jawOpen",
      "jawRight", "mouthClose", "mouthDimpleLeft", "mouthDimpleRight", "mouthFrownLeft", "mouthFrownRight",
      "mouthFunnel", "mouthLeft", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthPressLeft", "mouthPressRight",
      "mouthPucker", "mouthRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
      "mouthSmileLeft", "mouthSmileRight", "mouthStretchLeft", "mouthStretchRight", "mouthUpperUpLeft",
      "mouthUpperUpRight", "noseSneerLeft", "noseSneerRight", "tongueOut"};
  ASSERT_EQ(arkit52.size(), 52u);
  const auto table = arkit_table();
  ASSERT_GE(table.size(), 40u);
  std::vector<int> aus;
  for (const ArkitRule& row : table) {
    SCOPED_TRACE(std::string(row.target));
    // An unsided name must be an ARKit name itself or the base of a Left/Right pair.
    const bool exact = std::find(arkit52.begin(), arkit52.end(), row.target) != arkit52.end();
    const bool sided = std::find(arkit52.begin(), arkit52.end(), std::string(row.target) + "Left") != arkit52.end() &&
                       std::find(arkit52.begin(), arkit52.end(), std::string(row.target) + "Right") != arkit52.end();
    EXPECT_TRUE(exact || sided) << "not an ARKit-52 name";
    EXPECT_TRUE(std::isfinite(row.gain));
    EXPECT_GE(row.gain, -1.0f);
    EXPECT_LE(row.gain, 1.0f);
    EXPECT_GE(row.reason.size(), 10u) << "every row says why";
    EXPECT_TRUE(facs::parse_au("AU" + std::to_string(row.au)).has_value()) << "AU" << row.au;
    aus.push_back(row.au);
  }
  // every default-control AU with an ARKit counterpart has a row; the eight without none
  // (AU11, AU38 and the head positions AU51-AU56, bones in ARKit rigs)
  for (const auto& c : facs::kDefaultControls) {
    if (c.au == 0) continue;
    const bool has = std::find(aus.begin(), aus.end(), c.au) != aus.end();
    const bool none = c.au == 11 || c.au == 38 || (c.au >= 51 && c.au <= 56);
    EXPECT_EQ(has, !none) << c.code;
  }
}

// Whatever the gains, every prototype keeps every target weight in [0, 1].
TEST(RigMap, PrototypesStayInRange) {
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, kFaceCap);
  ASSERT_TRUE(r.ok());
  for (std::string_view c : {"Happiness", "Sadness", "Anger", "Fear", "Surprise", "Disgust", "AU1", "AU4"})
    for (float w : {0.3f, 1.0f, 2.0f})
      for (float t : drive(r.value(), controls.size(), c, w)) {
        EXPECT_GE(t, 0.0f) << c;
        EXPECT_LE(t, 1.0f) << c;
      }
  // AU1 holds back AU4's browDown (a negative row): alone it drives no browDown at all
  const auto au1 = drive(r.value(), controls.size(), "AU1", 1.0f);
  EXPECT_FLOAT_EQ(au1[index(kFaceCap, "browDown_L")], 0.0f);
  const auto sad = drive(r.value(), controls.size(), "Sadness", 1.0f);
  const auto anger = drive(r.value(), controls.size(), "Anger", 1.0f);
  EXPECT_LT(sad[index(kFaceCap, "browDown_L")], anger[index(kFaceCap, "browDown_L")]);
  EXPECT_GT(sad[index(kFaceCap, "browDown_L")], 0.0f);
}

TEST(RigMap, SidedTargetsCoverAnUnsidedArkitName) {
  // ICT-FaceKit splits browInnerUp into _L and _R; AU1 must drive both.
  const std::vector<std::string_view> ict = {"browInnerUp_L", "browInnerUp_R", "jawOpen"};
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, ict);
  ASSERT_TRUE(r.ok());
  const auto tw = drive(r.value(), controls.size(), "AU1", 0.5f);
  EXPECT_FLOAT_EQ(tw[0], 0.5f);
  EXPECT_FLOAT_EQ(tw[1], 0.5f);
}

TEST(RigMap, CompositesExpandOnlyWhereTheRigHasNoCompositeShape) {
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, kFaceCap);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->match(static_cast<std::size_t>(index(controls, "Happiness"))), MatchKind::Composite);
  const auto tw = drive(r.value(), controls.size(), "Happiness", 0.6f);  // AU6 + AU12
  // each target gets 0.6 x the sum of the AU6 and AU12 rows' gains for it (clamped)
  for (std::string_view t : {"cheekSquint_L", "mouthSmile_R", "eyeSquint_L", "browDown_L", "jawOpen"}) {
    std::string base(t);
    if (base.ends_with("_L") || base.ends_with("_R")) base.resize(base.size() - 2);
    float gain = 0.0f;
    for (const ArkitRule& row : arkit_table())
      if ((row.au == 6 || row.au == 12) && row.target == base) gain += row.gain;
    EXPECT_FLOAT_EQ(tw[index(kFaceCap, t)], std::clamp(0.6f * gain, 0.0f, 1.0f)) << t;
  }
  EXPECT_GE(tw[index(kFaceCap, "mouthSmile_R")], 0.6f);
  EXPECT_GE(tw[index(kFaceCap, "cheekSquint_L")], 0.6f);
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "jawOpen")], 0.0f);

  std::vector<std::string_view> with_shape = kFaceCap;
  with_shape.push_back("Happiness");
  const auto s = RigMap::build(controls, with_shape);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->match(static_cast<std::size_t>(index(controls, "Happiness"))), MatchKind::Exact);
  const auto sw = drive(s.value(), controls.size(), "Happiness", 0.6f);
  EXPECT_FLOAT_EQ(sw.back(), 0.6f);
  EXPECT_FLOAT_EQ(sw[index(kFaceCap, "mouthSmile_R")], 0.0f);

  const auto off = RigMap::build(controls, kFaceCap, {.expand_composites = false});
  ASSERT_TRUE(off.ok());
  EXPECT_EQ(off->match(static_cast<std::size_t>(index(controls, "Happiness"))), MatchKind::None);
}

TEST(RigMap, SumsAreClampedToOne) {
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, kFaceCap);
  ASSERT_TRUE(r.ok());
  std::vector<float> cw(controls.size(), 0.0f);
  cw[index(controls, "AU4")] = 0.8f;
  cw[index(controls, "Anger")] = 0.8f;  // anger drives AU4 too
  std::vector<float> tw(kFaceCap.size());
  r->apply(cw, tw);
  EXPECT_FLOAT_EQ(tw[index(kFaceCap, "browDown_L")], 1.0f);
}

TEST(RigMap, UserTableReplacesTheBuiltInRulesForItsControls) {
  const std::vector<std::string_view> rig = {"Smile", "BrowsDown_Left", "BrowsDown_Right", "JawOpen"};
  const MappingRow rows[] = {{"AU12", "Smile", 1.0f},
                             {"AU4", "BrowsDown_Left", 0.9f},
                             {"AU4", "BrowsDown_Right", 0.9f},
                             {"AU26", "JawOpen", 0.5f}};
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, rig, {.arkit = false, .user = rows});
  ASSERT_TRUE(r.ok()) << r.error().what();
  EXPECT_EQ(r->match(static_cast<std::size_t>(index(controls, "AU4"))), MatchKind::User);
  auto tw = drive(r.value(), controls.size(), "AU4", 1.0f);
  EXPECT_FLOAT_EQ(tw[1], 0.9f);
  EXPECT_FLOAT_EQ(tw[2], 0.9f);
  tw = drive(r.value(), controls.size(), "AU26", 1.0f);
  EXPECT_FLOAT_EQ(tw[3], 0.5f);
  // Composites reach the rig through the user rows of their AUs: happiness (AU12),
  // sadness, anger (AU4), fear (AU4, AU26), surprise (AU26); disgust (9+15+16) cannot.
  tw = drive(r.value(), controls.size(), "Happiness", 1.0f);
  EXPECT_FLOAT_EQ(tw[0], 1.0f);
  EXPECT_EQ(r->unmapped_controls().size(), controls.size() - 3 - 5);
  EXPECT_EQ(r->match(static_cast<std::size_t>(index(controls, "Disgust"))), MatchKind::None);
}

TEST(RigMap, UserRowNamingAMissingTargetIsAnError) {
  const std::vector<std::string_view> rig = {"Smile"};
  const MappingRow rows[] = {{"AU12", "Smiel", 1.0f}};
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, rig, {.user = rows});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::Invalid);
  EXPECT_NE(r.error().what().find("Smiel"), std::string_view::npos) << r.error().what();
}

// A row whose control the bank lacks would drive nothing: refused with its name. A row
// naming an AU that only a composite control of the bank holds is the bank's (above).
TEST(RigMap, UserRowNamingAControlTheBankLacksIsAnError) {
  const std::vector<std::string_view> rig = {"Smile", "JawOpen"};
  const auto controls = default_controls();
  const MappingRow typo[] = {{"AU12", "Smile", 1.0f}, {"AU 26", "JawOpen", 1.0f}, {"AU260", "JawOpen", 1.0f}};
  const auto r = RigMap::build(controls, rig, {.user = typo});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, Errc::Invalid);
  EXPECT_EQ(r.error().what(), R"(mapping row "AU260" -> "JawOpen": the bank has no control "AU260")");
  const std::vector<std::string_view> few = {"AU12", "Happiness"};
  const MappingRow via_composite[] = {{"AU6", "Smile", 1.0f}};  // only Happiness (AU6 + AU12) holds AU6
  EXPECT_TRUE(RigMap::build(few, rig, {.user = via_composite}).ok());
  EXPECT_FALSE(RigMap::build(few, rig, {.expand_composites = false, .user = via_composite}).ok())
      << "without composite expansion nothing reaches AU6";
}

// A row's names are quoted by the one rule (issue 27 item 13): a line break, an escape or
// a long name still gives one short printable line.
TEST(RigMap, ARefusedRowIsQuotedOnOneLine) {
  const std::vector<std::string_view> rig = {"Smile"};
  const auto controls = default_controls();
  const MappingRow nl[] = {{"AU12", "Smi\nle\x1b]0;x\x07", 1.0f}};
  const auto r = RigMap::build(controls, rig, {.user = nl});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().what(), R"(mapping row "AU12" -> "Smi\nle\x1b]0;x\x07": the rig has no target "Smi\nle\x1b]0;x\x07")");
  const std::string long_name(500, 'x');
  const MappingRow longer[] = {{long_name, "Smile", 1.0f}};
  const auto l = RigMap::build(controls, rig, {.user = longer});
  ASSERT_FALSE(l.ok());
  const std::string_view m = l.error().what();
  EXPECT_EQ(m.rfind("mapping row \"xxxx", 0), 0u) << m;
  EXPECT_NE(m.find("the bank has no control \""), std::string_view::npos) << m;
  for (const unsigned char c : m) EXPECT_GE(c, 0x20) << m;
}

TEST(RigMap, UserRowsReachSidedTargetsAndRejectBadWeights) {
  const std::vector<std::string_view> rig = {"browDown_L", "browDown_R"};
  const MappingRow sided[] = {{"AU4", "browDown", 0.5f}};
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, rig, {.user = sided});
  ASSERT_TRUE(r.ok()) << r.error().what();
  const auto tw = drive(r.value(), controls.size(), "AU4", 1.0f);
  EXPECT_FLOAT_EQ(tw[0], 0.5f);
  EXPECT_FLOAT_EQ(tw[1], 0.5f);
  const MappingRow nan_row[] = {{"AU4", "browDown_L", std::nanf("")}};
  const auto bad = RigMap::build(controls, rig, {.user = nan_row});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().what().find("not a finite number"), std::string_view::npos);
  // NaN control weights (a caller's bug) come out as 0, never as NaN.
  std::vector<float> cw(controls.size(), std::nanf(""));
  std::vector<float> out(rig.size(), -1.0f);
  r->apply(cw, out);
  for (float w : out) EXPECT_EQ(w, 0.0f);
}

TEST(RigMap, ShortSpansWriteNothing) {
  const auto controls = default_controls();
  const auto r = RigMap::build(controls, kFaceCap);
  ASSERT_TRUE(r.ok());
  std::vector<float> cw(10, 1.0f), tw(kFaceCap.size(), -1.0f);
  r->apply(cw, tw);
  EXPECT_EQ(tw[0], -1.0f);
}

TEST(RigMap, NormalisesNames) {
  char buf[64];
  auto norm = [&](std::string_view s) { return std::string(buf, normalize_target_name(s, buf)); };
  EXPECT_EQ(norm("browDown_L"), "browdownleft");
  EXPECT_EQ(norm("browDownLeft"), "browdownleft");
  EXPECT_EQ(norm("blendShape1.browDown_L"), "browdownleft");
  EXPECT_EQ(norm("brow_down.R"), "browdownright");
  EXPECT_EQ(norm("jawOpen"), "jawopen");
  EXPECT_EQ(norm("AU12"), "au12");
  EXPECT_EQ(norm("blendShape1.browDown.L"), "browdownleft");
  EXPECT_EQ(norm("browDown_L.001"), "browdownleft") << "Blender copy suffix";
}

// Issue 27 item 11: a 16 MB name is not walked on every lookup. The name's bytes past its
// first page sit behind an inaccessible page, so reading further than the first 256
// bytes faults: the test fails by crashing, with no clock involved.
TEST(RigMap, NormalisingAHugeNameReadsOnlyItsStart) {
  const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  void* mem = ::mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(mem, MAP_FAILED);
  char* p = static_cast<char*>(mem);
  std::memset(p, 'a', page);
  std::memcpy(p, "browDown_", 9);
  ASSERT_EQ(::mprotect(p + page, page, PROT_NONE), 0);
  // The view claims 16 MiB; only its first page is readable.
  const std::string_view huge(p, std::size_t(16) << 20);
  char buf[96];
  const std::size_t n = normalize_target_name(huge, buf);
  EXPECT_EQ(n, sizeof buf - 1);
  EXPECT_EQ(std::string(buf, 8), "browdown");
  // Its first 256 bytes decide: the same as that prefix alone.
  char prefix_buf[96];
  const std::size_t m = normalize_target_name(huge.substr(0, 256), prefix_buf);
  EXPECT_EQ(std::string(buf, n), std::string(prefix_buf, m));
  // Names of a normal length are untouched by the cut.
  EXPECT_EQ(std::string(buf, normalize_target_name("blendShape1.browDown_L", buf)), "browdownleft");
  ::munmap(mem, 2 * page);
}

}  // namespace
}  // namespace mien
