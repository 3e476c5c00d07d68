// expresser.cpp — variant picking and playback for one agent.
//
// Timeline of a variant with K keyframes (key k's pose scaled by the intensity gain):
//   Play:  [0, attack)             from-pose (whatever the face showed) -> key 0
//          [attack, attack+(K-1)T) key k -> key k+1, T = frames_per_key / fps each
//   Hold:  the last key, for hold_frames / fps (forever with AfterPlay::Hold)
//   Relax: last key -> neutral (relax_seconds, or T before a loop), then Rest / Play
// Every segment uses cosine easing, so weights are continuous and their per-frame
// change is at most (pi/2) * gain * dt / (shortest segment).
#include "mien/expresser.hpp"

#include "playback_kernels.hpp"

#include <algorithm>
#include <cmath>

namespace mien {
namespace {

constexpr std::uint16_t kNoPick = 0xFFFF;
constexpr float kInvQ = 1.0f / 65535.0f;

std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

float uniform01(std::uint64_t& state) noexcept {
  return static_cast<float>(splitmix64(state) >> 40) * (1.0f / 16777216.0f);
}

bool finite_nonneg(float x) noexcept { return std::isfinite(x) && x >= 0.0f; }

}  // namespace

float cosine_ease(float f) noexcept {
  // 0.5 - 0.5 cos(pi f) = 0.5 + 0.5 sin(pi (f - 1/2)); sin by its odd Taylor series
  // to y^11 on [-pi/2, pi/2] (error < 6e-8): no libm call on the per-frame path.
  if (!(f > 0.0f)) return 0.0f;  // exact at both ends (and 0 for NaN)
  if (f >= 1.0f) return 1.0f;
  const float y = 3.14159265358979f * (f - 0.5f);
  const float y2 = y * y;
  const float s =
      y * (1.0f + y2 * (-1.0f / 6 + y2 * (1.0f / 120 + y2 * (-1.0f / 5040 + y2 * (1.0f / 362880 - y2 / 39916800.0f)))));
  return 0.5f + 0.5f * s;
}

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
  float x = uniform01(rng_) * total;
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
  std::copy_n(out_.begin(), control_count_, from_.begin());
}

void Expresser::start_relax(float seconds, bool then_loop) noexcept {
  phase_ = Phase::Relax;
  t_ = 0.0f;
  relax_s_ = seconds > 0.0f ? seconds : key_s_;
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
  auto& recent = recent_[index_of(emotion)];
  for (std::size_t k = kRecentPicks - 1; k > 0; --k) recent[k] = recent[k - 1];
  recent[0] = static_cast<std::uint16_t>(idx);
  t_ = 0.0f;
  restart_play(options_.transition_seconds);
  res.emotion = emotion;
  res.variant = idx;
  return res;
}

void Expresser::update(float dt) noexcept {
  using namespace kernels;
  const std::size_t C = control_count_;
  if (C == 0) return;       // unbound
  if (dt > 0.0f && std::isfinite(dt)) t_ += dt;  // ignores negative, NaN and infinite dt
  float* out = out_.data();
  for (;;) {
    switch (phase_) {
      case Phase::Rest:
        if (dirty_) std::fill_n(out, C, 0.0f);
        dirty_ = false;
        return;
      case Phase::Play: {
        const float total = attack_ + static_cast<float>(key_count_ - 1) * key_s_;
        if (t_ >= total) {
          t_ -= total;
          phase_ = Phase::Hold;
          dirty_ = true;
          continue;
        }
        if (t_ < attack_) {
          blend_from(out, from_.data(), keys_, C, scale_, cosine_ease(t_ * inv_attack_));
          return;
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
        const std::uint16_t* k0 = keys_ + j * C;
        blend_keys(out, k0, k0 + C, C, scale_, cosine_ease(u - static_cast<float>(j)));
        return;
      }
      case Phase::Hold: {
        const bool leaving = after_play_ != AfterPlay::Hold && t_ >= hold_s_;
        if (dirty_ || leaving) {
          scale_key(out, keys_ + static_cast<std::size_t>(key_count_ - 1) * C, C, scale_);
          dirty_ = false;
        }
        if (!leaving) return;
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
        fade(out, from_.data(), C, 1.0f - cosine_ease(t_ / relax_s_));
        return;
      }
    }
    return;
  }
}

void update_all(std::span<Expresser> agents, float dt) noexcept {
  for (Expresser& a : agents) a.update(dt);
}

}  // namespace mien
