// plausibility.cpp — the plausibility table of plausibility.hpp: parsing and validating
// the data file's JSON (compiled in from tools/evolver/data/plausibility.json), finding
// violations in a face as seen, and repairing a face against them.
#include "mien/evolver/plausibility.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/data/plausibility_data.hpp"  // generated from data/plausibility.json
#include "mien/facs.hpp"

namespace mien::evolver {

namespace {

using nlohmann::json;

[[noreturn]] void bad(std::size_t row, const std::string& field, const std::string& what) {
  throw std::invalid_argument("plausibility rules[" + std::to_string(row) + "]: '" + field + "': " + what);
}

const json& required(const json& row, std::size_t i, const char* field) {
  const auto it = row.find(field);
  if (it == row.end()) bad(i, field, "missing");
  return *it;
}

std::string required_text(const json& row, std::size_t i, const char* field) {
  const json& v = required(row, i, field);
  if (!v.is_string() || v.get_ref<const std::string&>().empty()) bad(i, field, "must be a non-empty string");
  return v.get<std::string>();
}

// An action unit of the default head ("AU24"); composites are not AUs.
int required_au(const json& row, std::size_t i, const char* field) {
  const std::string code = required_text(row, i, field);
  const auto au = facs::parse_au(code);
  const int c = au ? facs::default_control_index(code) : -1;
  if (!au || c < 0 || facs::kDefaultControls[static_cast<std::size_t>(c)].au != *au)
    bad(i, field, "unknown AU '" + code + "'");
  return *au;
}

const facs::ControlInfo* info_of(int au) {
  for (const auto& c : facs::kDefaultControls)
    if (c.au == au) return &c;
  return nullptr;
}

std::string au_label(int au, float level) {
  const auto* c = info_of(au);
  char num[16];
  std::snprintf(num, sizeof num, "%.2f", static_cast<double>(level));
  std::string s = "AU" + std::to_string(au);
  if (c) s += " " + std::string(c->facs_name);
  return s + " " + num;
}

}  // namespace

std::string Violation::describe() const {
  if (!rule) return "(no rule)";
  std::string s = au_label(rule->a, a);
  if (rule->kind == PlausibilityRule::Kind::Pair)
    s += " with " + au_label(rule->b, b);
  else
    s += " contradicts " + std::string(name_of(rule->emotion));
  std::string why = rule->why;
  while (!why.empty() && (why.back() == '.' || why.back() == ' ')) why.pop_back();
  if (!why.empty()) s += " \u2014 " + why;
  return s + " (" + rule->source + ")";
}

std::vector<PlausibilityRule> parse_plausibility(std::string_view json_text) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(std::string("plausibility table: not JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("rules") || !doc["rules"].is_array())
    throw std::invalid_argument("plausibility table: expected an object with a \"rules\" array");
  static const std::set<std::string> kFields = {"kind", "a", "b", "emotion", "threshold", "source", "why"};
  std::vector<PlausibilityRule> out;
  // (kind, a, b, emotion) of the rows so far, pairs with a < b, to refuse duplicates.
  std::set<std::tuple<int, int, int, int>> seen;
  const json& rows = doc["rules"];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const json& row = rows[i];
    if (!row.is_object()) throw std::invalid_argument("plausibility rules[" + std::to_string(i) + "]: not an object");
    for (auto it = row.begin(); it != row.end(); ++it)
      if (!kFields.count(it.key())) bad(i, it.key(), "unknown field");
    PlausibilityRule r;
    const std::string kind = required_text(row, i, "kind");
    if (kind == "pair")
      r.kind = PlausibilityRule::Kind::Pair;
    else if (kind == "emotion")
      r.kind = PlausibilityRule::Kind::Emotion;
    else
      bad(i, "kind", "unknown kind '" + kind + "' (pair or emotion)");
    r.a = required_au(row, i, "a");
    if (r.kind == PlausibilityRule::Kind::Pair) {
      r.b = required_au(row, i, "b");
      if (r.b == r.a) bad(i, "b", "a pair needs two different AUs");
      if (row.contains("emotion")) bad(i, "emotion", "pair rows take no emotion");
    } else {
      if (row.contains("b")) bad(i, "b", "emotion rows take no second AU");
      const std::string name = required_text(row, i, "emotion");
      Emotion e = Emotion::Neutral;
      if (!parse_emotion_name(name, e) || e == Emotion::Neutral)
        bad(i, "emotion", "unknown emotion '" + name + "' (one of the six basic emotions)");
      r.emotion = e;
    }
    const json& t = required(row, i, "threshold");
    if (!t.is_number()) bad(i, "threshold", "must be a number");
    const double th = t.get<double>();
    if (!(th > 0.0 && th <= 1.0)) bad(i, "threshold", "must be in (0, 1], got " + t.dump());
    r.threshold = static_cast<float>(th);
    r.source = required_text(row, i, "source");
    r.why = required_text(row, i, "why");
    const auto key = r.kind == PlausibilityRule::Kind::Pair
                         ? std::make_tuple(0, std::min(r.a, r.b), std::max(r.a, r.b), 0)
                         : std::make_tuple(1, r.a, 0, static_cast<int>(r.emotion));
    if (!seen.insert(key).second) bad(i, "a", "duplicates an earlier row");
    out.push_back(std::move(r));
  }
  return out;
}

std::span<const PlausibilityRule> plausibility_rules() {
  static const std::vector<PlausibilityRule> rules = [] {
    try {
      return parse_plausibility(data::kPlausibilityJson);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("the embedded tools/evolver/data/plausibility.json is malformed: ") +
                               e.what());
    }
  }();
  return rules;
}

