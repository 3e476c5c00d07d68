// mien/expresser.hpp — one agent's face: express(emotion, intensity) picks a variant
// from a shared Bank and update(dt) plays it, producing control weights in bank
// order. On top of that one emotion: up to kMaxBlends more emotions mixed in
// (blend), directly driven controls (drive: BML faceFacs), per-region gains and
// ownership (lip-sync owns the mouth), look-at and the living-face layer (blinks,
// gaze, breathing). Fixed-size state, no allocation, no exceptions, no I/O, no global
// state. The layered state lives in a Layers the caller owns (one per layered agent,
// sized at set-up), so an agent that plays one emotion at a time stays under 1 KB.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "mien/bank.hpp"
#include "mien/emotion.hpp"
#include "mien/limits.hpp"
#include "mien/liveliness.hpp"
#include "mien/regions.hpp"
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
  LivelinessOptions liveliness{};      // blinks, gaze, breathing (off unless enabled)
};

enum class ExpressStatus : std::uint8_t {
  Ok,
  NoVariant,         // the bank has no variant of that emotion: the face relaxes to neutral
  IntensityClamped,  // intensity was outside [0,1] or NaN and was clamped (0 for NaN)
  NoFreeSlot,        // blend(): kMaxBlends other emotions are already mixed in; nothing changed
  NoLayers = 5,      // blend(): the agent has no layer storage (attach_layers); nothing changed
                     // (4 is the C API's MIEN_EXPRESS_INVALID_ARGUMENT)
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

class Expresser;
class LayeredExpresser;
void update_all(std::span<Expresser> agents, float dt) noexcept;

// The layered state of one agent: the mixed emotions' slots, the driven controls, the
// per-region gains and shares, the composed weights and the living face (blinks, gaze,
// look-at, breathing). An Expresser alone plays one emotion at a time and stays small
// (sizeof(Expresser) <= 1 KB); blend(), drive(), set_region_gain(), look_at() and the
// living face need a Layers, which the caller owns and sizes at set-up:
//   - a crowd: one array of N Layers beside the N agents, attach_layers(agents, layers)
//     (or attach to only the agents that need them: the rest stay single-emotion);
//   - one agent: Expresser::create(bank, options, layers), or LayeredExpresser, which
//     carries its own.
// Fixed-size (no allocation ever), default-constructible, plain storage: the Expresser it
// is attached to initialises it and is its only user. It must outlive that attachment
// and stay where it is meanwhile (e.g. a std::vector<Layers> sized once at set-up; the
// agents themselves may be moved or copied freely). Aligned to a cache line, so the
// lines a frame touches are the same for every agent of an array.
class alignas(64) Layers {
 public:
  Layers() = default;

 private:
  friend class Expresser;
  friend class LayeredExpresser;
  friend void update_all(std::span<Expresser> agents, float dt) noexcept;
  // A value easing from `from` to `to` over `seconds` (cosine ease).
  struct Ease {
    float from = 0.0f, to = 0.0f, t = 0.0f, seconds = 0.0f, inv = 0.0f;
    float at() const noexcept;
    bool moving() const noexcept { return t < seconds; }
    void start(float now, float target, float secs) noexcept;
    void advance(float dt) noexcept { t = t < seconds ? t + dt : t; }
  };
  // An emotion mixed in by blend(): its variant plays its keys once and holds the last;
  // only the controls the variant moves are kept (sparse).
  // The header and the shares fill its first cache line (what a frame reads while the
  // mix plays, fades or its shares move); the sparse pose follows.
  struct alignas(64) Mix {
    const std::uint16_t* keys = nullptr;
    float t = 0.0f;        // seconds into the variant
    float scale = 0.0f;    // quantised key -> weight at amount 1
    Ease amount;           // how much of the emotion is mixed in
    std::array<float, kRegionCount> share{};
    std::uint16_t key_count = 0;
    std::int16_t variant = -1;
    Emotion emotion = Emotion::Neutral;
    std::uint8_t n = 0;                           // controls the variant moves
    bool fresh = false;     // shares not yet set (the first compose sets them to target)
    bool posed = false;     // past the last key: `value` is final
    std::array<float, kRegionCount> share_to{};   // what share moves toward
    std::array<std::uint8_t, kMaxControls> control{};
    std::array<float, kMaxControls> value{};      // their weights at amount 1
    bool active() const noexcept { return emotion != Emotion::Neutral; }
  };
  struct Driven {
    Ease value;
    float now = 0.0f;           // value.at(), cached while it eases
    std::int16_t control = -1;  // -1: free
  };

