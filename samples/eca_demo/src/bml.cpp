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

#include "mien/liveliness.hpp"
#include "mien/text.hpp"
#include "mien/tools/quoted.hpp"
#include "speech.hpp"
#include "mien_eca/lexemes_tsv.hpp"

namespace mien::eca {
namespace {

// ---- small text helpers -------------------------------------------------------------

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
    if (!upper_name(name)) fail("lexeme " + quoted(name) + " is not an upper-case name");
    int au = 0;
    const std::string_view au_text = trim(f[1]);
    const auto [p, ec] = std::from_chars(au_text.data(), au_text.data() + au_text.size(), au);
    if (ec != std::errc() || p != au_text.data() + au_text.size() || au < 1 || au > 99)
      fail("AU must be an integer in 1..99, got " + quoted(au_text));
    const std::string_view side_text = trim(f[2]);
    Side side = Side::Both;
    if (side_text == "LEFT") side = Side::Left;
    else if (side_text == "RIGHT") side = Side::Right;
    else if (side_text != "BOTH") fail("side must be BOTH, LEFT or RIGHT, got " + quoted(side_text));
    const auto w = number(f[3]);
    if (!w || !(*w > 0.0f && *w <= 1.0f)) fail("weight must be a number in (0, 1], got " + quoted(trim(f[3])));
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

std::string_view name_of(HeadLexeme h) {
  switch (h) {
    case HeadLexeme::Shake: return "SHAKE";
    case HeadLexeme::TiltLeft: return "TILT_LEFT";
    case HeadLexeme::TiltRight: return "TILT_RIGHT";
    case HeadLexeme::Nod: break;
  }
  return "NOD";
}

std::string name_for_message(std::string_view name) {
  for (char c : name)
    if (c <= ' ' || c > '~') return quoted(name);
  return name.empty() ? quoted(name) : std::string(name);
}

std::string BmlWarning::text() const {
  std::string s = file + ":" + std::to_string(line) + ": ";
  if (!element.empty()) s += "<" + element + "> ";
  return s + message;
}

const BmlScene::Target* BmlScene::find(std::string_view name) const {
  for (const Target& t : targets)
    if (iequals(t.name, trim(name))) return &t;
  return nullptr;
}

// ---- BML blocks -------------------------------------------------------------------------

namespace {

enum SyncId : int { kStart = 0, kAttackPeak = 1, kRelax = 2, kEnd = 3 };
constexpr std::array<std::string_view, 4> kSyncNames = {"start", "attackPeak", "relax", "end"};
constexpr std::size_t kMaxSpeechBytes = 2000;  // per <speech>: ~150 s at the speaking rate
constexpr std::size_t kMaxSpeechMarks = 200;   // per <speech>

// A behaviour is skipped: thrown inside the behaviour's parsing, caught by the block.
struct Skip {
  int line;
  std::string message;
};
// A parsed behaviour is dropped while its sync points are resolved.
struct Drop {
  std::size_t behaviour;
  std::string message;
};

// Default timing of a behaviour whose sync points are not all given (seconds):
// end = start + duration, attackPeak = start + attack, relax = end - decay.
struct Timing {
  float duration, attack, decay;
  float attack_share = 0.5f, decay_share = 0.5f;  // at most these shares of a short behaviour
};

Timing default_timing(const FaceBehaviour& b, float speech_seconds) {
  switch (b.kind) {
    case BehaviourKind::Gaze: return {2.0f, 0.3f, 0.3f};
    case BehaviourKind::Head:
      // mien's choice: 0.4 s per nod or shake, 0.15 s into and out of the stroke.
      return {0.3f + 0.4f * std::max(1.0f, std::round(b.repetition)), 0.15f, 0.15f};
    case BehaviourKind::Blink: {
      // The runtime's own blink (mien/liveliness.hpp BlinkStatistics): close, closed, open.
      const BlinkStatistics s{};
      const float moving = s.close_seconds + s.open_seconds;
      return {s.close_seconds + s.closed_seconds + s.open_seconds, s.close_seconds, s.open_seconds,
              s.close_seconds / moving, s.open_seconds / moving};
    }
    case BehaviourKind::Speech: return {speech_seconds, 0.0f, 0.0f};
    default: return {2.0f, 0.3f, 0.4f};  // face behaviours (README.md, "BML")
  }
}

// The sync point a name refers to on a behaviour of `kind` (-1: none). BML 1.0 names
// them per behaviour type; SmartBody's older names (ready, stroke) are read on faces too.
int slot_of(BehaviourKind kind, std::string_view n) {
  if (n == "start") return kStart;
  if (n == "end") return kEnd;
  switch (kind) {
    case BehaviourKind::Speech:
    case BehaviourKind::Blink: return -1;
    case BehaviourKind::Gaze:
      if (n == "ready") return kAttackPeak;
      if (n == "relax") return kRelax;
      return -1;
    case BehaviourKind::Head:
      if (n == "ready" || n == "strokeStart" || n == "stroke") return kAttackPeak;
      if (n == "strokeEnd" || n == "relax") return kRelax;
      return -1;
    default:
      if (n == "attackPeak" || n == "ready" || n == "stroke" || n == "strokeStart") return kAttackPeak;
      if (n == "relax" || n == "strokeEnd") return kRelax;
      return -1;
  }
}

const char* sync_names_of(BehaviourKind kind) {
  switch (kind) {
    case BehaviourKind::Speech: return "start, end and its <sync> marks";
    case BehaviourKind::Blink: return "start, end";
    case BehaviourKind::Gaze: return "start, ready, relax, end";
    case BehaviourKind::Head: return "start, ready, strokeStart, stroke, strokeEnd, relax, end";
    default: return "start, attackPeak, relax, end";
  }
}

// Attributes BML 1.0 (or SmartBody, Greta) defines that mien reads but does not act on.
bool read_not_acted_on(BehaviourKind kind, std::string_view n) {
  if (n == "priority") return true;
  switch (kind) {
    case BehaviourKind::Gaze: return n == "influence" || n == "dynamic";
    case BehaviourKind::Speech:
      return n == "type" || n == "ref" || n == "voice" || n == "language" || n == "text" || n == "xmlns";
    case BehaviourKind::Head: return n == "velocity";
    default: return false;
  }
}

// One sync point's value as written.
struct SyncExpr {
  bool given = false;
  bool is_ref = false;
  float value = 0;        // absolute seconds (not a ref)
  std::string ref_id;     // behaviour referred to
  std::string ref_name;   // its sync point, as written
  std::size_t ref_node = 0;  // resolved: the node referred to
  float offset = 0;       // added to the referred time
  std::string text;       // as written, for messages
  std::string attribute;  // the attribute it was given in ("ready", "start", ...)
};

struct Pending {
  FaceBehaviour b;
  std::array<SyncExpr, 4> sync;
  std::vector<float> mark_offsets;  // speech: each mark's time from the speech's start
  float speech_seconds = 0;
  bool dropped = false;
};

struct SyncAttr {
  int slot;
  std::string_view name;
};

class BlockParser {
 public:
  BlockParser(const std::string& source, const tinyxml2::XMLElement& bml, const BmlOptions& options, std::size_t index)
      : source_(source), bml_(bml), options_(options), index_in_doc_(index) {}

