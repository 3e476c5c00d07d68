// bml.cpp — the BML 1.0 parser (tinyxml2) and the faceLexeme lexicon (see bml.hpp).
//
// What BML 1.0 says and this file follows (BML 1.0 Standard, bml-initiative.org;
// mindmakers.org/projects/bml-1-0/wiki): a <bml> block has a required id and holds
// behaviours; face behaviours (faceLexeme, faceFacs) have the sync points start,
// attackPeak (the expression reaches its full amount), relax (it starts to decay)
// and end; a sync point's value is either a time in seconds from the block's start
// or a reference "behaviourId:syncId" (optionally "blockId:behaviourId:syncId")
// plus or minus an offset in seconds. The lexemes are the standard's 17
// (data/lexemes.tsv). BML 1.0's reference parser (saiba.bml.core in the ASAP/Elckerlyc
// realizer, by the standard's editors) gives the attribute details followed here:
// faceLexeme and faceFacs amount default 0.5, faceFacs side LEFT|RIGHT|BOTH default
// BOTH and au a required integer, faceFacs also in the core-extensions namespace.
// Where the standard leaves a value to the realizer (missing sync points), the choice
// made here is documented next to it and in README.md ("BML").
#include "bml.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "mien/text.hpp"
#include "mien_eca/lexemes_tsv.hpp"

namespace mien::eca {
namespace {

// ---- small text helpers -------------------------------------------------------------

// A user's text quoted for a one-line message: control characters become '?', long
// text is cut.
std::string quote(std::string_view s) {
  std::string out = "'";
  std::size_t n = 0;
  for (char ch : s) {
    if (++n > 48) {
      out += "...";
      break;
    }
    const auto c = static_cast<unsigned char>(ch);
    out += (c < 0x20 || c == 0x7f) ? '?' : ch;
  }
  return out + "'";
}

std::string one_line(std::string_view s) {
  std::string out;
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    out += (c < 0x20 || c == 0x7f) ? ' ' : ch;
  }
  return out;
}

std::string seconds(float v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(v));
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s + " s";
}

// A whole-string decimal number (no sign handling beyond what from_chars accepts).
std::optional<float> number(std::string_view s) {
  s = trim(s);
  if (s.empty() || s.front() == '+') return std::nullopt;
  float v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

bool upper_name(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'A' && c <= 'Z') || c == '_')) return false;
  return true;
}

}  // namespace

BmlError::BmlError(const std::string& file_, int line_, const std::string& message_)
    : std::runtime_error(file_ + ":" + std::to_string(line_) + ": " + message_),
      file(file_),
      line(line_),
      message(message_) {}

std::string_view name_of(Side s) {
  switch (s) {
    case Side::Left: return "LEFT";
    case Side::Right: return "RIGHT";
    case Side::Both: break;
  }
  return "BOTH";
}

// ---- the lexicon ----------------------------------------------------------------------

std::vector<Lexeme> parse_lexicon(std::string_view text, const std::string& source) {
  std::vector<Lexeme> out;
  std::set<std::tuple<std::string, int, int>> seen;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty() || trim(line).front() == '#') continue;
    std::vector<std::string_view> f;
    std::size_t at = 0;
    while (f.size() < 4) {
      const std::size_t tab = line.find('\t', at);
      if (tab == std::string_view::npos) break;
      f.push_back(line.substr(at, tab - at));
      at = tab + 1;
    }
    f.push_back(line.substr(at));
    auto fail = [&](const std::string& m) { throw BmlError(source, line_no, m); };
    if (f.size() != 5 || trim(f[4]).empty())
      fail("a row is LEXEME<tab>AU<tab>SIDE<tab>WEIGHT<tab>REASON, got " + std::to_string(f.size()) + " fields");
    const std::string_view name = trim(f[0]);
    if (!upper_name(name)) fail("lexeme " + quote(name) + " is not an upper-case name");
    int au = 0;
    const std::string_view au_text = trim(f[1]);
    const auto [p, ec] = std::from_chars(au_text.data(), au_text.data() + au_text.size(), au);
    if (ec != std::errc() || p != au_text.data() + au_text.size() || au < 1 || au > 99)
      fail("AU must be an integer in 1..99, got " + quote(au_text));
    const std::string_view side_text = trim(f[2]);
    Side side = Side::Both;
    if (side_text == "LEFT") side = Side::Left;
    else if (side_text == "RIGHT") side = Side::Right;
    else if (side_text != "BOTH") fail("side must be BOTH, LEFT or RIGHT, got " + quote(side_text));
    const auto w = number(f[3]);
    if (!w || !(*w > 0.0f && *w <= 1.0f)) fail("weight must be a number in (0, 1], got " + quote(trim(f[3])));
    if (!seen.insert({std::string(name), au, static_cast<int>(side)}).second)
      fail(std::string(name) + " lists AU" + std::to_string(au) + " " + std::string(name_of(side)) + " twice");
    auto it = std::find_if(out.begin(), out.end(), [&](const Lexeme& l) { return l.name == name; });
    if (it == out.end()) {
      out.push_back({std::string(name), {}});
      it = out.end() - 1;
    }
    it->aus.push_back({au, side, *w, std::string(trim(f[4]))});
  }
  if (out.empty()) throw BmlError(source, line_no, "the lexicon has no rows");
  return out;
}

