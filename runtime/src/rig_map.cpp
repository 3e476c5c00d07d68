// rig_map.cpp — building a RigMap from names. The built-in AU -> ARKit table is data
// (runtime/data/arkit_map.tsv, parsed at compile time into kArkit below); matching works on normalised names so "browDownLeft",
// "browDown_L" and "blendShape1.browDown_L" are the same target.
#include "mien/rig_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "mien/data/arkit_map_data.hpp"
#include "mien/facs.hpp"
#include "mien/text.hpp"
#include "table_text.hpp"

namespace mien {
namespace {

constexpr std::size_t kNameBuf = 96;

char lower(char c) noexcept { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

struct Norm {
  std::array<char, kNameBuf> buf{};
  std::size_t len = 0;
  explicit Norm(std::string_view s) noexcept { len = normalize_target_name(s, buf); }
  std::string_view view() const noexcept { return {buf.data(), len}; }
};

// The built-in AU -> ARKit table is data: runtime/data/arkit_map.tsv, embedded by CMake
// as a string constant and parsed here at compile time (rows "AU TARGET GAIN REASON",
// '#' comments). A malformed row stops the build at the static_assert below.
constexpr std::size_t kMaxArkitRows = 128;

struct ParsedArkit {
  std::array<ArkitRule, kMaxArkitRows> rows{};
  std::size_t count = 0;
  int bad_line = 0;  // first malformed line (1-based), 0 if none
};

constexpr ParsedArkit parse_arkit(std::string_view text) {
  ParsedArkit p;
  using namespace table;
  int line_no = 0;
  while (!text.empty()) {
    std::string_view rest = next_line(text);
    ++line_no;
    const std::string_view au = next_field(rest);
    if (au.empty() || au[0] == '#') continue;
    const std::string_view target = next_field(rest);
    const std::string_view gain = next_field(rest);
    rest = trimmed(rest);
    ArkitRule row{};
    bool ok = au.size() <= 3 && !target.empty() && p.count < kMaxArkitRows && parse_number(gain, row.gain) &&
              !rest.empty();
    for (char c : au) ok = ok && is_digit(c);
    for (char c : target) ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_');
    if (!ok) {
      if (p.bad_line == 0) p.bad_line = line_no;
      continue;
    }
    for (char c : au) row.au = row.au * 10 + (c - '0');
    row.target = target;
    row.reason = rest;
    p.rows[p.count++] = row;
  }
  return p;
}

constexpr ParsedArkit kArkit = parse_arkit(data::kArkitMapTsv);
static_assert(kArkit.bad_line == 0, "runtime/data/arkit_map.tsv has a malformed row (AU TARGET GAIN REASON)");
static_assert(kArkit.count > 0, "runtime/data/arkit_map.tsv has no rows");

class Builder {
 public:
  Builder(std::span<const std::string_view> targets, std::span<const MappingRow> user, RigMap::Entries& entries,
          std::uint16_t& count) noexcept
      : targets_(targets), user_(user), entries_(entries), count_(count) {}

  // Adds the user rows naming `name`; returns whether any row names it at all (then
  // the built-in rules do not apply to it). `found` counts the targets added.
  bool add_user(std::uint16_t control, std::string_view name, float weight, int& found) noexcept {
    bool named = false;
    const Norm want(name);
    for (std::size_t r = 0; r < user_.size(); ++r) {
      const MappingRow& row = user_[r];
      if (Norm(row.from).view() != want.view()) continue;
      named = true;
      if (r < used_.size()) used_[r] = true;
      found += add_by_name(control, row.to, weight * row.weight);
    }
    return named;
  }

  bool overflow() const noexcept { return overflow_; }
  // Whether user row `r` named a control (or an AU of a composite control) it reached.
  bool used(std::size_t r) const noexcept { return r < used_.size() && used_[r]; }

  // Adds control -> every target matching `name` (normalised, with the side rule).
  // Returns how many targets it found.
  int add_by_name(std::uint16_t control, std::string_view name, float weight) noexcept {
    const Norm want(name);
    int found = 0;
    for (std::size_t t = 0; t < targets_.size(); ++t)
      if (Norm(targets_[t]).view() == want.view()) found += push(control, t, weight);
    if (found) return found;
    std::array<char, kNameBuf + 8> sided{};
    for (std::string_view side : {std::string_view("left"), std::string_view("right")}) {
      if (want.len + side.size() >= sided.size()) break;
      std::copy_n(want.buf.data(), want.len, sided.data());
      std::copy(side.begin(), side.end(), sided.data() + want.len);
      const std::string_view s{sided.data(), want.len + side.size()};
      for (std::size_t t = 0; t < targets_.size(); ++t)
        if (Norm(targets_[t]).view() == s) found += push(control, t, weight);
    }
    return found;
  }

  // AU -> targets: its exact FACS name, else (optionally) the ARKit rows.
  int add_au(std::uint16_t control, int au, float weight, bool arkit, MatchKind& kind) noexcept {
    char code[16];
    const int n = au_code(au, code);
    const std::string_view name{code, static_cast<std::size_t>(n)};
    int by_user = 0;
    if (add_user(control, name, weight, by_user)) {
      if (by_user && kind == MatchKind::None) kind = MatchKind::User;
      return by_user;
    }
    if (int f = add_by_name(control, name, weight)) {
      if (kind == MatchKind::None) kind = MatchKind::Exact;
      return f;
    }
    if (!arkit) return 0;
    int found = 0;
    for (std::size_t i = 0; i < kArkit.count; ++i)
      if (kArkit.rows[i].au == au) found += add_by_name(control, kArkit.rows[i].target, weight * kArkit.rows[i].gain);
    if (found && kind == MatchKind::None) kind = MatchKind::Arkit;
    return found;
  }

 private:
  static int au_code(int au, char* out) noexcept {
    out[0] = 'A';
    out[1] = 'U';
    char digits[8];
    int d = 0;
    do {
      digits[d++] = static_cast<char>('0' + au % 10);
      au /= 10;
    } while (au > 0 && d < 7);
    for (int i = 0; i < d; ++i) out[2 + i] = digits[d - 1 - i];
    return 2 + d;
  }

  int push(std::uint16_t control, std::size_t target, float weight) noexcept {
    // Merge duplicates (a composite listing an AU twice, two rows to one shape).
    for (std::uint16_t i = 0; i < count_; ++i)
      if (entries_[i].control == control && entries_[i].target == target) {
        entries_[i].weight += weight;
        return 1;
      }
    if (count_ >= entries_.size()) {
      overflow_ = true;
      return 0;
    }
    entries_[count_++] = RigMapEntry{control, static_cast<std::uint16_t>(target), weight};
    return 1;
  }

  std::span<const std::string_view> targets_;
  std::span<const MappingRow> user_;
  RigMap::Entries& entries_;
  std::uint16_t& count_;
  bool overflow_ = false;
  std::array<bool, kMaxRigMapEntries> used_{};
};

}  // namespace

std::span<const ArkitRule> arkit_table() noexcept { return {kArkit.rows.data(), kArkit.count}; }

std::size_t normalize_target_name(std::string_view name, std::span<char> out) noexcept {
  if (out.empty()) return 0;
  // 0. Only the first 256 bytes count (a longer name is normalised as that prefix, its
  // suffixes ignored): every step below is then bounded, so a hostile 16 MB name costs
  // what a 256-byte one does on every lookup (issue 27 item 11).
  constexpr std::size_t kMaxTargetNameBytes = 256;
  if (name.size() > kMaxTargetNameBytes) name = name.substr(0, kMaxTargetNameBytes);
  // 1. A numeric copy suffix (Blender's "browDown_L.001") is not part of the name.
  if (const auto dot = name.rfind('.'); dot != std::string_view::npos && dot + 1 < name.size() &&
                                        name.find_first_not_of("0123456789", dot + 1) == std::string_view::npos)
    name = name.substr(0, dot);
  // 2. A trailing single-letter side after a separator: "_L", "-R", ".L", " l".
  std::string_view side;
  if (name.size() >= 2) {
    const char sep = name[name.size() - 2];
    const char s = lower(name.back());
    if ((sep == '_' || sep == '-' || sep == '.' || sep == ' ') && (s == 'l' || s == 'r')) {
      side = s == 'l' ? "left" : "right";
      name.remove_suffix(2);
    }
  }
  // 3. Any "prefix." (Maya's "blendShape1.browDown_L").
  if (const auto dot = name.rfind('.'); dot != std::string_view::npos && dot + 1 < name.size())
    name = name.substr(dot + 1);
  std::size_t n = 0;
  const std::size_t cap = out.size() - 1;
  for (char c : name)
    if (c != '_' && c != '-' && c != '.' && c != ' ' && n < cap) out[n++] = lower(c);
  for (char c : side)
    if (n < cap) out[n++] = c;
  out[n] = '\0';
  return n;
}

namespace {

// A refused mapping row, its names quoted by the one rule (mien/text.hpp): a row holding
// a line break or an escape still gives a one-line message. `name` (if any) follows
// `problem`, quoted too. Each quote is cut to fit the message's fixed buffer.
Error row_error(const MappingRow& row, const char* problem, const std::string_view* name) noexcept {
  constexpr std::size_t kQuote = 49, kChars = 40;  // 3 quotes + the fixed text fit Error::message
  char from[kQuote], to[kQuote], named[kQuote];
  quote_into(from, sizeof from, row.from, kChars);
  quote_into(to, sizeof to, row.to, kChars);
  named[0] = '\0';
  if (name) quote_into(named, sizeof named, *name, kChars);
  return make_error(Errc::Invalid, "mapping row %s -> %s: %s%s", from, to, problem, named);
}

}  // namespace

Result<RigMap> RigMap::build(std::span<const std::string_view> controls, std::span<const std::string_view> targets,
                             const RigMapOptions& options) noexcept {
  if (controls.size() > kMaxControls)
    return make_error(Errc::CapacityExceeded, "%zu controls; a RigMap holds at most %zu", controls.size(),
                      kMaxControls);
  if (targets.size() > kMaxRigTargets)
    return make_error(Errc::CapacityExceeded, "rig has %zu targets; a RigMap addresses at most %zu",
                      targets.size(), kMaxRigTargets);
  if (options.user.size() > kMaxRigMapEntries)
    return make_error(Errc::CapacityExceeded, "%zu mapping rows; a RigMap takes at most %zu", options.user.size(),
                      kMaxRigMapEntries);
  RigMap map;
  map.control_count_ = static_cast<std::uint16_t>(controls.size());
  map.target_count_ = static_cast<std::uint16_t>(targets.size());
  Builder b(targets, options.user, map.entries_, map.entry_count_);

  // User rows first: a row naming a target the rig lacks is a data error worth failing on.
  for (const MappingRow& row : options.user) {
    if (!std::isfinite(row.weight))
      return row_error(row, "the weight is not a finite number", nullptr);
    // The target exists if the row would reach it: exactly, or as its _L/_R pair.
    RigMap::Entries probe_entries{};
    std::uint16_t probe_count = 0;
    Builder probe(targets, {}, probe_entries, probe_count);
    if (probe.add_by_name(0, row.to, 1.0f) == 0) {
      return row_error(row, "the rig has no target ", &row.to);
    }
  }

  for (std::size_t ci = 0; ci < controls.size(); ++ci) {
    const auto c = static_cast<std::uint16_t>(ci);
    const std::string_view name = controls[ci];
    MatchKind kind = MatchKind::None;
    int by_user = 0;
    if (b.add_user(c, name, 1.0f, by_user)) {
      if (by_user) kind = MatchKind::User;
    } else {
      if (const auto au = facs::parse_au(name)) {
        b.add_au(c, *au, 1.0f, options.arkit, kind);
      } else if (b.add_by_name(c, name, 1.0f)) {
        kind = MatchKind::Exact;
      } else if (const auto comp = facs::parse_composite(name); comp && options.expand_composites) {
        int found = 0;
        MatchKind sub = MatchKind::None;
        for (int au : facs::composite_aus(*comp)) found += b.add_au(c, au, 1.0f, options.arkit, sub);
        if (found) kind = MatchKind::Composite;
      }
    }
    if (b.overflow())
      return make_error(Errc::CapacityExceeded, "more than %zu control->target pairs", kMaxRigMapEntries);
    map.match_[ci] = kind;
    if (kind == MatchKind::None) map.unmapped_[map.unmapped_count_++] = c;
  }
  // A row whose control the bank lacks (a typo, or a table for another bank) would
  // drive nothing without a word: as a target the rig lacks, it is refused.
  for (std::size_t r = 0; r < options.user.size(); ++r) {
    if (b.used(r)) continue;
    const MappingRow& row = options.user[r];
    return row_error(row, "the bank has no control ", &row.from);
  }

  for (std::size_t t = 0; t < targets.size(); ++t) {
    bool driven = false;
    for (std::uint16_t i = 0; i < map.entry_count_ && !driven; ++i) driven = map.entries_[i].target == t;
    if (!driven) map.undriven_[map.undriven_count_++] = static_cast<std::uint16_t>(t);
  }
  // Sort by target so apply() writes each target's sum in one run.
  std::sort(map.entries_.begin(), map.entries_.begin() + map.entry_count_,
            [](const RigMapEntry& x, const RigMapEntry& y) {
              return x.target != y.target ? x.target < y.target : x.control < y.control;
            });
  return map;
}

Result<RigMap> RigMap::build(const Bank& bank, std::span<const std::string_view> targets,
                             const RigMapOptions& options) noexcept {
  std::array<std::string_view, kMaxControls> names{};
  const std::size_t n = std::min(bank.control_count(), kMaxControls);
  for (std::size_t i = 0; i < n; ++i) names[i] = bank.control(i);
  return build(std::span<const std::string_view>(names.data(), n), targets, options);
}

void RigMap::apply(std::span<const float> control_weights, std::span<float> target_weights) const noexcept {
  if (control_weights.size() < control_count_ || target_weights.size() < target_count_) return;
  std::fill_n(target_weights.begin(), target_count_, 0.0f);
  for (std::uint16_t i = 0; i < entry_count_; ++i) {
    const RigMapEntry& e = entries_[i];
    target_weights[e.target] += e.weight * control_weights[e.control];
  }
  for (std::uint16_t t = 0; t < target_count_; ++t) {
    const float v = target_weights[t];
    target_weights[t] = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // NaN -> 0
  }
}

}  // namespace mien
