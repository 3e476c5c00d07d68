// evaluation_stats.cpp — the participant evaluation's analysis and report
// (mien/evolver/evaluation_stats.hpp). Student's t quantiles and the binomial
// distribution come from Boost.Math.
#include "mien/evolver/evaluation_stats.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <nlohmann/json.hpp>

#include "mien/evolver/data/evaluation_dissertation_data.hpp"

namespace mien::evolver::evaluation {

MeanCi mean_ci(std::span<const double> values, Bounds bounds, double level) {
  MeanCi m;
  m.n = static_cast<int>(values.size());
  if (m.n == 0) return m;
  for (double v : values) m.sum += v;
  m.mean = m.sum / m.n;
  m.low = m.high = m.mean;
  if (m.n < kMinIntervalN) return m;
  double ss = 0;
  for (double v : values) ss += (v - m.mean) * (v - m.mean);
  const double se = std::sqrt(ss / (m.n - 1)) / std::sqrt(double(m.n));
  const boost::math::students_t t(m.n - 1);
  const double q = boost::math::quantile(boost::math::complement(t, (1.0 - level) / 2.0));
  m.interval = true;
  m.low = m.mean - q * se;
  m.high = m.mean + q * se;
  if (m.low < bounds.low || m.high > bounds.high) m.clipped = true;
  m.low = std::max(m.low, bounds.low);
  m.high = std::min(m.high, bounds.high);
  return m;
}

double binomial_two_sided(int successes, int n, double p) {
  if (n <= 0) return 1.0;
  if (successes < 0 || successes > n) throw std::invalid_argument("successes must be in 0..n");
  const boost::math::binomial b(n, p);
  const double observed = boost::math::pdf(b, successes);
  // Outcomes at most as likely as the observed one, with R's relative tolerance for ties.
  double total = 0;
  for (int k = 0; k <= n; ++k) {
    const double pk = boost::math::pdf(b, k);
    if (pk <= observed * (1 + 1e-7)) total += pk;
  }
  return std::min(1.0, total);
}

namespace {

struct Values {
  std::array<std::vector<double>, kScaleCount> scale;
  std::vector<double> reaction;
};

void finish(Cell& c, const Values& v) {
  for (std::size_t s = 0; s < kScaleCount; ++s) c.scale[s] = mean_ci(v.scale[s], kScaleBounds);
  c.reaction = mean_ci(v.reaction, kReactionBounds);
}

}  // namespace

Report analyse(const Design& design, std::span<const Rating> ratings, std::span<const Preference> preferences) {
  Report r;
  std::set<std::string> people;
  std::map<Emotion, std::array<Values, kSourceCount>> values;
  std::array<Values, kSourceCount> all;
  for (const Rating& a : ratings) {
    check(design, a);
    people.insert(a.participant);
    const Stimulus& st = design.rated[static_cast<std::size_t>(a.stimulus)];
    const auto s = static_cast<std::size_t>(st.source);
    for (Cell* c : {&r.cells[st.emotion][s], &r.overall[s]}) {
      ++c->presented;
      c->identified += a.identified == st.emotion ? 1 : 0;
      ++c->confusion[choice_of(a.identified)];
    }
    for (Values* v : {&values[st.emotion][s], &all[s]}) {
      for (std::size_t k = 0; k < kScaleCount; ++k) v->scale[k].push_back(a.scale[k]);
      v->reaction.push_back(a.reaction_seconds);
    }
  }
  for (auto& [e, cells] : r.cells)
    for (std::size_t s = 0; s < kSourceCount; ++s) finish(cells[s], values[e][s]);
  for (std::size_t s = 0; s < kSourceCount; ++s) finish(r.overall[s], all[s]);
  for (const Preference& p : preferences) {
    check(design, p);
    people.insert(p.participant);
    const Emotion e = design.pairs[static_cast<std::size_t>(p.pair)].emotion;
    for (PreferenceCell* c : {&r.preference[e], &r.preference_overall}) {
      ++c->shown;
      c->evolved_chosen += p.chosen == Source::Evolved ? 1 : 0;
    }
  }
  for (auto& [e, c] : r.preference) c.p_value = binomial_two_sided(c.evolved_chosen, c.shown);
  r.preference_overall.p_value = binomial_two_sided(r.preference_overall.evolved_chosen, r.preference_overall.shown);
  r.participants = static_cast<int>(people.size());
  return r;
}

namespace {

// The dissertation's figures (its Tables 23, 25, 27 and 28), as printed.
struct Paper {
  nlohmann::json j;
  Paper() {
    try {
      j = nlohmann::json::parse(data::kEvaluationDissertationJson);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(std::string("the embedded evaluation_dissertation.json is malformed: ") + e.what());
    }
  }
  // Per emotion (or "all") and source: the total and how many were presented.
  std::pair<double, double> total(const std::string& what, const std::string& emotion, Source s) const {
    const auto& src = j.at(s == Source::Evolved ? "iga" : "manual");
    return {src.at(what).at(emotion).get<double>(), j.at(emotion == "all" ? "presented_all" : "presented").get<double>()};
  }
  std::pair<double, double> preferred(const std::string& emotion, Source s) const {
    const auto& p = j.at("preference").at(emotion);
    return {p.at(s == Source::Evolved ? "iga" : "manual").get<double>(),
            j.at(emotion == "all" ? "presented_all" : "presented").get<double>()};
  }
};

const Paper& paper() {
  static const Paper p;
  return p;
}

std::string key_of(Emotion e) { return std::string(mien::name_of(e)); }

// "[ 3.10,  6.20]", "[ 1.00,  6.20]*" (clipped to the bounds), "[n too small  ]" (no interval): one width.
std::string interval_text(const MeanCi& m, int width) {
  char buf[64];
  if (!m.interval) {
    std::snprintf(buf, sizeof buf, "[%-*s]", 2 * width + 3, "n too small");
    return buf;
  }
  std::snprintf(buf, sizeof buf, "[%*.2f, %*.2f]%s", width, m.low, width, m.high, m.clipped ? "*" : " ");
  return buf;
}

}  // namespace

std::string format_report(const Report& r) {
  const Paper& p = paper();
  std::string out;
  out += "Participant evaluation: " + std::to_string(r.participants) + " participants, " +
         std::to_string(r.overall[0].presented + r.overall[1].presented) + " ratings, " +
         std::to_string(r.preference_overall.shown) + " preference choices\n";
  out += "(dissertation: 8 participants; IGA = evolved. Its figures are per emotion of 16 presented, of 96 in all.)\n\n";

  out += "Identification (Tables 23, 24: identified / presented)\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-10s %-8s %18s %16s   confusion: anger disgust fear happy sad surprise none\n",
                "emotion", "source", "mien", "dissertation");
  out += line;
  auto ident_row = [&](const std::string& label, const std::string& key, const Cell& c, Source s) {
    const auto [pt, pn] = p.total("identification", key, s);
    std::snprintf(line, sizeof line, "  %-10s %-8s %8d/%-3d (%3.0f%%) %6.0f/%-3.0f (%3.0f%%)  ", label.c_str(),
                  std::string(name_of(s)).c_str(), c.identified, c.presented, 100 * c.identification_rate(), pt, pn,
                  100 * pt / pn);
    out += line;
    for (int k : c.confusion) out += " " + std::to_string(k);
    out += "\n";
  };
  for (Emotion e : kChoiceEmotions) {
    const auto it = r.cells.find(e);
    if (it == r.cells.end()) continue;
    for (std::size_t s = 0; s < kSourceCount; ++s) ident_row(key_of(e), key_of(e), it->second[s], static_cast<Source>(s));
  }
  for (std::size_t s = 0; s < kSourceCount; ++s) ident_row("all", "all", r.overall[s], static_cast<Source>(s));