  BmlBlock parse() {
    BmlBlock block;
    block.line = bml_.GetLineNum();
    const char* ns = bml_.Attribute("xmlns");
    if (ns && trim(ns) != kBmlNamespace)
      warn(bml_, "bml", "is in namespace " + quoted(ns) + ", not BML 1.0's \"" + std::string(kBmlNamespace) +
                            "\"; read as BML 1.0");
    const char* id = bml_.Attribute("id");
    if (id && !trim(id).empty() && valid_id(trim(id))) {
      block.id = trim(id);
    } else {
      block.id = "bml" + std::to_string(index_in_doc_ + 1);
      warn(bml_, "bml",
           std::string(id ? "id " + quoted(id) + " is not a usable id" : "has no id (BML 1.0 requires one)") +
               "; called " + quoted(block.id));
    }
    block_id_ = block.id;
    for (const tinyxml2::XMLAttribute* a = bml_.FirstAttribute(); a; a = a->Next()) {
      const std::string_view n = a->Name();
      if (n == "id" || n == "characterId" || n == "character" || extension_attribute(n)) continue;
      if (n == "composition") {
        const std::string_view v = trim(a->Value());
        if (v != "MERGE" && v != "APPEND" && v != "REPLACE")
          warn(bml_, "bml", "composition must be MERGE, APPEND or REPLACE, got " + quoted(v) + "; ignored");
        continue;
      }
      warn(bml_, "bml", "attribute " + quoted(n) + " ignored (known: id, characterId, composition)");
    }
    children(bml_, false);
    resolve();
    for (Pending& p : pending_)
      if (!p.dropped) block.behaviours.push_back(std::move(p.b));
    block.warnings = std::move(warnings_);
    return block;
  }

 private:
  void warn(const tinyxml2::XMLNode& at, std::string element, std::string message) {
    warn(at.GetLineNum(), std::move(element), std::move(message));
  }
  void warn(int line, std::string element, std::string message) {
    warnings_.push_back({source_, std::max(1, line), std::move(element), std::move(message)});
  }
  [[noreturn]] void skip(const tinyxml2::XMLNode& at, const std::string& m) const {
    throw Skip{std::max(1, at.GetLineNum()), m};
  }

  static bool extension_attribute(std::string_view n) {
    return n == "xmlns" || n.find(':') != std::string_view::npos;  // xmlns:p and p:attr
  }
  static bool valid_id(std::string_view id) {
    if (id.empty()) return false;
    for (char c : id)
      if (c == ':' || c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '+') return false;
    return true;
  }

  // The namespace URI bound to `prefix` on `e` or an ancestor, or null.
  static const char* namespace_of(const tinyxml2::XMLElement& e, std::string_view prefix) {
    const std::string attr = prefix.empty() ? std::string("xmlns") : "xmlns:" + std::string(prefix);
    for (const tinyxml2::XMLNode* n = &e; n; n = n->Parent())
      if (const tinyxml2::XMLElement* x = n->ToElement())
        if (const char* v = x->Attribute(attr.c_str())) return v;
    return nullptr;
  }

  // The behaviours of <bml> (or of a <required> inside it).
  void children(const tinyxml2::XMLElement& parent, bool required) {
    bool warned_text = false;
    for (const tinyxml2::XMLNode* n = parent.FirstChild(); n; n = n->NextSibling()) {
      if (const tinyxml2::XMLText* t = n->ToText()) {
        if (!trim(t->Value()).empty() && !warned_text) {
          warned_text = true;
          warn(*n, "", "text " + quoted(trim(t->Value())) + " in <bml> ignored");
        }
        continue;
      }
      const tinyxml2::XMLElement* e = n->ToElement();
      if (!e) continue;  // comments, processing instructions
      if (std::string_view(e->Name()) == "required" && !required) {
        children(*e, true);
        continue;
      }
      if (++elements_ > kMaxBmlBehaviours)
        throw BmlError(source_, std::max(1, e->GetLineNum()),
                       "block " + quoted(block_id_) + " has more than " + std::to_string(kMaxBmlBehaviours) +
                           " behaviours (the limit per block)");
      const char* id = e->Attribute("id");
      const bool repeated_id = id && ids_.count(trim(id));
      try {
        pending_.push_back(behaviour(*e));
      } catch (const Skip& s) {
        std::string m = "skipped: " + s.message;
        if (required) m += " (inside <required>: BML 1.0 would fail the block; mien plays the rest)";
        warn(s.line, name_for_message(e->Name()), m);
        if (id && !trim(id).empty() && !repeated_id) skipped_.insert(std::string(trim(id)));
      }
    }
  }