const std::vector<Lexeme>& lexicon() {
  static const std::vector<Lexeme> table = parse_lexicon(data::kLexemesTsv, "lexemes.tsv");
  return table;
}

const Lexeme* find_lexeme(std::string_view name) {
  for (const Lexeme& l : lexicon())
    if (iequals(l.name, name)) return &l;
  return nullptr;
}

float BmlBlock::duration() const {
  float d = 0;
  for (const FaceBehaviour& b : behaviours) d = std::max(d, b.times.end);
  return d;
}

// ---- BML blocks -------------------------------------------------------------------------

namespace {

enum SyncId : int { kStart = 0, kAttackPeak = 1, kRelax = 2, kEnd = 3 };
constexpr std::array<std::string_view, 4> kSyncNames = {"start", "attackPeak", "relax", "end"};
constexpr std::size_t kMaxBehaviours = 1000;  // per block: a bound for hostile input

// Default timing of a face behaviour whose sync points are not all given (seconds).
constexpr float kDefaultDuration = 2.0f;  // end = start + 2 s
constexpr float kDefaultAttack = 0.3f;    // attackPeak = start + 0.3 s
constexpr float kDefaultDecay = 0.4f;     // relax = end - 0.4 s

// One sync point's value as written.
struct SyncExpr {
  bool given = false;
  bool is_ref = false;
  float value = 0;        // absolute seconds (not a ref)
  std::string ref_id;     // behaviour referred to
  int ref_sync = kStart;
  float offset = 0;       // added to the referred time
};

struct Pending {
  FaceBehaviour b;
  std::array<SyncExpr, 4> sync;
};

const char* supported_behaviours() { return "supported: <faceLexeme>, <faceFacs>, <mien:emotion>"; }

class BlockParser {
 public:
  BlockParser(const std::string& source, const tinyxml2::XMLElement& bml) : source_(source), bml_(bml) {}

  BmlBlock parse() {
    BmlBlock block;
    block.line = bml_.GetLineNum();
    check_namespace_of_bml();
    const char* id = bml_.Attribute("id");
    if (!id) fail(bml_, "<bml> has no id (BML 1.0 requires one)");
    block.id = trim(id);
    check_id(bml_, block.id, "<bml> id");
    block_id_ = block.id;
    for (const tinyxml2::XMLAttribute* a = bml_.FirstAttribute(); a; a = a->Next()) {
      const std::string_view n = a->Name();
      if (n == "id" || n == "characterId" || extension_attribute(n)) continue;
      if (n == "composition") {
        const std::string_view v = trim(a->Value());
        if (v != "MERGE" && v != "APPEND" && v != "REPLACE")
          fail(bml_, "composition must be MERGE, APPEND or REPLACE, got " + quote(v));
        continue;
      }
      fail(bml_, "unknown attribute " + quote(n) + " on <bml> (known: id, characterId, composition)");
    }
    for (const tinyxml2::XMLNode* n = bml_.FirstChild(); n; n = n->NextSibling()) {
      if (const tinyxml2::XMLText* t = n->ToText()) {
        if (!trim(t->Value()).empty()) fail(*n, "text " + quote(trim(t->Value())) + " in <bml>; " + supported_behaviours());
        continue;
      }
      const tinyxml2::XMLElement* e = n->ToElement();
      if (!e) continue;  // comments, processing instructions
      if (pending_.size() >= kMaxBehaviours)
        fail(*e, "more than " + std::to_string(kMaxBehaviours) + " behaviours in one block");
      pending_.push_back(behaviour(*e));
    }
    resolve();
    for (Pending& p : pending_) block.behaviours.push_back(std::move(p.b));
    return block;
  }

