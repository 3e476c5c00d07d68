// bml_player.hpp — plays one parsed BML block on a mien::Expresser: as time passes the
// behaviours' sync points, it issues the runtime calls they stand for (drive() for
// faceLexeme/faceFacs controls, head AUs and blinks, express()/blend() for mien:emotion,
// look_at()/look_ahead() for gaze, a speech hook for speech) and reports BML feedback
// (block and sync-point progress, warnings). Deterministic, no rendering: the caller
// advances it and updates the Expresser as a game would.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "bml.hpp"
#include "mien/mien.hpp"

namespace mien::eca {

// One call the player made, for logs and tests.
struct PlayerCall {
  enum class Kind { Drive, Express, Blend, Look, LookAhead, Speak };
  Kind kind = Kind::Drive;
  float time = 0;             // the sync point it stands for (seconds from the block's start)
  std::size_t behaviour = 0;  // index into BmlBlock::behaviours
  std::size_t control = 0;    // Drive: the bank control
  Emotion emotion = Emotion::Neutral;  // Express/Blend
  float amount = 0;           // Drive: target value; Express/Blend: intensity
  float seconds = 0;          // Drive/Blend: the ease's length
  float yaw = 0, pitch = 0;   // Look: degrees
  bool ok = true;             // the runtime accepted it (else a warning says why)
};

// BML feedback (BML 1.0 "Feedback"): a block started or ended, a behaviour passed one of
// its sync points, or a warning (what the parser skipped, what the bank cannot show).
struct BmlFeedback {
  enum class Kind { BlockStart, SyncPoint, BlockEnd, Warning };
  Kind kind = Kind::SyncPoint;
  std::string block;       // the block's id
  std::string behaviour;   // SyncPoint: the behaviour's id ("" if it has none)
  std::string element;     // SyncPoint: its element name
  std::string sync;        // SyncPoint: the sync point ("start", "attackPeak", a speech mark, ...)
  float time = 0;          // seconds from the block's start (as scheduled)
  std::string message;     // Warning: one line, "file:line: <element> ..." for the parser's
  std::string text() const;  // one line for a log
};

class BmlPlayer {
 public:
  // Says `text` from `late` seconds into it (a speech behaviour's start passed `late`
  // seconds ago): the Agent gives it to its text-timed speech layer.
  using SpeakHook = std::function<void(const FaceBehaviour& speech, float late)>;

  // Binds `block` to `face` (which must outlive the player) and its `bank`: maps every
  // lexeme, AU, head movement and blink onto bank controls now. A part the bank lacks, a
  // LEFT/RIGHT side on a bank without sided controls (applied to both sides) are
  // warnings, never errors. The block's own warnings become Warning feedback first.
  BmlPlayer(BmlBlock block, Expresser& face, const Bank& bank, SpeakHook speak = {});

  // Issues, in time order, every call whose sync point is at or before `now` (seconds
  // from the block's start) and was not issued yet. A call issued late (advance runs
  // per frame) has its ease shortened by the lateness, so the face still reaches its
  // amount at the sync point. Call it before face.update(dt) each frame.
  void advance(float now);

  bool done() const { return next_ >= events_.size(); }
  float duration() const { return block_.duration(); }
  const BmlBlock& block() const { return block_; }
  const std::vector<PlayerCall>& calls() const { return calls_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Every feedback so far, in order (grows as advance() passes sync points).
  const std::vector<BmlFeedback>& feedback() const { return feedback_; }

 private:
  enum class Ev : std::uint8_t { BlockStart, On, Off, Key, Sync, BlockEnd };
  struct Event {
    float time = 0;
    Ev type = Ev::On;
    int rank = 1;            // order at one instant: 0 relax, 1 start, 2 relax of a zero-length hold, 3 feedback
    std::size_t behaviour = 0;
    std::size_t index = 0;   // Key: into keys_; Sync: which sync point of the behaviour
  };
  struct Target {
    std::size_t control = 0;
    float amount = 0;        // amount x lexeme weight, in [0,1]
  };
  // One step of a head movement: `control` eases to `amount` over `seconds`.
  struct Key {
    std::size_t control = 0;
    float amount = 0, seconds = 0;
  };

  void warn(const std::string& message);
  std::vector<std::size_t> controls_for(int au, Side side, const std::string& what);
  void plan_head(std::size_t i);
  void issue(const Event& e, float now);
  void drive_channel(std::size_t control, float time, float seconds, std::size_t behaviour);
  void drive_key(const Key& k, float time, float late, std::size_t behaviour);
  void blend_channel(Emotion emotion, float time, float seconds, std::size_t behaviour);
  void sync_feedback(const Event& e);

  BmlBlock block_;
  Expresser* face_ = nullptr;
  const Bank* bank_ = nullptr;
  SpeakHook speak_;
  std::vector<std::vector<Target>> targets_;  // per behaviour (Lexeme/Facs/Blink)
  std::vector<bool> active_;                  // per behaviour: between start and relax
  std::vector<Key> keys_;                     // head movements' steps
  std::vector<Event> events_;                 // sorted
  std::size_t next_ = 0;
  int expressing_ = -1;                       // the express-mode behaviour shown last
  int looking_ = -1;                          // the gaze behaviour looked with last
  bool warned_sides_ = false;
  std::vector<PlayerCall> calls_;
  std::vector<std::string> warnings_;
  std::vector<BmlFeedback> feedback_;
};

}  // namespace mien::eca