  // What kind of behaviour `e` is, or a Skip saying why mien does not perform it.
  BehaviourKind kind_of(const tinyxml2::XMLElement& e, bool& shift) const {
    const std::string_view full = e.Name();
    const std::size_t colon = full.find(':');
    const std::string_view prefix = colon == std::string_view::npos ? std::string_view() : full.substr(0, colon);
    const std::string_view local = colon == std::string_view::npos ? full : full.substr(colon + 1);
    const char* ns = namespace_of(e, prefix);
    const std::string_view uri = ns ? trim(ns) : std::string_view();
    shift = false;
    // Blinks: no BML 1.0 behaviour; realizers' extensions ask for them (<mien:blink>,
    // a <blink> in another realizer's namespace, as the SignON realizer's "blink").
    if (local == "blink") return BehaviourKind::Blink;
    if (!prefix.empty() && uri == kMienBmlNamespace) {
      if (local == "emotion") return BehaviourKind::Emotion;
      skip(e, "unknown mien extension (mien's are <mien:emotion>, <mien:blink>)");
    }
    if (!prefix.empty() && uri != kBmlNamespace && uri != kBmlCoreExtensionsNamespace) {
      if (!ns) skip(e, "its prefix " + quoted(prefix) + " is bound to no namespace; an extension mien does not know");
      skip(e, "an extension in namespace " + quoted(uri) + " that mien does not know");
    }
    if (local == "faceLexeme") return BehaviourKind::Lexeme;
    if (local == "faceFacs") return BehaviourKind::Facs;
    if (local == "faceShift") {
      shift = true;
      return e.Attribute("au") ? BehaviourKind::Facs : BehaviourKind::Lexeme;
    }
    if (local == "face") {
      // BML's draft <face> (SmartBody): type="facs" with au, or a lexeme.
      const char* type = e.Attribute("type");
      if ((type && iequals(trim(type), "facs")) || (!type && e.Attribute("au"))) return BehaviourKind::Facs;
      if (e.Attribute("lexeme")) return BehaviourKind::Lexeme;
      skip(e, "a <face> mien performs has type=\"facs\" with au, or a lexeme" +
                  std::string(type ? ", got type " + quoted(type) : ""));
    }
    if (local == "gaze") return BehaviourKind::Gaze;
    if (local == "gazeShift") {
      shift = true;
      return BehaviourKind::Gaze;
    }
    if (local == "head") return BehaviourKind::Head;
    if (local == "speech") return BehaviourKind::Speech;
    static constexpr std::array<std::string_view, 9> kCore = {"gesture",  "pointing",           "posture",
                                                             "postureShift", "locomotion",     "headDirectionShift",
                                                             "wait",     "constraint",         "animation"};
    for (std::string_view c : kCore)
      if (local == c) skip(e, "mien performs faces, gaze, head nods/shakes/tilts, speech and blinks, not <" + std::string(c) + ">");
    skip(e, "not a behaviour mien knows");
  }

