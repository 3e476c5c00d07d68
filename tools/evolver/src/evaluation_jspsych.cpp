// evaluation_jspsych.cpp — the participant evaluation as a self-contained jsPsych 8
// experiment and its CSV back (mien/evolver/evaluation_jspsych.hpp): the blind animation
// names, study.json (the questions and each participant's order), the export directory
// and the answers read back. The page's files are jspsych_page.cpp's, face.glb is
// jspsych_face.cpp's, the CSV records csv.cpp's.
#include "mien/evolver/evaluation_jspsych.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "jspsych_parts.hpp"
#include "mien/evolver/csv.hpp"
#include "mien/evolver/random.hpp"
#include "mien/tools/quoted.hpp"
#include "mien/tools/write_file.hpp"

namespace mien::evolver::evaluation {

namespace {

namespace fs = std::filesystem;

// Random-stream tag of the blind animation names (evaluation.cpp's tags are ...01, ...02).
constexpr std::uint64_t kTagNames = 0x65'76'61'6c'03;

}  // namespace

namespace jspsych {

std::vector<std::string> slot_names(const Design& d, std::uint64_t seed) {
  const std::size_t n = d.rated.size() + 2 * d.pairs.size();
  std::vector<std::size_t> k(n);
  std::iota(k.begin(), k.end(), std::size_t(0));
  Rng rng = derive_rng(seed, {kTagNames});
  std::shuffle(k.begin(), k.end(), rng);
  std::vector<std::string> names(n);
  for (std::size_t s = 0; s < n; ++s) names[s] = "a" + std::to_string(k[s]);
  return names;
}

std::size_t pair_slot(const Design& d, std::size_t pair, Source side) {
  return d.rated.size() + 2 * pair + (side == Source::Evolved ? 0 : 1);
}

}  // namespace jspsych

namespace {

using jspsych::kGlb;
using jspsych::pair_slot;
using jspsych::slot_names;

// The questions exactly as docs/evaluation.md quotes the dissertation.
constexpr const char* kIdentificationPrompt = "Select the facial expression being displayed:";
constexpr const char* kNoneOfTheAboveLabel = "None of the above";
constexpr std::array<const char*, kScaleCount> kScalePrompts = {
    "Rate Intensity on a scale from 1-7, with 1 being the least intense and 7 being the most intense. Intensity "
    "is the degree to which an emotion appears to be felt. For example, a low intensity anger appears as "
    "irritation, whereas a high intensity anger appears as rage.",
    "Rate Naturalness on a scale from 1-7, with 1 being the least natural, and 7 being the most natural. An "
    "expression is natural if it is something people normally do. Any artistic or technical faults in the "
    "animation should be considered unnatural.",
    "Rate Sincerity on a scale from 1-7, with 1 meaning the avatar appears to be faking or pretending, and 7 "
    "meaning the avatar appears to really mean the underlying emotion.",
    "Rate Credibility on a scale from 1-7, with 1 being the least credible and 7 being the most credible. "
    "Credibility reflects how believable or realistic the animation is."};
constexpr const char* kPairQuestion = "Which sequence captures the essence of the expression better?";

std::string capitalised(std::string_view s) {
  std::string out(s);
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z') out[0] = static_cast<char>(out[0] - 'a' + 'A');
  return out;
}

std::vector<std::string> choice_labels() {
  std::vector<std::string> v;
  for (Emotion e : kChoiceEmotions) v.push_back(capitalised(mien::name_of(e)));
  v.emplace_back(kNoneOfTheAboveLabel);
  return v;
}

void write_file(const fs::path& path, std::string_view bytes) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw FileWriteError(quoted(path.parent_path().string(), 1024) + ": cannot create the folder: " + ec.message());
  write_file_atomic(path, bytes);  // mien/tools/write_file.hpp
}

// study.json: every participant's order, or (only >= 0) participant `only`'s alone.
nlohmann::json study_json(const Design& d, const JspsychOptions& o, const std::vector<std::string>& names,
                          int only = -1) {
  nlohmann::json scales = nlohmann::json::array();
  for (std::size_t s = 0; s < kScaleCount; ++s)
    scales.push_back({{"name", std::string(name_of(static_cast<Scale>(s)))}, {"prompt", kScalePrompts[s]}});
  nlohmann::json orders = nlohmann::json::array();
  for (int p = only >= 0 ? only : 0; p < (only >= 0 ? only + 1 : o.participants); ++p) {
    const Presentation pr = present(d, o.seed, p);
    nlohmann::json rated = nlohmann::json::array(), pairs = nlohmann::json::array();
    for (int i : pr.rated_order) rated.push_back(names[static_cast<std::size_t>(i)]);
    for (std::size_t k = 0; k < pr.pair_order.size(); ++k) {
      const auto j = static_cast<std::size_t>(pr.pair_order[k]);
      const Source left = pr.evolved_left[k] ? Source::Evolved : Source::Manual;
      const Source right = pr.evolved_left[k] ? Source::Manual : Source::Evolved;
      pairs.push_back({{"emotion", capitalised(mien::name_of(d.pairs[j].emotion))},
                       {"left", names[pair_slot(d, j, left)]},
                       {"right", names[pair_slot(d, j, right)]}});
    }
    orders.push_back({{"rated", rated}, {"pairs", pairs}});
  }
  const std::string r = std::to_string(d.rated.size()), n = std::to_string(d.pairs.size());
  const nlohmann::json text = {
      {"welcome",
       {"Thank you for taking part. You will see short animations of a face and answer questions about them.",
        "Part 1: " + r + " animations, one at a time. Each plays in a repeating loop with a pause at the end; "
        "press Replay to see it again from the start. Answer all five questions about the face, then press Next."}},
      {"part2",
       {"Part 2: " + n + " pairs of animations side by side. The expression they show is named above them.",
        std::string("For each pair, answer the question below the faces with Left or Right: ") + kPairQuestion}},
      {"done", "Thank you: the study is complete. Your browser has saved your answers as a CSV file."},
      {"sending", "Thank you: the study is complete. Sending your answers..."},
      {"sent", "Thank you: the study is complete and your answers are sent."},
      {"start", "Start"},
      {"next", "Next"},
      {"left", "Left"},
      {"right", "Right"}};
  nlohmann::json j = {{"format", "mien jsPsych study 1"},
          {"participants", o.participants},
          {"animations", kGlb},
          {"pause_seconds", o.pause_seconds},
          {"questions",
           {{"identification", {{"prompt", kIdentificationPrompt}, {"choices", choice_labels()}}},
            {"scales", scales},
            {"pair", kPairQuestion}}},
          {"text", text},
          {"orders", orders}};
  if (only >= 0) j["participant"] = only;
  if (o.jatos) j["jatos"] = true;
  return j;
}

// --- the answers back ------------------------------------------------------------------

[[noreturn]] void fail(std::size_t line, const std::string& what) {
  throw std::invalid_argument("line " + std::to_string(line) + ": " + what);
}

class Rows {
 public:
  explicit Rows(std::vector<CsvRecord> records) : records_(std::move(records)) {
    if (records_.empty()) throw std::invalid_argument("line 1: the CSV is empty");
    const auto& h = records_[0].fields;
    for (std::size_t c = 0; c < h.size(); ++c) columns_.emplace(h[c], c);
    if (!columns_.count("mien_task"))
      fail(1, "no column 'mien_task': not the data of a mien jsPsych study");
  }
  const std::vector<CsvRecord>& records() const { return records_; }
  const std::string& get(const CsvRecord& r, const std::string& column) const {
    const auto it = columns_.find(column);
    if (it == columns_.end()) fail(r.line, "no column '" + column + "'");
    return r.fields[it->second];
  }
  bool is_header(const CsvRecord& r) const { return r.fields == records_[0].fields; }

