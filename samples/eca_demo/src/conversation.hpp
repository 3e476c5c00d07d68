// conversation.hpp — the agent itself: dialogue rules + emotional state driving one
// mien::Expresser at a fixed frame rate, as a game would. A scripted conversation
// runs turn by turn; every frame goes to a FrameSink (the renderer, or a test).
#pragma once

#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "emotional_state.hpp"
#include "mien/mien.hpp"
#include "rules.hpp"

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
};

struct Frame {
  double time = 0;                     // seconds since the start
  std::span<const float> weights;      // bank control weights
  const Turn* turn = nullptr;          // the turn being played (null before the first)
};

using FrameSink = std::function<void(const Frame&)>;

class Agent {
 public:
  Agent(const Rules& rules, const Bank& bank, std::uint64_t seed, float fps = 30.0f);

  // The user says `line`: the agent replies, its mood changes, the face is asked to
  // show the dominant emotion (a fresh express() every turn, so a repeated emotion
  // shows a new variant).
  Turn say(const std::string& line);
  // Lets `seconds` pass at the fixed frame rate; the mood decays and, when the
  // dominant emotion changes, the face follows. Each frame goes to `sink`.
  void play(float seconds, const FrameSink& sink);

  const Turn* current() const { return turns_.empty() ? nullptr : &turns_.back(); }
  // Turns so far; references stay valid as turns are added (Frame::turn points here).
  const std::deque<Turn>& turns() const { return turns_; }
  const EmotionalState& mood() const { return mood_; }
  std::span<const float> weights() const { return face_.weights(); }
  float fps() const { return fps_; }

 private:
  void show(Emotion e, float intensity, Turn* turn);

  const Rules& rules_;
  const Bank& bank_;
  EmotionalState mood_;
  Expresser face_;
  float fps_;
  double clock_ = 0;
  Emotion showing_ = Emotion::Neutral;
  std::deque<Turn> turns_;
};

// How long a turn plays: time to read the reply, at least `minimum` seconds.
float turn_seconds(const Turn& turn, float minimum = 2.2f);

// Runs a whole script through `agent`, frames to `sink`; returns the turns.
std::vector<Turn> run_script(Agent& agent, const std::vector<ScriptLine>& script, const FrameSink& sink);

// The transcript: per turn the user line, the reply, emotion, intensity, variant.
std::string transcript(const std::vector<Turn>& turns);

}  // namespace mien::eca