  Pending behaviour(const tinyxml2::XMLElement& e) {
    Pending p;
    bool shift = false;
    p.b.kind = kind_of(e, shift);
    p.b.shift = shift;
    p.b.element = name_for_message(e.Name());
    p.b.line = e.GetLineNum();
    const BehaviourKind k = p.b.kind;
    std::optional<float> amount, intensity;
    bool have_lexeme = false, have_au = false, have_emotion = false, have_head = false, have_target = false;
    float offset_angle = 0.0f;
    std::string offset_direction = "RIGHT";
    std::vector<std::string> ignored;
    for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      const std::string_view n = a->Name(), v = a->Value();
      if (extension_attribute(n)) continue;
      if (n == "id") {
        const std::string_view id = trim(v);
        if (!valid_id(id)) skip(e, "id " + quoted(v) + " is empty or holds ':', '+' or spaces");
        if (!ids_.insert(std::string(id)).second) skip(e, "a second behaviour with id " + quoted(id) + " in block " + quoted(block_id_));
        p.b.id = id;
        continue;
      }
      if (const int slot = slot_of(k, n); slot >= 0) {
        if (p.sync[slot].given) {
          ignored.push_back(std::string(n) + " (the same point as another given one)");
          continue;
        }
        p.sync[slot] = sync_expr(e, n, v);
        continue;
      }
      if (read_not_acted_on(k, n)) continue;
      if (n == "amount" && k != BehaviourKind::Speech && k != BehaviourKind::Gaze && k != BehaviourKind::Blink) {
        amount = unit(e, "amount", v);
      } else if ((k == BehaviourKind::Lexeme || k == BehaviourKind::Facs) && n == "type") {
        continue;  // <face type="facs">, <face type="lexeme">
      } else if (k == BehaviourKind::Lexeme && n == "lexeme") {
        const Lexeme* l = find_lexeme(trim(v));
        if (!l) skip(e, "unknown lexeme " + quoted(trim(v)) + " (BML 1.0 lexemes: " + lexeme_list() + ")");
        p.b.lexeme = l->name;
        have_lexeme = true;
      } else if (k == BehaviourKind::Facs && n == "au") {
        const std::string_view t = trim(v);
        int au = 0;
        const auto [q, ec] = std::from_chars(t.data(), t.data() + t.size(), au);
        if (t.empty() || ec != std::errc() || q != t.data() + t.size() || au < 1 || au > 99)
          skip(e, "au must be an integer in 1..99, got " + quoted(t));
        p.b.au = au;
        have_au = true;
      } else if (k == BehaviourKind::Facs && n == "side") {
        const std::string_view t = trim(v);
        if (iequals(t, "LEFT")) p.b.side = Side::Left;
        else if (iequals(t, "RIGHT")) p.b.side = Side::Right;
        else if (iequals(t, "BOTH")) p.b.side = Side::Both;
        else skip(e, "side must be LEFT, RIGHT or BOTH, got " + quoted(t));
      } else if (k == BehaviourKind::Emotion && n == "emotion") {
        const auto em = parse_emotion(trim(v));
        if (!em || *em == Emotion::Neutral)
          skip(e, "unknown emotion " + quoted(trim(v)) + " (happiness, sadness, anger, fear, surprise, disgust)");
        p.b.emotion = *em;
        have_emotion = true;
      } else if (k == BehaviourKind::Emotion && n == "intensity") {
        intensity = unit(e, "intensity", v);
      } else if (k == BehaviourKind::Emotion && n == "mode") {
        const std::string_view t = trim(v);
        if (iequals(t, "express")) p.b.mode = EmotionMode::Express;
        else if (iequals(t, "blend")) p.b.mode = EmotionMode::Blend;
        else skip(e, "mode must be express or blend, got " + quoted(t));
      } else if (k == BehaviourKind::Head && (n == "lexeme" || n == "type")) {
        const std::string_view t = trim(v);
        if (iequals(t, "NOD")) p.b.head = HeadLexeme::Nod;
        else if (iequals(t, "SHAKE")) p.b.head = HeadLexeme::Shake;
        else if (iequals(t, "TILT_LEFT") || iequals(t, "TILT-LEFT") || iequals(t, "TILTLEFT")) p.b.head = HeadLexeme::TiltLeft;
        else if (iequals(t, "TILT") || iequals(t, "TILT_RIGHT") || iequals(t, "TILT-RIGHT") || iequals(t, "TILTRIGHT"))
          p.b.head = HeadLexeme::TiltRight;
        else skip(e, "head lexeme " + quoted(t) + " is not one mien performs (NOD, SHAKE, TILT, TILT_LEFT, TILT_RIGHT)");
        have_head = true;
      } else if (k == BehaviourKind::Head && (n == "repetition" || n == "repeats")) {
        const auto r = number(v);
        if (!r || *r < 0.0f || *r > 10.0f) skip(e, std::string(n) + " must be a number in [0, 10], got " + quoted(trim(v)));
        p.b.repetition = std::max(0.5f, *r);
      } else if (k == BehaviourKind::Gaze && n == "target") {
        p.b.target = trim(v);
        have_target = true;
      } else if (k == BehaviourKind::Gaze && n == "offsetAngle") {
        const auto x = number(v);
        if (!x || std::fabs(*x) > 90.0f) skip(e, "offsetAngle must be degrees in [-90, 90], got " + quoted(trim(v)));
        offset_angle = *x;
      } else if (k == BehaviourKind::Gaze && n == "offsetDirection") {
        offset_direction = trim(v);
      } else {
        ignored.push_back(quoted(n));
      }
    }
    if (!ignored.empty()) {
      std::string list;
      for (const std::string& s : ignored) list += (list.empty() ? "" : ", ") + s;
      warn(e, p.b.element, "attribute" + std::string(ignored.size() > 1 ? "s " : " ") + list + " ignored");
    }
    if (k == BehaviourKind::Lexeme && !have_lexeme) skip(e, "no lexeme");
    if (k == BehaviourKind::Facs && !have_au) skip(e, "no au");
    if (k == BehaviourKind::Emotion && !have_emotion) skip(e, "no emotion");
    if (k == BehaviourKind::Head && !have_head) skip(e, "no lexeme (NOD, SHAKE, TILT)");
    if (amount && intensity) skip(e, "both intensity and amount; give one");
    // BML 1.0's reference parser (saiba.bml.core FaceLexemeBehaviour/FaceFacsBehaviour)
    // defaults amount to 0.5; mien:emotion's intensity defaults to 1 (full emotion).
    const float fallback = k == BehaviourKind::Emotion || k == BehaviourKind::Blink ? 1.0f : 0.5f;
    p.b.amount = intensity ? *intensity : amount ? *amount : fallback;
    if (k == BehaviourKind::Gaze) gaze(e, p, have_target, offset_angle, offset_direction);
    if (k == BehaviourKind::Speech) {
      speech(e, p);
    } else if (k != BehaviourKind::Gaze) {
      if (e.FirstChildElement())
        warn(e, p.b.element, "child elements ignored (<" + name_for_message(e.FirstChildElement()->Name()) + ">, ...)");
    } else if (const tinyxml2::XMLElement* c = e.FirstChildElement()) {
      warn(e, p.b.element, "child elements ignored (<" + name_for_message(c->Name()) + ">, ...)");
    }
    return p;
  }

  void gaze(const tinyxml2::XMLElement& e, Pending& p, bool have_target, float angle, const std::string& dir) {
    if (!have_target) skip(e, "no target (BML 1.0 requires one)");
    const BmlScene::Target* t = options_.scene.find(p.b.target);
    if (!t) {
      std::string known;
      for (const auto& x : options_.scene.targets) known += (known.empty() ? "" : ", ") + x.name;
      skip(e, "unknown target " + quoted(p.b.target) + " (the scene has " + (known.empty() ? "no targets" : known) + ")");
    }
    p.b.yaw = t->yaw;
    p.b.pitch = t->pitch;
    // BML 1.0 offsetDirection, from the agent's point of view; yaw > 0 is the agent's left.
    const float d = angle * 0.70710678f;
    float dy = 0, dp = 0;
    if (iequals(dir, "RIGHT")) dy = -angle;
    else if (iequals(dir, "LEFT")) dy = angle;
    else if (iequals(dir, "UP")) dp = angle;
    else if (iequals(dir, "DOWN")) dp = -angle;
    else if (iequals(dir, "UPRIGHT") || iequals(dir, "UP_RIGHT")) dy = -d, dp = d;
    else if (iequals(dir, "UPLEFT") || iequals(dir, "UP_LEFT")) dy = d, dp = d;
    else if (iequals(dir, "DOWNRIGHT") || iequals(dir, "DOWN_RIGHT")) dy = -d, dp = -d;
    else if (iequals(dir, "DOWNLEFT") || iequals(dir, "DOWN_LEFT")) dy = d, dp = -d;
    else skip(e, "offsetDirection " + quoted(dir) + " is not one mien performs (RIGHT, LEFT, UP, DOWN, UPRIGHT, UPLEFT, DOWNRIGHT, DOWNLEFT)");
    p.b.yaw += dy;
    p.b.pitch += dp;
  }

