// signature.cpp — each emotion's signature (see signature.hpp).
#include "mien/evolver/signature.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "mien/evolver/data/signatures_data.hpp"
#include "mien/evolver/plausibility.hpp"
#include "mien/facs.hpp"
#include "mien/text.hpp"

namespace mien::evolver {

namespace {

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t at = 0;
  while (true) {
    const auto next = s.find(sep, at);
    out.push_back(s.substr(at, next == std::string_view::npos ? std::string_view::npos : next - at));
    if (next == std::string_view::npos) break;
    at = next + 1;
  }
  return out;
}

}  // namespace

std::string SignatureClause::describe() const {
  std::string s;
  for (int au : any_of) s += (s.empty() ? "AU" : "|AU") + std::to_string(au);
  char buf[32];
  std::snprintf(buf, sizeof buf, " >= %.2f", static_cast<double>(level));
  return s + buf;
}

std::vector<SignatureClause> parse_signatures(std::string_view tsv) {
  std::vector<SignatureClause> out;
  bool header = true;
  int line_no = 0;
  for (std::string_view line : split(tsv, '\n')) {
    ++line_no;
    // A line ends at '\n' (or "\r\n"); its tabs are field separators, so only the fields
    // are trimmed, never the line (a trailing tab is an empty last field).
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty() || trim(line).front() == '#') continue;
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument("signature table line " + std::to_string(line_no) + ": " + why);
    };
    const auto f = split(line, '\t');
    if (f.size() != 5) throw bad("expected 5 tab-separated fields (emotion, form, any_of, level, source)");
    if (header) {
      header = false;
      if (trim(f[0]) == "emotion") continue;
    }
    SignatureClause c;
    const auto e = parse_emotion(trim(f[0]));
    if (!e || *e == Emotion::Neutral) throw bad("unknown emotion '" + std::string(trim(f[0])) + "'");
    c.emotion = *e;
    c.form = std::string(trim(f[1]));
    if (c.form.empty()) throw bad("no form");
    for (auto code : split(trim(f[2]), '|')) {
      const auto au = facs::parse_au(trim(code));
      if (!au) throw bad("unknown AU '" + std::string(trim(code)) + "'");
      c.any_of.push_back(*au);
    }
    const std::string level(trim(f[3]));
    std::size_t used = 0;
    try {
      c.level = std::stof(level, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != level.size() || level.empty() || !(c.level > 0.0f && c.level <= 1.0f))
      throw bad("level must be a number in (0,1], not '" + level + "'");
    c.source = std::string(trim(f[4]));
    if (c.source.empty()) throw bad("no source");
    out.push_back(std::move(c));
  }
  return out;
}

std::span<const SignatureClause> signature_table() {
  static const std::vector<SignatureClause> table = [] {
    try {
      return parse_signatures(data::kSignaturesTsv);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("the compiled-in signature table is malformed: ") + e.what());
    }
  }();
  return table;
}

SignatureChecker::SignatureChecker(const std::vector<std::string>& controls, Emotion emotion,
                                   std::span<const SignatureClause> rules)
    : controls_(controls), fold_(controls) {
  std::vector<std::string> names;
  for (const auto& r : rules) {
    if (r.emotion != emotion) continue;
    auto it = std::find(names.begin(), names.end(), r.form);
    if (it == names.end()) {
      names.push_back(r.form);
      forms_.emplace_back();
      it = names.end() - 1;
    }
    Bound b{&r, {}};
    for (int au : r.any_of)
      if (int i = au_index(controls_, au); i >= 0) b.controls.push_back(i);
    if (!b.controls.empty()) forms_[static_cast<std::size_t>(it - names.begin())].clauses.push_back(std::move(b));
  }
  // A form whose clauses all dropped out says nothing about this rig.
  std::erase_if(forms_, [](const Form& f) { return f.clauses.empty(); });
}

double SignatureChecker::shortfall(const Form& f, std::span<const float> eff) const {
  double need = 0;
  for (const auto& b : f.clauses) {
    float best = 0;
    for (int i : b.controls) best = std::max(best, eff[static_cast<std::size_t>(i)]);
    need += std::max(0.0f, b.clause->level - best);
  }
  return need;
}

