// cli/cmd_study.cpp — `mien-evolver study`: the dissertation's participant evaluation
// kept in a project (evaluation.hpp, Store's studies): compose a study from a bank's
// evolved and manual variants, list studies, print the report beside the dissertation's
// figures, write every answer as CSV, export the study as a jsPsych experiment and import
// its participants' CSV files, and turn a study's answers into surrogate training samples
// (opt-in). docs/evaluation.md.
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <span>
#include <fstream>
#include <sstream>

#include "args.hpp"
#include "commands.hpp"
#include "open_bank.hpp"
#include "mien/evolver/evaluation.hpp"
#include "mien/evolver/evaluation_jspsych.hpp"
#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/csv.hpp"
#include "mien/evolver/evaluation_stats.hpp"
#include "mien/evolver/project_lock.hpp"
#include "mien/evolver/store.hpp"
#include "mien/evolver/study.hpp"
#include "mien/tools/quoted.hpp"
#include "mien/tools/write_file.hpp"

namespace mien::cli {
namespace {

namespace ev = mien::evolver::evaluation;
using mien::evolver::Store;
using mien::evolver::StudyRecord;

constexpr const char* kStudyUsage =
    "usage: mien-evolver study create --project P --bank B [--name N] [--participants 8] [--seed 1]\n"
    "                                 [--rated 2] [--pairs 2] [--training]\n"
    "           a study drawn from the bank: per basic emotion --rated evolved and --rated manual\n"
    "           variants to rate (manual = provenance.manual, e.g. the studio's exported manual\n"
    "           animations) and --pairs evolved/manual pairs; the defaults are the dissertation's\n"
    "           24 + 12. The bank is copied into the study. --training: its answers may become\n"
    "           surrogate training samples.\n"
    "       mien-evolver study list --project P\n"
    "       mien-evolver study report --project P [--study ID]\n"
    "           identification and confusion, the four 1-7 scales with 95% CIs, reaction times and\n"
    "           preferences with binomial tests, beside the dissertation's Tables 23-28 (default:\n"
    "           the latest study)\n"
    "       mien-evolver study answers --project P [--study ID] [-o FILE.csv]\n"
    "           every answer as CSV (stdout without -o)\n"
    "       mien-evolver study export --project P [--study ID] -o DIR [--participants N]\n"
    "                                 [--node-modules DIR] [--jatos]\n"
    "           the study as a self-contained jsPsych experiment for any static host or Pavlovia\n"
    "           (participant N opens DIR/index.html?participant=N; docs/evaluation.md); --jatos:\n"
    "           for a JATOS server, which receives each participant's CSV\n"
    "       mien-evolver study import --project P [--study ID] FILE.csv...\n"
    "           the CSV files the experiment's participants saved, into the study's answers, in one\n"
    "           transaction: answers already stored (the same file again) are skipped and counted;\n"
    "           a different answer to a question a participant already answered refuses the whole\n"
    "           import, naming it (stored answers are never replaced)\n"
    "       mien-evolver study samples --project P [--study ID]\n"
    "           a --training study's answers as surrogate training samples of the project: the\n"
    "           intended emotion identified and credibility >= 5 a positive, a wrong identification\n"
    "           a negative (the animation's strongest key); answers already added are skipped\n"
    "\n"
    "create, import and samples write the project: one writer per project, so they are refused\n"
    "(naming the holder) while a studio or run has it open; list, report, answers and export\n"
    "only read it and work meanwhile.\n";

std::string project_of(const Args& a) {
  const auto p = a.get("project");
  if (!p) throw UsageError("no project (--project FILE.db)");
  return *p;
}

StudyRecord study_of(Store& store, const Args& a) {
  if (const auto id = a.integer("study")) {
    auto s = store.study(*id);
    if (!s) throw Failure(store.path().string() + ": no study " + std::to_string(*id) + " (mien-evolver study list)");
    return *s;
  }
  auto all = store.studies();
  if (all.empty()) throw Failure(store.path().string() + ": no study yet (mien-evolver study create)");
  return all.back();
}

int create(const Args& a) {
  a.allow_only({"project", "bank", "name", "participants", "seed", "rated", "pairs", "training"});
  const std::string project = project_of(a);
  const auto bank_path = a.get("bank");
  if (!bank_path) throw UsageError("no bank (--bank FILE)");
  const OpenedBank ob = open_bank(*bank_path);
  const ev::Candidates c = evolver::study_candidates(ob.bank);
  ev::DesignOptions o;
  o.seed = static_cast<std::uint64_t>(a.integer("seed").value_or(1));
  o.rated_per_emotion_and_source = static_cast<int>(a.integer("rated").value_or(2));
  o.pairs_per_emotion = static_cast<int>(a.integer("pairs").value_or(2));
  const long long participants = a.integer("participants").value_or(8);
  if (participants < 1 || participants > 100000) throw UsageError("--participants must be 1..100000");
  StudyRecord s;
  try {
    s.design = ev::compose(c, o);
  } catch (const std::invalid_argument& e) {
    throw Failure(*bank_path + ": " + e.what());
  }
  s.name = a.get_or("name", "study of " + std::filesystem::path(*bank_path).filename().string());
  s.seed = o.seed;
  s.participants = static_cast<int>(participants);
  s.training = a.has("training");
  s.bank = ob.bytes;
  const evolver::ProjectLock lock(project);  // one writer per project
  Store store(project);
  s.id = store.create_study(s);
  std::printf("study %lld '%s' in %s: %zu animations to rate and %zu pairs from %s, %d participants planned%s\n",
              static_cast<long long>(s.id), s.name.c_str(), project.c_str(), s.design.rated.size(),
              s.design.pairs.size(), bank_path->c_str(), s.participants,
              s.training ? ", answers may train the surrogate" : "");
  return 0;
}

int list(const Args& a) {
  a.allow_only({"project"});
  Store store(project_of(a));
  const auto all = store.studies();
  if (all.empty()) std::printf("%s: no study yet\n", store.path().c_str());
  for (const StudyRecord& s : all) {
    const auto ratings = store.study_ratings(s.id);
    const auto prefs = store.study_preferences(s.id);
    std::printf("study %lld '%s': %zu + %zu pairs, %d planned, %zu ratings and %zu choices so far\n",
                static_cast<long long>(s.id), s.name.c_str(), s.design.rated.size(), s.design.pairs.size(),
                s.participants, ratings.size(), prefs.size());
  }
  return 0;
}

int report(const Args& a) {
  a.allow_only({"project", "study"});
  Store store(project_of(a));
  const StudyRecord s = study_of(store, a);
  const auto ratings = store.study_ratings(s.id);
  const auto prefs = store.study_preferences(s.id);
  std::printf("study %lld '%s'\n", static_cast<long long>(s.id), s.name.c_str());
  std::fputs(ev::format_report(ev::analyse(s.design, ratings, prefs)).c_str(), stdout);
  return 0;
}

int answers(std::vector<std::string> words) {
  const Args a(with_short_out(std::move(words)));
  a.allow_only({"project", "study", "out"});
  Store store(project_of(a));
  const StudyRecord s = study_of(store, a);
  const std::string csv = evolver::answers_csv(s.design, store.study_ratings(s.id), store.study_preferences(s.id));
  if (const auto out = a.get("out")) {
    try {
      write_file_atomic(*out, csv);  // mien/tools/write_file.hpp
    } catch (const FileWriteError& e) {
      throw Failure(e.what());
    }
    std::fprintf(stderr, "wrote %s\n", quoted(*out, 1024).c_str());
  } else {
    std::fputs(csv.c_str(), stdout);
  }
  return 0;
}

// The keyframes of variant `id` of `e` in `bank`, or a Failure.
std::vector<std::vector<float>> keyframes_of(const Bank& bank, Emotion e, const std::string& id) {
  for (std::size_t i = 0; i < bank.variant_count(e); ++i) {
    const VariantView v = bank.variant(e, i);
    if (v.id != id) continue;
    std::vector<std::vector<float>> keys(v.key_count, std::vector<float>(bank.control_count()));
    for (std::size_t k = 0; k < v.key_count; ++k)
      for (std::size_t c = 0; c < bank.control_count(); ++c) keys[k][c] = v.weight(k, c, bank.control_count());
    return keys;
  }
  throw Failure("the study's bank has no " + std::string(name_of(e)) + " variant '" + id + "'");
}

// The study's bank copy, opened, or a Failure.
evolver::StudyBank study_bank_of(const StudyRecord& s) {
  try {
    return evolver::open_study_bank(s);
  } catch (const std::runtime_error& e) {
    throw Failure(e.what());
  }
}

std::string label_of(const StudyRecord& s) { return evolver::study_label(s); }

int export_study(std::vector<std::string> words) {
  const Args a(with_short_out(std::move(words)), {"jatos"});
  a.allow_only({"project", "study", "out", "participants", "node-modules", "jatos"});
  Store store(project_of(a));
  const StudyRecord s = study_of(store, a);
  const auto dir = a.get("out");
  if (!dir) throw UsageError("no output directory (-o DIR)");
  const evolver::StudyBank b = study_bank_of(s);
  ev::JspsychOptions o;
  o.seed = s.seed;
  o.participants = static_cast<int>(a.integer("participants").value_or(s.participants));
  if (o.participants < 1 || o.participants > 100000) throw UsageError("--participants must be 1..100000");
  o.node_modules = a.get_or("node-modules", MIEN_NODE_MODULES_DIR);
  o.jatos = a.has("jatos");
  ev::JspsychExport done;
  try {
    done = ev::export_jspsych(*dir, std::span<const Bank>(&b.bank, 1), s.design, o);
  } catch (const std::invalid_argument& e) {
    throw Failure(label_of(s) + ": " + e.what());
  }
  std::printf("wrote %s: %s as a jsPsych experiment, %zu animations, %zu files, %d participant orders; "
              "%s\n",
              dir->c_str(), label_of(s).c_str(), done.animations, done.files.size(), o.participants,
              o.jatos ? "upload DIR to JATOS as one component's files; participants get JATOS's study links"
                      : "participant N opens index.html?participant=N");
  return 0;
}

int import_study(const Args& a) {
  a.allow_only({"project", "study", "participants"});
  if (a.positional().empty()) throw UsageError("no CSV file (study import --project P FILE.csv...)");
  const evolver::ProjectLock lock(project_of(a));  // one writer per project
  Store store(project_of(a));
  const StudyRecord s = study_of(store, a);
  const int participants = static_cast<int>(a.integer("participants").value_or(s.participants));
  // Every file is read and checked before anything is stored: a bad file stores nothing.
  std::vector<ev::JspsychAnswers> all;
  for (const std::string& file : a.positional()) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Failure(quoted(file, 1024) + ": cannot read");
    // At most one byte past the cap is read: a larger file is refused without loading it.
    std::string text(evolver::kMaxCsvBytes + 1, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
    if (in.bad()) throw Failure(quoted(file, 1024) + ": cannot read");
    if (text.size() > evolver::kMaxCsvBytes)
      throw Failure(quoted(file, 1024) + ": larger than the " + std::to_string(evolver::kMaxCsvBytes >> 20) +
                    " MiB a study's answers file may be; nothing imported");
    try {
      all.push_back(ev::import_jspsych_csv(text, s.design, s.seed, participants));
    } catch (const std::invalid_argument& e) {
      throw Failure(file + ": " + e.what());
    }
  }
  // One transaction: answers already stored (the same file again) are skipped, and a
  // different answer to a question already answered refuses the whole import.
  std::vector<ev::Rating> ratings;
  std::vector<ev::Preference> prefs;
  std::vector<std::size_t> ratings_end, prefs_end;  // per file: where its answers end
  for (const ev::JspsychAnswers& ans : all) {
    ratings.insert(ratings.end(), ans.ratings.begin(), ans.ratings.end());
    prefs.insert(prefs.end(), ans.preferences.begin(), ans.preferences.end());
    ratings_end.push_back(ratings.size());
    prefs_end.push_back(prefs.size());
  }
  evolver::AnswersAdded n;
  try {
    n = store.add_answers(s.id, ratings, prefs);
  } catch (const evolver::AnswerConflict& c) {
    const auto& ends = c.preference ? prefs_end : ratings_end;
    std::size_t f = 0;
    while (f + 1 < ends.size() && ends[f] <= c.index) ++f;
    throw Failure(a.positional()[f] + ": " + c.what() + "; nothing imported");
  }
  const std::size_t files = a.positional().size();
  std::printf("%s: added %zu ratings and %zu preference choices from %zu file%s; skipped %zu ratings and %zu "
              "choices already stored\n",
              label_of(s).c_str(), n.ratings_added, n.preferences_added, files, files == 1 ? "" : "s",
              n.ratings_skipped, n.preferences_skipped);
  return 0;
}

int samples(const Args& a) {
  a.allow_only({"project", "study"});
  const evolver::ProjectLock lock(project_of(a));  // one writer per project
  Store store(project_of(a));
  const StudyRecord s = study_of(store, a);
  const std::string label = label_of(s);
  if (!s.training)
    throw Failure(label + " was not created with --training: its answers do not become training samples");
  // Project samples are faces over the evolver's controls; the study's bank must use them.
  const evolver::StudyBank sb = study_bank_of(s);
  const Bank* bank = &sb.bank;
  const auto& controls = evolver::default_controls();
  bool same = bank->control_count() == controls.size();
  for (std::size_t c = 0; same && c < controls.size(); ++c) same = bank->control(c) == controls[c];
  if (!same) throw Failure(label + ": its bank's controls are not the evolver's 39, so its faces cannot train the surrogate");
  int added = 0, skipped = 0, positives = 0;
  std::map<Emotion, std::set<std::string>> known;
  for (const ev::TrainingLabel& l : ev::training_labels(s.design, store.study_ratings(s.id))) {
    auto& sources = known[l.emotion];
    if (sources.empty())
      for (const auto& f : store.samples(l.emotion)) sources.insert(f.source);
    const std::string source = "study:" + std::to_string(s.id) + "/" + l.participant + "/a" + std::to_string(l.stimulus);
    if (!sources.insert(source).second) {
      ++skipped;
      continue;
    }
    const ev::Stimulus& st = s.design.rated[static_cast<std::size_t>(l.stimulus)];
    const auto keys = keyframes_of(*bank, st.emotion, st.variant_id);
    store.add_sample(l.emotion, {keys[evolver::strongest_key(keys)], l.positive, source});
    ++added;
    positives += l.positive;
  }
  std::printf("%s: added %d training samples (%d positive, %d negative) to %s; %d already there\n", label.c_str(),
              added, positives, added - positives, store.path().c_str(), skipped);
  return 0;
}

}  // namespace

int cmd_study(std::vector<std::string> args) {
  if (args.empty()) {
    std::fputs(kStudyUsage, stderr);
    return 2;
  }
  const std::string what = args.front();
  args.erase(args.begin());
  if (what == "--help" || what == "-h" || what == "help") {
    std::fputs(kStudyUsage, stdout);
    return 0;
  }
  if (what == "answers") return answers(std::move(args));
  if (what == "export") return export_study(std::move(args));
  const Args a(args, {"training"});
  if (what == "create") return create(a);
  if (what == "list") return list(a);
  if (what == "report") return report(a);
  if (what == "samples") return samples(a);
  if (what == "import") return import_study(a);
  throw UsageError("unknown study command '" + what + "' (create, list, report, answers, export, import, samples)");
}

}  // namespace mien::cli