  // The text of a <speech> (in <text> as BML 1.0, or directly as SmartBody and Greta
  // write it) and its marks: BML 1.0 <sync id>, SSML <mark name>, Greta <tm id>. Other
  // children (<description>, <pitchaccent>, <boundary>, SSML <break>) add no text.
  void speech(const tinyxml2::XMLElement& e, Pending& p) {
    std::string text;
    std::vector<std::pair<std::string, std::size_t>> marks;
    std::set<std::string> seen;
    auto add_text = [&](std::string_view t) {
      for (char c : t) {
        const bool space = c == ' ' || c == '\t' || c == '\n' || c == '\r';
        if (space) {
          if (!text.empty() && text.back() != ' ') text += ' ';
        } else {
          text += c;
        }
        if (text.size() > kMaxSpeechBytes)
          skip(e, "its text is longer than " + std::to_string(kMaxSpeechBytes) + " bytes (the limit per <speech>)");
      }
    };
    auto walk = [&](const tinyxml2::XMLElement& parent, auto& self) -> void {
      for (const tinyxml2::XMLNode* n = parent.FirstChild(); n; n = n->NextSibling()) {
        if (const tinyxml2::XMLText* t = n->ToText()) {
          add_text(t->Value());
          continue;
        }
        const tinyxml2::XMLElement* c = n->ToElement();
        if (!c) continue;
        const std::string_view name = c->Name();
        const char* mark = name == "sync" || name == "tm" ? c->Attribute("id") : name == "mark" ? c->Attribute("name") : nullptr;
        if (name == "text") {
          self(*c, self);
        } else if (mark) {
          const std::string id(trim(mark));
          if (!valid_id(id) || slot_of(BehaviourKind::Speech, id) >= 0 || !seen.insert(id).second) {
            warn(*c, name_for_message(c->Name()), "mark " + quoted(mark) + " ignored (empty, a repeat, holds ':' or '+', or named start/end)");
            continue;
          }
          if (marks.size() >= kMaxSpeechMarks)
            skip(e, "more than " + std::to_string(kMaxSpeechMarks) + " sync marks (the limit per <speech>)");
          marks.push_back({id, text.size()});
        }
      }
    };
    walk(e, walk);
    while (!text.empty() && text.back() == ' ') text.pop_back();
    std::size_t lead = 0;
    while (lead < text.size() && text[lead] == ' ') ++lead;
    if (lead == text.size()) skip(e, "no text to say");
    Speech timing{std::vector<std::string>{}};
    timing.start(text);
    p.speech_seconds = timing.duration();
    for (const auto& [id, at] : marks) {
      p.b.marks.push_back({id, 0.0f});
      p.mark_offsets.push_back(timing.time_of(at));
    }
    p.b.text = std::move(text);
  }

  static std::string lexeme_list() {
    std::string s;
    for (const Lexeme& l : lexicon()) s += (s.empty() ? "" : ", ") + l.name;
    return s;
  }

  float unit(const tinyxml2::XMLElement& e, const char* what, std::string_view v) const {
    const auto x = number(v);
    if (!x || *x < 0.0f || *x > 1.0f) skip(e, std::string(what) + " must be a number in [0, 1], got " + quoted(trim(v)));
    return *x;
  }

  float time_value(const tinyxml2::XMLElement& e, std::string_view what, std::string_view text, std::string_view v,
                   bool offset) const {
    const auto x = number(v);
    if (!x)
      skip(e, std::string(what) + " must be seconds or a sync reference like f1:relax+0.5, got " + quoted(text));
    if (*x < 0.0f)
      skip(e, std::string(what) + " " + quoted(text) + (offset ? ": give a negative offset as id:sync-0.5" : " is before the block's start"));
    if (*x > kMaxBmlTime)
      throw BmlError(source_, std::max(1, e.GetLineNum()),
                     std::string(what) + " " + quoted(text) + " is more than " + seconds(kMaxBmlTime) +
                         " (the limit for a sync point)");
    return *x;
  }

  SyncExpr sync_expr(const tinyxml2::XMLElement& e, std::string_view what, std::string_view raw) const {
    SyncExpr s;
    s.given = true;
    s.attribute = what;
    const std::string_view text = trim(raw);
    s.text = text;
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
      if (c == std::string_view::npos || parts.size() > 3) break;
      at = c + 1;
    }
    if (parts.size() > 3)
      skip(e, std::string(what) + " " + quoted(text) + " is not a sync reference (behaviourId:syncId[+/-seconds])");
    for (std::string_view p : parts)
      if (p.empty()) skip(e, std::string(what) + " " + quoted(text) + " has an empty part");
    if (parts.size() == 3 && parts[0] != block_id_)
      skip(e, std::string(what) + " " + quoted(text) + " refers to block " + quoted(parts[0]) +
                  "; mien resolves references within the block (" + quoted(block_id_) + ") only");
    s.is_ref = true;
    s.ref_id = parts[parts.size() - 2];
    const std::string_view last = parts.back();
    std::size_t k = 0;
    while (k < last.size() && last[k] != '+' && last[k] != '-' && last[k] != ' ' && last[k] != '*') ++k;
    s.ref_name = trim(last.substr(0, k));
    const std::string_view rest = trim(last.substr(k));
    if (!rest.empty()) {
      if (rest.front() != '+' && rest.front() != '-')
        skip(e, std::string(what) + " " + quoted(text) + ": after the sync point comes +seconds or -seconds");
      const float off = time_value(e, what, text, rest.substr(1), true);
      s.offset = rest.front() == '-' ? -off : off;
    }
    return s;
  }