 private:
  [[noreturn]] void fail(const tinyxml2::XMLNode& at, const std::string& m) const {
    throw BmlError(source_, std::max(1, at.GetLineNum()), m);
  }
  [[noreturn]] void fail(int line, const std::string& m) const { throw BmlError(source_, std::max(1, line), m); }

  static bool extension_attribute(std::string_view n) {
    return n == "xmlns" || n.find(':') != std::string_view::npos;  // xmlns:p and p:attr
  }

  void check_id(const tinyxml2::XMLNode& at, std::string_view id, const std::string& what) const {
    if (id.empty()) fail(at, what + " is empty");
    for (char c : id)
      if (c == ':' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '+')
        fail(at, what + " " + quote(id) + " may not contain ':', '+' or spaces");
  }

  void check_namespace_of_bml() const {
    const char* ns = bml_.Attribute("xmlns");
    if (ns && trim(ns) != kBmlNamespace)
      fail(bml_, "<bml> is in namespace " + quote(ns) + ", not BML 1.0's '" + std::string(kBmlNamespace) + "'");
  }

  // The namespace URI bound to `prefix` on `e` or on the <bml> element, or null.
  const char* namespace_of(const tinyxml2::XMLElement& e, std::string_view prefix) const {
    const std::string attr = prefix.empty() ? std::string("xmlns") : "xmlns:" + std::string(prefix);
    if (const char* v = e.Attribute(attr.c_str())) return v;
    if (const char* v = bml_.Attribute(attr.c_str())) return v;
    return nullptr;
  }

