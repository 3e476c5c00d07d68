// bml.hpp — BML 1.0 input for the sample agent, a partial realizer: parses <bml> blocks
// (faceLexeme, faceFacs, face/faceShift, gaze/gazeShift, head NOD/SHAKE/TILT, speech
// with its sync marks, blink, the mien:emotion extension) into typed behaviours whose
// sync points are resolved to absolute seconds from the block's start, skipping with a
// warning what it cannot perform; and the faceLexeme lexicon (data/lexemes.tsv, compiled
// in) that maps each BML 1.0 lexeme onto FACS action units. A document that leaves
// nothing to perform throws BmlError, whose what() is "file:line: what is wrong".
// README.md ("BML") lists what is performed and what is skipped.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mien/emotion.hpp"

namespace mien::eca {

// The namespace the mien extension elements (<mien:emotion>) must be bound to.
inline constexpr std::string_view kBmlNamespace = "http://www.bml-initiative.org/bml/bml-1.0";
// BML 1.0's core extensions, where the reference parser (saiba.bml.core) puts faceFacs.
inline constexpr std::string_view kBmlCoreExtensionsNamespace = "http://www.bml-initiative.org/bml/coreextensions-1.0";
inline constexpr std::string_view kMienBmlNamespace = "urn:mien:bml:1";

// What a BML input (or the lexicon) gets wrong: what() is "file:line: message", one line.
struct BmlError : std::runtime_error {
  BmlError(const std::string& file, int line, const std::string& message);
  std::string file;
  int line = 0;
  std::string message;  // without the "file:line: " prefix
};

enum class Side { Both, Left, Right };
std::string_view name_of(Side s);  // "BOTH", "LEFT", "RIGHT"

// ---- the faceLexeme lexicon (data/lexemes.tsv) -------------------------------------

struct LexemeAu {
  int au = 0;
  Side side = Side::Both;
  float weight = 1.0f;  // in (0, 1]: the AU is driven to amount x weight
  std::string reason;
};

struct Lexeme {
  std::string name;  // upper case, as in <faceLexeme lexeme="...">
  std::vector<LexemeAu> aus;
};

// Parses lexicon text in the lexemes.tsv format; `source` names it in errors.
std::vector<Lexeme> parse_lexicon(std::string_view text, const std::string& source);
// The compiled-in lexicon (data/lexemes.tsv), parsed once.
const std::vector<Lexeme>& lexicon();
// The lexeme called `name` (ASCII case-insensitive), or null.
const Lexeme* find_lexeme(std::string_view name);

// ---- BML blocks ---------------------------------------------------------------------

// The four core sync points of a behaviour, in seconds from the block's start;
// start <= attack_peak <= relax <= end. Face behaviours name them start, attackPeak,
// relax, end; gaze and head call attackPeak "ready" (head also strokeStart and stroke)
// and relax "strokeEnd"/"relax"; speech and blink have start and end (README.md, "BML").
struct SyncTimes {
  float start = 0.0f;
  float attack_peak = 0.3f;  // the expression reaches its full amount (gaze, head: ready)
  float relax = 1.6f;        // the expression starts to decay
  float end = 2.0f;          // the expression is gone
};

enum class BehaviourKind { Lexeme, Facs, Emotion, Gaze, Head, Speech, Blink };
enum class EmotionMode { Express, Blend };
enum class HeadLexeme { Nod, Shake, TiltLeft, TiltRight };
std::string_view name_of(HeadLexeme h);  // "NOD", "SHAKE", "TILT_LEFT", "TILT_RIGHT"

// A named point in a speech behaviour's text (<sync id>, SSML <mark name>, Greta <tm id>).
struct SpeechMark {
  std::string id;
  float time = 0;  // seconds from the block's start
};

struct FaceBehaviour {
  BehaviourKind kind = BehaviourKind::Lexeme;
  std::string id;             // may be empty (then nothing can refer to it)
  std::string element;        // as written, e.g. "faceLexeme", "sbm:head", for messages
  int line = 0;               // of its element, for messages
  // In [0, 1]: faceLexeme/faceFacs/head amount (default 0.5, as BML 1.0's reference
  // parser), mien:emotion intensity (default 1).
  float amount = 0.5f;
  SyncTimes times;
  // faceShift, gazeShift: the new state stays after the behaviour (no relax).
  bool shift = false;
  // kind == Lexeme
  std::string lexeme;         // canonical (upper-case) lexicon name
  // kind == Facs
  int au = 0;                 // 1..99
  Side side = Side::Both;
  // kind == Emotion
  Emotion emotion = Emotion::Neutral;  // one of the six basic emotions
  EmotionMode mode = EmotionMode::Express;
  // kind == Gaze: where to look, degrees (yaw > 0: the agent's left; pitch > 0: up),
  // as Expresser::look_at takes them.
  std::string target;         // the scene target's name ("" for offsets only)
  float yaw = 0.0f, pitch = 0.0f;
  // kind == Head
  HeadLexeme head = HeadLexeme::Nod;
  float repetition = 1.0f;    // in [0.5, 10]: nods or shakes (0.5: down or aside once)
  // kind == Speech
  std::string text;           // what is said, whitespace collapsed
  std::vector<SpeechMark> marks;
};

// A behaviour (or block) skipped, or a value ignored, by the partial realizer: BML 1.0's
// warning feedback. what() of text() is "file:line: <element> message", one line.
struct BmlWarning {
  std::string file;
  int line = 0;
  std::string element;   // "faceLexeme", "bml", ... ("" for the document)
  std::string message;
  std::string text() const;
};

struct BmlBlock {
  std::string id;
  int line = 0;
  std::vector<FaceBehaviour> behaviours;  // in document order, the ones mien performs
  std::vector<BmlWarning> warnings;       // what was skipped or ignored, in document order
  // The latest end of any behaviour (0 for an empty block).
  float duration() const;
};

// What the caller knows of the agent's surroundings: gaze targets by name (compared
// ASCII case-insensitively), as (yaw, pitch) degrees from the agent's rest gaze.
struct BmlScene {
  struct Target {
    std::string name;
    float yaw = 0.0f, pitch = 0.0f;
  };
  std::vector<Target> targets;
  const Target* find(std::string_view name) const;
};

struct BmlOptions {
  BmlScene scene;
};

// Parses a document of one or more <bml> blocks (also inside SmartBody's <act> or
// Greta's <fml-apml> wrapper). A partial realizer, as BML 1.0 asks: a behaviour mien
// cannot perform, or one written wrong, is skipped with one warning; a behaviour whose
// sync points refer to a skipped one is dropped with a warning; the rest plays. Sync
// references resolve within their block; defaults for missing sync points are in
// README.md ("BML"). `source` names the input in messages ("greeting.bml:12: ...").
// Throws BmlError only for what leaves nothing to perform: bad XML, a DOCTYPE, no
// <bml> block, or a limit below exceeded.
std::vector<BmlBlock> parse_bml(std::string_view text, const std::string& source, const BmlOptions& options = {});

// A name from the file (element, sync mark) for a message: as is when it is plain
// printable ASCII, else mien::quoted (control bytes and broken UTF-8 escaped).
std::string name_for_message(std::string_view name);

// Bounds for hostile input (a refusal names the limit).
inline constexpr float kMaxBmlTime = 600.0f;              // any sync point, seconds from its block's start
inline constexpr float kMaxPerformanceSeconds = 600.0f;   // all blocks of a document, one after another
inline constexpr std::size_t kMaxBmlBlocks = 100;         // per document
inline constexpr std::size_t kMaxBmlBehaviours = 1000;    // per block
inline constexpr std::size_t kMaxBmlAttributes = 64;      // per element
inline constexpr std::size_t kMaxBmlBytes = 4u << 20;     // per document

}  // namespace mien::eca