  // ---- resolution ----------------------------------------------------------------------

  enum class State : std::uint8_t { Open, Visiting, Done };
  enum class Outcome { Ok, Cycle };

  std::size_t nodes_of(std::size_t i) const { return 4 + pending_[i].mark_offsets.size(); }

  // Links every reference to its node; a reference to a skipped or unknown behaviour,
  // or to a sync point it does not have, drops the behaviour (BML 1.0), and with it
  // every behaviour that refers to a dropped one.
  void link() {
    std::map<std::string, std::size_t, std::less<>> index;
    for (std::size_t i = 0; i < pending_.size(); ++i)
      if (!pending_[i].b.id.empty()) index[pending_[i].b.id] = i;
    referrers_.assign(pending_.size(), {});
    std::vector<std::pair<std::size_t, std::string>> broken;
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      Pending& p = pending_[i];
      for (int s = 0; s < 4; ++s) {
        SyncExpr& x = p.sync[s];
        if (!x.is_ref) continue;
        const std::string head = x.attribute + " " + quoted(x.text) + " refers to " + quoted(x.ref_id);
        const auto it = index.find(x.ref_id);
        if (skipped_.count(x.ref_id)) {
          broken.push_back({i, head + ", which was skipped"});
          break;
        }
        if (it == index.end()) {
          broken.push_back({i, head + ", which is no behaviour of block " + quoted(block_id_)});
          break;
        }
        const Pending& t = pending_[it->second];
        referrers_[it->second].push_back(i);
        bool found = false;
        if (const int slot = slot_of(t.b.kind, x.ref_name); slot >= 0) {
          x.ref_node = base_of(it->second) + static_cast<std::size_t>(slot);
          found = true;
        }
        for (std::size_t m = 0; m < t.b.marks.size() && !found; ++m)
          if (t.b.marks[m].id == x.ref_name) {
            x.ref_node = base_of(it->second) + 4 + m;
            found = true;
          }
        if (!found) {
          broken.push_back({i, x.attribute + " " + quoted(x.text) + " names sync point " +
                                   quoted(x.ref_name) + ", which <" + t.b.element + "> has not (it has " +
                                   sync_names_of(t.b.kind) + ")"});
          break;
        }
      }
    }
    for (const auto& [i, why] : broken) drop(i, why);
  }

  // Drops behaviour i, then everything that refers to it, and so on.
  void drop(std::size_t i, const std::string& why) {
    if (pending_[i].dropped) return;
    std::vector<std::size_t> todo = {i};
    pending_[i].dropped = true;
    warn(pending_[i].b.line, pending_[i].b.element, "dropped: " + why);
    while (!todo.empty()) {
      const std::size_t d = todo.back();
      todo.pop_back();
      for (std::size_t r : referrers_[d]) {
        Pending& p = pending_[r];
        if (p.dropped) continue;
        p.dropped = true;
        std::string via;
        for (int s = 0; s < 4 && via.empty(); ++s)
          if (p.sync[s].is_ref && p.sync[s].ref_id == pending_[d].b.id)
            via = p.sync[s].attribute + " " + quoted(p.sync[s].text);
        warn(p.b.line, p.b.element, "dropped: " + via + " refers to " + quoted(pending_[d].b.id) + ", which was dropped");
        todo.push_back(r);
      }
    }
  }

  std::size_t base_of(std::size_t i) const { return base_.at(i); }

