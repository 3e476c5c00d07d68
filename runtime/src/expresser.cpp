// expresser.cpp — variant picking and playback for one agent.
//
// Timeline of a variant with K keyframes (key k's pose scaled by the intensity gain):
//   Play:  [0, attack)             from-pose (whatever the face showed) -> key 0
//          [attack, attack+(K-1)T) key k -> key k+1, T = frames_per_key / fps each
//   Hold:  the last key, for hold_frames / fps (forever with AfterPlay::Hold)
//   Relax: last key -> neutral (relax_seconds, or T before a loop), then Rest / Play
// Every segment uses cosine easing, so weights are continuous and their per-frame
// change is at most (pi/2) * gain * dt / (shortest segment).
//
// Layers (compose(), only when one is in use; otherwise weights() is the pose itself):
//   out[c] = max( pose[c] * share0[r] , mix_m[c] * share_m[r] , driven[c] ) * gain[r]
// for control c in region r, then the living-face layer (blinks, gaze, look-at,
// breathing) on top. share_l[r] is layer l's share of region r (blend_priorities.tsv),
// moving at most kShareRate per second; gains, mix amounts and driven controls ease over >= kMinEaseSeconds.
#include "mien/expresser.hpp"

#include "lanes.hpp"
#include "liveliness_engine.hpp"
#include "mien/data/blend_priorities_data.hpp"
#include "playback_kernels.hpp"
#include "random.hpp"
#include "table_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <new>

