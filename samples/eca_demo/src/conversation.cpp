// conversation.cpp — see conversation.hpp.
#include "conversation.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstdlib>

#include "mien/text.hpp"

namespace mien::eca {

std::vector<ScriptLine> parse_script(std::string_view text, const std::string& source) {
  std::vector<ScriptLine> out;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string line(trim(text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos)));
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("wait", 0) == 0 && (line.size() == 4 || line[4] == ' ')) {
      char* end = nullptr;
      const std::string num = line.substr(4);
      const float s = std::strtof(num.c_str(), &end);
      if (num.find_first_not_of(' ') == std::string::npos || *end != '\0' || !(s > 0.0f && s <= 60.0f))
        throw RulesError(source + ":" + std::to_string(line_no) + ": wait wants seconds in (0, 60], e.g. 'wait 2'");
      out.push_back(ScriptLine{"", s, line_no});
    } else {
      out.push_back(ScriptLine{line, 0.0f, line_no});
    }
  }
  if (out.empty()) throw RulesError(source + ": the script has no lines");
  return out;
}

Agent::Agent(const Rules& rules, const Bank& bank, std::uint64_t seed, float fps)
    : rules_(rules), bank_(bank), mood_(rules.settings), speech_(bank), fps_(fps) {
  ExpresserOptions o{.seed = seed, .transition_seconds = 0.3f, .after_play = AfterPlay::Hold, .relax_seconds = 0.8f};
  o.liveliness.enabled = true;  // blinks, gaze, breathing: the runtime's defaults
  auto made = LayeredExpresser::create(bank, o);
  if (!made) throw RulesError(std::string("cannot drive the bank: ") + made.error().message);
  face_ = made.value();
  frame_.assign(face_.weights().begin(), face_.weights().end());
}

void Agent::show(Emotion e, float intensity, Turn* turn) {
  const ExpressResult r = face_.express(e, intensity);
  showing_ = r.emotion;
  if (turn) {
    turn->emotion = e;
    turn->intensity = e == Emotion::Neutral ? 0.0f : intensity;
    turn->variant = r.variant;
    turn->missing = r.status == ExpressStatus::NoVariant;
    turn->variant_id = r.variant >= 0 ? std::string(bank_.variant(e, static_cast<std::size_t>(r.variant)).id) : "";
  }
}

// The second emotion follows the mood: mixed in when two are strong, its amount
// following its level, faded out when it weakens.
void Agent::mix(Turn* turn) {
  const Emotion second = mood_.second();
  const float level = second == Emotion::Neutral ? 0.0f : mood_.level(second);
  if (second != blended_) {
    if (blended_ != Emotion::Neutral) face_.blend(blended_, 0.0f, 0.6f);
    if (second != Emotion::Neutral) face_.blend(second, level, 0.6f);
    blended_ = second;
    blended_level_ = level;
  } else if (second != Emotion::Neutral && std::fabs(level - blended_level_) > 0.1f) {
    face_.blend(second, level, 0.5f);
    blended_level_ = level;
  }
  if (turn) {
    turn->also = second;
    turn->also_intensity = level;
  }
}

Turn Agent::say(const std::string& line) {
  const Rule& rule = rules_.match(line);
  for (std::size_t e : rule.events) mood_.apply(rules_.events[e].effect);
  if (rule.push) mood_.push(rule.push->first, rule.push->second);
  Turn t;
  t.number = static_cast<int>(turns_.size()) + 1;
  t.user = line;
  t.reply = rule.reply;
  turns_.push_back(t);
  Turn* turn = &turns_.back();
  show(mood_.dominant(), mood_.intensity(), turn);
  mix(turn);
  // The reply is spoken: the speech layer takes the mouth, the mood's mouth stays under
  // it as a baseline, blinks come faster and the gaze leaves the listener more often.
  speak(rule.reply, 0.0f);
  if (rule.look) {
    face_.look_at(rule.look->yaw, rule.look->pitch);
    look_until_ = clock_ + rule.look->seconds;
    turn->looked = true;
  }
  perform(rule.bml);
  turn->bml_blocks = rule.bml.size();
  return *turn;
}

void Agent::speak(const std::string& text, float late) {
  speech_.start(text);
  speech_start_ = clock_ - static_cast<double>(late);
  talking_ = true;
  face_.set_speaking(true);
  face_.give_region(Region::Mouth);
  face_.set_region_gain(Region::Mouth, kSpeakingMouthGain, 0.2f);
}