  Pending behaviour(const tinyxml2::XMLElement& e) {
    const std::string_view full = e.Name();
    const std::size_t colon = full.find(':');
    const std::string_view prefix = colon == std::string_view::npos ? std::string_view() : full.substr(0, colon);
    const std::string_view local = colon == std::string_view::npos ? full : full.substr(colon + 1);
    Pending p;
    p.b.line = e.GetLineNum();
    if (prefix.empty()) {
      const char* ns = e.Attribute("xmlns");
      const bool core_ext = ns && trim(ns) == kBmlCoreExtensionsNamespace;
      if (ns && trim(ns) != kBmlNamespace && !(core_ext && local == "faceFacs"))
        fail(e, "unknown element <" + one_line(full) + "> in namespace " + quote(ns) + "; " + supported_behaviours());
      if (local == "faceLexeme") p.b.kind = BehaviourKind::Lexeme;
      else if (local == "faceFacs") p.b.kind = BehaviourKind::Facs;
      else
        fail(e, "unsupported BML behaviour <" + one_line(full) + ">; " + supported_behaviours());
    } else {
      const char* ns = namespace_of(e, prefix);
      if (!ns)
        fail(e, "the prefix of <" + one_line(full) + "> is not bound to a namespace (xmlns:" + one_line(prefix) +
                    "=\"" + std::string(kMienBmlNamespace) + "\" for mien's extensions)");
      if (trim(ns) == kBmlCoreExtensionsNamespace && local == "faceFacs") {
        p.b.kind = BehaviourKind::Facs;  // <ext:faceFacs xmlns:ext="...coreextensions-1.0">
      } else {
        if (trim(ns) != kMienBmlNamespace)
          fail(e, "unknown element <" + one_line(full) + "> in namespace " + quote(ns) + "; " + supported_behaviours());
        if (local != "emotion")
          fail(e, "unknown mien extension <" + one_line(full) + ">; " + supported_behaviours());
        p.b.kind = BehaviourKind::Emotion;
      }
    }
    const char* tag = p.b.kind == BehaviourKind::Lexeme ? "<faceLexeme>"
                      : p.b.kind == BehaviourKind::Facs ? "<faceFacs>"
                                                        : "<mien:emotion>";
    for (const tinyxml2::XMLNode* c = e.FirstChild(); c; c = c->NextSibling())
      if (c->ToElement()) fail(*c, std::string(tag) + " has a child element <" + one_line(c->Value()) + ">; face behaviours have none");

    std::optional<float> amount, intensity;
    bool have_lexeme = false, have_au = false, have_emotion = false;
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      const std::string_view n = a->Name();
      const std::string_view v = a->Value();
      if (extension_attribute(n)) continue;
      if (n == "id") {
        p.b.id = trim(v);
        check_id(e, p.b.id, std::string(tag) + " id");
        if (!ids_.insert(p.b.id).second) fail(e, "a second behaviour with id " + quote(p.b.id) + " in block " + quote(block_id_));
        continue;
      }
      bool sync = false;
      for (int s = 0; s < 4; ++s)
        if (n == kSyncNames[s]) {
          p.sync[s] = sync_expr(e, n, v);
          sync = true;
        }
      if (sync) continue;
      if (n == "amount") {
        amount = unit(e, "amount", v);
      } else if (p.b.kind == BehaviourKind::Lexeme && n == "lexeme") {
        const Lexeme* l = find_lexeme(trim(v));
        if (!l) fail(e, "unknown lexeme " + quote(trim(v)) + " (BML 1.0 lexemes: " + lexeme_list() + ")");
        p.b.lexeme = l->name;
        have_lexeme = true;
      } else if (p.b.kind == BehaviourKind::Facs && n == "au") {
        const std::string_view t = trim(v);
        int au = 0;
        const auto [q, ec] = std::from_chars(t.data(), t.data() + t.size(), au);
        if (t.empty() || ec != std::errc() || q != t.data() + t.size() || au < 1 || au > 99)
          fail(e, "au must be an integer in 1..99, got " + quote(t));
        p.b.au = au;
        have_au = true;
      } else if (p.b.kind == BehaviourKind::Facs && n == "side") {
        const std::string_view t = trim(v);
        if (t == "LEFT") p.b.side = Side::Left;
        else if (t == "RIGHT") p.b.side = Side::Right;
        else if (t == "BOTH") p.b.side = Side::Both;
        else fail(e, "side must be LEFT, RIGHT or BOTH, got " + quote(t));
      } else if (p.b.kind == BehaviourKind::Emotion && n == "emotion") {
        const auto em = parse_emotion(trim(v));
        if (!em || *em == Emotion::Neutral)
          fail(e, "unknown emotion " + quote(trim(v)) + " (happiness, sadness, anger, fear, surprise, disgust)");
        p.b.emotion = *em;
        have_emotion = true;
      } else if (p.b.kind == BehaviourKind::Emotion && n == "intensity") {
        intensity = unit(e, "intensity", v);
      } else if (p.b.kind == BehaviourKind::Emotion && n == "mode") {
        const std::string_view t = trim(v);
        if (iequals(t, "express")) p.b.mode = EmotionMode::Express;
        else if (iequals(t, "blend")) p.b.mode = EmotionMode::Blend;
        else fail(e, "mode must be express or blend, got " + quote(t));
      } else {
        const char* known = p.b.kind == BehaviourKind::Lexeme ? "id, lexeme, amount, start, attackPeak, relax, end"
                            : p.b.kind == BehaviourKind::Facs ? "id, au, side, amount, start, attackPeak, relax, end"
                                                              : "id, emotion, intensity (or amount), mode, start, attackPeak, relax, end";
        fail(e, "unknown attribute " + quote(n) + " on " + tag + " (known: " + known + ")");
      }
    }
    if (p.b.kind == BehaviourKind::Lexeme && !have_lexeme) fail(e, "<faceLexeme> has no lexeme");
    if (p.b.kind == BehaviourKind::Facs && !have_au) fail(e, "<faceFacs> has no au");
    if (p.b.kind == BehaviourKind::Emotion && !have_emotion) fail(e, "<mien:emotion> has no emotion");
    if (amount && intensity) fail(e, "<mien:emotion> has both intensity and amount; give one");
    // BML 1.0's reference parser (saiba.bml.core FaceLexemeBehaviour/FaceFacsBehaviour)
    // defaults amount to 0.5; mien:emotion's intensity defaults to 1 (full emotion).
    const float fallback = p.b.kind == BehaviourKind::Emotion ? 1.0f : 0.5f;
    p.b.amount = intensity ? *intensity : amount ? *amount : fallback;
    return p;
  }

  static std::string lexeme_list() {
    std::string s;
    for (const Lexeme& l : lexicon()) s += (s.empty() ? "" : ", ") + l.name;
    return s;
  }