namespace mien {
namespace {

constexpr std::uint16_t kNoPick = 0xFFFF;
// Expresser::layer_hint_: what the agent's next layered frame is likely to read beyond
// the lines every layered frame reads (a prefetch hint only: a wrong hint costs time,
// never a result). Bit kHintMix << i: mix i plays or fades (its header line).
constexpr std::uint8_t kHintRebuild = 1;  // the overlay and per-control gains rebuild: every active mix's lines
constexpr std::uint8_t kHintDriven = 2;   // the driven slots: one eases, or some are in use and the overlay rebuilds
constexpr std::uint8_t kHintMix = 4;
static_assert(kMaxBlends <= 6, "layer_hint_ has a bit per mix slot");
constexpr float kInvQ = 1.0f / 65535.0f;

bool finite_nonneg(float x) noexcept { return std::isfinite(x) && x >= 0.0f; }
bool unit(float x) noexcept { return x >= 0.0f && x <= 1.0f; }  // false for NaN
bool positive(float x) noexcept { return std::isfinite(x) && x > 0.0f; }

// --- runtime/data/blend_priorities.tsv, parsed at compile time ------------------------
struct Priorities {
  std::array<std::array<float, kRegionCount>, kEmotionCount> p{};  // Neutral row stays 0
  int bad_line = 0;
  int rows = 0;
};

constexpr Priorities parse_priorities(std::string_view text) {
  using namespace table;
  Priorities out;
  int line_no = 0;
  while (!text.empty()) {
    std::string_view rest = next_line(text);
    ++line_no;
    const std::string_view name = next_field(rest);
    if (name.empty() || name[0] == '#') continue;
    std::size_t e = 0;
    for (std::size_t i = 1; i < kEmotionCount; ++i)
      if (name_of(static_cast<Emotion>(i)) == name) e = i;
    bool ok = e != 0;
    for (std::size_t r = 0; r < kRegionCount; ++r) {
      float v = -1.0f;
      ok = ok && parse_number(next_field(rest), v) && v >= 0.0f && v <= 1.0f;
      if (ok) out.p[e][r] = v;
    }
    if (!ok || trimmed(rest).empty()) {
      if (out.bad_line == 0) out.bad_line = line_no;
      continue;
    }
    ++out.rows;
  }
  return out;
}

constexpr Priorities kPriorities = parse_priorities(data::kBlendPrioritiesTsv);
static_assert(kPriorities.bad_line == 0,
              "runtime/data/blend_priorities.tsv has a malformed row (EMOTION 5 x priority REASON)");
static_assert(kPriorities.rows == 6, "runtime/data/blend_priorities.tsv needs one row per basic emotion");

float priority(Emotion e, std::size_t region) noexcept { return kPriorities.p[index_of(e)][region]; }

// A layer's share of a region given its claim and the strongest claim there.
float share_for(float claim, float strongest) noexcept {
  if (!(strongest > 1e-6f)) return 1.0f;
  return std::clamp((claim / strongest - 0.5f) * 2.0f, 0.0f, 1.0f);
}

float toward(float x, float target, float max_step) noexcept {
  return x + std::clamp(target - x, -max_step, max_step);
}

// The weight of key-frame playback at time t (no transition in: key 0 at t = 0, keys
// eased one interval apart, the last key held).
float key_value(const std::uint16_t* keys, std::size_t K, std::size_t C, std::size_t c, std::size_t j, float e,
                float scale) noexcept {
  if (j + 1 >= K) return std::min(1.0f, static_cast<float>(keys[(K - 1) * C + c]) * scale);
  const float a = static_cast<float>(keys[j * C + c]), b = static_cast<float>(keys[(j + 1) * C + c]);
  return std::min(1.0f, (a + (b - a) * e) * scale);
}

Status check_liveliness(const LivelinessOptions& o) noexcept {
  if (!(unit(o.blink) && unit(o.gaze) && unit(o.breathing) && unit(o.head_motion) && unit(o.stillness)))
    return make_error(Errc::InvalidArgument, "liveliness dials must be in [0,1]");
  const BlinkStatistics& b = o.blinks;
  if (!(positive(b.rest_per_minute) && positive(b.speaking_per_minute) && positive(b.surprised_factor) &&
        finite_nonneg(b.interval_sigma) && finite_nonneg(b.min_interval_seconds) && unit(b.double_share) &&
        positive(b.double_gap_seconds) && positive(b.close_seconds) && finite_nonneg(b.closed_seconds) &&
        positive(b.open_seconds) && unit(b.suppress_above)))
    return make_error(Errc::InvalidArgument, "blink statistics must be positive rates and durations, shares in [0,1]");
  const GazeOptions& g = o.gaze_options;
  if (!(unit(g.eye_contact_listening) && unit(g.eye_contact_speaking) && positive(g.mean_fixation_seconds) &&
        finite_nonneg(g.away_degrees) && finite_nonneg(g.microsaccade_degrees) && positive(g.eye_yaw_degrees) &&
        positive(g.eye_pitch_degrees) && positive(g.head_yaw_degrees) && positive(g.head_pitch_degrees) &&
        finite_nonneg(g.eye_comfort_degrees) && positive(g.eye_seconds) && positive(g.head_seconds)))
    return make_error(Errc::InvalidArgument, "gaze options must be finite, angles and times positive");
  if (!positive(o.breaths_per_minute)) return make_error(Errc::InvalidArgument, "breaths_per_minute must be > 0");
  return {};
}

}  // namespace

float Layers::Ease::at() const noexcept {
  if (!(t < seconds)) return to;
  return from + (to - from) * kernels::ease(t * inv);
}

void Layers::Ease::start(float now, float target, float secs) noexcept {
  from = now;
  to = target;
  t = 0.0f;
  seconds = std::max(secs, Expresser::kMinEaseSeconds);
  inv = 1.0f / seconds;
}

// The living-face state lives in opaque storage so the public header does not carry
// the engine's internals.
static_assert(sizeof(live::State) <= 256 && alignof(live::State) <= 16, "grow Layers::live_state_");
static_assert(sizeof(live::Controls) <= 64 && alignof(live::Controls) <= 8, "grow Layers::live_controls_");
#define MIEN_LIVE_STATE(l) (*std::launder(reinterpret_cast<live::State*>((l).live_state_.data())))
#define MIEN_LIVE_STATE_C(l) (*std::launder(reinterpret_cast<const live::State*>((l).live_state_.data())))
#define MIEN_LIVE_CONTROLS(l) (*std::launder(reinterpret_cast<live::Controls*>((l).live_controls_.data())))

// Issue 26: an agent that plays one emotion at a time stays under 1 KB; the layers are
// the caller's (Layers).
static_assert(sizeof(Expresser) <= 1024, "a single-emotion agent must stay <= 1 KB: move state into Layers");

float cosine_ease(float f) noexcept { return kernels::ease(f); }

Result<Expresser> Expresser::create(const Bank& bank, const ExpresserOptions& o) noexcept {
  if (bank.control_count() == 0)
    return make_error(Errc::InvalidArgument, "bank is not open (it has no controls)");
  if (!std::isfinite(o.transition_seconds))
    return make_error(Errc::InvalidArgument, "transition_seconds must be finite");
  if (!finite_nonneg(o.relax_seconds)) return make_error(Errc::InvalidArgument, "relax_seconds must be >= 0");
  if (!std::isfinite(o.max_gain) || o.max_gain < 1.0f)
    return make_error(Errc::InvalidArgument, "max_gain must be >= 1");
  if (!finite_nonneg(o.rating_preference))
    return make_error(Errc::InvalidArgument, "rating_preference must be >= 0");
  if (!std::isfinite(o.intensity_width) || o.intensity_width <= 0.0f)
    return make_error(Errc::InvalidArgument, "intensity_width must be > 0");
  if (Status live = check_liveliness(o.liveliness); !live) return live.error();
  if (o.liveliness.enabled)
    return make_error(Errc::InvalidArgument,
                      "liveliness.enabled needs layer storage: create(bank, options, layers) or LayeredExpresser");
  Expresser x;
  x.bank_ = &bank;
  x.options_ = o;
  x.control_count_ = static_cast<std::uint16_t>(bank.control_count());
  x.key_s_ = bank.timing().key_seconds();
  x.inv_key_s_ = 1.0f / x.key_s_;
  x.hold_s_ = bank.timing().hold_seconds();
  x.after_play_ = o.after_play;
  x.rng_ = o.seed ^ 0x6D69656E2D657870ull;  // "mien-exp": seed 0 still gives a good stream
  for (auto& r : x.recent_) r.fill(kNoPick);
  x.dirty_ = true;
  for (std::size_t c = 0; c < x.control_count_; ++c)
    x.region_[c] = static_cast<std::uint8_t>(index_of(classify_control(bank.control(c)).region));
  return x;
}

Result<Expresser> Expresser::create(const Bank& bank, const ExpresserOptions& o, Layers& layers) noexcept {
  ExpresserOptions off = o;
  off.liveliness.enabled = false;
  auto made = create(bank, off);
  if (!made) return made.error();
  Expresser& x = made.value();
  x.options_.liveliness.enabled = o.liveliness.enabled;
  (void)x.attach_layers(layers);  // bound: cannot fail
  return x;
}

// A fresh layer state for this agent: what create() set before the layers moved out.
void Expresser::init_layers(Layers& L) const noexcept {
  L = Layers{};
  L.share_.fill(1.0f);
  L.share_to_.fill(1.0f);
  L.gain_now_.fill(1.0f);
  for (auto& g : L.gain_) g = Ease{1.0f, 1.0f, 0.0f, 0.0f, 0.0f};
  new (L.live_controls_.data()) live::Controls(live::resolve(*bank_));
  new (L.live_state_.data()) live::State();
  live::init(MIEN_LIVE_STATE(L), options_.seed, options_.liveliness);
}

Status Expresser::attach_layers(Layers& layers) noexcept {
  if (!bank_) return make_error(Errc::InvalidArgument, "attach_layers: the expresser is not bound to a bank");
  if (layers_ == &layers) return {};
  if (layers_) {
    layers = *layers_;  // carry the state over: the face goes on as it was
  } else {
    init_layers(layers);
  }
  layers_ = &layers;
  if (options_.liveliness.enabled) layered_ = true;
  return {};
}

void Expresser::detach_layers() noexcept {
  if (!layers_) return;
  layers_ = nullptr;
  layered_ = false;
  options_.liveliness.enabled = false;
  dirty_ = true;  // weights() reads pose_ again: recompute it at the next update()
}

Status attach_layers(std::span<Expresser> agents, std::span<Layers> layers) noexcept {
  const std::size_t n = std::min(agents.size(), layers.size());
  for (std::size_t i = 0; i < n; ++i)
    if (Status s = agents[i].attach_layers(layers[i]); !s) return s;
  return {};
}

Result<LayeredExpresser> LayeredExpresser::create(const Bank& bank, const ExpresserOptions& o) noexcept {
  LayeredExpresser x;
  auto made = Expresser::create(bank, o, x.own_);
  if (!made) return made.error();
  static_cast<Expresser&>(x) = made.value();  // points at x.own_
  return x;
}

float Expresser::scale_of(float intensity, float natural) const noexcept {
  return std::min(options_.max_gain, intensity / natural);
}

int Expresser::pick(Emotion emotion, float intensity) noexcept {
  const std::size_t n = bank_->variant_count(emotion);
  if (n <= 1) return 0;
  const auto& recent = recent_[index_of(emotion)];
  auto weight = [&](std::size_t i) {
    if (i == recent[0]) return 0.0f;  // never the same variant twice in a row
    const VariantView v = bank_->variant(emotion, i);
    const float r = v.rating;
    const float rated = 1.0f + options_.rating_preference * (r > 0.0f ? 2.0f * (r - 1.0f) / 9.0f : 1.0f);
    const float d = (intensity - v.natural_intensity) / options_.intensity_width;
    const float fit = std::exp(-d * d) + 0.05f;
    float w = rated * fit;
    for (std::size_t k = 1; k < kRecentPicks; ++k)
      if (i == recent[k]) w *= 0.35f;  // spread: recently shown variants are less likely
    return w;
  };
  float total = 0.0f;
  for (std::size_t i = 0; i < n; ++i) total += weight(i);
  float x = rnd::uniform01(rng_) * total;
  std::size_t chosen = n;
  for (std::size_t i = 0; i < n; ++i) {
    const float w = weight(i);
    if (w <= 0.0f) continue;
    chosen = i;
    if (x < w) break;
    x -= w;
  }
  return static_cast<int>(chosen < n ? chosen : 0);
}

void Expresser::snapshot_from() noexcept {
  std::copy_n(pose_.begin(), control_count_, from_.begin());
}

void Expresser::start_relax(float seconds, bool then_loop) noexcept {
  phase_ = Phase::Relax;
  t_ = 0.0f;
  relax_s_ = seconds > 0.0f ? seconds : key_s_;
  inv_relax_ = 1.0f / relax_s_;
  loop_after_relax_ = then_loop;
  dirty_ = true;
}

void Expresser::restart_play(float attack_seconds) noexcept {
  phase_ = Phase::Play;
  attack_ = attack_seconds > 0.0f ? attack_seconds : key_s_;
  inv_attack_ = 1.0f / attack_;
  dirty_ = true;
}

ExpressResult Expresser::express(Emotion emotion, float intensity) noexcept {
  ExpressResult res;
  if (!bank_) {
    res.status = ExpressStatus::NoVariant;
    return res;
  }
  if (!(intensity >= 0.0f && intensity <= 1.0f)) {  // also catches NaN
    intensity = std::isnan(intensity) ? 0.0f : std::clamp(intensity, 0.0f, 1.0f);
    res.status = ExpressStatus::IntensityClamped;
  }
  snapshot_from();
  if (emotion == Emotion::Neutral || bank_->variant_count(emotion) == 0) {
    if (emotion != Emotion::Neutral) res.status = ExpressStatus::NoVariant;
    emotion_ = Emotion::Neutral;
    variant_ = -1;
    intensity_ = 0.0f;
    keys_ = nullptr;
    start_relax(options_.relax_seconds, false);
    claims_dirty_ = true;
    return res;
  }
  const int idx = pick(emotion, intensity);
  const VariantView v = bank_->variant(emotion, static_cast<std::size_t>(idx));
  keys_ = v.keys;
  key_count_ = v.key_count;
  scale_ = scale_of(intensity, v.natural_intensity) * kInvQ;
  emotion_ = emotion;
  variant_ = idx;
  intensity_ = intensity;
  remember(emotion, idx);
  if (phase_ == Phase::Rest) snap_shares_ = true;
  claims_dirty_ = true;
  t_ = 0.0f;
  restart_play(options_.transition_seconds);
  res.emotion = emotion;
  res.variant = idx;
  return res;
}

void Expresser::update(float dt) noexcept {
  if (control_count_ == 0) return;  // unbound
  if (!(dt > 0.0f && std::isfinite(dt))) dt = 0.0f;  // ignores negative, NaN and infinite dt
  play_primary(dt);
  if (layered_) compose(dt);
}

// What primary_step() leaves to primary_finish().
constexpr std::uint8_t kBlendFrom = 1, kBlendKeys = 2, kFade = 3;
// primary_step() and primary_finish() are compiled into play_primary() and into
// update_all(), each as one piece of code: as calls, the single-emotion crowd got
// slower (the step went through memory).
#if defined(__GNUC__) || defined(__clang__)
#define MIEN_INLINE_STEP inline __attribute__((always_inline))
#else
#define MIEN_INLINE_STEP inline
#endif

MIEN_INLINE_STEP void Expresser::primary_finish(const PrimaryStep& s, float e) noexcept {
  using namespace kernels;
  const std::size_t C = control_count_;
  float* out = pose_.data();
  switch (s.kind) {
    case kBlendFrom: blend_from(out, from_.data(), keys_, C, scale_, e); break;
    case kBlendKeys: blend_keys(out, s.k0, s.k0 + C, C, scale_, e); break;
    case kFade: fade(out, from_.data(), C, 1.0f - e); break;
    default: break;
  }
}

MIEN_INLINE_STEP Expresser::PrimaryStep Expresser::primary_step(float dt) noexcept {
  using namespace kernels;
  const std::size_t C = control_count_;
  t_ += dt;
  float* out = pose_.data();
  for (;;) {
    switch (phase_) {
      case Phase::Rest:
        if (dirty_) std::fill_n(out, C, 0.0f);
        dirty_ = false;
        return {};
      case Phase::Play: {
        const float total = attack_ + static_cast<float>(key_count_ - 1) * key_s_;
        if (t_ >= total) {
          t_ -= total;
          phase_ = Phase::Hold;
          dirty_ = true;
          continue;
        }
        if (t_ < attack_) {
          return {nullptr, t_ * inv_attack_, kBlendFrom};
        }
        if (key_count_ < 2) {  // a single key: the attack leads straight to the hold
          t_ -= attack_;
          phase_ = Phase::Hold;
          dirty_ = true;
          continue;
        }
        const float u = (t_ - attack_) * inv_key_s_;
        std::size_t j = static_cast<std::size_t>(u);
        if (j > static_cast<std::size_t>(key_count_) - 2) j = key_count_ - 2;
        return {keys_ + j * C, u - static_cast<float>(j), kBlendKeys};
      }
      case Phase::Hold: {
        const bool leaving = after_play_ != AfterPlay::Hold && t_ >= hold_s_;
        if (dirty_ || leaving) {
          scale_key(out, keys_ + static_cast<std::size_t>(key_count_ - 1) * C, C, scale_);
          dirty_ = false;
        }
        if (!leaving) return {};
        t_ -= hold_s_;
        snapshot_from();
        const float carry = t_;
        if (after_play_ == AfterPlay::Loop) {
          start_relax(key_s_, true);
        } else {
          start_relax(options_.relax_seconds, false);
        }
        t_ = carry;
        continue;
      }
      case Phase::Relax: {
        if (t_ >= relax_s_) {
          t_ -= relax_s_;
          std::fill_n(from_.begin(), C, 0.0f);
          if (loop_after_relax_ && keys_) {
            // A very long dt must not spin through many loops: drop whole cycles.
            const float cycle = key_s_ + static_cast<float>(key_count_ - 1) * key_s_ + hold_s_ + key_s_;
            if (t_ > cycle) t_ = std::fmod(t_, cycle);
            if (!(t_ >= 0.0f)) t_ = 0.0f;
            restart_play(key_s_);
          } else {
            phase_ = Phase::Rest;
            emotion_ = Emotion::Neutral;
            variant_ = -1;
            dirty_ = true;
          }
          continue;
        }
        return {nullptr, t_ * inv_relax_, kFade};
      }
    }
    return {};
  }
}

void Expresser::play_primary(float dt) noexcept {
  const PrimaryStep s = primary_step(dt);
  if (s.kind) primary_finish(s, kernels::ease(s.f));
}

void Expresser::remember(Emotion emotion, int idx) noexcept {
  auto& recent = recent_[index_of(emotion)];
  for (std::size_t k = kRecentPicks - 1; k > 0; --k) recent[k] = recent[k - 1];
  recent[0] = static_cast<std::uint16_t>(idx);
}

// --- layers ---------------------------------------------------------------------------

void Expresser::layer_on() noexcept {
  layer_hint_ = 0xFF;  // a layered call changed something: the next frame reads it all
  if (layered_) return;
  Layers& L = *layers_;
  // weights() switches to L.out_: it must show what it showed until the next update().
  std::copy_n(pose_.begin(), control_count_, L.out_.begin());
  std::fill_n(L.mult_.begin(), control_count_, 1.0f);
  L.unit_mult_ = true;
  for (std::size_t r = 0; r < kRegionCount; ++r) {
    L.gain_now_[r] = L.gain_[r].at();
    L.unit_mult_ = L.unit_mult_ && L.share_[r] == 1.0f && L.gain_now_[r] == 1.0f;
  }
  if (!L.unit_mult_)
    for (std::size_t c = 0; c < control_count_; ++c) L.mult_[c] = L.share_[region_[c]] * L.gain_now_[region_[c]];
  layered_ = true;
}

// From the flags that decide what the next frame's compose_layers() reads.
void Expresser::set_layer_hint() noexcept {
  const Layers& L = *layers_;
  const bool rebuild = L.shares_moving_ || L.gains_moving_ || L.mix_busy_ || L.driven_easing_ || claims_dirty_;
  const bool driven = L.driven_easing_ || (rebuild && L.driven_used_);
  layer_hint_ = static_cast<std::uint8_t>((rebuild ? kHintRebuild : 0u) | (driven ? kHintDriven : 0u) |
                                          (static_cast<unsigned>(L.mix_busy_) * kHintMix));
}

bool Expresser::layers_idle() const noexcept {
  const Layers& L = *layers_;
  if (options_.liveliness.enabled || L.look_) return false;
  for (const Mix& m : L.mix_)
    if (m.active()) return false;
  for (const Driven& d : L.driven_)
    if (d.control >= 0) return false;
  for (std::size_t r = 0; r < kRegionCount; ++r)
    if (L.share_[r] != 1.0f || L.gain_[r].moving() || L.gain_[r].to != 1.0f) return false;
  return !live::active(MIEN_LIVE_STATE_C(L));
}

ExpressResult Expresser::blend(Emotion emotion, float intensity, float fade_seconds) noexcept {
  ExpressResult res;
  if (!bank_ || emotion == Emotion::Neutral || bank_->variant_count(emotion) == 0) {
    res.status = ExpressStatus::NoVariant;
    return res;
  }
  if (!layers_) {
    res.status = ExpressStatus::NoLayers;
    return res;
  }
  Layers& L = *layers_;
  if (!unit(intensity)) {
    intensity = std::isnan(intensity) ? 0.0f : std::clamp(intensity, 0.0f, 1.0f);
    res.status = ExpressStatus::IntensityClamped;
  }
  if (!std::isfinite(fade_seconds)) fade_seconds = 0.0f;
  res.emotion = emotion;
  for (std::size_t i = 0; i < kMaxBlends; ++i) {
    Mix& m = L.mix_[i];
    if (m.emotion != emotion) continue;
    m.amount.start(m.amount.at(), intensity, fade_seconds);
    L.mix_busy_ = static_cast<std::uint8_t>(L.mix_busy_ | (1u << i));
    claims_dirty_ = L.overlay_dirty_ = true;
    layer_hint_ = 0xFF;
    res.variant = m.variant;
    return res;
  }
  if (intensity == 0.0f) return res;  // not mixed in, nothing to fade out
  Mix* slot = nullptr;
  for (Mix& m : L.mix_)
    if (!m.active()) {
      slot = &m;
      break;
    }
  if (!slot) {
    res.status = ExpressStatus::NoFreeSlot;
    res.emotion = Emotion::Neutral;
    return res;
  }
  const int idx = pick(emotion, intensity);
  remember(emotion, idx);
  const VariantView v = bank_->variant(emotion, static_cast<std::size_t>(idx));
  Mix& m = *slot;
  m.keys = v.keys;
  m.key_count = v.key_count;
  m.scale = scale_of(1.0f, v.natural_intensity) * kInvQ;
  m.t = 0.0f;
  m.amount = Ease{};
  m.amount.start(0.0f, intensity, fade_seconds);
  m.emotion = emotion;
  m.variant = static_cast<std::int16_t>(idx);
  m.n = 0;
  const std::size_t C = control_count_;
  for (std::size_t c = 0; c < C; ++c) {
    bool moves = false;
    for (std::size_t k = 0; k < m.key_count && !moves; ++k) moves = m.keys[k * C + c] != 0;
    if (moves) {
      m.control[m.n] = static_cast<std::uint8_t>(c);
      m.value[m.n] = 0.0f;
      ++m.n;
    }
  }
  m.fresh = true;
  m.posed = false;
  L.mix_busy_ = static_cast<std::uint8_t>(L.mix_busy_ | (1u << (slot - L.mix_.data())));
  m.share.fill(0.0f);
  claims_dirty_ = L.overlay_dirty_ = true;
  layer_on();
  res.variant = idx;
  return res;
}

float Expresser::blend_amount(Emotion emotion) const noexcept {
  if (!layers_) return 0.0f;
  const Layers& L = *layers_;
  for (const Mix& m : L.mix_)
    if (m.active() && m.emotion == emotion) return m.amount.at();
  return 0.0f;
}

Status Expresser::drive(std::size_t control, float amount, float seconds) noexcept {
  if (!bank_) return make_error(Errc::InvalidArgument, "the expresser is not bound to a bank");
  if (control >= control_count_) return make_error(Errc::InvalidArgument, "drive: no such control in the bank");
  if (!unit(amount)) return make_error(Errc::InvalidArgument, "drive: amount must be in [0,1]");
  if (!finite_nonneg(seconds)) return make_error(Errc::InvalidArgument, "drive: seconds must be >= 0");
  if (!layers_) return make_error(Errc::InvalidArgument, "drive: the agent has no layer storage (attach_layers)");
  Layers& L = *layers_;
  for (std::size_t i = 0; i < kMaxDriven; ++i) {
    Driven& d = L.driven_[i];
    if (d.control == static_cast<std::int16_t>(control)) {
      d.value.start(d.value.at(), amount, seconds);
      d.now = d.value.from;
      L.driven_easing_ = static_cast<std::uint8_t>(L.driven_easing_ | (1u << i));
      L.overlay_dirty_ = true;
      layer_hint_ = 0xFF;
      return {};
    }
  }
  if (amount == 0.0f) return {};
  for (std::size_t i = 0; i < kMaxDriven; ++i) {
    Driven& d = L.driven_[i];
    if (d.control < 0) {
      d.control = static_cast<std::int16_t>(control);
      L.driven_used_ = static_cast<std::uint8_t>(L.driven_used_ | (1u << i));
      d.value = Ease{};
      d.value.start(0.0f, amount, seconds);
      d.now = 0.0f;
      L.driven_easing_ = static_cast<std::uint8_t>(L.driven_easing_ | (1u << i));
      L.overlay_dirty_ = true;
      layer_on();
      return {};
    }
  }
  return make_error(Errc::CapacityExceeded, "drive: kMaxDriven controls are already driven");
}

bool Expresser::set_region_gain(Region r, float gain, float seconds) noexcept {
  const std::size_t i = index_of(r);
  if (i >= kRegionCount || !bank_ || !layers_) return false;
  Layers& L = *layers_;
  gain = std::isnan(gain) ? 1.0f : std::clamp(gain, 0.0f, 1.0f);
  if (!std::isfinite(seconds)) seconds = 0.0f;
  if (L.gain_[i].to == gain) return true;
  L.gain_[i].start(L.gain_[i].at(), gain, seconds);
  L.gains_moving_ = true;
  layer_on();
  return true;
}

float Expresser::region_gain(Region r) const noexcept {
  const std::size_t i = index_of(r);
  if (i >= kRegionCount) return 0.0f;
  return layers_ ? layers_->gain_[i].at() : 1.0f;
}

void Expresser::give_region(Region r) noexcept {
  if (index_of(r) < kRegionCount) given_ = static_cast<std::uint8_t>(given_ | (1u << index_of(r)));
}

void Expresser::claim_region(Region r) noexcept {
  if (index_of(r) < kRegionCount) given_ = static_cast<std::uint8_t>(given_ & ~(1u << index_of(r)));
}

void Expresser::write_to(std::span<float> controls) const noexcept {
  const std::span<const float> w = weights();
  if (controls.size() < w.size()) return;
  for (std::size_t c = 0; c < w.size(); ++c)
    if ((given_ & (1u << region_[c])) == 0) controls[c] = w[c];
}

bool Expresser::look_at(float yaw_degrees, float pitch_degrees) noexcept {
  if (!bank_ || !layers_ || !std::isfinite(yaw_degrees) || !std::isfinite(pitch_degrees)) return false;
  Layers& L = *layers_;
  L.look_ = true;
  L.look_yaw_ = yaw_degrees;
  L.look_pitch_ = pitch_degrees;
  layer_on();
  return true;
}

void Expresser::look_ahead() noexcept {
  if (layers_) layers_->look_ = false;
}

void Expresser::set_speaking(bool speaking) noexcept { speaking_ = speaking; }

Status Expresser::set_liveliness(const LivelinessOptions& o) noexcept {
  if (!bank_) return make_error(Errc::InvalidArgument, "the expresser is not bound to a bank");
  if (Status ok = check_liveliness(o); !ok) return ok;
  if (!layers_) {
    if (o.enabled)
      return make_error(Errc::InvalidArgument, "set_liveliness: the living face needs layer storage (attach_layers)");
    options_.liveliness = o;  // kept for when storage is attached
    return {};
  }
  Layers& L = *layers_;
  options_.liveliness = o;
  live::options_changed(MIEN_LIVE_STATE(L), o);
  if (o.enabled) layer_on();
  return {};
}

LivelinessStatus Expresser::liveliness() const noexcept {
  if (!bank_ || !layers_) return {};
  return live::status(MIEN_LIVE_STATE_C(*layers_));
}

// Claims per region (each layer's aimed amount x its priority there) and the shares
// they give. Recomputed only when a claim changes: express(), blend(), a mixed emotion
// freed, the expressed emotion starting to relax.
void Expresser::retarget_shares() noexcept {
  Layers& L = *layers_;
  const float own = L.claim_showing_ ? intensity_ : 0.0f;
  std::array<float, kRegionCount> strongest;
  for (std::size_t r = 0; r < kRegionCount; ++r) {
    float q = own * priority(emotion_, r);
    for (const Mix& m : L.mix_)
      if (m.active()) q = std::max(q, m.amount.to * priority(m.emotion, r));
    strongest[r] = q;
  }
  for (std::size_t r = 0; r < kRegionCount; ++r) L.share_to_[r] = share_for(own * priority(emotion_, r), strongest[r]);
  for (Mix& m : L.mix_)
    if (m.active())
      for (std::size_t r = 0; r < kRegionCount; ++r)
        m.share_to[r] = share_for(m.amount.to * priority(m.emotion, r), strongest[r]);
  claims_dirty_ = false;
  L.shares_moving_ = true;
  L.surprised_ = emotion_ == Emotion::Surprise || emotion_ == Emotion::Fear;
  for (const Mix& m : L.mix_)
    if ((m.emotion == Emotion::Surprise || m.emotion == Emotion::Fear) && m.amount.to >= 0.3f) L.surprised_ = true;
}

void Expresser::compose(float dt) noexcept {
  if (!compose_layers(dt)) return;
  live::filters(MIEN_LIVE_STATE(*layers_));
  apply_living_face();
}

void Expresser::apply_living_face() noexcept {
  Layers& L = *layers_;
  live::apply(MIEN_LIVE_STATE_C(L), MIEN_LIVE_CONTROLS(L), L.out_.data());
}

bool Expresser::compose_layers(float dt) noexcept {
  Layers& L = *layers_;
  const std::size_t C = control_count_;
  bool mult_dirty = false;
  // Region gains, cached in L.gain_now_ while they ease.
  if (L.gains_moving_) {
    L.gains_moving_ = false;
    for (std::size_t r = 0; r < kRegionCount; ++r) {
      if (!L.gain_[r].moving()) continue;
      L.gain_[r].advance(dt);
      L.gain_now_[r] = L.gain_[r].at();
      L.gains_moving_ = L.gains_moving_ || L.gain_[r].moving();
    }
    mult_dirty = L.overlay_dirty_ = true;
  }
  // Shares move toward their targets at kShareRate (a layer starting from nothing
  // takes its target at once: its weights are 0, so nothing jumps).
  const bool showing = emotion_ != Emotion::Neutral && (phase_ == Phase::Play || phase_ == Phase::Hold);
  if (showing != L.claim_showing_) L.claim_showing_ = showing, claims_dirty_ = true;
  if (claims_dirty_) retarget_shares();
  if (L.shares_moving_) {
    const float step = kShareRate * dt;
    L.shares_moving_ = false;
    for (std::size_t r = 0; r < kRegionCount; ++r) {
      L.share_[r] = snap_shares_ ? L.share_to_[r] : toward(L.share_[r], L.share_to_[r], step);
      L.shares_moving_ = L.shares_moving_ || L.share_[r] != L.share_to_[r];
    }
    for (Mix& m : L.mix_) {
      if (!m.active()) continue;
      for (std::size_t r = 0; r < kRegionCount; ++r) {
        m.share[r] = m.fresh ? m.share_to[r] : toward(m.share[r], m.share_to[r], step);
        L.shares_moving_ = L.shares_moving_ || m.share[r] != m.share_to[r];
      }
      m.fresh = false;
    }
    mult_dirty = L.overlay_dirty_ = true;
  }
  snap_shares_ = false;
  // Mixed-in emotions: a mix's pose changes only while its keys play, its amount only
  // while it fades.
  // Only the mixes whose bit is set in mix_busy_: a frame where every mix holds its
  // pose at a steady amount reads none of their headers.
  for (std::size_t i = 0; L.mix_busy_ >> i; ++i) {
    if (!((L.mix_busy_ >> i) & 1u)) continue;
    Mix& m = L.mix_[i];
    if (!m.posed) {  // the variant's pose at m.t (amount 1), sparse
      m.t += dt;
      const float play = static_cast<float>(m.key_count - 1) * key_s_;
      const float u = std::min(m.t, play) * inv_key_s_;
      std::size_t j = static_cast<std::size_t>(u);
      if (j + 1 >= m.key_count) j = static_cast<std::size_t>(m.key_count) - 1;
      const float e = kernels::ease(u - static_cast<float>(j));
      for (std::size_t i = 0; i < m.n; ++i) m.value[i] = key_value(m.keys, m.key_count, C, m.control[i], j, e, m.scale);
      m.posed = m.t >= play;
      L.overlay_dirty_ = true;
    }
    if (m.amount.moving()) {
      m.amount.advance(dt);
      L.overlay_dirty_ = true;
      if (!m.amount.moving() && m.amount.to == 0.0f) {  // faded out: the slot is free
        m.emotion = Emotion::Neutral;
        claims_dirty_ = true;
      }
    }
    if (!m.active() || (m.posed && !m.amount.moving()))
      L.mix_busy_ = static_cast<std::uint8_t>(L.mix_busy_ & ~(1u << i));
  }
  // Driven controls: only the slots that ease (a bit each in driven_easing_), so a frame
  // without one does not read the slots' cache lines.
  for (std::size_t i = 0; L.driven_easing_ >> i; ++i) {
    if (!((L.driven_easing_ >> i) & 1u)) continue;
    Driven& d = L.driven_[i];
    d.value.advance(dt);
    d.now = d.value.at();
    if (!d.value.moving()) {
      L.driven_easing_ = static_cast<std::uint8_t>(L.driven_easing_ & ~(1u << i));
      if (d.value.to == 0.0f) {
        d.control = -1;
        L.driven_used_ = static_cast<std::uint8_t>(L.driven_used_ & ~(1u << i));
      }
    }
    L.overlay_dirty_ = true;
  }
  set_layer_hint();
  if (mult_dirty) {
    L.unit_mult_ = true;
    for (std::size_t r = 0; r < kRegionCount; ++r) L.unit_mult_ = L.unit_mult_ && L.share_[r] == 1.0f && L.gain_now_[r] == 1.0f;
    std::array<float, kRegionCount> k;
    for (std::size_t r = 0; r < kRegionCount; ++r) k[r] = L.share_[r] * L.gain_now_[r];
    // Blocks of 8, the last one overlapping (each mult_[c] is a copy of k[region_[c]]).
    kernels::for_controls(
        C,
        [&](std::size_t c) {
          for (std::size_t i = 0; i < kernels::kBlock; ++i) L.mult_[c + i] = k[region_[c + i]];
        },
        [&](std::size_t c) { L.mult_[c] = k[region_[c]]; });
  }
  // The overlay: every mixed emotion and driven control, each scaled by its share and
  // the region gain, combined by max — dense, so the per-frame pass below is one loop.
  if (L.overlay_dirty_) {
    L.overlay_dirty_ = false;
    L.has_overlay_ = false;
    std::fill_n(L.overlay_.begin(), C, 0.0f);
    for (const Mix& m : L.mix_) {
      if (!m.active()) continue;
      L.has_overlay_ = true;
      const float amount = m.amount.at();
      std::array<float, kRegionCount> k;
      for (std::size_t r = 0; r < kRegionCount; ++r) k[r] = amount * m.share[r] * L.gain_now_[r];
      for (std::size_t i = 0; i < m.n; ++i) {
        const std::size_t c = m.control[i];
        L.overlay_[c] = std::max(L.overlay_[c], m.value[i] * k[region_[c]]);
      }
    }
    for (std::size_t i = 0; L.driven_used_ >> i; ++i) {  // the slots in use only
      if (!((L.driven_used_ >> i) & 1u)) continue;
      const Driven& d = L.driven_[i];
      L.has_overlay_ = true;
      const std::size_t c = static_cast<std::size_t>(d.control);
      L.overlay_[c] = std::max(L.overlay_[c], d.now * L.gain_now_[region_[c]]);
    }
  }
  float* __restrict out = L.out_.data();
  const float* __restrict pose = pose_.data();
  const float* __restrict mult = L.mult_.data();
  const float* __restrict over = L.overlay_.data();
  if (L.has_overlay_) {
    if (L.unit_mult_)
      kernels::max_of(out, pose, over, C);
    else
      kernels::max_scaled(out, pose, mult, over, C);
  } else if (L.unit_mult_) {
    std::copy_n(pose, C, out);
  } else {
    kernels::scaled(out, pose, mult, C);
  }
  // The living face: blinks, gaze, look-at, breathing, head drift.
  live::State& ls = MIEN_LIVE_STATE(L);
  if (live::enabled(ls) || L.look_ || live::active(ls)) {  // live::enabled: options_.liveliness.enabled, kept in the state
    const live::Controls& lc = MIEN_LIVE_CONTROLS(L);
    live::Context ctx;
    ctx.speaking = speaking_;
    ctx.surprised = L.surprised_;
    for (const auto& idx : lc.index[static_cast<std::size_t>(Role::Blink)])
      if (idx >= 0) ctx.eyes_closed = std::max(ctx.eyes_closed, out[idx]);
    ctx.look_at = L.look_;
    ctx.look_yaw = L.look_yaw_;
    ctx.look_pitch = L.look_pitch_;
    live::prepare(ls, options_.liveliness, ctx, dt);  // then the filters and apply (compose, update_all)
    return true;
  }
  if (!L.has_overlay_ && !L.shares_moving_ && layers_idle()) layered_ = false;  // out_ equals pose_: weights() may read it again
  return false;
}

// The cache lines an update reads and writes, a few agents ahead, in two stages: the
// agent's own lines (its timing and pose) 2 x kPrefetchAhead agents ahead, then, once
// those are in cache and its layers_ pointer can be read without a stall, the lines of
// its Layers that a layered update touches (composed weights, per-control gains,
// overlay, the mixes' and driven controls' state, the living face) kPrefetchAhead ahead:
// they are spread over ~2 KB, too scattered for the hardware prefetcher to follow.
namespace {
constexpr std::size_t kPrefetchAhead = 3;
inline void prefetch(const void* p, bool write = true) noexcept {
#if defined(__GNUC__) || defined(__clang__)
  if (write)
    __builtin_prefetch(p, 1);
  else
    __builtin_prefetch(p, 0);
#else
  (void)p, (void)write;  // a hint only: without it the results are the same
#endif
}
template <class T>
void prefetch_range(const T& x) noexcept {
  const char* p = reinterpret_cast<const char*>(&x);
  for (std::size_t b = 0; b < sizeof(T); b += 64) prefetch(p + b);
}
}  // namespace

// `controls`: the control count of an agent already in cache (the one being updated):
// reading the far agent's own count would wait for the very line being prefetched.
// Agents of a crowd mostly share a bank; a wrong count only prefetches too few or too
// many lines.
void Expresser::prefetch_hot(const Expresser& a, std::size_t controls) noexcept {
  prefetch(&a);
  const std::size_t bytes = controls * sizeof(float);
  for (std::size_t b = 0; b < bytes; b += 64) prefetch(reinterpret_cast<const char*>(a.pose_.data()) + b);
}

void Expresser::prefetch_layers(const Expresser& a) noexcept {
  // The pose a transition or a relax starts from (read while the agent eases).
  if (a.phase_ == Phase::Relax || (a.phase_ == Phase::Play && a.t_ < a.attack_)) {
    const std::size_t bytes = a.control_count_ * sizeof(float);
    for (std::size_t b = 0; b < bytes; b += 64) prefetch(reinterpret_cast<const char*>(a.from_.data()) + b, false);
  }
  if (!a.layered_) return;
  const Layers& L = *a.layers_;
  prefetch(&L.share_);  // the layers' flags: the first line compose_layers() reads
  const std::size_t bytes = a.control_count_ * sizeof(float);
  for (std::size_t b = 0; b < bytes; b += 64) {
    prefetch(reinterpret_cast<const char*>(L.out_.data()) + b);
    prefetch(reinterpret_cast<const char*>(L.mult_.data()) + b, false);
    prefetch(reinterpret_cast<const char*>(L.overlay_.data()) + b, false);
  }
  // The mixes and driven slots only when the agent's hint says the frame reads them:
  // a mix's header while it plays or fades; when the overlay and the per-control gains
  // rebuild, every line of the mixes, the driven slots in use and the agent's region table.
  const unsigned hint = a.layer_hint_;
  for (std::size_t i = 0; i < kMaxBlends; ++i) {
    const char* m = reinterpret_cast<const char*>(&L.mix_[i]);
    if (hint & kHintRebuild) {
      // its header, shares, controls and the first 16 values (variants move few controls)
      for (std::size_t b = 0; b < offsetof(Mix, value) + 16 * sizeof(float); b += 64)
        prefetch(m + b, false);
    } else if ((hint >> i) & kHintMix) {
      prefetch(m);
    }
  }
  if (hint & kHintDriven) prefetch_range(L.driven_);
  if (hint & kHintRebuild) {
    prefetch(a.region_.data(), false);
    prefetch(&L.share_to_);  // what the expressed emotion's shares move toward (the last line of Layers)
  }
  // Not the agent's liveliness options: prepare() and apply() read the values they need
  // from the living face's state (the options only at events).
  prefetch_range(L.live_state_);
  prefetch_range(L.live_controls_);
}

// update() on every agent, in groups of lanes::kWidth agents: first each agent's
// primary_step(), then the expressed emotions' eased factors of the whole group in SIMD
// lanes (lanes::ease: the same bits as kernels::ease, and the dependent chains of
// consecutive agents overlap), then per agent its blend and layers. The living face's
// filters of lanes::kWidth agents at a time run in SIMD lanes (live::filters_wide)
// between their prepare() and apply(). Agents are independent, so running an agent's
// steps interleaved with the next agents' changes nothing.
void update_all(std::span<Expresser> agents, float dt) noexcept {
  if (!(dt > 0.0f && std::isfinite(dt))) dt = 0.0f;  // as update() does
  constexpr std::size_t W = lanes::kWidth;
  // The agents' first lines are read by the next group's primary_step(): prefetched a
  // group and kPrefetchAhead agents ahead.
  constexpr std::size_t kHotAhead = W + kPrefetchAhead;
  Expresser* pending[W];
  live::State* states[W];
  std::size_t n = 0;
  const std::size_t count = agents.size();
  const std::uint16_t* k0[W];
  std::uint8_t kind[W];
  alignas(32) float f[W] = {};
  alignas(32) float e[W];
  for (std::size_t base = 0; base < count; base += W) {
    const std::size_t m = std::min(W, count - base);
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC unroll 1  // one copy of the inlined phase machine, not kWidth
#endif
    for (std::size_t j = 0; j < m; ++j) {
      Expresser& a = agents[base + j];
      kind[j] = 0;
      if (a.control_count_ == 0) continue;  // unbound
      const Expresser::PrimaryStep st = a.primary_step(dt);
      kind[j] = st.kind;
      k0[j] = st.k0;
      f[j] = st.f;
    }
    lanes::store(e, lanes::ease(lanes::load(f, lanes::Wide{})));
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = base + j;
      if (i + kHotAhead < count) Expresser::prefetch_hot(agents[i + kHotAhead], agents[i].control_count_);
      if (i + kPrefetchAhead < count) Expresser::prefetch_layers(agents[i + kPrefetchAhead]);
      Expresser& a = agents[i];
      if (a.control_count_ == 0) continue;  // unbound
      if (kind[j]) a.primary_finish({k0[j], 0.0f, kind[j]}, e[j]);
      if (!a.layered_ || !a.compose_layers(dt)) continue;
      pending[n] = &a;
      states[n] = &MIEN_LIVE_STATE(*a.layers_);
      if (++n < W) continue;
      live::filters_wide(states);
      for (Expresser* p : pending) p->apply_living_face();
      n = 0;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {  // the last few: one at a time, the same filters
    live::filters(*states[i]);
    pending[i]->apply_living_face();
  }
}

}  // namespace mien
