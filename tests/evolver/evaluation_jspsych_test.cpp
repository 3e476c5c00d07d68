// evaluation_jspsych_test.cpp — the participant evaluation as a jsPsych experiment
// (mien/evolver/evaluation_jspsych.hpp): the exported directory is self-contained (every
// file the page loads is in it) and blind (no source, no variant id in anything it
// serves), its animations are the stimuli each participant's order names, Chromium goes
// through the whole study for two participants (browser/evaluation_jspsych.test.mjs, fed
// by this test) and the CSV it saves imports as exactly the answers given; bad CSV and
// bad exports are refused with one line naming the fault.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <cctype>
#include <regex>
#include <string_view>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../rig/rig_test_util.hpp"
#include "mien/bank.hpp"
#include "mien/bank/prototypes.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/evaluation.hpp"
#include "mien/evolver/evaluation_jspsych.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"

namespace mien::evolver::evaluation {
namespace {

namespace fs = std::filesystem;
using mien::rig::test::read_bytes;
using mien::rig::test::split_glb;

const fs::path kSource(MIEN_SOURCE_DIR);
constexpr std::uint64_t kSeed = 11;

std::string text(const fs::path& p) {
  const auto b = read_bytes(p);
  return {b.begin(), b.end()};
}

// A prototype bank of 4 variants per emotion; the first two of each emotion stand for the
// evolved candidates, the other two for the manual ones. The default design: 24 + 12.
struct Study {
  std::vector<std::uint8_t> blob;
  Bank bank;
  Design design;
  std::vector<std::string> ids;  // every variant id of the bank
  Candidates candidates;
  Study() {
    bank::PrototypeOptions o;
    o.seed = 5;
    o.variants_per_emotion = 4;
    bank::BankSpec spec = bank::prototype_bank(o);
    spec.timing.hold_frames = 36;  // a 1.5 s hold: the screenshots catch the faces at their peak
    blob = bank::write_bank(spec);
    auto b = Bank::open(blob.data(), blob.size());
    if (!b) throw std::runtime_error(std::string(b.error().what()));
    bank = b.value();
    for (Emotion e : kChoiceEmotions)
      for (std::size_t i = 0; i < bank.variant_count(e); ++i) {
        const std::string id(bank.variant(e, i).id);
        ids.push_back(id);
        (i < 2 ? candidates.evolved : candidates.manual)[e].push_back(id);
      }
    design = compose(candidates, {.seed = 3});
  }
  JspsychOptions options() const {
    JspsychOptions o;
    o.seed = kSeed;
    o.participants = 8;
    o.node_modules = kSource / "node_modules";
    return o;
  }
};

void require_npm() {
  for (const char* m : {"jspsych", "@jspsych/plugin-survey-html-form", "@jspsych/plugin-html-button-response", "three"})
    if (!fs::exists(kSource / "node_modules" / m)) FAIL() << m << " is not installed: run `npm ci` in " << kSource;
}

class EvaluationJspsych : public ::testing::Test {
 protected:
  void SetUp() override {
    require_npm();
    dir_ = mien::rig::test::temp_dir("jspsych");
    exported_ = export_jspsych(dir_ / "study", std::span(&study_.bank, 1), study_.design, study_.options());
  }
  void TearDown() override {
    std::error_code ec;
    if (std::getenv("MIEN_KEEP_TMP") == nullptr) fs::remove_all(dir_, ec);
  }
  nlohmann::json study_json() const { return nlohmann::json::parse(text(dir_ / "study/study.json")); }
  Study study_;
  fs::path dir_;
  JspsychExport exported_;
};

// The float values of a tightly packed FLOAT accessor of a .glb.
std::vector<float> floats(const mien::rig::test::Glb& g, int accessor) {
  const auto& a = g.json["accessors"][static_cast<std::size_t>(accessor)];
  const auto& bv = g.json["bufferViews"][a["bufferView"].get<std::size_t>()];
  const std::size_t off = bv.value("byteOffset", std::size_t(0)) + a.value("byteOffset", std::size_t(0));
  const std::size_t n = a["count"].get<std::size_t>() * (a["type"] == "SCALAR" ? 1 : 0);
  std::vector<float> v(n);
  if (off + n * sizeof(float) > g.bin.size()) return {};
  std::memcpy(v.data(), g.bin.data() + off, n * sizeof(float));
  return v;
}

// The module an import or re-export statement on one line names: the specifier after
// "from" ("import ... from '...'", "export ... from '...'", "} from '...'") or of a bare
// "import '...'"; "" for any other line (comments, code). Not a std::regex: three's
// module has an import line of thousands of characters, and libstdc++'s recursive
// matcher overflows the stack on it under AddressSanitizer.
std::string import_of(const std::string& line) {
  const auto b = line.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const std::string_view l = std::string_view(line).substr(b);
  const auto keyword = [&](std::string_view w) {
    return l.starts_with(w) && (l.size() == w.size() || !(std::isalnum(static_cast<unsigned char>(l[w.size()])) ||
                                                          l[w.size()] == '_' || l[w.size()] == '$'));
  };
  // The quoted specifier at the start of `r` after blanks, or "".
  const auto quoted = [](std::string_view r) -> std::string {
    r.remove_prefix(std::min(r.find_first_not_of(" \t"), r.size()));
    if (!r.starts_with('\'')) return {};
    const auto e = r.find('\'', 1);
    return e == std::string_view::npos ? std::string() : std::string(r.substr(1, e - 1));
  };
  if (keyword("import"))
    if (auto bare = quoted(l.substr(6)); !bare.empty()) return bare;
  if (!keyword("import") && !keyword("export") && !l.starts_with('}')) return {};
  for (auto p = l.rfind("from"); p != std::string_view::npos; p = p == 0 ? std::string_view::npos : l.rfind("from", p - 1)) {
    const bool word_start = p == 0 || !(std::isalnum(static_cast<unsigned char>(l[p - 1])) || l[p - 1] == '_');
    if (!word_start) continue;
    if (auto spec = quoted(l.substr(p + 4)); !spec.empty()) return spec;
  }
  return {};
}

TEST_F(EvaluationJspsych, TheDirectoryHoldsEveryFileThePageLoads) {
  const fs::path d = dir_ / "study";
  for (const auto& f : exported_.files) EXPECT_TRUE(fs::is_regular_file(d / f)) << f;
  std::set<fs::path> on_disk;
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (e.is_regular_file()) on_disk.insert(fs::relative(e.path(), d));
  EXPECT_EQ(on_disk, std::set<fs::path>(exported_.files.begin(), exported_.files.end()));

  // index.html's scripts, styles and import map.
  const std::string html = text(d / "index.html");
  std::set<std::string> loaded;
  const std::regex attr(R"((?:src|href)="([^"]+)\")"), mapped(R"re("(\./vendor/[^"]+)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it)
    loaded.insert((*it)[1]);
  for (auto it = std::sregex_iterator(html.begin(), html.end(), mapped); it != std::sregex_iterator(); ++it)
    loaded.insert((*it)[1]);
  EXPECT_GE(loaded.size(), 7u) << html;
  for (const auto& f : loaded) {
    if (f.rfind("data:", 0) == 0) continue;  // the empty favicon: no request at all
    if (f.back() == '/') EXPECT_TRUE(fs::is_directory(d / f)) << f;
    else EXPECT_TRUE(fs::is_regular_file(d / f)) << "index.html loads " << f;
  }
  // Every relative import of every module resolves to a file (bare 'three' and
  // 'three/addons/...' go through the import map).
  // (the import and re-export statements: lines beginning "import", "export" or "} from",
  // not the examples in comments)
  std::size_t imports = 0;
  for (const auto& f : exported_.files) {
    if (f.extension() != ".js" || f.filename() == "jspsych.js" || f.filename().string().rfind("plugin-", 0) == 0) continue;
    std::istringstream js(text(d / f));
    for (std::string line; std::getline(js, line);) {
      const std::string spec = import_of(line);
      if (spec.empty()) continue;
      ++imports;
      fs::path target;
      if (spec == "three") target = d / "vendor/three/three.module.js";
      else if (spec.rfind("three/addons/", 0) == 0) target = d / "vendor/three/addons" / spec.substr(13);
      else target = (d / f).parent_path() / spec;
      EXPECT_TRUE(fs::is_regular_file(target)) << f << " imports " << spec;
    }
  }
  EXPECT_GE(imports, 9u) << "study.js, three.module.js, GLTFLoader.js and its utils import";
  const nlohmann::json s = study_json();
  EXPECT_TRUE(fs::is_regular_file(d / s["animations"].get<std::string>()));
  // The vendored files are the installed packages' (their CDN source-map comments dropped).
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"jspsych/dist/index.browser.min.js", "vendor/jspsych/jspsych.js"},
           {"three/build/three.core.js", "vendor/three/three.core.js"},
           {"three/examples/jsm/loaders/GLTFLoader.js", "vendor/three/addons/loaders/GLTFLoader.js"}}) {
    const std::string original = text(kSource / "node_modules" / from), copy = text(d / to);
    ASSERT_EQ(original.compare(0, copy.size(), copy), 0) << to;
    const std::string rest = original.substr(copy.size());
    EXPECT_TRUE(rest.empty() || rest.rfind("//# sourceMappingURL=", 0) == 0) << to << ": " << rest.substr(0, 80);
    EXPECT_EQ(copy.find("sourceMappingURL"), std::string::npos) << to;
  }
}

TEST_F(EvaluationJspsych, NothingThePageLoadsNamesASourceOrAVariant) {
  const fs::path d = dir_ / "study";
  const std::regex source(R"(\b(evolved|manual|iga)\b)", std::regex::icase);
  for (const auto& f : exported_.files) {
    std::string t = f.extension() == ".glb" ? split_glb(read_bytes(d / f)).json.dump() : text(d / f);
    for (const auto& id : study_.ids) EXPECT_EQ(t.find(id), std::string::npos) << f << " names " << id;
    // three.js's own comments use the word "manual"; the vendored files are checked above
    // to be the packages' files, so they carry nothing of the study.
    if (f.begin()->string() == "vendor") continue;
    std::smatch m;
    EXPECT_FALSE(std::regex_search(t, m, source)) << f << " says '" << m.str() << "'";
  }
  // Names are blind: "a<k>", one per rated stimulus and per side of each pair.
  const auto g = split_glb(read_bytes(d / "face.glb"));
  ASSERT_EQ(g.json["animations"].size(), 24u + 2 * 12u);
  for (std::size_t k = 0; k < g.json["animations"].size(); ++k)
    EXPECT_EQ(g.json["animations"][k]["name"], "a" + std::to_string(k));
}

// Each participant's order in study.json names, position by position, the animation of
// the stimulus present() puts there (and for pairs the evolved one on the side present()
// says), and that animation is the variant's runtime preview.
TEST_F(EvaluationJspsych, EachParticipantsOrderShowsTheStimuliPresentPutsThere) {
  const auto g = split_glb(read_bytes(dir_ / "study/face.glb"));
  const auto& head = mien::rig::default_rig();
  const auto names = head.target_names();
  const std::vector<std::string_view> views(names.begin(), names.end());
  const auto map = RigMap::build(study_.bank, views).value();
  std::map<std::string, std::vector<float>> weights;
  for (const auto& a : g.json["animations"]) {
    const auto& sampler = a["samplers"][0];
    weights[a["name"]] = floats(g, sampler["output"].get<int>());
  }
  // The frame of the last key (5 keys at frames_per_key each): the expression at its peak.
  auto shows = [&](const std::string& anim, Emotion e, const std::string& id) {
    std::size_t i = 0;
    while (std::string(study_.bank.variant(e, i).id) != id) ++i;
    const VariantView v = study_.bank.variant(e, i);
    const std::size_t C = study_.bank.control_count();
    std::vector<float> keys(std::size_t(v.key_count) * C), cw(C), tw(names.size());
    for (std::size_t k = 0; k < v.key_count; ++k)
      for (std::size_t c = 0; c < C; ++c) keys[k * C + c] = v.weight(k, c, C);
    const std::size_t frame = std::size_t(v.key_count) * study_.bank.timing().frames_per_key;
    sample_preview(keys, v.key_count, C, study_.bank.timing(), static_cast<float>(frame) / study_.bank.timing().fps,
                   true, cw);
    map.apply(cw, tw);
    const auto& w = weights.at(anim);
    EXPECT_GT(*std::max_element(tw.begin(), tw.end()), 0.2f) << id;
    for (std::size_t t = 0; t < names.size(); ++t)
      EXPECT_NEAR(w.at(frame * names.size() + t), tw[t], 1e-6) << anim << " is " << id << ", target " << names[t];
  };
  const nlohmann::json s = study_json();
  ASSERT_EQ(s["orders"].size(), 8u);
  for (int p = 0; p < 8; p += 7) {
    const Presentation pr = present(study_.design, kSeed, p);
    const auto& order = s["orders"][static_cast<std::size_t>(p)];
    ASSERT_EQ(order["rated"].size(), 24u);
    for (std::size_t k = 0; k < 24; ++k) {
      const Stimulus& st = study_.design.rated[static_cast<std::size_t>(pr.rated_order[k])];
      shows(order["rated"][k], st.emotion, st.variant_id);
    }
    ASSERT_EQ(order["pairs"].size(), 12u);
    for (std::size_t k = 0; k < 12; ++k) {
      const Pair& pair = study_.design.pairs[static_cast<std::size_t>(pr.pair_order[k])];
      const auto& shown = order["pairs"][k];
      EXPECT_EQ(shown["emotion"], std::string(1, static_cast<char>(std::toupper(mien::name_of(pair.emotion)[0]))) +
                                      std::string(mien::name_of(pair.emotion).substr(1)));
      shows(shown["left"], pair.emotion, pr.evolved_left[k] ? pair.evolved_id : pair.manual_id);
      shows(shown["right"], pair.emotion, pr.evolved_left[k] ? pair.manual_id : pair.evolved_id);
    }
  }
  EXPECT_NE(s["orders"][0]["rated"], s["orders"][1]["rated"]) << "participants see different orders";
  EXPECT_EQ(s["questions"]["pair"], "Which sequence captures the essence of the expression better?");
  EXPECT_EQ(s["questions"]["identification"]["choices"],
            nlohmann::json({"Anger", "Disgust", "Fear", "Happiness", "Sadness", "Surprise", "None of the above"}));
}

// The scripted answer of participant p at rated position k / pair position k.
std::string identification(int p, std::size_t k) {
  static const char* c[] = {"Anger", "Disgust", "Fear", "Happiness", "Sadness", "Surprise", "None of the above"};
  return c[(k + static_cast<std::size_t>(p) * 3) % 7];
}
int scale(int p, std::size_t k, std::size_t s) { return 1 + static_cast<int>((k * (s + 1) + s + static_cast<std::size_t>(p)) % 7); }
bool left(int p, std::size_t k) { return (k + static_cast<std::size_t>(p)) % 3 != 1; }

// Runs browser/evaluation_jspsych.test.mjs on dir/study with dir/script.json = `script`;
// every test in it must pass (none skipped).
void run_browser(const fs::path& dir, const nlohmann::json& script) {
  std::ofstream(dir / "script.json") << script.dump(1);
  const std::string cmd = "cd \"" + kSource.string() + "\" && MIEN_JSPSYCH_DIR=\"" + dir.string() +
                          "\" node --test tests/evolver/browser/evaluation_jspsych.test.mjs > \"" +
                          (dir / "browser.txt").string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = text(dir / "browser.txt");
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << log;
  EXPECT_NE(log.find("# pass "), std::string::npos) << log;
  EXPECT_EQ(log.find("# pass 0\n"), std::string::npos) << log;
  EXPECT_NE(log.find("# fail 0\n"), std::string::npos) << log;
  EXPECT_NE(log.find("# skipped 0\n"), std::string::npos) << log;
}

// Participant p's scripted answers to `rated` animations and `pairs` pairs, by `input`
// ("mouse" or "keyboard"); `index` is the order the page will show (participant p's
// unless JATOS's worker id picks another).
nlohmann::json scripted_run(int p, const char* input, std::size_t rated, std::size_t pairs) {
  nlohmann::json r = nlohmann::json::array(), q = nlohmann::json::array();
  for (std::size_t k = 0; k < rated; ++k) {
    nlohmann::json a = {{"identification", identification(p, k)}};
    for (std::size_t s = 0; s < kScaleCount; ++s) a[std::string(name_of(static_cast<Scale>(s)))] = scale(p, k, s);
    r.push_back(a);
  }
  for (std::size_t k = 0; k < pairs; ++k) q.push_back(left(p, k) ? "left" : "right");
  return {{"participant", p}, {"input", input}, {"rated", r}, {"pairs", q}};
}

// The identification the page's label `want` names, as a Rating holds it.
std::string as_identified(const std::string& want) {
  return want == "None of the above" ? want : std::string(1, static_cast<char>(std::tolower(want[0]))) + want.substr(1);
}

// The browser tests run small designs: the page's code is the same for any design, the
// default 24 + 12 is checked in study.json above and run whole, by mouse and keyboard with
// a reload, in the studio's Study mode (tests/studio/browser/study.test.mjs). A trial
// takes a few seconds of software rendering, so small designs keep CI short: two emotions
// (surprise among them, for the pair picture), one animation per emotion and source, one
// pair per emotion (4 + 2) for the participants here; one emotion (2 + 1) for the JATOS
// run, which checks what JATOS adds.
Design small_design(const Study& s, std::vector<Emotion> emotions = {Emotion::Fear, Emotion::Surprise}) {
  return compose(s.candidates,
                 {.rated_per_emotion_and_source = 1, .pairs_per_emotion = 1, .seed = 3, .emotions = std::move(emotions)});
}

TEST_F(EvaluationJspsych, ChromiumRunsTheStudyAndItsCsvImportsAsAnswered) {
  for (const char* m : {"playwright-core"})
    if (!fs::exists(kSource / "node_modules" / m)) FAIL() << m << " is not installed: run `npm ci` in " << kSource;
  const Design small = small_design(study_);
  const std::size_t rated = small.rated.size(), pairs = small.pairs.size();
  ASSERT_EQ(rated, 4u);
  ASSERT_EQ(pairs, 2u);
  const fs::path dir = dir_ / "small";
  export_jspsych(dir / "study", std::span(&study_.bank, 1), small, study_.options());
  const nlohmann::json runs = {scripted_run(0, "mouse", rated, pairs), scripted_run(1, "keyboard", rated, pairs)};
  run_browser(dir, {{"runs", runs}, {"forbidden", study_.ids}});

  std::string both;
  for (int p : {0, 1}) {
    const std::string csv = text(dir / ("participant-" + std::to_string(p) + ".csv"));
    both += csv;
    const JspsychAnswers got = import_jspsych_csv(csv, small, kSeed, 8);
    ASSERT_EQ(got.ratings.size(), rated);
    ASSERT_EQ(got.preferences.size(), pairs);
    const Presentation pr = present(small, kSeed, p);
    for (std::size_t k = 0; k < rated; ++k) {
      const Rating& r = got.ratings[k];  // in the order answered
      EXPECT_EQ(r.participant, std::to_string(p));
      EXPECT_EQ(r.stimulus, pr.rated_order[k]);
      const std::string want = identification(p, k);
      EXPECT_EQ(r.identified ? std::string(mien::name_of(*r.identified)) : "None of the above", as_identified(want))
          << "participant " << p << " position " << k;
      for (std::size_t s = 0; s < kScaleCount; ++s) EXPECT_EQ(r.scale[s], scale(p, k, s)) << p << " " << k << " " << s;
      EXPECT_GT(r.reaction_seconds, 0.0) << "the first answer comes after the animation starts";
    }
    for (std::size_t k = 0; k < pairs; ++k) {
      const Preference& f = got.preferences[k];
      EXPECT_EQ(f.pair, pr.pair_order[k]);
      EXPECT_EQ(f.chosen, left(p, k) == pr.evolved_left[k] ? Source::Evolved : Source::Manual) << p << " pair " << k;
    }
    if (p == 1) {
      const Presentation first = present(small, kSeed, 0);
      EXPECT_NE(pr.rated_order, first.rated_order) << "each participant sees their own order";
    }
  }
  // Two participants' files concatenated (the second header is skipped) import as both.
  const JspsychAnswers all = import_jspsych_csv(both, small, kSeed, 8);
  EXPECT_EQ(all.ratings.size(), 2 * rated);
  EXPECT_EQ(all.preferences.size(), 2 * pairs);
  // The same file twice is the same answers twice: refused.
  const std::string once = text(dir / "participant-0.csv");
  EXPECT_THROW(import_jspsych_csv(once + once, small, kSeed, 8), std::invalid_argument);
}

TEST_F(EvaluationJspsych, ChromiumRunsTheJatosExportAndJatosGetsTheCsv) {
  const Design small = small_design(study_, {Emotion::Anger});
  JspsychOptions o = study_.options();
  o.jatos = true;
  o.participants = 1;  // so JATOS's worker id picks order 0
  const fs::path dir = dir_ / "jatos";
  export_jspsych(dir / "study", std::span(&study_.bank, 1), small, o);
  EXPECT_NE(text(dir / "study/index.html").find("<script src=\"jatos.js\"></script>"), std::string::npos);
  EXPECT_EQ(text(dir_ / "study/index.html").find("jatos"), std::string::npos) << "only a --jatos export loads it";
  EXPECT_EQ(nlohmann::json::parse(text(dir / "study/study.json")).value("jatos", false), true);
  fs::copy_file(kSource / "tests/evolver/browser/mock_jatos.js", dir / "study/jatos.js");
  run_browser(dir, {{"runs", {scripted_run(0, "mouse", small.rated.size(), small.pairs.size())}}, {"forbidden", study_.ids}});

  const JspsychAnswers got = import_jspsych_csv(text(dir / "participant-0.csv"), small, kSeed, 1);
  ASSERT_EQ(got.ratings.size(), 2u);
  ASSERT_EQ(got.preferences.size(), 1u);
  const Presentation pr = present(small, kSeed, 0);
  for (std::size_t k = 0; k < got.ratings.size(); ++k) {
    EXPECT_EQ(got.ratings[k].participant, "4711") << "the id is JATOS's worker id";
    EXPECT_EQ(got.ratings[k].stimulus, pr.rated_order[k]);
    const auto& id = got.ratings[k].identified;
    EXPECT_EQ(id ? std::string(mien::name_of(*id)) : "None of the above", as_identified(identification(0, k)));
    for (std::size_t s = 0; s < kScaleCount; ++s) EXPECT_EQ(got.ratings[k].scale[s], scale(0, k, s));
  }
  for (std::size_t k = 0; k < got.preferences.size(); ++k)
    EXPECT_EQ(got.preferences[k].chosen, left(0, k) == pr.evolved_left[k] ? Source::Evolved : Source::Manual);
}

// A hand-written CSV in the page's format: a header, an instruction row, one rating.
struct Csv {
  std::string header =
      "\"trial_type\",\"mien_task\",\"mien_participant\",\"mien_participant_id\",\"mien_position\","
      "\"mien_animation\",\"identification\",\"intensity\",\"naturalness\",\"sincerity\",\"credibility\","
      "\"mien_first_answer_ms\",\"response\"\r\n";
  std::string intro = "\"html-button-response\",\"\",\"0\",\"p-7\",\"\",\"\",\"\",\"\",\"\",\"\",\"\",\"\",\"0\"\r\n";
  std::string row(const std::string& animation, int intensity = 4, const std::string& id = "Fear") const {
    return "\"survey-html-form\",\"rate\",\"0\",\"p-7\",\"0\",\"" + animation + "\",\"" + id + "\",\"" +
           std::to_string(intensity) + "\",\"5\",\"6\",\"7\",\"1234.5\",\"{\"\"identification\"\":\"\"x,\r\ny\"\"}\"\r\n";
  }
};

void refuses(const std::string& csv, const Design& d, const std::string& says) {
  try {
    (void)import_jspsych_csv(csv, d, kSeed, 8);
    ADD_FAILURE() << "accepted: " << says;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), says);
  }
}

TEST_F(EvaluationJspsych, ImportReadsTheFormatAndRefusesBadCsvNamingTheLine) {
  const nlohmann::json s = study_json();
  const std::string first = s["orders"][0]["rated"][0], second = s["orders"][0]["rated"][1];
  const Csv c;
  const JspsychAnswers ok = import_jspsych_csv(c.header + c.intro + c.row(first), study_.design, kSeed, 8);
  ASSERT_EQ(ok.ratings.size(), 1u);
  EXPECT_EQ(ok.ratings[0].participant, "p-7");
  EXPECT_EQ(ok.ratings[0].stimulus, present(study_.design, kSeed, 0).rated_order[0]);
  EXPECT_EQ(ok.ratings[0].identified, Emotion::Fear);
  EXPECT_EQ(ok.ratings[0].scale, (std::array<int, 4>{4, 5, 6, 7}));
  EXPECT_DOUBLE_EQ(ok.ratings[0].reaction_seconds, 1.2345);
  EXPECT_TRUE(ok.preferences.empty());

  // The quoted response holds a line break: the next record starts on line 5.
  refuses(c.header + c.intro + c.row(first) + c.row("a999"), study_.design, "line 5: unknown animation 'a999'");
  refuses(c.header + c.row("zz"), study_.design, "line 2: unknown animation 'zz'");
  refuses(c.header + c.intro + c.row(second), study_.design,
          "line 3: animation '" + second + "' is not what participant 0's rate position 0 showed ('" + first + "')");
  refuses(c.header + c.row(first, 9), study_.design, "line 2: intensity 9 is outside 1..7");
  refuses(c.header + c.row(first, 4, "Grumpy"), study_.design, "line 2: identification 'Grumpy' is not one of the choices");
  refuses(c.header + c.row(first) + c.row(first), study_.design,
          "line 4: participant 'p-7' answered participant 0's rate position 0 twice");
  refuses(c.header + "\"survey-html-form\",\"rate\"\r\n", study_.design, "line 2: 2 fields; the header has 13");
  refuses(c.header + c.intro + "\"survey-html-form\",\"rate,\"0\"\r\n", study_.design,
          "line 3: text after a closing quote");
  refuses(c.header + c.intro + "\"survey-html-form\",\"rate", study_.design, "line 3: a quoted field is not closed");
  refuses(c.header + "survey\"html,rate\r\n", study_.design, "line 2: a quote inside an unquoted field");
  refuses("\"a\",\"b\"\r\n\"1\",\"2\"\r\n", study_.design, "line 1: no column 'mien_task': not the data of a mien jsPsych study");
  refuses("", study_.design, "line 1: the CSV is empty");
  std::string pair_row = c.header;
  pair_row.insert(pair_row.size() - 2, ",\"mien_left\"");
  refuses(pair_row + "\"html-button-response\",\"pair\",\"0\",\"p-7\",\"0\",\"\",\"\",\"\",\"\",\"\",\"\",\"\",\"0\",\"" +
              std::string(s["orders"][0]["pairs"][0]["left"]) + "\"\r\n",
          study_.design, "line 2: no column 'mien_right'");
}

TEST_F(EvaluationJspsych, ExportRefusesWhatItCannotWrite) {
  Design bad = study_.design;
  bad.rated[3].variant_id = "nope";
  const Bank banks[] = {study_.bank};
  try {
    export_jspsych(dir_ / "bad", banks, bad, study_.options());
    ADD_FAILURE() << "accepted an unknown variant";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "no bank has the " + std::string(mien::name_of(bad.rated[3].emotion)) +
                                         " variant 'nope'");
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  try {
    export_jspsych(dir_ / "study", banks, study_.design, study_.options());
    ADD_FAILURE() << "wrote into a non-empty directory";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "study").string() + ": exists and is not empty");
  }
  JspsychOptions o = study_.options();
  o.node_modules = dir_ / "no_node_modules";
  try {
    export_jspsych(dir_ / "npm", banks, study_.design, o);
    ADD_FAILURE() << "exported without jsPsych";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              (o.node_modules / "jspsych/dist/index.browser.min.js").string() + ": missing; run `npm ci` in the source tree");
  }
  EXPECT_FALSE(fs::exists(dir_ / "npm"));
  o = study_.options();
  o.participants = 0;
  EXPECT_THROW(export_jspsych(dir_ / "none", banks, study_.design, o), std::invalid_argument);
  EXPECT_THROW(export_jspsych(dir_ / "none", banks, Design{}, study_.options()), std::invalid_argument);
}

}  // namespace
}  // namespace mien::evolver::evaluation