  float unit(const tinyxml2::XMLElement& e, const char* what, std::string_view v) const {
    const auto x = number(v);
    if (!x || *x < 0.0f || *x > 1.0f) fail(e, std::string(what) + " must be a number in [0, 1], got " + quote(trim(v)));
    return *x;
  }

  float time_value(const tinyxml2::XMLElement& e, std::string_view what, std::string_view text, std::string_view v,
                   bool offset) const {
    const auto x = number(v);
    if (!x)
      fail(e, std::string(what) + " must be seconds or a sync reference like f1:relax+0.5, got " + quote(text));
    if (*x < 0.0f)
      fail(e, std::string(what) + " " + quote(text) + (offset ? ": give a negative offset as id:sync-0.5" : " is before the block's start"));
    if (*x > kMaxBmlTime) fail(e, std::string(what) + " " + quote(text) + " is more than an hour");
    return *x;
  }

  SyncExpr sync_expr(const tinyxml2::XMLElement& e, std::string_view what, std::string_view raw) const {
    SyncExpr s;
    s.given = true;
    const std::string_view text = trim(raw);
    if (text.find(':') == std::string_view::npos) {
      s.value = time_value(e, what, text, text, false);
      return s;
    }
    // [blockId:]behaviourId:syncId[(+|-)offset]
    std::vector<std::string_view> parts;
    std::size_t at = 0;
    for (;;) {
      const std::size_t c = text.find(':', at);
      parts.push_back(trim(text.substr(at, c == std::string_view::npos ? std::string_view::npos : c - at)));
      if (c == std::string_view::npos) break;
      at = c + 1;
    }
    if (parts.size() > 3)
      fail(e, std::string(what) + " " + quote(text) + " is not a sync reference (behaviourId:syncId[+/-seconds])");
    for (std::string_view p : parts)
      if (p.empty()) fail(e, std::string(what) + " " + quote(text) + " has an empty part");
    if (parts.size() == 3 && parts[0] != block_id_)
      fail(e, std::string(what) + " " + quote(text) + " refers to block " + quote(parts[0]) +
                  "; only references within the block (" + quote(block_id_) + ") are supported");
    s.is_ref = true;
    s.ref_id = parts[parts.size() - 2];
    std::string_view last = parts.back();
    std::size_t k = 0;
    while (k < last.size() && ((last[k] >= 'a' && last[k] <= 'z') || (last[k] >= 'A' && last[k] <= 'Z'))) ++k;
    const std::string_view sync_name = last.substr(0, k);
    const std::string_view rest = trim(last.substr(k));
    s.ref_sync = -1;
    for (int i = 0; i < 4; ++i)
      if (sync_name == kSyncNames[i]) s.ref_sync = i;
    if (s.ref_sync < 0)
      fail(e, std::string(what) + " " + quote(text) + " names sync point " + quote(sync_name) +
                  "; face behaviours have start, attackPeak, relax, end");
    if (!rest.empty()) {
      if (rest.front() != '+' && rest.front() != '-')
        fail(e, std::string(what) + " " + quote(text) + ": after the sync point comes +seconds or -seconds");
      const float off = time_value(e, what, text, rest.substr(1), true);
      s.offset = rest.front() == '-' ? -off : off;
    }
    return s;
  }

  // ---- resolution ----------------------------------------------------------------------

  enum class State : std::uint8_t { Open, Visiting, Done };
  enum class Outcome { Ok, Cycle };

