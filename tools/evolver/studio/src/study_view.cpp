// study_view.cpp — Study mode (see views.hpp, docs/studio.md "Study mode"): the
// designer composes a participant study from the studio's bank, adds participants (each
// with a link of their own), and reads the report; a participant's link serves the
// jsPsych page of `mien-evolver study export` for them alone and stores every answer as
// it is given, so a reload resumes where they left off. Nothing a participant's page
// receives names a source or a variant id (the animations are "a0".."aN").
#include <algorithm>
#include <limits>
#include <span>
#include <variant>

#include "fields.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/evaluation_jspsych.hpp"
#include "mien/evolver/evaluation_stats.hpp"
#include "mien/evolver/study.hpp"
#include "mien/studio/server.hpp"
#include "mien/text.hpp"
#include "views.hpp"

namespace mien::studio {

namespace {

using nlohmann::json;
namespace ev = evolver::evaluation;
using evolver::StudyParticipant;
using evolver::StudyRecord;

constexpr std::size_t kMaxLabel = 64;

std::filesystem::path node_modules_of(const Context& ctx) {
  return ctx.options.node_modules.empty() ? std::filesystem::path(MIEN_NODE_MODULES_DIR) : ctx.options.node_modules;
}

std::string link_of(const StudyParticipant& p) { return "/take/" + p.key + "/"; }

StudyRecord study_locked(Context& ctx, std::int64_t id) {
  auto s = ctx.store.study(id);
  if (!s) throw ApiError(404, "the project has no study " + std::to_string(id));
  return *s;
}

json participant_json(const StudyRecord& s, const StudyParticipant& p, std::span<const ev::Rating> ratings,
                      std::span<const ev::Preference> prefs) {
  const auto shown = ev::present(s.design, s.seed, p.number);
  const auto done = evolver::study_progress(s.design, shown, p.label, ratings, prefs);
  return {{"index", p.number},
          {"label", p.label},
          {"link", link_of(p)},
          {"rated_done", done.rated_done},
          {"pairs_done", done.pairs_done},
          {"rated_total", shown.rated_order.size()},
          {"pairs_total", shown.pair_order.size()}};
}

json summary_locked(Context& ctx, const StudyRecord& s) {
  const auto ratings = ctx.store.study_ratings(s.id);
  const auto prefs = ctx.store.study_preferences(s.id);
  json people = json::array();
  for (const auto& p : ctx.store.participants(s.id)) people.push_back(participant_json(s, p, ratings, prefs));
  return {{"id", s.id},
          {"name", s.name},
          {"rated", s.design.rated.size()},
          {"pairs", s.design.pairs.size()},
          {"planned", s.participants},
          {"training", s.training},
          {"seed", s.seed},
          {"ratings", ratings.size()},
          {"preferences", prefs.size()},
          {"answers_file", evolver::answers_csv_filename(s)},
          {"participants", people}};
}

// The studio's bank file as a study would copy it, and opened.
struct BankNow {
  std::vector<std::uint8_t> bytes;
  evolver::StudyBank opened;
};
std::optional<BankNow> bank_now(Context& ctx) {
  BankNow b;
  {
    std::lock_guard bl(ctx.bank_mu);
    if (!std::filesystem::exists(ctx.options.bank)) return std::nullopt;
    b.bytes = bank::read_file(ctx.options.bank);
  }
  StudyRecord tmp;
  tmp.name = ctx.options.bank.filename().string();
  tmp.bank = b.bytes;
  try {
    b.opened = evolver::open_study_bank(tmp);
  } catch (const std::runtime_error& e) {
    throw ApiError(500, e.what());
  }
  return b;
}

json counts_json(const std::map<Emotion, std::vector<std::string>>& by) {
  json j = json::object();
  for (Emotion e : kBasicEmotions) j[std::string(name_of(e))] = by.count(e) ? by.at(e).size() : 0;
  return j;
}

// low, high: null when n is too small for an interval (ev::kMinIntervalN); clipped: the
// t-interval reached past the measure's bounds and low/high are cut to them.
json mean_json(const ev::MeanCi& m) {
  return {{"n", m.n},
          {"mean", m.mean},
          {"interval", m.interval},
          {"low", m.interval ? json(m.low) : json(nullptr)},
          {"high", m.interval ? json(m.high) : json(nullptr)},
          {"clipped", m.clipped}};
}

json cell_json(const std::string& emotion, ev::Source source, const ev::Cell& c) {
  json scales = json::object();
  for (std::size_t k = 0; k < ev::kScaleCount; ++k)
    scales[std::string(ev::name_of(static_cast<ev::Scale>(k)))] = mean_json(c.scale[k]);
  return {{"emotion", emotion},
          {"source", ev::name_of(source)},
          {"presented", c.presented},
          {"identified", c.identified},
          {"rate", c.identification_rate()},
          {"confusion", c.confusion},
          {"scales", scales},
          {"reaction", mean_json(c.reaction)}};
}

json preference_json(const std::string& emotion, const ev::PreferenceCell& p) {
  return {{"emotion", emotion},
          {"shown", p.shown},
          {"evolved_chosen", p.evolved_chosen},
          {"share", p.evolved_share()},
          {"p", p.p_value}};
}

// The participant behind a link, or 404 (the same answer for any unknown key).
StudyParticipant participant_locked(Context& ctx, const std::string& key) {
  auto p = ctx.store.participant_by_key(key);
  if (!p) throw ApiError(404, "this study link is not known (ask for a new one)");
  return *p;
}

ev::JspsychOptions page_options(const Context& ctx, const StudyRecord& s) {
  ev::JspsychOptions o;
  o.seed = s.seed;
  o.participants = std::max(1, s.participants);
  o.node_modules = node_modules_of(ctx);
  return o;
}

}  // namespace

json studies_view(Context& ctx) {
  const auto bank = bank_now(ctx);
  json b = {{"path", ctx.options.bank.string()}};
  const ev::Candidates c = bank ? evolver::study_candidates(bank->opened.bank) : ev::Candidates{};
  b["evolved"] = counts_json(c.evolved);
  b["manual"] = counts_json(c.manual);
  std::lock_guard lk(ctx.mu);
  json list = json::array();
  for (const StudyRecord& s : ctx.store.studies()) list.push_back(summary_locked(ctx, s));
  return {{"studies", list}, {"bank", b}};
}

json study_create(Context& ctx, const json& body) {
  require_object(body);
  for (const auto& [k, v] : body.items())
    if (k != "name" && k != "rated" && k != "pairs" && k != "participants" && k != "seed" && k != "training")
      bad("unknown field '" + k + "' (name, rated, pairs, participants, seed, training)");
  ev::DesignOptions o;
  o.rated_per_emotion_and_source = static_cast<int>(int_field(body, "rated", 0, 50).value_or(2));
  o.pairs_per_emotion = static_cast<int>(int_field(body, "pairs", 0, 50).value_or(2));
  o.seed = static_cast<std::uint64_t>(int_field(body, "seed", 0, 1'000'000'000).value_or(1));
  if (o.rated_per_emotion_and_source == 0 && o.pairs_per_emotion == 0) bad("a study needs rated animations or pairs");
  StudyRecord s;
  s.participants = static_cast<int>(int_field(body, "participants", 1, 100000).value_or(8));
  s.seed = o.seed;
  if (body.contains("training") && !body["training"].is_null()) {
    if (!body["training"].is_boolean()) bad("training must be true or false");
    s.training = body["training"].get<bool>();
  }
  auto bank = bank_now(ctx);
  if (!bank) throw ApiError(409, "the studio's bank has no variants yet: finish a run or export manual animations first");
  try {
    s.design = ev::compose(evolver::study_candidates(bank->opened.bank), o);
  } catch (const std::invalid_argument& e) {
    bad(std::string("the bank cannot fill the study: ") + e.what() +
        " (manual variants come from the Manual editor's Export to bank)");
  }
  s.name = body.contains("name") && !body["name"].is_null() ? string_field(body, "name") : "";
  if (s.name.size() > 200) bad("name is longer than 200 characters");
  s.bank = std::move(bank->bytes);
  std::lock_guard lk(ctx.mu);
  if (s.name.empty()) s.name = "study " + std::to_string(ctx.store.studies().size() + 1);
  s.id = ctx.store.create_study(s);
  ctx.changed_locked();
  return {{"study", summary_locked(ctx, study_locked(ctx, s.id))}};
}

json study_participant(Context& ctx, const json& body) {
  require_object(body);
  const auto id = int_field(body, "study", 1, std::numeric_limits<std::int64_t>::max());
  if (!id) bad("study is required (a study id)");
  std::lock_guard lk(ctx.mu);
  const StudyRecord s = study_locked(ctx, *id);
  std::string label;
  if (body.contains("label") && !body["label"].is_null()) label = std::string(mien::trim(string_field(body, "label")));
  const auto people = ctx.store.participants(s.id);
  if (label.empty()) label = "P" + std::to_string(people.size() + 1);
  if (label.size() > kMaxLabel) bad("label is longer than " + std::to_string(kMaxLabel) + " characters");
  for (unsigned char c : label)
    if (c < 0x20 || c == 0x7f) bad("label holds a control character");
  for (const auto& p : people)
    if (p.label == label) bad("the study already has a participant '" + label + "'");
  const StudyParticipant p = ctx.store.add_participant(s.id, label, random_token());
  ctx.changed_locked();
  const auto ratings = ctx.store.study_ratings(s.id);
  const auto prefs = ctx.store.study_preferences(s.id);
  return {{"participant", participant_json(s, p, ratings, prefs)}, {"study", summary_locked(ctx, s)}};
}

json study_report(Context& ctx, std::int64_t id) {
  std::lock_guard lk(ctx.mu);
  const StudyRecord s = study_locked(ctx, id);
  const auto ratings = ctx.store.study_ratings(s.id);
  const auto prefs = ctx.store.study_preferences(s.id);
  const ev::Report r = ev::analyse(s.design, ratings, prefs);
  json choices = json::array();
  for (Emotion e : ev::kChoiceEmotions) {
    std::string n(name_of(e));
    n[0] = static_cast<char>(n[0] - 'a' + 'A');
    choices.push_back(n);
  }
  choices.push_back("None of the above");
  json scales = json::array();
  for (std::size_t k = 0; k < ev::kScaleCount; ++k) scales.push_back(ev::name_of(static_cast<ev::Scale>(k)));
  json rows = json::array(), preference = json::array();
  for (const auto& [e, cells] : r.cells)
    for (std::size_t src = 0; src < ev::kSourceCount; ++src)
      rows.push_back(cell_json(std::string(name_of(e)), static_cast<ev::Source>(src), cells[src]));
  for (std::size_t src = 0; src < ev::kSourceCount; ++src)
    rows.push_back(cell_json("all", static_cast<ev::Source>(src), r.overall[src]));
  for (const auto& [e, p] : r.preference) preference.push_back(preference_json(std::string(name_of(e)), p));
  preference.push_back(preference_json("all", r.preference_overall));
  return {{"study", summary_locked(ctx, s)},
          {"participants", r.participants},
          {"choices", choices},
          {"scales", scales},
          {"rows", rows},
          {"preference", preference},
          // How the means' intervals are made and shown (evaluation_stats.hpp).
          {"intervals",
           {{"level", 0.95},
            {"method", "Student's t (for reaction times a normal approximation)"},
            {"min_n", ev::kMinIntervalN},
            {"scale_bounds", {ev::kScaleBounds.low, ev::kScaleBounds.high}},
            {"reaction_low", ev::kReactionBounds.low}}},
          {"dissertation", json::parse(ev::dissertation_figures_json())}};
}

Studio::AnswersFile study_answers_csv(Context& ctx, std::int64_t id) {
  std::lock_guard lk(ctx.mu);
  const StudyRecord s = study_locked(ctx, id);
  return {evolver::answers_csv_filename(s),
          evolver::answers_csv(s.design, ctx.store.study_ratings(s.id), ctx.store.study_preferences(s.id))};
}

// --- the participant's side: /take/<key>/...

json take_study(Context& ctx, const std::string& key) {
  std::lock_guard lk(ctx.mu);
  const StudyParticipant p = participant_locked(ctx, key);
  const StudyRecord s = study_locked(ctx, p.study);
  const auto shown = ev::present(s.design, s.seed, p.number);
  const auto done = evolver::study_progress(s.design, shown, p.label, ctx.store.study_ratings(s.id),
                                            ctx.store.study_preferences(s.id));
  json j = ev::jspsych_participant_json(s.design, page_options(ctx, s), p.number);
  j["session"] = {{"participant_id", p.label},
                  {"answer", "answer"},
                  {"answered", {{"rate", done.rated}, {"pair", done.pairs}}}};
  const std::size_t total = done.rated.size() + done.pairs.size(), given = done.rated_done + done.pairs_done;
  if (given > 0 && given < total)
    j["text"]["welcome"] = json::array(
        {"Welcome back. You have answered " + std::to_string(given) + " of the " + std::to_string(total) +
         " questions; press Start to go on where you left off."});
  j["text"]["done"] = "Thank you: the study is complete and your answers are saved. You may close this page.";
  return j;
}

json take_answer(Context& ctx, const std::string& key, const json& body) {
  require_object(body);
  std::lock_guard lk(ctx.mu);
  const StudyParticipant p = participant_locked(ctx, key);
  const StudyRecord s = study_locked(ctx, p.study);
  const auto shown = ev::present(s.design, s.seed, p.number);
  const ev::TrialFields field = [&](const std::string& column) -> std::string {
    if (!body.contains(column)) throw std::invalid_argument("no field '" + column + "'");
    const json& v = body[column];
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number()) return v.dump();
    throw std::invalid_argument("field '" + column + "' is neither text nor a number");
  };
  ev::Answer a;
  try {
    a = ev::read_jspsych_trial(field, s.design, s.seed, p.number, p.label);
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }
  // An answer is never replaced: the same answer again (a retried POST whose reply was
  // lost) is answered as saved, a different one is 409 and the first one stays.
  evolver::AnswerSaved saved;
  try {
    if (const auto* r = std::get_if<ev::Rating>(&a))
      saved = ctx.store.save_rating(s.id, *r);
    else
      saved = ctx.store.save_preference(s.id, std::get<ev::Preference>(a));
  } catch (const evolver::AnswerConflict& c) {
    throw ApiError(409, c.preference ? "this pair is answered already (the first answer stays)"
                                     : "this animation is answered already (the first answer stays)");
  }
  if (saved == evolver::AnswerSaved::Added) ctx.changed_locked();
  const auto done = evolver::study_progress(s.design, shown, p.label, ctx.store.study_ratings(s.id),
                                            ctx.store.study_preferences(s.id));
  return {{"saved", true}, {"rated_done", done.rated_done}, {"pairs_done", done.pairs_done}};
}

std::vector<std::uint8_t> take_face(Context& ctx, const std::string& key) {
  StudyRecord s;
  {
    std::lock_guard lk(ctx.mu);
    const StudyParticipant p = participant_locked(ctx, key);
    if (const auto it = ctx.study_faces.find(p.study); it != ctx.study_faces.end()) return it->second;
    s = study_locked(ctx, p.study);
  }
  // Baked outside the lock (a few hundred milliseconds); a study's face never changes.
  const evolver::StudyBank b = evolver::open_study_bank(s);
  std::vector<std::uint8_t> glb;
  try {
    glb = ev::jspsych_face_glb(std::span<const Bank>(&b.bank, 1), s.design, page_options(ctx, s));
  } catch (const std::invalid_argument& e) {
    throw ApiError(500, evolver::study_label(s) + ": " + e.what());
  }
  std::lock_guard lk(ctx.mu);
  return ctx.study_faces.emplace(s.id, std::move(glb)).first->second;
}

std::optional<std::string> take_file(Context& ctx, const std::string& key, const std::string& path) {
  {
    std::lock_guard lk(ctx.mu);
    participant_locked(ctx, key);
  }
  return ev::jspsych_page_file(path.empty() ? "index.html" : path, node_modules_of(ctx));
}

}  // namespace mien::studio
