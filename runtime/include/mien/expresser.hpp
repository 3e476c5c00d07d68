// mien/expresser.hpp — one agent's face: express(emotion, intensity) picks a variant
// from a shared Bank and update(dt) plays it, producing control weights in bank
// order. Fixed-size state, no allocation, no exceptions, no I/O.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mien/bank.hpp"
#include "mien/emotion.hpp"
#include "mien/limits.hpp"
#include "mien/result.hpp"

namespace mien {

// What happens once a variant has played its keyframes and held the last one.
enum class AfterPlay : std::uint8_t {
  Hold,   // stay on the last keyframe until the next express()
  Loop,   // ease back to neutral over one key interval and play again (evolver preview)
  Relax,  // ease back to neutral over relax_seconds and rest there (emotion -> Neutral)
};

struct ExpresserOptions {
  std::uint64_t seed = 0;              // same seed + same calls = same picks, same weights
  float transition_seconds = 0.25f;    // current pose -> first keyframe; <= 0: one key interval
  AfterPlay after_play = AfterPlay::Hold;
  float relax_seconds = 0.6f;          // ease to neutral: Relax, express(Neutral), missing emotion
  float max_gain = 1.5f;               // cap on (asked intensity / natural intensity)
  float rating_preference = 1.0f;      // 0: ignore ratings; 1: a 10 is 3x as likely as a 1
  float intensity_width = 0.3f;        // how sharply the pick prefers natural ~ asked intensity
};

enum class ExpressStatus : std::uint8_t {
  Ok,
  NoVariant,         // the bank has no variant of that emotion: the face relaxes to neutral
  IntensityClamped,  // intensity was outside [0,1] or NaN and was clamped (0 for NaN)
};

struct ExpressResult {
  ExpressStatus status = ExpressStatus::Ok;
  Emotion emotion = Emotion::Neutral;  // what the face now shows (Neutral if NoVariant)
  int variant = -1;                    // index within the emotion's variants, -1 if none
};

enum class Phase : std::uint8_t {
  Rest,    // neutral, nothing playing
  Play,    // transition into the first key, then key to key
  Hold,    // on the last keyframe
  Relax,   // easing to neutral (then Rest), or back to neutral before a loop
};

class Expresser {
 public:
  Expresser() = default;  // unbound: weights() is empty, update() does nothing
  // Binds to `bank` (which must outlive the Expresser). Fails only on bad options.
  static Result<Expresser> create(const Bank& bank, const ExpresserOptions& options = {}) noexcept;

  // Starts showing `emotion` at `intensity` in [0,1] from whatever pose the face is
  // in now; Neutral relaxes. Never makes a weight jump.
  ExpressResult express(Emotion emotion, float intensity) noexcept;

  // Advances time by dt seconds (negative/NaN dt is ignored) and recomputes weights.
  void update(float dt) noexcept;

  // Current weights, one per bank control, in [0,1].
  std::span<const float> weights() const noexcept { return {out_.data(), control_count_}; }

  Emotion emotion() const noexcept { return emotion_; }
  int variant() const noexcept { return variant_; }
  float intensity() const noexcept { return intensity_; }
  Phase phase() const noexcept { return phase_; }
  const Bank* bank() const noexcept { return bank_; }

 private:
  float scale_of(float intensity, float natural) const noexcept;
  int pick(Emotion emotion, float intensity) noexcept;
  void start_relax(float seconds, bool then_loop) noexcept;
  void snapshot_from() noexcept;
  void restart_play(float attack_seconds) noexcept;

  // --- hot state first: what update() reads and writes every frame -----------------
  const std::uint16_t* keys_ = nullptr;  // current variant's keyframes (in the blob)
  float t_ = 0.0f;                       // seconds into the current phase
  float attack_ = 0.25f;                 // duration of the transition into key 0
  float inv_attack_ = 4.0f;
  float key_s_ = 1.0f / 6.0f;            // seconds per key interval
  float inv_key_s_ = 6.0f;
  float hold_s_ = 1.0f / 3.0f;
  float relax_s_ = 0.6f;                 // duration of the current Relax phase
  float scale_ = 1.0f / 65535.0f;        // gain / 65535: quantised key -> weight
  std::uint16_t control_count_ = 0;
  std::uint16_t key_count_ = 0;
  Phase phase_ = Phase::Rest;
  bool loop_after_relax_ = false;
  bool dirty_ = true;                    // weights need recomputing even when static
  AfterPlay after_play_ = AfterPlay::Hold;
  std::array<float, kMaxControls> out_{};   // current weights
  std::array<float, kMaxControls> from_{};  // pose a transition starts from
  // --- cold state: touched by express() --------------------------------------------
  const Bank* bank_ = nullptr;
  ExpresserOptions options_{};
  std::uint64_t rng_ = 0;
  Emotion emotion_ = Emotion::Neutral;
  int variant_ = -1;
  float intensity_ = 0.0f;
  std::array<std::array<std::uint16_t, kRecentPicks>, kEmotionCount> recent_{};
};

// Batch path for crowds: updates every agent by dt. Agents are independent and the
// Bank is immutable, so disjoint sub-spans may be updated on different threads.
void update_all(std::span<Expresser> agents, float dt) noexcept;

// The easing every transition uses: 0.5 - 0.5 cos(pi f), f clamped to [0,1].
float cosine_ease(float f) noexcept;

}  // namespace mien
