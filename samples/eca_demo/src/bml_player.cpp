// bml_player.cpp — schedules a BML block's behaviours onto an Expresser (see
// bml_player.hpp). Per sync point:
//   faceLexeme / faceFacs: at start, every control of the behaviour is driven to
//     amount x lexeme weight over attackPeak - start; at relax, back over end - relax.
//     Several behaviours on one control combine by max: a control is driven to the
//     largest amount of the behaviours active on it (between their start and relax),
//     and a call is made only when that changes.
//   mien:emotion, mode express: express(emotion, intensity) at start; at relax,
//     express(Neutral) if it is still the emotion expressed last (the Expresser's own
//     relax_seconds then ease the face to neutral).
//   mien:emotion, mode blend: blend(emotion, intensity, attackPeak - start) at start,
//     blend(emotion, 0, end - relax) at relax (by max per emotion, as controls).
//   faceShift: as faceLexeme/faceFacs without the relax: the new face stays.
//   blink: AU45 (AU43 where the bank has no AU45) driven to 1 at start over
//     attackPeak - start and back at relax over end - relax, by max as faceFacs.
//   gaze: look_at(yaw, pitch) at start, look_ahead() at relax if no later gaze took
//     over; gazeShift never looks back.
//   head: NOD drives AU54 (head down) down and up once per repetition, SHAKE AU51/AU52
//     (turn left/right) left, right, ... and back to the centre, both spread evenly from
//     start to end with cosine eases, each repetition at 0.8 of the one before (mien's
//     choice: a damped oscillation); TILT drives AU55/AU56 like a faceFacs.
//   speech: the speak hook at start (the Agent's text-timed viseme layer).
//   feedback: block start at 0, every behaviour's sync points as they pass, block end.
#include "bml_player.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "mien/tools/quoted.hpp"

namespace mien::eca {
namespace {

float clamp01(float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; }

std::string describe(const FaceBehaviour& b) {
  std::string s = "<" + b.element;
  if (!b.id.empty()) s += " id=" + quoted(b.id);
  return s + "> (line " + std::to_string(b.line) + ")";
}

// The sync points feedback reports for a behaviour, by kind: index 0..3 the core ones
// (start, attackPeak/ready, relax, end), 4.. a speech's marks.
std::vector<std::size_t> feedback_points(const FaceBehaviour& b) {
  switch (b.kind) {
    case BehaviourKind::Speech:
    case BehaviourKind::Blink: {
      std::vector<std::size_t> v = {0};
      for (std::size_t m = 0; m < b.marks.size(); ++m) v.push_back(4 + m);
      v.push_back(3);
      return v;
    }
    default: return {0, 1, 2, 3};
  }
}

std::string sync_name(const FaceBehaviour& b, std::size_t k) {
  if (k >= 4) return b.marks[k - 4].id;
  const bool ready = b.kind == BehaviourKind::Gaze || b.kind == BehaviourKind::Head;
  static constexpr const char* kFace[] = {"start", "attackPeak", "relax", "end"};
  static constexpr const char* kReady[] = {"start", "ready", "relax", "end"};
  return (ready ? kReady : kFace)[k];
}

float sync_time(const FaceBehaviour& b, std::size_t k) {
  if (k >= 4) return b.marks[k - 4].time;
  const float t[] = {b.times.start, b.times.attack_peak, b.times.relax, b.times.end};
  return t[k];
}

}  // namespace

std::string BmlFeedback::text() const {
  switch (kind) {
    case Kind::BlockStart: return "blockProgress " + quoted(block) + ":start at " + std::to_string(time) + " s";
    case Kind::BlockEnd: return "blockProgress " + quoted(block) + ":end at " + std::to_string(time) + " s";
    case Kind::Warning: return "warning " + message;
    case Kind::SyncPoint: break;
  }
  return "syncPointProgress " + quoted(block) + ":" + (behaviour.empty() ? "<" + element + ">" : quoted(behaviour)) + ":" +
         name_for_message(sync) + " at " + std::to_string(time) + " s";
}

BmlPlayer::BmlPlayer(BmlBlock block, Expresser& face, const Bank& bank, SpeakHook speak)
    : block_(std::move(block)), face_(&face), bank_(&bank), speak_(std::move(speak)) {
  for (const BmlWarning& w : block_.warnings) {
    BmlFeedback f;
    f.kind = BmlFeedback::Kind::Warning;
    f.block = block_.id;
    f.message = w.text();
    feedback_.push_back(std::move(f));
  }
  const std::size_t n = block_.behaviours.size();
  targets_.resize(n);
  active_.assign(n, false);
  events_.push_back({0.0f, Ev::BlockStart, -1, 0, 0});
  for (std::size_t i = 0; i < n; ++i) {
    const FaceBehaviour& b = block_.behaviours[i];
    auto add = [&](std::size_t c, float amount) {
      auto it = std::find_if(targets_[i].begin(), targets_[i].end(), [&](const Target& t) { return t.control == c; });
      if (it == targets_[i].end()) targets_[i].push_back({c, clamp01(amount)});
      else it->amount = std::max(it->amount, clamp01(amount));
    };
    if (b.kind == BehaviourKind::Lexeme) {
      const Lexeme* lx = find_lexeme(b.lexeme);
      if (!lx) {
        warn(describe(b) + ": lexeme " + b.lexeme + " is not in the lexicon; it shows nothing");
      } else {
        for (const LexemeAu& la : lx->aus)
          for (std::size_t c : controls_for(la.au, la.side, "lexeme " + lx->name))
            add(c, b.amount * la.weight);
      }
    } else if (b.kind == BehaviourKind::Facs) {
      for (std::size_t c : controls_for(b.au, b.side, describe(b))) add(c, b.amount);
    } else if (b.kind == BehaviourKind::Blink) {
      const bool has45 = bank.find_control("AU45") >= 0;
      for (std::size_t c : controls_for(has45 ? 45 : 43, Side::Both, describe(b))) add(c, 1.0f);
    } else if (b.kind == BehaviourKind::Emotion && bank.variant_count(b.emotion) == 0) {
      warn(describe(b) + ": the bank has no variant of " + std::string(name_of(b.emotion)) + "; it shows nothing");
    } else if (b.kind == BehaviourKind::Head) {
      plan_head(i);
    }
    if (b.kind != BehaviourKind::Head || b.head == HeadLexeme::TiltLeft || b.head == HeadLexeme::TiltRight) {
      events_.push_back({b.times.start, Ev::On, 1, i, 0});
      // A behaviour that relaxes the instant it starts relaxes after its own start.
      if (!b.shift) events_.push_back({b.times.relax, Ev::Off, b.times.relax > b.times.start ? 0 : 2, i, 0});
    }
    for (std::size_t k : feedback_points(b)) events_.push_back({sync_time(b, k), Ev::Sync, 3, i, k});
  }
  events_.push_back({block_.duration(), Ev::BlockEnd, 4, n, 0});
  // Time order; at one instant relaxes before starts, then document order.
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.rank != b.rank) return a.rank < b.rank;
    if (a.behaviour != b.behaviour) return a.behaviour < b.behaviour;
    return a.index < b.index;
  });
}