 private:
  std::vector<CsvRecord> records_;
  std::map<std::string, std::size_t> columns_;
};

long whole_of(const std::string& column, const std::string& v) {
  long x = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size())
    throw std::invalid_argument(column + " '" + v + "' is not a whole number");
  return x;
}

double number_of(const std::string& column, const std::string& v) {
  double x = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || end != v.data() + v.size())
    throw std::invalid_argument(column + " '" + v + "' is not a number");
  return x;
}

// One trial's answer (task "rate" or "pair") read from its fields, checked against what
// `shown` presented at its position under the blind names.
Answer read_trial(const TrialFields& field, const Design& design, const std::vector<std::string>& names,
                  const Presentation& pr, int participant, const std::string& who) {
  const std::string task = field("mien_task");
  if (task != "rate" && task != "pair") throw std::invalid_argument("unknown task '" + task + "'");
  const long k = whole_of("mien_position", field("mien_position"));
  const std::size_t count = task == "rate" ? pr.rated_order.size() : pr.pair_order.size();
  if (k < 0 || static_cast<std::size_t>(k) >= count)
    throw std::invalid_argument(task + " position " + std::to_string(k) + " is outside the study's " +
                                std::to_string(count));
  const auto pos = static_cast<std::size_t>(k);
  const std::string where = "participant " + std::to_string(participant) + "'s " + task + " position " + std::to_string(k);
  auto animation = [&](const std::string& column, const std::string& expected) {
    const std::string got = field(column);
    if (std::find(names.begin(), names.end(), got) == names.end())
      throw std::invalid_argument("unknown animation '" + got + "'");
    if (got != expected)
      throw std::invalid_argument("animation '" + got + "' is not what " + where + " showed ('" + expected + "')");
  };
  if (task == "rate") {
    Rating rating;
    rating.participant = who;
    rating.stimulus = pr.rated_order[pos];
    animation("mien_animation", names[static_cast<std::size_t>(rating.stimulus)]);
    const std::vector<std::string> labels = choice_labels();
    const std::string id = field("identification");
    const auto c = std::find(labels.begin(), labels.end(), id);
    if (c == labels.end()) throw std::invalid_argument("identification '" + id + "' is not one of the choices");
    const auto choice = static_cast<std::size_t>(c - labels.begin());
    if (choice != kNoneOfTheAbove) rating.identified = kChoiceEmotions[choice];
    for (std::size_t s = 0; s < kScaleCount; ++s) {
      const std::string column(name_of(static_cast<Scale>(s)));
      rating.scale[s] = static_cast<int>(whole_of(column, field(column)));
    }
    rating.reaction_seconds = number_of("mien_first_answer_ms", field("mien_first_answer_ms")) / 1000.0;
    check(design, rating);
    return rating;
  }
  const auto j = static_cast<std::size_t>(pr.pair_order[pos]);
  const bool evolved_left = pr.evolved_left[pos];
  animation("mien_left", names[pair_slot(design, j, evolved_left ? Source::Evolved : Source::Manual)]);
  animation("mien_right", names[pair_slot(design, j, evolved_left ? Source::Manual : Source::Evolved)]);
  const std::string side = field("mien_chosen");
  if (side != "left" && side != "right") throw std::invalid_argument("mien_chosen '" + side + "' is neither left nor right");
  Preference pref;
  pref.participant = who;
  pref.pair = static_cast<int>(j);
  pref.chosen = (side == "left") == evolved_left ? Source::Evolved : Source::Manual;
  check(design, pref);
  return pref;
}

}  // namespace