  // --- what a layered update reads and writes every frame, first --------------------
  std::array<float, kMaxControls> out_{};    // the composed weights
  std::array<float, kMaxControls> mult_{};   // per control: primary share x region gain
  std::array<float, kMaxControls> overlay_{};  // mixes and driven controls, combined
  std::array<float, kRegionCount> share_{};  // the expressed emotion's share per region
  std::array<float, kRegionCount> gain_now_{};  // gain_[r].at(), cached while they ease
  bool gains_moving_ = false;
  bool shares_moving_ = false;               // some share_ is not 1
  bool unit_mult_ = true;                    // every mult_ is 1: out_ = pose_
  bool claim_showing_ = false;               // the expressed emotion claims its regions
  bool surprised_ = false;                   // surprise or fear shows (blinks come faster)
  bool overlay_dirty_ = false;
  bool has_overlay_ = false;                 // some mix or driven control is active
  std::uint8_t driven_easing_ = 0;           // bit i: driven_[i] is easing (update advances it)
  static_assert(kMaxDriven <= 8, "driven_easing_ has a bit per driven slot");
  std::uint8_t mix_busy_ = 0;                // bit i: mix_[i] plays its keys or fades (update advances it)
  std::uint8_t driven_used_ = 0;             // bit i: driven_[i] drives a control (the overlay reads it)
  static_assert(kMaxBlends <= 8, "mix_busy_ has a bit per mix slot");
  bool look_ = false;
  float look_yaw_ = 0.0f, look_pitch_ = 0.0f;
  alignas(16) std::array<std::byte, 256> live_state_{};    // live::State
  alignas(8) std::array<std::byte, 64> live_controls_{};   // live::Controls
  std::array<Driven, kMaxDriven> driven_{};
  std::array<Mix, kMaxBlends> mix_{};
  std::array<Ease, kRegionCount> gain_{};
  std::array<float, kRegionCount> share_to_{};  // what share_ moves toward
};

// Aligned to a cache line: the state an update reads every frame (the first line and
// the pose) starts a line in every agent of an array.
class alignas(64) Expresser {
 public:
  Expresser() = default;  // unbound: weights() is empty, update() does nothing
  Expresser(const Expresser&) = default;
  Expresser& operator=(const Expresser&) = default;
  // A LayeredExpresser does not slice into an Expresser (the copy would point at the
  // original's layers); bind an Expresser& to it instead.
  Expresser(const LayeredExpresser&) = delete;
  Expresser& operator=(const LayeredExpresser&) = delete;
  // Binds to `bank` (which must outlive the Expresser), without layer storage: the agent
  // plays one emotion at a time (express()) and the layered calls say they have no
  // storage. Fails on bad options, and with InvalidArgument when options.liveliness is
  // enabled (the living face needs layers: use the overload below).
  static Result<Expresser> create(const Bank& bank, const ExpresserOptions& options = {}) noexcept;
  // The same with `layers` attached (attach_layers()): every layer is available, and
  // options.liveliness may be enabled. `layers` must outlive the agent's use of it.
  static Result<Expresser> create(const Bank& bank, const ExpresserOptions& options, Layers& layers) noexcept;

  // --- layer storage (docs/runtime.md, "Agents and their layers") ---------------------
  // Attaches `layers` to this agent. Storage that is not attached to it yet starts
  // fresh (no mix, no driven control, gains 1, the living face seeded from the options'
  // seed and set by their liveliness dials); if the agent already had other storage, its
  // layered state is copied over first, so the face carries on unchanged (this is how a
  // copy of a layered agent gets storage of its own). Allocation-free; fails only when
  // the agent is unbound.
  Status attach_layers(Layers& layers) noexcept;
  // Gives the storage back: the face shows the expressed emotion only from the next
  // update() on (mixes, driven controls, gains, look-at and the living face are dropped
  // at once) and the liveliness options are switched off.
  void detach_layers() noexcept;
  bool has_layers() const noexcept { return layers_ != nullptr; }
  // Note: copying an Expresser copies the pointer to its layers, as copying a span does;
  // give the copy its own storage with attach_layers() before updating both.

  // Starts showing `emotion` at `intensity` in [0,1] from whatever pose the face is
  // in now; Neutral relaxes. Never makes a weight jump. Needs no layers.
  ExpressResult express(Emotion emotion, float intensity) noexcept;

  // Mixes `emotion` in beside the one express() shows, fading its amount to
  // `intensity` over `fade_seconds` (cosine ease, from whatever amount it has now);
  // intensity 0 fades it out and frees its slot. Each mixed emotion plays its own
  // variant and holds its last key. Per control the layers combine by max, each layer
  // scaled by its share of the control's region (docs/living_face.md): the emotion
  // with the higher priority for a region (runtime/data/blend_priorities.tsv) leads
  // there. Shares move at most kShareRate per second, so weights never jump.
  // Neutral, or an emotion the bank lacks, gives NoVariant and changes nothing; an
  // agent without layer storage gives NoLayers and changes nothing.
  ExpressResult blend(Emotion emotion, float intensity, float fade_seconds = 0.4f) noexcept;
  // The amount `emotion` is mixed in now (0 if it is not).
  float blend_amount(Emotion emotion) const noexcept;