  void resolve() {
    base_.assign(pending_.size(), 0);
    std::size_t total = 0;
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      base_[i] = total;
      total += nodes_of(i);
    }
    owner_.assign(total, 0);
    for (std::size_t i = 0; i < pending_.size(); ++i)
      for (std::size_t k = 0; k < nodes_of(i); ++k) owner_[base_[i] + k] = i;
    link();
    // Resolve; a behaviour in a cycle or out of order is dropped and the rest is
    // resolved again (each round drops one, so this ends).
    for (;;) {
      state_.assign(total, State::Open);
      value_.assign(total, 0.0f);
      try {
        for (std::size_t i = 0; i < pending_.size(); ++i) {
          if (pending_[i].dropped) continue;
          for (std::size_t k = 0; k < nodes_of(i); ++k)
            if (node(base_[i] + k) == Outcome::Cycle) {
              const Pending& at = pending_[owner_[cycle_at_]];
              const std::size_t slot = cycle_at_ - base_[owner_[cycle_at_]];
              throw Drop{owner_[cycle_at_], "sync references form a cycle through " +
                                                (at.b.id.empty() ? std::string("its ") : quoted(at.b.id) + ":") +
                                                std::string(slot < 4 ? kSyncNames[slot] : std::string_view(at.b.marks[slot - 4].id))};
            }
          check_order(i);
        }
        break;
      } catch (const Drop& d) {
        if (pending_[d.behaviour].dropped)  // cannot happen: a dropped behaviour is not resolved
          throw BmlError(source_, std::max(1, pending_[d.behaviour].b.line), "sync references cannot be resolved");
        drop(d.behaviour, d.message);  // and who referred to it
      }
    }
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      if (pending_[i].dropped) continue;
      FaceBehaviour& b = pending_[i].b;
      const std::size_t n = base_[i];
      b.times.start = value_[n + kStart];
      b.times.attack_peak = std::max(value_[n + kAttackPeak], b.times.start);
      b.times.relax = std::max(value_[n + kRelax], b.times.attack_peak);
      b.times.end = std::max(value_[n + kEnd], b.times.relax);
      for (std::size_t m = 0; m < b.marks.size(); ++m) b.marks[m].time = value_[n + 4 + m];
    }
  }

  void check_order(std::size_t i) const {
    const std::size_t n = base_[i];
    const float st = value_[n + kStart], ap = value_[n + kAttackPeak], rl = value_[n + kRelax], en = value_[n + kEnd];
    constexpr float eps = 1e-4f;
    auto order = [&](float later, float earlier, int l, int e) {
      if (later + eps < earlier)
        throw Drop{i, std::string(kSyncNames[l]) + " (" + seconds(later) + ") is before " + std::string(kSyncNames[e]) +
                          " (" + seconds(earlier) + ")"};
    };
    order(en, st, kEnd, kStart);
    order(ap, st, kAttackPeak, kStart);
    order(rl, ap, kRelax, kAttackPeak);
    order(en, rl, kEnd, kRelax);
  }

  // Resolves node n into value_. Cycle: a node on the current path was reached again
  // (cycle_at_ says which); states on the path are reopened so a default can fall back
  // to another rule.
  Outcome node(std::size_t n) {
    if (state_[n] == State::Done) return Outcome::Ok;
    if (state_[n] == State::Visiting) {
      cycle_at_ = n;
      return Outcome::Cycle;
    }
    const std::size_t i = owner_[n];
    if (++steps_ > 2'000'000)
      throw BmlError(source_, std::max(1, pending_[i].b.line), "sync references are too entangled to resolve");
    state_[n] = State::Visiting;
    std::optional<float> v;
    const Outcome o = compute(i, n - base_[i], v);
    if (o == Outcome::Cycle) {
      state_[n] = State::Open;
      return o;
    }
    const std::size_t slot = n - base_[i];
    const std::string what(slot < 4 ? kSyncNames[slot] : std::string_view(pending_[i].b.marks[slot - 4].id));
    if (*v < -1e-4f) throw Drop{i, what + " resolves to " + seconds(*v) + ", before the block's start"};
    if (*v > kMaxBmlTime)
      throw BmlError(source_, std::max(1, pending_[i].b.line),
                     what + " resolves to more than " + seconds(kMaxBmlTime) + " (the limit for a sync point)");
    value_[n] = std::max(0.0f, *v);
    state_[n] = State::Done;
    return Outcome::Ok;
  }

  Outcome get(std::size_t i, std::size_t s, float& out) {
    const Outcome o = node(base_[i] + s);
    if (o == Outcome::Ok) out = value_[base_[i] + s];
    return o;
  }

  // The defaults (README.md, "BML"): start 0 (or attackPeak - attack when only
  // attackPeak is given); end start + duration (or relax + decay when relax is given,
  // and never before attackPeak + decay); attackPeak start + attack and relax end - decay,
  // each at most half the behaviour's length and kept in order with a given neighbour.
  // A speech mark is its speech's start plus the mark's time into the text.
  Outcome compute(std::size_t i, std::size_t s, std::optional<float>& v) {
    const Pending& p = pending_[i];
    if (s >= 4) {
      float st = 0;
      if (get(i, kStart, st) == Outcome::Cycle) return Outcome::Cycle;
      v = st + p.mark_offsets[s - 4];
      return Outcome::Ok;
    }
    const SyncExpr& x = p.sync[s];
    if (x.given) {
      if (!x.is_ref) {
        v = x.value;
        return Outcome::Ok;
      }
      if (node(x.ref_node) == Outcome::Cycle) return Outcome::Cycle;
      v = value_[x.ref_node] + x.offset;
      return Outcome::Ok;
    }
    const Timing tm = default_timing(p.b, p.speech_seconds);
    const bool ap_given = p.sync[kAttackPeak].given, rl_given = p.sync[kRelax].given;
    float st = 0, en = 0, ap = 0, rl = 0;
    switch (s) {
      case kStart:
        if (ap_given && get(i, kAttackPeak, ap) == Outcome::Ok) {
          v = std::max(0.0f, ap - tm.attack);
          return Outcome::Ok;
        }
        v = 0.0f;
        return Outcome::Ok;
      case kEnd:
        if (rl_given && get(i, kRelax, rl) == Outcome::Ok) {
          v = rl + tm.decay;
          return Outcome::Ok;
        }
        if (get(i, kStart, st) == Outcome::Cycle) return Outcome::Cycle;
        v = st + tm.duration;
        if (ap_given && get(i, kAttackPeak, ap) == Outcome::Ok) v = std::max(*v, ap + tm.decay);
        return Outcome::Ok;
      case kAttackPeak:
        if (get(i, kStart, st) == Outcome::Cycle || get(i, kEnd, en) == Outcome::Cycle) return Outcome::Cycle;
        v = st + std::min(tm.attack, tm.attack_share * std::max(0.0f, en - st));
        if (rl_given) {
          if (get(i, kRelax, rl) == Outcome::Cycle) return Outcome::Cycle;
          v = std::max(st, std::min(*v, rl));
        }
        return Outcome::Ok;
      case kRelax:
      default:
        if (get(i, kStart, st) == Outcome::Cycle || get(i, kEnd, en) == Outcome::Cycle) return Outcome::Cycle;
        v = en - std::min(tm.decay, tm.decay_share * std::max(0.0f, en - st));
        if (ap_given) {
          if (get(i, kAttackPeak, ap) == Outcome::Cycle) return Outcome::Cycle;
          v = std::min(en, std::max(*v, ap));
        }
        return Outcome::Ok;
    }
  }

  const std::string& source_;
  const tinyxml2::XMLElement& bml_;
  const BmlOptions& options_;
  std::size_t index_in_doc_ = 0;
  std::string block_id_;
  std::vector<Pending> pending_;
  std::vector<BmlWarning> warnings_;
  std::set<std::string, std::less<>> ids_;
  std::set<std::string, std::less<>> skipped_;
  std::vector<std::size_t> base_, owner_;
  std::vector<std::vector<std::size_t>> referrers_;  // per behaviour: who refers to it
  std::vector<State> state_;
  std::vector<float> value_;
  std::size_t cycle_at_ = 0;
  std::size_t steps_ = 0;
  std::size_t elements_ = 0;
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
  return "bad XML: " + quoted(doc.ErrorName());
}