  for (std::size_t k = 0; k < kScaleCount; ++k) {
    const std::string scale(name_of(static_cast<Scale>(k)));
    out += "\n" + std::string(1, static_cast<char>(std::toupper(scale[0]))) + scale.substr(1) +
           " 1-7 (Tables 23-26: mean [95% CI], dissertation mean; * clipped to 1-7, n < " +
           std::to_string(kMinIntervalN) + ": no interval)\n";
    auto row = [&](const std::string& label, const std::string& key, const Cell& c, Source s) {
      const auto [pt, pn] = p.total(scale, key, s);
      const MeanCi& m = c.scale[k];
      std::snprintf(line, sizeof line, "  %-10s %-8s n=%-4d %5.2f %s  dissertation %4.2f\n", label.c_str(),
                    std::string(name_of(s)).c_str(), m.n, m.mean, interval_text(m, 5).c_str(), pt / pn);
      out += line;
    };
    for (Emotion e : kChoiceEmotions) {
      const auto it = r.cells.find(e);
      if (it == r.cells.end()) continue;
      for (std::size_t s = 0; s < kSourceCount; ++s) row(key_of(e), key_of(e), it->second[s], static_cast<Source>(s));
    }
    for (std::size_t s = 0; s < kSourceCount; ++s) row("all", "all", r.overall[s], static_cast<Source>(s));
  }

  out += "\nReaction time, seconds from the animation's start to the first answer (mean [95% t-interval, a normal\n"
         "approximation; * its lower end clipped at 0], n < " + std::to_string(kMinIntervalN) + ": no interval)\n";
  for (std::size_t s = 0; s < kSourceCount; ++s) {
    const MeanCi& m = r.overall[s].reaction;
    std::snprintf(line, sizeof line, "  %-10s %-8s n=%-4d %6.2f %s  (the dissertation reports none)\n",
                  "all", std::string(name_of(static_cast<Source>(s))).c_str(), m.n, m.mean, interval_text(m, 6).c_str());
    out += line;
  }

  out += "\nPreference: evolved chosen / shown, two-sided binomial test against 50% (Tables 27, 28)\n";
  auto pref_row = [&](const std::string& label, const std::string& key, const PreferenceCell& c) {
    const auto [pe, pn] = p.preferred(key, Source::Evolved);
    std::snprintf(line, sizeof line, "  %-10s %4d/%-4d (%3.0f%%)  p = %.3g   dissertation IGA %2.0f/%-2.0f (%3.0f%%)\n",
                  label.c_str(), c.evolved_chosen, c.shown, 100 * c.evolved_share(), c.p_value, pe, pn, 100 * pe / pn);
    out += line;
  };
  for (Emotion e : kChoiceEmotions)
    if (const auto it = r.preference.find(e); it != r.preference.end()) pref_row(key_of(e), key_of(e), it->second);
  pref_row("all", "all", r.preference_overall);
  return out;
}

std::string_view dissertation_figures_json() { return data::kEvaluationDissertationJson; }

}  // namespace mien::evolver::evaluation