  // Drives bank control `control` directly (BML faceFacs): its driven value eases
  // from where it is to `amount` in [0,1] over `seconds`; 0 releases it once reached.
  // Driven values combine with the emotions by max. Fails with CapacityExceeded when
  // kMaxDriven controls are already driven, InvalidArgument for a bad index or an
  // agent without layer storage.
  Status drive(std::size_t control, float amount, float seconds) noexcept;

  // Scales everything the emotions write in region `r` by `gain` in [0,1], easing to
  // it over `seconds` (lip-sync: a mood's mouth baseline at 0.3 while speaking).
  // Returns false, changing nothing, when the agent has no layer storage or is unbound.
  bool set_region_gain(Region r, float gain, float seconds = 0.2f) noexcept;
  float region_gain(Region r) const noexcept;  // 1 without layer storage
  // Gives region `r` to another system: write_to() no longer writes its controls
  // (weights() still holds what mien would show there, for a caller that mixes a
  // baseline in). claim_region() takes it back. Needs no layers.
  void give_region(Region r) noexcept;
  void claim_region(Region r) noexcept;
  bool owns(Region r) const noexcept { return (given_ & (1u << index_of(r))) == 0; }
  // Copies weights() into `controls` for every control of an owned region and leaves
  // the others untouched. A span shorter than the bank's control count writes nothing.
  void write_to(std::span<float> controls) const noexcept;

  // Looks toward (yaw, pitch) degrees (yaw > 0: the agent's left; pitch > 0: up):
  // the eyes move first and the head follows for the part beyond the eyes' comfort
  // range, within the rig's turn range (LivelinessOptions::gaze_options). Works with
  // liveliness off too. Returns false, changing nothing, without layer storage (or for
  // a non-finite angle). look_ahead() drops the target (back to idle gaze).
  bool look_at(float yaw_degrees, float pitch_degrees) noexcept;
  void look_ahead() noexcept;
  // Speaking raises the blink rate and lowers the eye-contact share.
  void set_speaking(bool speaking) noexcept;
  // Replaces the living-face dials (the layer's state carries on: no jump). Enabling
  // the living face on an agent without layer storage fails with InvalidArgument.
  Status set_liveliness(const LivelinessOptions& options) noexcept;
  LivelinessStatus liveliness() const noexcept;

  // Advances time by dt seconds (negative/NaN dt is ignored) and recomputes weights.
  void update(float dt) noexcept;

  // Current weights, one per bank control, in [0,1].
  std::span<const float> weights() const noexcept {
    return {layered_ ? layers_->out_.data() : pose_.data(), control_count_};
  }

  // How fast a layer's share of a region may change (per second): the mixing rule's
  // continuity bound (docs/living_face.md).
  static constexpr float kShareRate = 4.0f;
  // Shortest ease of blend(), drive() and set_region_gain(): shorter asks are lengthened
  // to this, so nothing jumps faster than a key interval does.
  static constexpr float kMinEaseSeconds = 0.1f;

  Emotion emotion() const noexcept { return emotion_; }
  int variant() const noexcept { return variant_; }
  float intensity() const noexcept { return intensity_; }
  Phase phase() const noexcept { return phase_; }
  const Bank* bank() const noexcept { return bank_; }

 private:
  using Ease = Layers::Ease;
  using Mix = Layers::Mix;
  using Driven = Layers::Driven;
  float scale_of(float intensity, float natural) const noexcept;
  int pick(Emotion emotion, float intensity) noexcept;
  void start_relax(float seconds, bool then_loop) noexcept;
  void snapshot_from() noexcept;
  void restart_play(float attack_seconds) noexcept;
  // play_primary() in two steps around its one eased factor, so that update_all() can
  // ease several agents' factors at once in SIMD lanes: primary_step() advances the
  // phase and returns what is left to do (kind 0: nothing) with the ease's argument;
  // primary_finish() blends with the eased factor e.
  struct PrimaryStep {
    const std::uint16_t* k0 = nullptr;  // BlendKeys: the segment's first key
    float f = 0.0f;                     // the ease's argument
    std::uint8_t kind = 0;              // 0 none, then kBlendFrom, kBlendKeys, kFade (expresser.cpp)
  };
  PrimaryStep primary_step(float dt) noexcept;
  void primary_finish(const PrimaryStep& s, float e) noexcept;
  void play_primary(float dt) noexcept;
  void compose(float dt) noexcept;
  bool compose_layers(float dt) noexcept;  // true: the living face's filters and apply() are to run
  void apply_living_face() noexcept;
  static void prefetch_hot(const Expresser& a, std::size_t controls) noexcept;
  static void prefetch_layers(const Expresser& a) noexcept;
  friend void update_all(std::span<Expresser> agents, float dt) noexcept;
  friend class LayeredExpresser;
  void init_layers(Layers& l) const noexcept;
  void retarget_shares() noexcept;
  void remember(Emotion emotion, int idx) noexcept;
  void layer_on() noexcept;
  bool layers_idle() const noexcept;
  void set_layer_hint() noexcept;