PlausibilityChecker::PlausibilityChecker(std::vector<std::string> controls, Emotion emotion,
                                         std::span<const PlausibilityRule> rules)
    : controls_(std::move(controls)), emotion_(emotion), fold_(controls_) {
  for (const auto& r : rules) {
    if (r.kind == PlausibilityRule::Kind::Emotion && (emotion == Emotion::Neutral || r.emotion != emotion)) continue;
    const int ia = au_index(controls_, r.a);
    if (ia < 0) continue;
    int ib = -1;
    if (r.kind == PlausibilityRule::Kind::Pair) {
      ib = au_index(controls_, r.b);
      if (ib < 0) continue;
    }
    bound_.push_back({&r, ia, ib});
  }
}

void PlausibilityChecker::check_size(std::size_t n) const {
  if (n != controls_.size())
    throw std::invalid_argument("plausibility: face has " + std::to_string(n) + " weights for " +
                                std::to_string(controls_.size()) + " controls");
}

std::vector<PlausibilityChecker::Found> PlausibilityChecker::find(std::span<const float> eff) const {
  std::vector<Found> out;
  for (const auto& b : bound_) {
    const float va = eff[static_cast<std::size_t>(b.ia)];
    if (!(va > b.rule->threshold)) continue;
    if (b.rule->kind == PlausibilityRule::Kind::Emotion) {
      out.push_back({&b, va, 0.0f});
      continue;
    }
    const float vb = eff[static_cast<std::size_t>(b.ib)];
    if (vb > b.rule->threshold) out.push_back({&b, va, vb});
  }
  return out;
}

std::vector<Violation> PlausibilityChecker::violations(std::span<const float> face) const {
  check_size(face.size());
  std::vector<Violation> out;
  for (const auto& f : find(fold_.apply(face.data()))) out.push_back({f.bound->rule, f.a, f.b});
  return out;
}

int PlausibilityChecker::repair(std::span<float> face, std::span<const int> keep) const {
  check_size(face.size());
  const auto kept = [&](int au) { return std::find(keep.begin(), keep.end(), au) != keep.end(); };
  std::vector<float> eff(controls_.size());
  // What composites alone drive into control i: zeroing the AU's own weight leaves this.
  const auto composite_part = [&](int i) {
    const float own = face[static_cast<std::size_t>(i)];
    face[static_cast<std::size_t>(i)] = 0.0f;
    std::vector<float> rest(controls_.size());
    fold_.apply(face.data(), rest);
    face[static_cast<std::size_t>(i)] = own;
    return rest[static_cast<std::size_t>(i)];
  };
  int changed = 0;
  // Each pass zeroes one weight, so a face needs at most one pass per control (a
  // zeroed weight never makes another rule fire); the bound is only a safety net.
  for (std::size_t pass = 0; pass <= controls_.size(); ++pass) {
    fold_.apply(face.data(), eff);
    const auto found = find(eff);
    if (found.empty()) break;
    // Emotion rows first: zeroing a contradicting AU may settle a pair as well.
    std::vector<const Found*> order;
    for (const auto& v : found)
      if (v.bound->rule->kind == PlausibilityRule::Kind::Emotion) order.push_back(&v);
    for (const auto& v : found)
      if (v.bound->rule->kind == PlausibilityRule::Kind::Pair) order.push_back(&v);
    std::optional<int> target;
    for (const Found* v : order) {
      const PlausibilityRule& r = *v->bound->rule;
      const int ia = v->bound->ia;
      const auto fixable = [&](int i) {
        return face[static_cast<std::size_t>(i)] > 0.0f && !(composite_part(i) > r.threshold);
      };
      if (r.kind == PlausibilityRule::Kind::Emotion) {
        if (fixable(ia)) target = ia;
      } else {
        const int ib = v->bound->ib;
        // Preference: the AU not kept when exactly one is kept, else the weaker (b on a tie).
        int first = v->a < v->b ? ia : ib, second = first == ia ? ib : ia;
        if (kept(r.a) != kept(r.b)) {
          first = kept(r.a) ? ib : ia;
          second = first == ia ? ib : ia;
        }
        if (fixable(first))
          target = first;
        else if (fixable(second))
          target = second;
      }
      if (target) break;
    }
    if (!target) break;  // only composites drive what is left; they are not ours to change
    face[static_cast<std::size_t>(*target)] = 0.0f;
    ++changed;
  }
  return changed;
}

std::vector<Violation> violations(const std::vector<std::string>& controls, std::span<const float> face,
                                  Emotion emotion, std::span<const PlausibilityRule> rules) {
  return PlausibilityChecker(controls, emotion, rules).violations(face);
}

int repair(const std::vector<std::string>& controls, std::span<float> face, Emotion emotion,
           std::span<const int> keep, std::span<const PlausibilityRule> rules) {
  return PlausibilityChecker(controls, emotion, rules).repair(face, keep);
}

}  // namespace mien::evolver