  void resolve() {
    index_.clear();
    for (std::size_t i = 0; i < pending_.size(); ++i)
      if (!pending_[i].b.id.empty()) index_[pending_[i].b.id] = i;
    for (const Pending& p : pending_)
      for (int s = 0; s < 4; ++s)
        if (p.sync[s].is_ref && !index_.count(p.sync[s].ref_id))
          fail(p.b.line, std::string(kSyncNames[s]) + " refers to " + quote(p.sync[s].ref_id) +
                             ", which is no behaviour of block " + quote(block_id_));
    state_.assign(pending_.size() * 4, State::Open);
    value_.assign(pending_.size() * 4, 0.0f);
    for (std::size_t i = 0; i < pending_.size(); ++i)
      for (int s = 0; s < 4; ++s)
        if (node(i, s) == Outcome::Cycle) {
          const Pending& at = pending_[cycle_at_ / 4];
          fail(at.b.line, "sync references form a cycle through " +
                              (at.b.id.empty() ? std::string("this behaviour's ") : quote(at.b.id) + ":") +
                              std::string(kSyncNames[cycle_at_ % 4]));
        }
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      FaceBehaviour& b = pending_[i].b;
      const float st = value_[i * 4 + kStart], ap = value_[i * 4 + kAttackPeak], rl = value_[i * 4 + kRelax],
                  en = value_[i * 4 + kEnd];
      constexpr float eps = 1e-4f;
      auto order = [&](float later, float earlier, int l, int e) {
        if (later + eps < earlier)
          fail(b.line, std::string(kSyncNames[l]) + " (" + seconds(later) + ") is before " +
                           std::string(kSyncNames[e]) + " (" + seconds(earlier) + ")");
      };
      order(en, st, kEnd, kStart);
      order(ap, st, kAttackPeak, kStart);
      order(rl, ap, kRelax, kAttackPeak);
      order(en, rl, kEnd, kRelax);
      b.times.start = st;
      b.times.attack_peak = std::max(ap, st);
      b.times.relax = std::max(rl, b.times.attack_peak);
      b.times.end = std::max(en, b.times.relax);
    }
  }

  // Resolves node (behaviour i, sync s) into value_. Cycle: a node on the current path
  // was reached again (cycle_at_ says which); states on the path are reopened so a
  // default can fall back to another rule.
  Outcome node(std::size_t i, int s) {
    const std::size_t n = i * 4 + static_cast<std::size_t>(s);
    if (state_[n] == State::Done) return Outcome::Ok;
    if (state_[n] == State::Visiting) {
      cycle_at_ = n;
      return Outcome::Cycle;
    }
    if (++steps_ > 2'000'000) fail(pending_[i].b.line, "sync references are too entangled to resolve");
    state_[n] = State::Visiting;
    std::optional<float> v;
    const Outcome o = compute(i, s, v);
    if (o == Outcome::Cycle) {
      state_[n] = State::Open;
      return o;
    }
    if (*v < -1e-4f)
      fail(pending_[i].b.line, std::string(kSyncNames[s]) + " resolves to " + seconds(*v) + ", before the block's start");
    if (*v > kMaxBmlTime) fail(pending_[i].b.line, std::string(kSyncNames[s]) + " resolves to more than an hour");
    value_[n] = std::max(0.0f, *v);
    state_[n] = State::Done;
    return Outcome::Ok;
  }

  Outcome get(std::size_t i, int s, float& out) {
    const Outcome o = node(i, s);
    if (o == Outcome::Ok) out = value_[i * 4 + static_cast<std::size_t>(s)];
    return o;
  }

  // The defaults (README.md, "BML"): start 0 (or attackPeak - 0.3 s when only attackPeak
  // is given); end start + 2 s (or relax + 0.4 s when relax is given, and never before
  // attackPeak + 0.4 s); attackPeak start + 0.3 s and relax end - 0.4 s, each at most
  // half the behaviour's length and kept in order with a given neighbour.
  Outcome compute(std::size_t i, int s, std::optional<float>& v) {
    const Pending& p = pending_[i];
    const SyncExpr& x = p.sync[s];
    if (x.given) {
      if (!x.is_ref) {
        v = x.value;
        return Outcome::Ok;
      }
      float t = 0;
      if (get(index_.at(x.ref_id), x.ref_sync, t) == Outcome::Cycle) return Outcome::Cycle;
      v = t + x.offset;
      return Outcome::Ok;
    }
    const bool ap_given = p.sync[kAttackPeak].given, rl_given = p.sync[kRelax].given;
    float st = 0, en = 0, ap = 0, rl = 0;
    switch (s) {
      case kStart:
        if (ap_given) {
          if (get(i, kAttackPeak, ap) == Outcome::Ok) {
            v = std::max(0.0f, ap - kDefaultAttack);
            return Outcome::Ok;
          }
        }
        v = 0.0f;
        return Outcome::Ok;
      case kEnd:
        if (rl_given && get(i, kRelax, rl) == Outcome::Ok) {
          v = rl + kDefaultDecay;
          return Outcome::Ok;
        }
        if (get(i, kStart, st) == Outcome::Cycle) return Outcome::Cycle;
        v = st + kDefaultDuration;
        if (ap_given && get(i, kAttackPeak, ap) == Outcome::Ok) v = std::max(*v, ap + kDefaultDecay);
        return Outcome::Ok;
      case kAttackPeak:
        if (get(i, kStart, st) == Outcome::Cycle || get(i, kEnd, en) == Outcome::Cycle) return Outcome::Cycle;
        v = st + std::min(kDefaultAttack, 0.5f * std::max(0.0f, en - st));
        if (rl_given) {
          if (get(i, kRelax, rl) == Outcome::Cycle) return Outcome::Cycle;
          v = std::max(st, std::min(*v, rl));
        }
        return Outcome::Ok;
      case kRelax:
      default:
        if (get(i, kStart, st) == Outcome::Cycle || get(i, kEnd, en) == Outcome::Cycle) return Outcome::Cycle;
        v = en - std::min(kDefaultDecay, 0.5f * std::max(0.0f, en - st));
        if (ap_given) {
          if (get(i, kAttackPeak, ap) == Outcome::Cycle) return Outcome::Cycle;
          v = std::min(en, std::max(*v, ap));
        }
        return Outcome::Ok;
    }
  }

  const std::string& source_;
  const tinyxml2::XMLElement& bml_;
  std::string block_id_;
  std::vector<Pending> pending_;
  std::set<std::string, std::less<>> ids_;
  std::map<std::string, std::size_t, std::less<>> index_;
  std::vector<State> state_;
  std::vector<float> value_;
  std::size_t cycle_at_ = 0;
  std::size_t steps_ = 0;
};