  // --- hot state first: what update() reads and writes every frame -----------------
  const std::uint16_t* keys_ = nullptr;  // current variant's keyframes (in the blob)
  float t_ = 0.0f;                       // seconds into the current phase (right after keys_:
                                         // bench/runtime_bench.cpp's memory floor reads it there)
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
  bool dirty_ = true;                    // weights need recomputing even when static
  AfterPlay after_play_ = AfterPlay::Hold;
  bool layered_ = false;                 // layers_->out_ holds the weights (else pose_ does)
  bool claims_dirty_ = false;            // a layer's claim changed: retarget the shares
  bool speaking_ = false;
  std::uint8_t layer_hint_ = 0;          // what the next layered frame will read (update_all's prefetch)
  Emotion emotion_ = Emotion::Neutral;   // in the first line: every layered frame reads it
  float inv_relax_ = 1.0f / 0.6f;        // 1 / relax_s_ (no division per frame)
  Layers* layers_ = nullptr;             // the caller's layer storage (none: one emotion only)
  // Read at phase changes and by express() only: past the first line.
  bool loop_after_relax_ = false;
  bool snap_shares_ = false;             // the expressed emotion starts from rest
  std::uint8_t given_ = 0;               // bit per Region given away
  std::array<float, kMaxControls> pose_{};  // the expressed emotion's pose
  std::array<float, kMaxControls> from_{};  // pose a transition starts from
  std::array<std::uint8_t, kMaxControls> region_{};  // per control, from classify_control
  // --- cold state: touched by express() --------------------------------------------
  const Bank* bank_ = nullptr;
  ExpresserOptions options_{};
  std::uint64_t rng_ = 0;
  int variant_ = -1;
  float intensity_ = 0.0f;
  std::array<std::array<std::uint16_t, kRecentPicks>, kEmotionCount> recent_{};
};

// Attaches layers[i] to agents[i] for i < min(agents.size(), layers.size()) (a crowd of
// layered agents sized at set-up); the agents beyond stay single-emotion. Fails, having
// attached the agents before it, at the first unbound agent.
Status attach_layers(std::span<Expresser> agents, std::span<Layers> layers) noexcept;

// One agent that carries its own layer storage (the per-agent opt-in): an Expresser in
// every call, sizeof(Expresser) + sizeof(Layers) bytes, copyable (a copy has its own
// copy of the layers). For crowds, keep the agents small in one array and the Layers in
// another (attach_layers above): update_all walks fewer bytes.
class LayeredExpresser : public Expresser {
 public:
  LayeredExpresser() = default;
  static Result<LayeredExpresser> create(const Bank& bank, const ExpresserOptions& options = {}) noexcept;
  LayeredExpresser(const LayeredExpresser& o) noexcept : Expresser(static_cast<const Expresser&>(o)), own_(o.own_) {
    repoint(o);
  }
  LayeredExpresser& operator=(const LayeredExpresser& o) noexcept {
    if (this != &o) {
      Expresser::operator=(static_cast<const Expresser&>(o));
      own_ = o.own_;
      repoint(o);
    }
    return *this;
  }
  ~LayeredExpresser() = default;

 private:
  void repoint(const LayeredExpresser& o) noexcept {
    if (o.layers_ == &o.own_) layers_ = &own_;
  }
  Layers own_;
};

// Batch path for crowds: updates every agent by dt, with the same results to the last
// bit as calling update(dt) on each (layered or not, wherever their Layers live). The
// living face's per-frame filters (head drift, look-at with the eyes leading the head,
// breathing) run for 4 agents at once with SSE2
// (8 with AVX2 when the build enables it, -mavx2: chosen at compile time), over the
// agents whose living face is on or winding down. Allocation-free, no shared state:
// agents are independent and the Bank is immutable, so disjoint sub-spans may be
// updated on different threads.
void update_all(std::span<Expresser> agents, float dt) noexcept;

// The easing every transition uses: 0.5 - 0.5 cos(pi f), f clamped to [0,1].
float cosine_ease(float f) noexcept;

}  // namespace mien