// Before tinyxml2 sees the text (its duplicate-attribute check is quadratic): the size,
// and the attributes of every tag counted in one pass, quotes respected. A DOCTYPE is
// refused here too: no DTD is read, and an internal subset would be read as text.
void precheck(std::string_view text, const std::string& source) {
  if (text.size() > kMaxBmlBytes)
    throw BmlError(source, 1, "the document is " + std::to_string(text.size()) + " bytes, more than " +
                                  std::to_string(kMaxBmlBytes) + " (the limit for BML)");
  int line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      continue;
    }
    if (c != '<') continue;
    if (text.compare(i, 4, "<!--") == 0) {  // comments may hold anything
      const std::size_t close = text.find("-->", i + 4);
      const std::size_t stop = close == std::string_view::npos ? text.size() : close + 3;
      for (std::size_t k = i; k < stop; ++k) line += text[k] == '\n';
      i = stop - 1;
      continue;
    }
    if (text.compare(i, 9, "<![CDATA[") == 0) {
      const std::size_t close = text.find("]]>", i + 9);
      const std::size_t stop = close == std::string_view::npos ? text.size() : close + 3;
      for (std::size_t k = i; k < stop; ++k) line += text[k] == '\n';
      i = stop - 1;
      continue;
    }
    if (text.size() - i >= 9 && iequals(text.substr(i, 9), "<!DOCTYPE"))
      throw BmlError(source, line,
                     "a DOCTYPE declaration: BML is read without DTDs or entities; remove the <!DOCTYPE ...> part");
    // A tag: count name="value" pairs up to its '>'.
    std::size_t attrs = 0;
    char quote = 0;
    const int at_line = line;
    std::size_t k = i + 1;
    for (; k < text.size(); ++k) {
      const char d = text[k];
      if (d == '\n') ++line;
      if (quote) {
        if (d == quote) quote = 0;
        continue;
      }
      if (d == '"' || d == '\'') {
        quote = d;
      } else if (d == '=') {
        if (++attrs > kMaxBmlAttributes)
          throw BmlError(source, at_line, "an element has more than " + std::to_string(kMaxBmlAttributes) +
                                              " attributes (the limit per element)");
      } else if (d == '>') {
        break;
      }
    }
    i = k;
  }
}

bool is_wrapper(std::string_view name) { return name == "act" || name == "fml-apml"; }

}  // namespace

std::vector<BmlBlock> parse_bml(std::string_view text, const std::string& source, const BmlOptions& options) {
  precheck(text, source);
  tinyxml2::XMLDocument doc;
  doc.Parse(text.empty() ? "" : text.data(), text.size());
  if (doc.Error()) throw BmlError(source, std::max(1, doc.ErrorLineNum()), xml_problem(doc));
  std::vector<BmlBlock> out;
  std::vector<BmlWarning> loose;  // document-level warnings, given to the next block
  std::set<std::string, std::less<>> block_ids;
  float total = 0;
  auto visit = [&](const tinyxml2::XMLNode& parent, bool top, auto& self) -> void {
    for (const tinyxml2::XMLNode* n = parent.FirstChild(); n; n = n->NextSibling()) {
      const int line = std::max(1, n->GetLineNum());
      if (const tinyxml2::XMLText* t = n->ToText()) {
        if (!trim(t->Value()).empty())
          loose.push_back({source, line, "", "text " + quoted(trim(t->Value())) + " outside a <bml> block ignored"});
        continue;
      }
      const tinyxml2::XMLElement* e = n->ToElement();
      if (!e) continue;  // the XML declaration, comments
      const std::string_view name = e->Name();
      if (top && is_wrapper(name)) {  // SmartBody's <act>, Greta's <fml-apml>
        self(*e, false, self);
        continue;
      }
      if (name != "bml") {
        loose.push_back({source, line, name_for_message(name), "skipped: not a <bml> block (mien performs BML only)"});
        continue;
      }
      if (out.size() >= kMaxBmlBlocks)
        throw BmlError(source, line, "more than " + std::to_string(kMaxBmlBlocks) + " <bml> blocks (the limit per document)");
      BmlBlock block = BlockParser(source, *e, options, out.size()).parse();
      if (!block_ids.insert(block.id).second) {
        loose.push_back({source, line, "bml", "skipped: a second block with id " + quoted(block.id)});
        continue;
      }
      total += block.duration();
      if (total > kMaxPerformanceSeconds)
        throw BmlError(source, line, "the performance would last more than " + seconds(kMaxPerformanceSeconds) +
                                         " (the limit for all blocks together)");
      block.warnings.insert(block.warnings.begin(), loose.begin(), loose.end());
      loose.clear();
      out.push_back(std::move(block));
    }
  };
  visit(doc, true, visit);
  if (out.empty()) throw BmlError(source, loose.empty() ? 1 : loose.front().line, "no <bml> block");
  out.back().warnings.insert(out.back().warnings.end(), loose.begin(), loose.end());
  return out;
}

}  // namespace mien::eca