// The head movement of behaviour i as drive steps (see the top of this file).
void BmlPlayer::plan_head(std::size_t i) {
  const FaceBehaviour& b = block_.behaviours[i];
  const float start = b.times.start, length = std::max(0.0f, b.times.end - b.times.start);
  const int reps = std::max(1, static_cast<int>(std::lround(b.repetition)));
  auto control = [&](int au) -> int {
    const auto c = controls_for(au, Side::Both, describe(b) + " (head " + std::string(name_of(b.head)) + ")");
    return c.empty() ? -1 : static_cast<int>(c.front());
  };
  auto key = [&](int c, float time, float amount, float seconds) {
    if (c < 0) return;
    keys_.push_back({static_cast<std::size_t>(c), clamp01(amount), seconds});
    events_.push_back({time, Ev::Key, 1, i, keys_.size() - 1});
  };
  constexpr float kDamping = 0.8f;  // each repetition at 0.8 of the one before (mien's choice)
  if (b.head == HeadLexeme::Nod) {
    const int down = control(54);
    const int swings = 2 * reps;
    const float seg = length / static_cast<float>(swings);
    float amp = b.amount;
    for (int k = 0; k < swings; ++k) {
      key(down, start + seg * static_cast<float>(k), k % 2 == 0 ? amp : 0.0f, seg);
      if (k % 2 == 1) amp *= kDamping;
    }
  } else if (b.head == HeadLexeme::Shake) {
    const int left = control(51), right = control(52);
    const int swings = 2 * reps + 1;  // left, right, ..., centre
    const float seg = length / static_cast<float>(swings);
    float amp = b.amount;
    for (int k = 0; k < swings; ++k) {
      const float t = start + seg * static_cast<float>(k);
      const bool last = k == swings - 1;
      key(left, t, !last && k % 2 == 0 ? amp : 0.0f, seg);
      key(right, t, !last && k % 2 == 1 ? amp : 0.0f, seg);
      if (k % 2 == 1) amp *= kDamping;
    }
  } else {
    for (std::size_t c : controls_for(b.head == HeadLexeme::TiltLeft ? 55 : 56, Side::Both, describe(b)))
      targets_[i].push_back({c, clamp01(b.amount)});
  }
}

