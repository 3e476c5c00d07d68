// study.cpp — a participant study kept in a project (mien/evolver/study.hpp).
#include "mien/evolver/study.hpp"

#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "mien/evolver/csv.hpp"

namespace mien::evolver {

namespace ev = evaluation;

ev::Candidates study_candidates(const Bank& bank) {
  ev::Candidates c;
  for (Emotion e : kBasicEmotions)
    for (std::size_t i = 0; i < bank.variant_count(e); ++i) {
      const VariantView v = bank.variant(e, i);
      (v.provenance.manual ? c.manual : c.evolved)[e].emplace_back(v.id);
    }
  return c;
}

std::string study_label(const StudyRecord& s) { return "study " + std::to_string(s.id) + " '" + s.name + "'"; }

std::string answers_csv_filename(const StudyRecord& s) {
  constexpr std::size_t kMaxSlug = 48;
  std::string slug;
  for (const char c : s.name) {
    const bool digit = c >= '0' && c <= '9', lower = c >= 'a' && c <= 'z', upper = c >= 'A' && c <= 'Z';
    if (digit || lower || upper) slug += upper ? static_cast<char>(c - 'A' + 'a') : c;
    else if (!slug.empty() && slug.back() != '-') slug += '-';
    if (slug.size() >= kMaxSlug) break;
  }
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  if (slug.empty() || slug == "study-" + std::to_string(s.id) || slug == "study") slug = std::to_string(s.id);
  return "mien-study-" + slug + "-answers.csv";
}

StudyBank open_study_bank(const StudyRecord& s) {
  StudyBank b;
  b.words.resize((s.bank.size() + 7) / 8);
  if (!s.bank.empty()) std::memcpy(b.words.data(), s.bank.data(), s.bank.size());
  auto opened = Bank::open(b.words.data(), s.bank.size());
  if (!opened)
    throw std::runtime_error(study_label(s) + ": its bank copy does not open: " + std::string(opened.error().what()));
  b.bank = opened.value();
  return b;
}

std::string answers_csv(const ev::Design& design, std::span<const ev::Rating> ratings,
                        std::span<const ev::Preference> prefs) {
  std::ostringstream out;
  out << "kind,participant,index,emotion,source,variant,identified,intensity,naturalness,sincerity,credibility,"
         "reaction_seconds,evolved,manual,chosen\n";
  for (const ev::Rating& r : ratings) {
    ev::check(design, r);
    const ev::Stimulus& st = design.rated[static_cast<std::size_t>(r.stimulus)];
    out << "rating," << csv_field(r.participant) << ',' << r.stimulus << ',' << name_of(st.emotion) << ','
        << ev::name_of(st.source) << ',' << csv_field(st.variant_id) << ','
        << (r.identified ? std::string(name_of(*r.identified)) : std::string("none"));
    for (int v : r.scale) out << ',' << v;
    char rt[32];
    std::snprintf(rt, sizeof rt, "%.3f", r.reaction_seconds);
    out << ',' << rt << ",,,\n";
  }
  for (const ev::Preference& p : prefs) {
    ev::check(design, p);
    const ev::Pair& pr = design.pairs[static_cast<std::size_t>(p.pair)];
    out << "preference," << csv_field(p.participant) << ',' << p.pair << ',' << name_of(pr.emotion) << ",,,,,,,,,"
        << csv_field(pr.evolved_id) << ',' << csv_field(pr.manual_id) << ',' << ev::name_of(p.chosen) << '\n';
  }
  return out.str();
}

StudyProgress study_progress(const ev::Design& design, const ev::Presentation& shown, const std::string& participant,
                             std::span<const ev::Rating> ratings, std::span<const ev::Preference> prefs) {
  StudyProgress p;
  std::vector<int> rated_at(design.rated.size(), -1), pair_at(design.pairs.size(), -1);
  for (std::size_t k = 0; k < shown.rated_order.size(); ++k) rated_at[static_cast<std::size_t>(shown.rated_order[k])] = int(k);
  for (std::size_t k = 0; k < shown.pair_order.size(); ++k) pair_at[static_cast<std::size_t>(shown.pair_order[k])] = int(k);
  p.rated.assign(shown.rated_order.size(), false);
  p.pairs.assign(shown.pair_order.size(), false);
  for (const ev::Rating& r : ratings)
    if (r.participant == participant && r.stimulus >= 0 && std::size_t(r.stimulus) < rated_at.size() &&
        rated_at[std::size_t(r.stimulus)] >= 0 && !p.rated[std::size_t(rated_at[std::size_t(r.stimulus)])]) {
      p.rated[std::size_t(rated_at[std::size_t(r.stimulus)])] = true;
      ++p.rated_done;
    }
  for (const ev::Preference& f : prefs)
    if (f.participant == participant && f.pair >= 0 && std::size_t(f.pair) < pair_at.size() &&
        pair_at[std::size_t(f.pair)] >= 0 && !p.pairs[std::size_t(pair_at[std::size_t(f.pair)])]) {
      p.pairs[std::size_t(pair_at[std::size_t(f.pair)])] = true;
      ++p.pairs_done;
    }
  return p;
}

}  // namespace mien::evolver