std::size_t SignatureChecker::nearest(std::span<const float> eff) const {
  std::size_t best = 0;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < forms_.size(); ++f)
    if (const double s = shortfall(forms_[f], eff); s < least) {
      least = s;
      best = f;
    }
  return best;
}

bool SignatureChecker::carries(std::span<const float> face) const { return missing(face).empty(); }

std::vector<const SignatureClause*> SignatureChecker::missing(std::span<const float> face) const {
  if (face.size() != controls_.size()) throw std::invalid_argument("signature check: a face of the wrong size");
  std::vector<const SignatureClause*> out;
  if (forms_.empty()) return out;
  const auto eff = fold_.apply(face.data());
  const Form& f = forms_[nearest(eff)];
  for (const auto& b : f.clauses) {
    float best = 0;
    for (int i : b.controls) best = std::max(best, eff[static_cast<std::size_t>(i)]);
    if (best < b.clause->level) out.push_back(b.clause);
  }
  return out;
}

int SignatureChecker::repair(std::span<float> face, std::span<const int> allowed,
                             const PlausibilityChecker* plausible, std::span<const float> scale) const {
  if (face.size() != controls_.size() || (!scale.empty() && scale.size() != face.size()))
    throw std::invalid_argument("signature repair: a face of the wrong size");
  if (forms_.empty()) return 0;
  const auto s = [&](int i) { return scale.empty() ? 1.0f : scale[static_cast<std::size_t>(i)]; };
  // The face as seen: folded, each control times its scale.
  auto seen = [&] {
    auto eff = fold_.apply(face.data());
    for (std::size_t i = 0; i < eff.size(); ++i) eff[i] *= s(static_cast<int>(i));
    return eff;
  };
  auto eff = seen();
  const auto ok = [&](int i) {
    return s(i) > 0.0f && !facs::parse_composite(controls_[static_cast<std::size_t>(i)]) &&
           (allowed.empty() || std::find(allowed.begin(), allowed.end(), i) != allowed.end());
  };
  // The form nearest to holding among those this face may be repaired to.
  std::size_t pick = forms_.size();
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < forms_.size(); ++f) {
    bool reachable = true;
    for (const auto& b : forms_[f].clauses) {
      float best = 0;
      bool any = false;
      for (int i : b.controls) {
        best = std::max(best, eff[static_cast<std::size_t>(i)]);
        any = any || ok(i);
      }
      if (best < b.clause->level && !any) reachable = false;
    }
    if (!reachable) continue;
    if (const double sf = shortfall(forms_[f], eff); sf < least) {
      least = sf;
      pick = f;
    }
  }
  if (pick == forms_.size()) return 0;
  int changed = 0;
  for (const auto& b : forms_[pick].clauses) {
    float have = 0;
    for (int i : b.controls) have = std::max(have, eff[static_cast<std::size_t>(i)]);
    if (have >= b.clause->level) continue;
    // The strongest allowed alternative, first one that breaks no plausibility rule.
    std::vector<int> order;
    for (int i : b.controls)
      if (ok(i)) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
      return eff[static_cast<std::size_t>(x)] > eff[static_cast<std::size_t>(y)];
    });
    // The weight at which control i is seen at the level (a hair above: no rounding under it).
    const auto raised = [&](int i) { return std::min(1.0f, b.clause->level / s(i) * (1.0f + 1e-5f)); };
    int chosen = order.front();
    if (plausible != nullptr) {
      const std::size_t before = plausible->violations(face).size();
      for (int i : order) {
        const float old = face[static_cast<std::size_t>(i)];
        face[static_cast<std::size_t>(i)] = raised(i);
        const bool fine = plausible->violations(face).size() <= before;
        face[static_cast<std::size_t>(i)] = old;
        if (fine) {
          chosen = i;
          break;
        }
      }
    }
    face[static_cast<std::size_t>(chosen)] = raised(chosen);
    eff = seen();
    ++changed;
  }
  return changed;
}

std::vector<int> SignatureChecker::aus() const {
  std::vector<int> out;
  for (const auto& f : forms_)
    for (const auto& b : f.clauses)
      for (int au : b.clause->any_of)
        if (std::find(out.begin(), out.end(), au) == out.end()) out.push_back(au);
  return out;
}

}  // namespace mien::evolver