JspsychExport export_jspsych(const fs::path& dir, std::span<const Bank> banks, const Design& design,
                             const JspsychOptions& o) {
  if (o.participants < 1) throw std::invalid_argument("a study needs at least 1 participant");
  if (!std::isfinite(o.pause_seconds) || o.pause_seconds < 0)
    throw std::invalid_argument("the pause must be a finite number of seconds >= 0");
  // Every variant and vendored file is found (and the face baked) before anything is written.
  const std::vector<std::uint8_t> glb = jspsych_face_glb(banks, design, o);
  const auto libraries = jspsych::vendored_files();
  std::vector<std::string> vendored;
  for (const jspsych::Vendored& v : libraries) vendored.push_back(jspsych::read_vendored(o.node_modules / v.from));

  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_empty(dir, ec))
    throw std::runtime_error(dir.string() + ": exists and is not empty");
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the directory: " + ec.message());

  JspsychExport out;
  out.animations = design.rated.size() + 2 * design.pairs.size();
  write_file(dir / kGlb, std::string_view(reinterpret_cast<const char*>(glb.data()), glb.size()));
  out.files.emplace_back(kGlb);
  write_file(dir / "study.json", study_json(design, o, slot_names(design, o.seed)).dump(1) + "\n");
  out.files.emplace_back("study.json");
  for (const auto& [name, text] : jspsych::page_files()) {
    std::string page(text);
    if (o.jatos && std::string_view(name) == "index.html") {  // JATOS serves jatos.js beside the page
      const std::string before = "<script type=\"module\" src=\"study.js\">";
      page.insert(page.find(before), "<script src=\"jatos.js\"></script>\n");
    }
    write_file(dir / name, page);
    out.files.emplace_back(name);
  }
  for (std::size_t v = 0; v < libraries.size(); ++v) {
    write_file(dir / libraries[v].to, vendored[v]);
    out.files.emplace_back(libraries[v].to);
  }
  return out;
}