void BmlPlayer::warn(const std::string& message) {
  if (std::find(warnings_.begin(), warnings_.end(), message) != warnings_.end()) return;
  warnings_.push_back(message);
  BmlFeedback f;
  f.kind = BmlFeedback::Kind::Warning;
  f.block = block_.id;
  f.message = message;
  feedback_.push_back(std::move(f));
}

// The bank controls AU<au> on `side`: sided controls are looked for as AU<n>_L / AU<n>L /
// AU<n>Left (and _R, R, Right); BOTH takes the unsided control, else both sided ones.
// A side on a bank with only the unsided control drives that one (warned once).
std::vector<std::size_t> BmlPlayer::controls_for(int au, Side side, const std::string& what) {
  const std::string base = "AU" + std::to_string(au);
  auto find_any = [&](std::initializer_list<std::string> names) -> int {
    for (const std::string& name : names)
      for (std::size_t c = 0; c < bank_->control_count(); ++c)
        if (iequals(bank_->control(c), name)) return static_cast<int>(c);
    return -1;
  };
  const int unsided = find_any({base});
  const int left = find_any({base + "_L", base + "L", base + "Left", base + "_Left"});
  const int right = find_any({base + "_R", base + "R", base + "Right", base + "_Right"});
  std::vector<std::size_t> out;
  if (side == Side::Both) {
    if (unsided >= 0) out.push_back(static_cast<std::size_t>(unsided));
    else {
      if (left >= 0) out.push_back(static_cast<std::size_t>(left));
      if (right >= 0) out.push_back(static_cast<std::size_t>(right));
    }
  } else {
    const int sided = side == Side::Left ? left : right;
    if (sided >= 0) out.push_back(static_cast<std::size_t>(sided));
    else if (unsided >= 0) {
      out.push_back(static_cast<std::size_t>(unsided));
      if (!warned_sides_) {
        warned_sides_ = true;
        warn(what + ": the bank has no sided controls (" + base + "_L/" + base +
             "_R); LEFT and RIGHT are applied to both sides");
      }
    }
  }
  if (out.empty()) warn(what + ": the bank has no control " + base + "; that part shows nothing");
  return out;
}

void BmlPlayer::advance(float now) {
  if (!std::isfinite(now)) return;
  while (next_ < events_.size() && events_[next_].time <= now) issue(events_[next_++], now);
}

void BmlPlayer::sync_feedback(const Event& e) {
  BmlFeedback f;
  f.block = block_.id;
  f.time = e.time;
  if (e.type == Ev::BlockStart || e.type == Ev::BlockEnd) {
    f.kind = e.type == Ev::BlockStart ? BmlFeedback::Kind::BlockStart : BmlFeedback::Kind::BlockEnd;
  } else {
    const FaceBehaviour& b = block_.behaviours[e.behaviour];
    f.kind = BmlFeedback::Kind::SyncPoint;
    f.behaviour = b.id;
    f.element = b.element;
    f.sync = sync_name(b, e.index);
  }
  feedback_.push_back(std::move(f));
}

void BmlPlayer::issue(const Event& e, float now) {
  if (e.type == Ev::BlockStart || e.type == Ev::BlockEnd || e.type == Ev::Sync) {
    sync_feedback(e);
    return;
  }
  const FaceBehaviour& b = block_.behaviours[e.behaviour];
  const float late = std::max(0.0f, now - e.time);
  if (e.type == Ev::Key) {
    drive_key(keys_[e.index], e.time, late, e.behaviour);
    return;
  }
  const bool on = e.type == Ev::On;
  const float ease = on ? b.times.attack_peak - b.times.start : b.times.end - b.times.relax;
  const float seconds = std::max(0.0f, ease - late);
  if (active_[e.behaviour] == on) return;
  active_[e.behaviour] = on;
  if (b.kind == BehaviourKind::Speech) {
    if (!on) return;
    PlayerCall call;
    call.kind = PlayerCall::Kind::Speak;
    call.time = e.time;
    call.behaviour = e.behaviour;
    calls_.push_back(call);
    if (speak_) speak_(b, late);
    return;
  }
  if (b.kind == BehaviourKind::Gaze) {
    PlayerCall call;
    call.time = e.time;
    call.behaviour = e.behaviour;
    if (on) {
      call.kind = PlayerCall::Kind::Look;
      call.yaw = b.yaw;
      call.pitch = b.pitch;
      face_->look_at(b.yaw, b.pitch);
      looking_ = static_cast<int>(e.behaviour);
    } else {
      if (looking_ != static_cast<int>(e.behaviour)) return;  // a later gaze took over
      looking_ = -1;
      call.kind = PlayerCall::Kind::LookAhead;
      face_->look_ahead();
    }
    calls_.push_back(call);
    return;
  }
  if (b.kind == BehaviourKind::Emotion) {
    if (b.mode == EmotionMode::Blend) {
      blend_channel(b.emotion, e.time, seconds, e.behaviour);
      return;
    }
    PlayerCall call;
    call.kind = PlayerCall::Kind::Express;
    call.time = e.time;
    call.behaviour = e.behaviour;
    if (on) {
      call.emotion = b.emotion;
      call.amount = b.amount;
      expressing_ = static_cast<int>(e.behaviour);
    } else {
      if (expressing_ != static_cast<int>(e.behaviour)) return;  // another emotion took over
      expressing_ = -1;
      call.emotion = Emotion::Neutral;
      call.amount = 0.0f;
    }
    const ExpressResult r = face_->express(call.emotion, call.amount);
    call.ok = r.status == ExpressStatus::Ok;
    if (r.status == ExpressStatus::NoVariant)
      warn(describe(b) + ": the bank has no variant of " + std::string(name_of(call.emotion)));
    calls_.push_back(call);
    return;
  }
  for (const Target& t : targets_[e.behaviour]) drive_channel(t.control, e.time, seconds, e.behaviour);
}

