// liveliness_engine.hpp (internal) — the living-face layer's state machine: blinks,
// idle gaze (eye contact, glances away, microsaccades), look-at with eyes leading the
// head, breathing and head micro-motion. The Expresser owns one State per agent and
// calls step() then apply() at the end of every update(). Fixed-size, no allocation,
// deterministic per seed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "mien/bank.hpp"
#include "mien/liveliness.hpp"
#include "mien/regions.hpp"

namespace mien::live {

inline constexpr std::size_t kPerRole = 2;  // e.g. ARKit eyeLookOutLeft + eyeLookInRight

// The bank's control indices for each Role (-1: none), resolved once at create().
struct Controls {
  std::array<std::array<std::int16_t, kPerRole>, kRoleCount> index{};
  std::uint8_t turn_slots = 0;  // slots (of kPerRole) any eye or head turn role uses: apply() looks at these only
  std::uint8_t full_turn_slots = 0;  // bit j: all eight turn roles have a control in slot j (apply() reads them unchecked)
  bool has(Role r) const noexcept { return index[static_cast<std::size_t>(r)][0] >= 0; }
};
Controls resolve(const Bank& bank) noexcept;

// What the rest of the face tells the layer this frame.
struct Context {
  bool speaking = false;
  bool surprised = false;       // the shown emotion is surprise or fear
  float eyes_closed = 0.0f;     // the expression's own weight on the Blink controls
  bool look_at = false;         // a look-at target is set
  float look_yaw = 0.0f;        // degrees (GazeOptions conventions)
  float look_pitch = 0.0f;
};

// The floats the per-frame filters (head drift, look-at with the eyes leading the head,
// breathing, the wind-down test) read and write, one block per agent in this fixed
// order: update_all transposes 4 (SSE2) or 8 (AVX2) agents' blocks into SIMD lanes and
// runs the same filter code over them that step() runs over one agent (lanes.hpp).
enum Field : std::uint8_t {
  // written by the filters (the first kWrittenFields)
  kDriftMid, kDriftYaw, kHeadYaw, kHeadYawV, kHeadPitch, kHeadPitchV, kEyeYaw, kEyePitch,
  kBreathPhase, kBreathGain,
  kBreathAdd,  // what apply() adds to the Breath control (from the phase and gain, in the filters' lanes)
  kTurns, kActive,  // kTurns, kActive: 1 or 0
  // read only, set by step() before the filters run (the ranges and the per-step
  // coefficients when the options or dt change: options_changed())
  // (kAwayYaw, kAwayPitch: the current glance away, 0 while in eye contact)
  kDriftTarget, kDialHead, kKDrift, kAwayYaw, kAwayPitch, kMicroYaw, kMicroPitch, kDialGaze,
  kLookYaw, kLookPitch, kEyeRangeYaw, kEyeRangePitch, kHeadRangeYaw, kHeadRangePitch,
  kComfortYaw, kComfortPitch, kHeadA, kHeadB, kDt, kKEye, kBreathStep, kDialBreath, kKBreath,
  kKeepTurns, kBlinking,
  // not read by the filters: what refresh() keeps of the options for prepare() and apply()
  kBlinkClose, kBlinkClosed, kBlinkOpen, kBlinkGap,  // the blink's durations
  kBlinkRateRest, kBlinkRateSpeaking,                // blinks per minute x the blink dial
  kInvEyeYaw, kInvEyePitch, kInvHeadYaw, kInvHeadPitch,  // turn weight per degree
  kFieldsUsed
};
inline constexpr std::size_t kWrittenFields = kActive + 1;
inline constexpr std::size_t kFields = (kFieldsUsed + 7) / 8 * 8;  // whole groups of 4 and 8
// The fields the filters read (filters_wide transposes these only): up to kBlinking.
inline constexpr std::size_t kFilterFields = (kBlinking + 1 + 3) / 4 * 4;
static_assert(kFilterFields <= kFields && kWrittenFields <= kFilterFields);

// Fixed-size per-agent state (liveliness_engine.cpp describes the processes).
struct State {
  // gaze, head, drift and breathing: f[kEyeYaw] etc. (degrees; head velocity in deg/s;
  // breath phase in [0,1) and the eased dial; head drift as two first-order stages)
  alignas(16) std::array<float, kFields> f{};
  std::uint64_t rng = 0;
  // blink
  float blink_wait = 0.0f;   // mean blink intervals (normalised) until the next event may start
  float blink_t = -1.0f;     // seconds into the current blink event, < 0: none
  float blink_rest = 0.0f;   // seconds until a blink may start again (min_interval_seconds)
  std::uint32_t blinks = 0;  // blinks started (each blink of a double counts)
  // 1 / f[kBlinkClose] and 1 / f[kBlinkOpen] (refresh()): no division inside a blink
  float inv_blink_close = 0.0f, inv_blink_open = 0.0f;
  // idle gaze: the fixation timer, the microsaccade timer, the head drift's timer (the
  // glance away, the jitter and the drift target are in f)
  float fixation_wait = 0.0f;
  float micro_wait = 0.0f;
  float drift_wait = 0.0f;
  // Per-step coefficients for the last dt and options (coef_dt < 0: to recompute), so a
  // fixed-step game pays no division per frame (k_drift, k_eye, k_breath, head_a,
  // head_b, breath_step live in f).
  float coef_dt = -1.0f;
  float blink_step = 0.0f;  // waits per step per blink/min
  bool double_blink = false;    // the current event is a double blink
  bool second_counted = false;  // its second blink has been counted
  bool eye_contact = true;      // the current fixation is on the viewer (or the look-at target)
  bool look_at = false;         // a look-at target was set at the last step
  // What every step reads of the options (with the dials, the blink's durations and
  // rates and the turns' scales in f), kept by refresh() whenever coef_dt is stale.
  bool enabled = false;         // LivelinessOptions::enabled (options_changed() sets it at once)
  float blink_surprised = 0.0f;  // the blink rate's factor while surprised
};
static_assert(sizeof(State) <= 256, "State lives in every living agent: keep it small");

void init(State& s, std::uint64_t seed, const LivelinessOptions& o) noexcept;
// Advances the layer by dt (>= 0, finite; the caller filters bad dt; a step longer
// than one second is taken as one second: huge steps stay numerically safe).
void step(State& s, const LivelinessOptions& o, const Context& c, float dt) noexcept;
// step() in two halves, for update_all: the timers and rare events of one agent (blinks,
// fixations, microsaccades, drift targets; libm at events only), then the filters.
// step(s, ...) is prepare(s, ...) then filters(s); filters_wide() runs the filters of
// lanes::kWidth agents at once, with results equal to the last bit to filters() on each.
void prepare(State& s, const LivelinessOptions& o, const Context& c, float dt) noexcept;
void filters(State& s) noexcept;
void filters_wide(State* const* states) noexcept;
// Writes the layer into `weights` (bank order, already holding the expression): a
// blink overrides the Blink controls and holds back LidRaise/LidTighten/LidDroop for its
// duration only; gaze and head angles add to the turn controls as signed pairs
// (left - right, up - down) on top of the expression's own turns; breathing adds to the
// Breath control. Every weight stays in [0,1].
void apply(const State& s, const Controls& k, float* weights) noexcept;

LivelinessStatus status(const State& s) noexcept;

// The options changed (Expresser::set_liveliness): the per-step coefficients are stale.
// prepare() reads the options' per-step values from the state, refreshed here and
// whenever dt changes: call this after changing the options an agent steps with.
inline void options_changed(State& s, const LivelinessOptions& o) noexcept {
  s.coef_dt = -1.0f;
  s.enabled = o.enabled;
}
// Whether the options the state was last given have the layer on.
inline bool enabled(const State& s) noexcept { return s.enabled; }

// Whether apply() would write anything: the layer is on, a look-at is set, or it is
// still winding down after being switched off (a blink finishing, breathing fading,
// eyes and head going home). While this is true the caller should keep calling
// step()/apply() even with the layer off, or the wind-down is cut short.
inline bool active(const State& s) noexcept { return s.f[kActive] != 0.0f; }

}  // namespace mien::live