JspsychAnswers import_jspsych_csv(std::string_view csv, const Design& design, std::uint64_t seed, int participants) {
  if (participants < 1) throw std::invalid_argument("a study needs at least 1 participant");
  const Rows rows(parse_csv(csv));
  const std::vector<std::string> names = slot_names(design, seed);
  std::map<int, Presentation> shown;
  std::set<std::pair<std::string, int>> rated_seen, paired_seen;
  JspsychAnswers out;
  for (std::size_t n = 1; n < rows.records().size(); ++n) {
    const CsvRecord& r = rows.records()[n];
    if (r.fields.size() != rows.records()[0].fields.size())
      fail(r.line, std::to_string(r.fields.size()) + " fields; the header has " +
                       std::to_string(rows.records()[0].fields.size()));
    if (rows.is_header(r)) continue;
    if (rows.get(r, "mien_task").empty()) continue;  // instructions
    try {
      const long p = whole_of("mien_participant", rows.get(r, "mien_participant"));
      if (p < 0 || p >= participants)
        fail(r.line, "participant " + std::to_string(p) + " is outside 0.." + std::to_string(participants - 1));
      const std::string& who = rows.get(r, "mien_participant_id");
      if (who.empty()) fail(r.line, "no participant id");
      auto at = shown.find(static_cast<int>(p));
      if (at == shown.end()) at = shown.emplace(static_cast<int>(p), present(design, seed, static_cast<int>(p))).first;
      const Answer a =
          read_trial([&](const std::string& c) { return rows.get(r, c); }, design, names, at->second, int(p), who);
      const std::string where = "participant " + std::to_string(p) + "'s " + rows.get(r, "mien_task") + " position " +
                                rows.get(r, "mien_position");
      if (const auto* rating = std::get_if<Rating>(&a)) {
        if (!rated_seen.emplace(who, rating->stimulus).second)
          fail(r.line, "participant '" + who + "' answered " + where + " twice");
        out.ratings.push_back(*rating);
      } else {
        const Preference& pref = std::get<Preference>(a);
        if (!paired_seen.emplace(who, pref.pair).second)
          fail(r.line, "participant '" + who + "' answered " + where + " twice");
        out.preferences.push_back(pref);
      }
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      if (what.rfind("line ", 0) == 0) throw;
      fail(r.line, what);
    }
  }
  return out;
}

Answer read_jspsych_trial(const TrialFields& field, const Design& design, std::uint64_t seed, int participant,
                          const std::string& participant_id) {
  if (participant < 0) throw std::invalid_argument("a participant number is >= 0");
  if (participant_id.empty()) throw std::invalid_argument("no participant id");
  return read_trial(field, design, slot_names(design, seed), present(design, seed, participant), participant,
                    participant_id);
}

nlohmann::json jspsych_participant_json(const Design& design, const JspsychOptions& options, int number) {
  if (number < 0) throw std::invalid_argument("a participant number is >= 0");
  return study_json(design, options, slot_names(design, options.seed), number);
}

}  // namespace mien::evolver::evaluation