void BmlPlayer::drive_key(const Key& k, float time, float late, std::size_t behaviour) {
  PlayerCall call;
  call.kind = PlayerCall::Kind::Drive;
  call.time = time;
  call.behaviour = behaviour;
  call.control = k.control;
  call.amount = k.amount;
  call.seconds = std::max(0.0f, k.seconds - late);
  const Status s = face_->drive(k.control, k.amount, call.seconds);
  call.ok = s.ok();
  if (!s.ok())
    warn(describe(block_.behaviours[behaviour]) + ": drive(" + std::string(bank_->control(k.control)) +
         ") was refused: " + std::string(s.error().what()));
  calls_.push_back(call);
}

void BmlPlayer::drive_channel(std::size_t control, float time, float seconds, std::size_t behaviour) {
  // The control's value: the largest amount of the behaviours active on it.
  float value = 0.0f;
  float before = 0.0f;  // the same without `behaviour`'s change, i.e. as it was
  for (std::size_t j = 0; j < targets_.size(); ++j)
    for (const Target& t : targets_[j])
      if (t.control == control) {
        if (active_[j]) value = std::max(value, t.amount);
        const bool was = j == behaviour ? !active_[j] : active_[j];
        if (was) before = std::max(before, t.amount);
      }
  if (value == before) return;
  PlayerCall call;
  call.kind = PlayerCall::Kind::Drive;
  call.time = time;
  call.behaviour = behaviour;
  call.control = control;
  call.amount = value;
  call.seconds = seconds;
  const Status s = face_->drive(control, value, seconds);
  call.ok = s.ok();
  if (!s.ok())
    warn(describe(block_.behaviours[behaviour]) + ": drive(" + std::string(bank_->control(control)) +
         ") was refused: " + std::string(s.error().what()));
  calls_.push_back(call);
}

void BmlPlayer::blend_channel(Emotion emotion, float time, float seconds, std::size_t behaviour) {
  float value = 0.0f, before = 0.0f;
  for (std::size_t j = 0; j < block_.behaviours.size(); ++j) {
    const FaceBehaviour& b = block_.behaviours[j];
    if (b.kind != BehaviourKind::Emotion || b.mode != EmotionMode::Blend || b.emotion != emotion) continue;
    if (active_[j]) value = std::max(value, b.amount);
    const bool was = j == behaviour ? !active_[j] : active_[j];
    if (was) before = std::max(before, b.amount);
  }
  if (value == before) return;
  PlayerCall call;
  call.kind = PlayerCall::Kind::Blend;
  call.time = time;
  call.behaviour = behaviour;
  call.emotion = emotion;
  call.amount = value;
  call.seconds = seconds;
  const ExpressResult r = face_->blend(emotion, value, seconds);
  call.ok = r.status == ExpressStatus::Ok;
  if (r.status == ExpressStatus::NoVariant)
    warn(describe(block_.behaviours[behaviour]) + ": the bank has no variant of " + std::string(name_of(emotion)));
  else if (r.status == ExpressStatus::NoFreeSlot)
    warn(describe(block_.behaviours[behaviour]) + ": blend refused, " + std::to_string(kMaxBlends) +
         " other emotions are mixed in already");
  calls_.push_back(call);
}

}  // namespace mien::eca