std::string xml_problem(const tinyxml2::XMLDocument& doc) {
  using tinyxml2::XMLError;
  switch (doc.ErrorID()) {
    case XMLError::XML_ERROR_EMPTY_DOCUMENT: return "the document is empty (expected <bml> blocks)";
    case XMLError::XML_ERROR_MISMATCHED_ELEMENT: return "bad XML: this element is not closed by its own closing tag";
    case XMLError::XML_ERROR_PARSING_ELEMENT: return "bad XML: malformed or unclosed element";
    case XMLError::XML_ERROR_PARSING_ATTRIBUTE: return "bad XML: malformed or repeated attribute";
    case XMLError::XML_ERROR_PARSING_TEXT: return "bad XML: malformed text (a stray '<' or '&'?)";
    case XMLError::XML_ERROR_PARSING_CDATA: return "bad XML: malformed CDATA section";
    case XMLError::XML_ERROR_PARSING_COMMENT: return "bad XML: malformed comment";
    case XMLError::XML_ERROR_PARSING_DECLARATION: return "bad XML: malformed declaration";
    case XMLError::XML_ERROR_PARSING_UNKNOWN: return "bad XML: malformed markup";
    case XMLError::XML_ELEMENT_DEPTH_EXCEEDED: return "bad XML: elements nested too deeply";
    default: break;
  }
  return "bad XML: " + one_line(doc.ErrorName());
}

}  // namespace

std::vector<BmlBlock> parse_bml(std::string_view text, const std::string& source) {
  tinyxml2::XMLDocument doc;
  doc.Parse(text.empty() ? "" : text.data(), text.size());
  if (doc.Error()) throw BmlError(source, std::max(1, doc.ErrorLineNum()), xml_problem(doc));
  std::vector<BmlBlock> out;
  std::set<std::string, std::less<>> block_ids;
  for (const tinyxml2::XMLNode* n = doc.FirstChild(); n; n = n->NextSibling()) {
    if (const tinyxml2::XMLText* t = n->ToText()) {
      if (!trim(t->Value()).empty())
        throw BmlError(source, std::max(1, n->GetLineNum()), "text " + quote(trim(t->Value())) + " outside a <bml> block");
      continue;
    }
    const tinyxml2::XMLElement* e = n->ToElement();
    if (!e) continue;  // the XML declaration, comments
    if (std::string_view(e->Name()) != "bml")
      throw BmlError(source, std::max(1, e->GetLineNum()),
                     "unknown element <" + one_line(e->Name()) + "> at the top level (expected <bml> blocks)");
    BmlBlock block = BlockParser(source, *e).parse();
    if (!block_ids.insert(block.id).second)
      throw BmlError(source, std::max(1, e->GetLineNum()), "a second <bml> block with id " + quote(block.id));
    out.push_back(std::move(block));
  }
  if (out.empty()) throw BmlError(source, 1, "no <bml> block");
  return out;
}

}  // namespace mien::eca