void Agent::perform(const std::vector<BmlBlock>& blocks) {
  double start = clock_;
  for (const auto& p : performances_) start = std::max(start, p.start + p.player->duration());
  for (const BmlBlock& b : blocks) {
    auto player = std::make_unique<BmlPlayer>(b, face_, bank_, [this](const FaceBehaviour& s, float late) {
      speak(s.text, late);
    });
    for (const auto& w : b.warnings) warnings_.push_back(w.text());
    for (const auto& w : player->warnings()) warnings_.push_back(w);
    const float length = player->duration();
    performances_.push_back({std::move(player), start, 0});
    start += length;
  }
}

// What the frame shows: mien's face where it owns the face, the speech layer's mouth
// (over the mood's scaled-down mouth) while the agent talks.
void Agent::compose() {
  const double t = clock_ - speech_start_;
  if (talking_ && !speech_.speaking(static_cast<float>(t))) {
    talking_ = false;
    face_.set_speaking(false);
    face_.claim_region(Region::Mouth);
    face_.set_region_gain(Region::Mouth, 1.0f, 0.3f);
  }
  face_.write_to(frame_);
  if (talking_) speech_.mouth(static_cast<float>(t), frame_, face_.weights());
}

void Agent::play(float seconds, const FrameSink& sink) {
  const float dt = 1.0f / fps_;
  const int frames = std::max(1, static_cast<int>(seconds * fps_ + 0.5f));
  for (int f = 0; f < frames; ++f) {
    mood_.decay(dt);
    const Emotion now = mood_.dominant();
    // Follow the mood when it changes on its own (e.g. anger fading to neutral), but
    // do not re-pick while the same emotion merely decays.
    if (now != showing_ && !(now == Emotion::Neutral && showing_ == Emotion::Neutral)) show(now, mood_.intensity(), nullptr);
    mix(nullptr);
    for (auto& p : performances_) {
      if (clock_ >= p.start) p.player->advance(static_cast<float>(clock_ - p.start));
      const auto& fb = p.player->feedback();
      if (clock_ >= p.start)
        for (; p.fed < fb.size(); ++p.fed) feedback_.push_back(fb[p.fed]);
    }
    std::erase_if(performances_, [](const Performance& p) { return p.player->done(); });
    if (look_until_ >= 0 && clock_ >= look_until_) {
      face_.look_ahead();
      look_until_ = -1;
    }
    face_.update(dt);
    clock_ += dt;
    compose();
    if (sink) sink(Frame{clock_, frame_, current(), talking_, face_.liveliness()});
  }
}

float turn_seconds(const Turn& turn, float minimum) {
  const float reading = 0.6f + 0.06f * static_cast<float>(turn.reply.size() + turn.user.size() / 2);
  return std::max(minimum, reading);
}

std::vector<Turn> run_script(Agent& agent, const std::vector<ScriptLine>& script, const FrameSink& sink) {
  agent.play(0.5f, sink);  // a moment of neutral before the first line
  for (const ScriptLine& l : script) {
    if (l.user.empty()) {
      agent.play(l.wait, sink);
      continue;
    }
    const Turn t = agent.say(l.user);
    agent.play(turn_seconds(t), sink);
  }
  return {agent.turns().begin(), agent.turns().end()};
}

std::string transcript(const std::vector<Turn>& turns) {
  std::string out = "# mien-eca-demo transcript\n\n";
  char buf[256];
  for (const Turn& t : turns) {
    out += "turn " + std::to_string(t.number) + "\n";
    out += "  user:    " + t.user + "\n";
    out += "  agent:   " + t.reply + "\n";
    if (t.emotion == Emotion::Neutral) {
      out += "  face:    neutral\n";
    } else if (t.missing) {
      std::snprintf(buf, sizeof buf, "  face:    %s %.2f (no variant in the bank: neutral)\n",
                    std::string(name_of(t.emotion)).c_str(), double(t.intensity));
      out += buf;
    } else {
      std::snprintf(buf, sizeof buf, "  face:    %s %.2f, variant %d (%s)\n", std::string(name_of(t.emotion)).c_str(),
                    double(t.intensity), t.variant, t.variant_id.c_str());
      out += buf;
    }
    if (t.also != Emotion::Neutral) {
      std::snprintf(buf, sizeof buf, "  mixed:   %s %.2f\n", std::string(name_of(t.also)).c_str(),
                    double(t.also_intensity));
      out += buf;
    }
    if (t.looked) out += "  gaze:    looks away (rule)\n";
    if (t.bml_blocks) out += "  bml:     " + std::to_string(t.bml_blocks) + " block(s)\n";
  }
  return out;
}

}  // namespace mien::eca
