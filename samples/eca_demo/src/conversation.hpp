// conversation.hpp — the agent itself: dialogue rules + emotional state driving one
// mien::Expresser at a fixed frame rate, as a game would. A scripted conversation
// runs turn by turn; every frame goes to a FrameSink (the renderer, or a test).
#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bml_player.hpp"
#include "emotional_state.hpp"
#include "mien/mien.hpp"
#include "rules.hpp"
#include "speech.hpp"

namespace mien::eca {

// One line of a conversation script: something the user says, or a silent pause.
struct ScriptLine {
  std::string user;      // empty for a pause
  float wait = 0.0f;     // seconds of silence ("wait 2")
  int line = 0;
};

// Parses a script: one user line per line, "wait SECONDS" for a pause, '#' comments.
std::vector<ScriptLine> parse_script(std::string_view text, const std::string& source);

// What happened in one turn (what the transcript shows).
struct Turn {
  int number = 0;
  std::string user, reply;
  Emotion emotion = Emotion::Neutral;  // what the face was asked to show
  float intensity = 0.0f;
  int variant = -1;                    // the variant the runtime picked (-1: neutral)
  std::string variant_id;
  bool missing = false;                // the bank had no variant of that emotion
  Emotion also = Emotion::Neutral;     // a second emotion mixed in (Expresser::blend)
  float also_intensity = 0.0f;
  bool looked = false;                 // the rule turned the agent's gaze (look = ...)
  std::size_t bml_blocks = 0;          // BML blocks the rule played
};

struct Frame {
  double time = 0;                     // seconds since the start
  std::span<const float> weights;      // bank control weights: the face with the speech layer's mouth
  const Turn* turn = nullptr;          // the turn being played (null before the first)
  bool speaking = false;               // the speech layer owns the mouth this frame
  LivelinessStatus alive;              // blinks, gaze
};

using FrameSink = std::function<void(const Frame&)>;

// The agent's face is a living one: it blinks and looks about (the runtime's
// liveliness layer), shows its mood's dominant emotion with a second one mixed in when
// two are strong (EmotionalState::second), says its replies with a text-timed speech
// layer that owns the mouth while the mood keeps the upper face (the mood's mouth stays
// as a baseline at kSpeakingMouthGain), and plays the BML its rules carry.
class Agent {
 public:
  Agent(const Rules& rules, const Bank& bank, std::uint64_t seed, float fps = 30.0f);

  // The mood's mouth, under the visemes, while the agent speaks.
  static constexpr float kSpeakingMouthGain = 0.35f;

  // The user says `line`: the agent replies (speaking it), its mood changes, the face is
  // asked to show the dominant emotion (a fresh express() every turn, so a repeated
  // emotion shows a new variant) and the rule's look and BML start.
  Turn say(const std::string& line);
  // Plays BML blocks one after another (no reply, no mood change) from now on.
  void perform(const std::vector<BmlBlock>& blocks);
  // Lets `seconds` pass at the fixed frame rate; the mood decays and, when the
  // dominant emotion changes, the face follows. Each frame goes to `sink`.
  void play(float seconds, const FrameSink& sink);
  // Warnings from the BML played so far (AUs the bank lacks, sides it cannot show).
  const std::vector<std::string>& warnings() const { return warnings_; }
  // BML feedback so far, every block's in order: what the parser skipped (warnings, as
  // a block is performed), block starts and ends, sync points as they pass.
  const std::vector<BmlFeedback>& feedback() const { return feedback_; }
  // Whether the speech layer is still saying the last reply.
  bool speaking() const { return talking_; }

  const Turn* current() const { return turns_.empty() ? nullptr : &turns_.back(); }
  // Turns so far; references stay valid as turns are added (Frame::turn points here).
  const std::deque<Turn>& turns() const { return turns_; }
  const EmotionalState& mood() const { return mood_; }
  std::span<const float> weights() const { return frame_; }
  const Expresser& face() const { return face_; }
  float fps() const { return fps_; }

 private:
  void show(Emotion e, float intensity, Turn* turn);
  // The speech layer says `text` from `late` seconds into it (a reply, a BML <speech>).
  void speak(const std::string& text, float late);
  void mix(Turn* turn);
  void compose();

  struct Performance {
    std::unique_ptr<BmlPlayer> player;
    double start = 0;
    std::size_t fed = 0;  // the player's feedback copied so far
  };

  const Rules& rules_;
  const Bank& bank_;
  EmotionalState mood_;
  LayeredExpresser face_;
  Speech speech_;
  float fps_;
  double clock_ = 0;
  Emotion showing_ = Emotion::Neutral;
  Emotion blended_ = Emotion::Neutral;
  float blended_level_ = 0.0f;
  bool talking_ = false;
  double speech_start_ = 0;
  double look_until_ = -1;
  std::vector<Performance> performances_;
  std::vector<std::string> warnings_;
  std::vector<BmlFeedback> feedback_;
  std::vector<float> frame_;
  std::deque<Turn> turns_;
};

// How long a turn plays: time to read the reply, at least `minimum` seconds.
float turn_seconds(const Turn& turn, float minimum = 2.2f);

// Runs a whole script through `agent`, frames to `sink`; returns the turns.
std::vector<Turn> run_script(Agent& agent, const std::vector<ScriptLine>& script, const FrameSink& sink);

// The transcript: per turn the user line, the reply, emotion, intensity, variant.
std::string transcript(const std::vector<Turn>& turns);

}  // namespace mien::eca
