// liveliness_engine.cpp — the living-face layer: blinks, idle gaze, look-at with the
// eyes leading the head, breathing and head drift (docs/living_face.md, "Liveliness").
//
// Blinks. Blink *events* (a single blink, or a double blink with double_share) start
// as a renewal process: the time between the starts of two events is log-normal with
// sigma interval_sigma and mean (1 + double_share) * 60 / rate, so that *every* blink,
// the second of a double included, counts toward the rate (as the blink counts of
// Bentivoglio et al. 1997 do). The wait is kept in units of that mean and consumed at
// the current rate, so speaking, surprise and the dials retime the wait in progress
// instead of cutting it. A blink cannot start sooner than min_interval_seconds after the
// last one ended, nor while the expression's own eye closure is above suppress_above
// (it starts once both allow). Time course: cosine close over close_seconds, closed for
// closed_seconds, cosine open over open_seconds; a double blink's second blink starts
// double_gap_seconds after the first one has opened.
//
// Idle gaze. Fixations are i.i.d.: each lasts 0.15 s + an exponential (mean
// mean_fixation_seconds in all), and is on the viewer (0, 0) with probability
// eye_contact_listening / _speaking, else a glance away of about away_degrees in a
// random direction (pitch half of yaw). So the long-run share of time in eye contact is
// that probability. Microsaccades: every 0.1 s + exponential(0.6 s) the fixation point
// moves by up to microsaccade_degrees per axis (1-2 per second, Martinez-Conde, Macknik
// & Hubel 2004). The gaze dial scales both offsets. While a look-at target is set the
// glances stop (the target holds the agent's attention); microsaccades go on.
//
// Look-at, per axis (yaw, pitch), with E the eye range (eye_*_degrees), H the head range
// (head_*_degrees), C = min(eye_comfort_degrees, E):
//   gaze G   = clamp(target + idle offsets, -(E + H), E + H)      -- the documented limit
//   head*    = sign(G) * clamp(|G| - C, 0, H)                      -- the part beyond C
//   head     : critically damped toward head*, time constant head_seconds (implicit
//              Euler: stable and overshoot-free at any dt)
//   eyes*    = clamp(G - head - drift, -E, E)                      -- counter-rotation
//   eyes     : first undo the head's motion of this step (vestibulo-ocular reflex), then
//              first order toward eyes*, time constant eye_seconds; clamped to +-E
// The eyes start at once toward the part of G within their range while the head is
// still at rest, and turn back as the head arrives: the eyes lead, the head follows, and
// the gaze stays on its target while the head turns or drifts.
//
// apply(): the blink curve b overrides the Blink controls (max) and holds back the lid
// controls (x (1 - b)); eye and head angles add to the turn controls as signed pairs;
// breathing adds kBreathAmplitude x dial x (0.5 - 0.5 cos 2 pi phase) to Breath.
//
// Continuity: every output is a continuous function of state that moves at most
// (constant x dt) per step: the blink curve's slope is at most pi / (2 min(close, open)),
// an eye turn weight moves at most 2 dt / eye_seconds (|eyes* - eyes| <= 2E) plus the
// head's own step / E, the head's velocity is bounded by its critically damped response
// (below 2 H / head_seconds), and the breathing gain and head drift are first-order
// filtered. Changing any dial never jumps a weight;
// turning the layer off (enabled = false) lets the blink in progress finish, fades
// breathing and drift out and brings the eyes home before apply() stops writing.
//
// Per frame: only arithmetic (about 350 instructions for step(), 400 for apply() on the
// default controls). libm (log, exp, sqrt, cos, sin) runs at rare events only:
// scheduling a blink, a fixation or a microsaccade.
#include "liveliness_engine.hpp"

#include "playback_kernels.hpp"

#include <algorithm>
#include <cmath>

#include "lanes.hpp"
#include "random.hpp"

namespace mien::live {
namespace {

constexpr float kBreathAmplitude = 0.12f;   // Breath weight at the top of a breath, dial 1
constexpr float kBreathGainSeconds = 0.3f;  // the breathing dial eases with this time constant
constexpr float kDriftDegrees = 1.5f;       // head drift: yaw within about +-1.5 deg
constexpr float kDriftSeconds = 1.2f;       // two cascaded first-order stages of this tau
constexpr float kDriftMinWait = 2.0f, kDriftWaitSpread = 3.0f;  // new drift target every 2-5 s
constexpr float kMicroMeanSeconds = 0.6f;   // microsaccade interval: 0.1 s + exponential(0.6 s)
constexpr float kMicroMinSeconds = 0.1f;
constexpr float kMinFixationSeconds = 0.15f;  // shortest fixation (part of the mean)
constexpr float kAwayPitchShare = 0.5f;     // glances away are flatter than they are wide
constexpr float kRestEpsilon = 1e-3f;       // degrees: eyes and head count as home below this
constexpr float kTinyTime = 1e-3f;          // floor for time constants and durations
constexpr float kMaxStep = 1.0f;            // seconds: longer steps are taken as this
constexpr double kTwoPi = 6.283185307179586;

float clamp01(float x) noexcept { return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f; }  // NaN -> 0
float nonneg(float x) noexcept { return x > 0.0f && x < 1e30f ? x : 0.0f; }        // NaN, inf -> 0
float duration(float x) noexcept { return x > kTinyTime && x < 1e30f ? x : kTinyTime; }
float finite_or_zero(float x) noexcept { return std::isfinite(x) ? x : 0.0f; }

using kernels::ease;  // the same easing as every transition (playback_kernels.hpp)

// The effective dials: each in [0,1], times (1 - stillness); all 0 when the layer is off.
struct Dials {
  float blink = 0.0f, gaze = 0.0f, breathing = 0.0f, head = 0.0f;
};
Dials dials_of(const LivelinessOptions& o) noexcept {
  if (!o.enabled) return {};
  const float live = 1.0f - clamp01(o.stillness);
  return {clamp01(o.blink) * live, clamp01(o.gaze) * live, clamp01(o.breathing) * live,
          clamp01(o.head_motion) * live};
}

// One blink's curve at t seconds into it (inv_close = 1 / close, inv_open = 1 / open).
float single_blink(float t, float close, float closed, float open, float inv_close, float inv_open) noexcept {
  if (t < 0.0f) return 0.0f;
  if (t < close) return ease(t * inv_close);
  t -= close;
  if (t < closed) return 1.0f;
  t -= closed;
  if (t < open) return 1.0f - ease(t * inv_open);
  return 0.0f;
}

struct BlinkShape {
  float close, closed, open, gap, one, total;  // seconds; one = a single blink
};
// From the durations refresh() keeps in the state (duration() and nonneg() of the
// options' close, closed, open and gap seconds): no options read per frame.
BlinkShape shape_of(const State& st, bool double_blink) noexcept {
  BlinkShape s{st.f[kBlinkClose], st.f[kBlinkClosed], st.f[kBlinkOpen], st.f[kBlinkGap], 0.0f, 0.0f};
  s.one = s.close + s.closed + s.open;
  s.total = double_blink ? 2.0f * s.one + s.gap : s.one;
  return s;
}

float blink_curve(const State& s) noexcept {
  if (s.blink_t < 0.0f) return 0.0f;
  const BlinkShape sh = shape_of(s, s.double_blink);
  const float second = sh.one + sh.gap;
  const float t = s.double_blink && s.blink_t >= second ? s.blink_t - second : s.blink_t;
  return single_blink(t, sh.close, sh.closed, sh.open, s.inv_blink_close, s.inv_blink_open);
}

// A log-normal wait with mean 1 (in units of the mean interval): exp(sigma z - sigma^2/2).
float lognormal_unit(std::uint64_t& rng, float sigma) noexcept {
  return std::exp(sigma * rnd::normal(rng) - 0.5f * sigma * sigma);
}

float fixation_seconds(std::uint64_t& rng, const GazeOptions& g) noexcept {
  const float mean = std::max(nonneg(g.mean_fixation_seconds), kMinFixationSeconds);
  return kMinFixationSeconds + rnd::exponential(rng, mean - kMinFixationSeconds);
}

void new_fixation(State& s, const LivelinessOptions& o, const Context& c, float gaze_dial) noexcept {
  const GazeOptions& g = o.gaze_options;
  s.fixation_wait += fixation_seconds(s.rng, g);
  if (s.fixation_wait < kMinFixationSeconds) s.fixation_wait = kMinFixationSeconds;
  const float share = clamp01(c.speaking ? g.eye_contact_speaking : g.eye_contact_listening);
  const float u = rnd::uniform01(s.rng);  // drawn always: the stream does not depend on the branch
  s.eye_contact = gaze_dial <= 0.0f || c.look_at || u < share;
  if (s.eye_contact) {
    s.f[kAwayYaw] = s.f[kAwayPitch] = 0.0f;
    return;
  }
  const float size = nonneg(g.away_degrees) * (0.5f + rnd::uniform01(s.rng));
  const double dir = kTwoPi * static_cast<double>(rnd::uniform01(s.rng));
  s.f[kAwayYaw] = size * static_cast<float>(std::cos(dir));
  s.f[kAwayPitch] = kAwayPitchShare * size * static_cast<float>(std::sin(dir));
}

float per_degree(float range) noexcept { return range > 0.0f && range < 1e30f ? 1.0f / range : 0.0f; }

// The per-step coefficients for this dt and these options.
void refresh(State& s, const LivelinessOptions& o, float dt) noexcept {
  const GazeOptions& g = o.gaze_options;
  s.coef_dt = dt;
  s.f[kKDrift] = dt / (kDriftSeconds + dt);
  s.f[kKEye] = dt / (nonneg(g.eye_seconds) + dt);
  s.f[kKBreath] = dt / (kBreathGainSeconds + dt);
  // The head: critically damped second order toward its target (omega = 1 / tau),
  // implicit Euler: v = (v + w^2 dt (target - x)) / (1 + w dt (2 + w dt)), x += v dt,
  // with a = w^2 dt and b = 1 / (1 + w dt (2 + w dt)).
  const float w = 1.0f / duration(g.head_seconds);
  const float wdt = w * dt;
  s.f[kHeadA] = w * wdt;
  s.f[kHeadB] = 1.0f / (1.0f + wdt * (2.0f + wdt));
  s.f[kBreathStep] = dt * nonneg(o.breaths_per_minute) * (1.0f / 60.0f);
  s.blink_step = dt * (1.0f / 60.0f) / (1.0f + clamp01(o.blinks.double_share));
  // The look-at's ranges (degrees) for the filters.
  const float ey = nonneg(g.eye_yaw_degrees), ep = nonneg(g.eye_pitch_degrees);
  const float comfort = nonneg(g.eye_comfort_degrees);
  s.f[kEyeRangeYaw] = ey;
  s.f[kEyeRangePitch] = ep;
  s.f[kHeadRangeYaw] = nonneg(g.head_yaw_degrees);
  s.f[kHeadRangePitch] = nonneg(g.head_pitch_degrees);
  s.f[kComfortYaw] = std::min(comfort, ey);
  s.f[kComfortPitch] = std::min(comfort, ep);
  s.f[kInvEyeYaw] = per_degree(g.eye_yaw_degrees);
  s.f[kInvEyePitch] = per_degree(g.eye_pitch_degrees);
  s.f[kInvHeadYaw] = per_degree(g.head_yaw_degrees);
  s.f[kInvHeadPitch] = per_degree(g.head_pitch_degrees);
  // What prepare() and apply() read of the options every step, so that they read only
  // the state (the options stay in the caller's memory, untouched, between events).
  const Dials d = dials_of(o);
  const BlinkStatistics& bo = o.blinks;
  s.f[kDialHead] = d.head;
  s.f[kDialGaze] = d.gaze;
  s.f[kDialBreath] = d.breathing;
  s.f[kBlinkRateRest] = nonneg(bo.rest_per_minute) * d.blink;
  s.f[kBlinkRateSpeaking] = nonneg(bo.speaking_per_minute) * d.blink;
  s.blink_surprised = nonneg(bo.surprised_factor);
  s.f[kBlinkClose] = duration(bo.close_seconds);
  s.f[kBlinkClosed] = nonneg(bo.closed_seconds);
  s.f[kBlinkOpen] = duration(bo.open_seconds);
  s.inv_blink_close = 1.0f / s.f[kBlinkClose];  // durations are >= kTinyTime
  s.inv_blink_open = 1.0f / s.f[kBlinkOpen];
  s.f[kBlinkGap] = nonneg(bo.double_gap_seconds);
  s.enabled = o.enabled;
}

// Adds `offset` (weight units, + toward `pos`) to a signed pair of controls. Where the
// expression uses at most one side this is pos' = max(0, v), neg' = max(0, -v) with
// v = pos - neg + offset, clamped to [0,1]; an offset first takes back the opposite side,
// so offset 0 leaves both controls exactly as they were.
[[maybe_unused]] void add_to_pair(float* w, const Controls& k, Role pos, Role neg, float offset) noexcept {
  const auto& p = k.index[static_cast<std::size_t>(pos)];
  const auto& n = k.index[static_cast<std::size_t>(neg)];
  for (std::size_t j = 0; j < kPerRole; ++j) {
    const int ip = p[j], in = n[j];
    if (ip < 0 && in < 0) continue;
    const float a = ip >= 0 ? w[ip] : 0.0f;
    const float b = in >= 0 ? w[in] : 0.0f;
    float a2, b2;
    if (offset >= 0.0f) {
      b2 = std::max(0.0f, b - offset);
      a2 = std::min(1.0f, a + std::max(0.0f, offset - b));
    } else {
      a2 = std::max(0.0f, a + offset);
      b2 = std::min(1.0f, b + std::max(0.0f, -offset - a));
    }
    if (ip >= 0) w[ip] = clamp01(a2);
    if (in >= 0) w[in] = clamp01(b2);
  }
}

// The four turn pairs (eyes and head, yaw and pitch) with their offsets, as four
// add_to_pair() calls: no two pairs share a control (each control has one role), so
// the pairs are independent and, with SSE2, run in the four lanes of one vector with
// the same operations (both signs' results computed and one selected, so no branch
// depends on the sign of a turn; minps/maxps/the mask as clamp01, std::min, std::max).
constexpr Role kTurnPos[4] = {Role::EyesLeft, Role::EyesUp, Role::HeadLeft, Role::HeadUp};
constexpr Role kTurnNeg[4] = {Role::EyesRight, Role::EyesDown, Role::HeadRight, Role::HeadDown};
void add_to_turn_pairs(float* w, const Controls& k, const float* offset) noexcept {
#if MIEN_LANES_SSE2
  const __m128 off = _mm_loadu_ps(offset);
  const __m128 zero = _mm_setzero_ps(), one = _mm_set1_ps(1.0f);
  const __m128 noff = _mm_xor_ps(_mm_set1_ps(-0.0f), off);
  const __m128 positive = _mm_cmpge_ps(off, zero);
  for (std::size_t j = 0; j < k.turn_slots; ++j) {
    int ip[4], in[4];
    float a[4], b[4];
    // A slot where every turn role has its control (the default FACS and ARKit sets):
    // the same values, read and written without a test per control.
    const bool full = (k.full_turn_slots >> j) & 1u;
    for (std::size_t p = 0; p < 4; ++p) {
      ip[p] = k.index[static_cast<std::size_t>(kTurnPos[p])][j];
      in[p] = k.index[static_cast<std::size_t>(kTurnNeg[p])][j];
    }
    if (full) {
      for (std::size_t p = 0; p < 4; ++p) {
        a[p] = w[ip[p]];
        b[p] = w[in[p]];
      }
    } else {
      bool any = false;
      for (std::size_t p = 0; p < 4; ++p) {
        a[p] = ip[p] >= 0 ? w[ip[p]] : 0.0f;
        b[p] = in[p] >= 0 ? w[in[p]] : 0.0f;
        any = any || ip[p] >= 0 || in[p] >= 0;
      }
      if (!any) continue;
    }
    // Built from the four floats in registers (not loaded from the array just written:
    // that load would wait for the stores).
    const __m128 va = _mm_setr_ps(a[0], a[1], a[2], a[3]), vb = _mm_setr_ps(b[0], b[1], b[2], b[3]);
    // offset >= 0: b2 = max(0, b - offset), a2 = min(1, a + max(0, offset - b))
    const __m128 b2p = _mm_max_ps(_mm_sub_ps(vb, off), zero);
    const __m128 a2p = _mm_min_ps(_mm_add_ps(va, _mm_max_ps(_mm_sub_ps(off, vb), zero)), one);
    // offset < 0 (or NaN): a2 = max(0, a + offset), b2 = min(1, b + max(0, -offset - a))
    const __m128 a2n = _mm_max_ps(_mm_add_ps(va, off), zero);
    const __m128 b2n = _mm_min_ps(_mm_add_ps(vb, _mm_max_ps(_mm_sub_ps(noff, va), zero)), one);
    __m128 a2 = _mm_or_ps(_mm_and_ps(positive, a2p), _mm_andnot_ps(positive, a2n));
    __m128 b2 = _mm_or_ps(_mm_and_ps(positive, b2p), _mm_andnot_ps(positive, b2n));
    a2 = _mm_and_ps(_mm_cmpgt_ps(a2, zero), _mm_min_ps(a2, one));  // clamp01
    b2 = _mm_and_ps(_mm_cmpgt_ps(b2, zero), _mm_min_ps(b2, one));
    _mm_store_ps(a, a2);
    _mm_store_ps(b, b2);
    if (full) {
      for (std::size_t p = 0; p < 4; ++p) w[ip[p]] = a[p], w[in[p]] = b[p];
      continue;
    }
    for (std::size_t p = 0; p < 4; ++p) {
      if (ip[p] >= 0) w[ip[p]] = a[p];
      if (in[p] >= 0) w[in[p]] = b[p];
    }
  }
#else
  for (std::size_t p = 0; p < 4; ++p) add_to_pair(w, k, kTurnPos[p], kTurnNeg[p], offset[p]);
#endif
}

bool is_au43(std::string_view name) noexcept {
  return name.size() == 4 && (name[0] == 'A' || name[0] == 'a') && (name[1] == 'U' || name[1] == 'u') &&
         name[2] == '4' && name[3] == '3';
}

}  // namespace

Controls resolve(const Bank& bank) noexcept {
  Controls k;
  for (auto& role : k.index) role.fill(-1);
  // AU45 (blink) is preferred; AU43 (eyes closed) blinks only where nothing else does.
  bool other_blink = false;
  for (std::size_t i = 0; i < bank.control_count(); ++i) {
    const ControlClass cc = classify_control(bank.control(i));
    if (cc.role == Role::Blink && !is_au43(bank.control(i))) other_blink = true;
  }
  for (std::size_t i = 0; i < bank.control_count() && i < 0x7FFF; ++i) {
    const std::string_view name = bank.control(i);
    const ControlClass cc = classify_control(name);
    if (cc.role == Role::None) continue;
    if (cc.role == Role::Blink && other_blink && is_au43(name)) continue;
    auto& slots = k.index[static_cast<std::size_t>(cc.role)];
    for (auto& slot : slots)
      if (slot < 0) {
        slot = static_cast<std::int16_t>(i);
        break;
      }
  }
  for (std::size_t j = 0; j < kPerRole; ++j)
    for (std::size_t p = 0; p < 4; ++p)
      if (k.index[static_cast<std::size_t>(kTurnPos[p])][j] >= 0 || k.index[static_cast<std::size_t>(kTurnNeg[p])][j] >= 0)
        k.turn_slots = static_cast<std::uint8_t>(j + 1);
  for (std::size_t j = 0; j < kPerRole; ++j) {
    bool full = true;
    for (std::size_t p = 0; p < 4; ++p)
      full = full && k.index[static_cast<std::size_t>(kTurnPos[p])][j] >= 0 && k.index[static_cast<std::size_t>(kTurnNeg[p])][j] >= 0;
    if (full) k.full_turn_slots = static_cast<std::uint8_t>(k.full_turn_slots | (1u << j));
  }
  return k;
}

void init(State& s, std::uint64_t seed, const LivelinessOptions& o) noexcept {
  s = State{};
  s.rng = seed ^ 0x6D69656E2D6C6976ull;  // "mien-liv": not the Expresser's stream
  // Start every process at a random point of its cycle so a crowd is not in step.
  s.blink_wait = rnd::uniform01(s.rng) * lognormal_unit(s.rng, nonneg(o.blinks.interval_sigma));
  s.fixation_wait = rnd::uniform01(s.rng) * fixation_seconds(s.rng, o.gaze_options);
  s.micro_wait = rnd::uniform01(s.rng) * (kMicroMinSeconds + kMicroMeanSeconds);
  s.drift_wait = rnd::uniform01(s.rng) * (kDriftMinWait + kDriftWaitSpread);
  s.f[kDriftTarget] = 2.0f * rnd::uniform01(s.rng) - 1.0f;
  s.f[kBreathPhase] = rnd::uniform01(s.rng);
  s.f[kBreathGain] = dials_of(o).breathing;
  s.eye_contact = true;
  s.enabled = o.enabled;
  s.f[kActive] = o.enabled ? 1.0f : 0.0f;
  s.f[kTurns] = o.enabled ? 1.0f : 0.0f;
}

namespace {

// The filters of one step, over one agent (V = float) or one SIMD lane per agent
// (lanes.hpp): the same operations in the same order either way. f[k] is field k.
//   head drift: two first-order stages toward kDriftDegrees x dial x target
//   gaze G   = clamp(look + dial x (glance + microsaccade), +-(E + H))
//   head     : critically damped toward head_share(G), the eyes' counter-rotation
//              (vestibulo-ocular reflex), then the eyes first order toward G - head
//   breathing: phase advances, the dial eases; the wind-down test (turns, active)
template <class V>
V clamp_abs(V x, V limit) noexcept {
  using namespace lanes;
  return vmin(vmax(x, vneg(limit)), limit);
}

template <class V>
V head_share(V gaze, V comfort, V head_range) noexcept {
  using namespace lanes;
  const V zero = splat(0.0f, gaze);
  const V a = vmin(vmax(vabs(gaze) - comfort, zero), head_range);
  return sel(lt(gaze, zero), vneg(a), a);
}

template <class V>
void run_filters(V* f) noexcept {
  using namespace lanes;
  const V zero = splat(0.0f, f[0]);
  // The head's angle before this step: the eyes counter-rotate by what it moves.
  const V head_y0 = f[kHeadYaw] + f[kDriftYaw], head_p0 = f[kHeadPitch];
  // Head drift (always filtered, so it fades out when the dial or layer goes off).
  const V kd = f[kKDrift];
  f[kDriftMid] = f[kDriftMid] + (kDriftDegrees * f[kDialHead] * f[kDriftTarget] - f[kDriftMid]) * kd;
  f[kDriftYaw] = f[kDriftYaw] + (f[kDriftMid] - f[kDriftYaw]) * kd;
  // Look-at: eyes lead, head follows.
  const V ey = f[kEyeRangeYaw], ep = f[kEyeRangePitch];
  const V gy = clamp_abs(f[kLookYaw] + f[kDialGaze] * (f[kAwayYaw] + f[kMicroYaw]), ey + f[kHeadRangeYaw]);
  const V gp = clamp_abs(f[kLookPitch] + f[kDialGaze] * (f[kAwayPitch] + f[kMicroPitch]), ep + f[kHeadRangePitch]);
  const V ha = f[kHeadA], hb = f[kHeadB], dt = f[kDt];
  f[kHeadYawV] = (f[kHeadYawV] + ha * (head_share(gy, f[kComfortYaw], f[kHeadRangeYaw]) - f[kHeadYaw])) * hb;
  f[kHeadYaw] = f[kHeadYaw] + f[kHeadYawV] * dt;
  f[kHeadPitchV] = (f[kHeadPitchV] + ha * (head_share(gp, f[kComfortPitch], f[kHeadRangePitch]) - f[kHeadPitch])) * hb;
  f[kHeadPitch] = f[kHeadPitch] + f[kHeadPitchV] * dt;
  // Vestibulo-ocular reflex: the eyes first undo this step's head motion (so a gaze on
  // target stays there exactly while the head moves), then move toward their target.
  V eye_y = clamp_abs(f[kEyeYaw] - (f[kHeadYaw] + f[kDriftYaw] - head_y0), ey);
  V eye_p = clamp_abs(f[kEyePitch] - (f[kHeadPitch] - head_p0), ep);
  const V ke = f[kKEye];
  const auto moving = gt(ke, zero);
  eye_y = sel(moving, eye_y + (clamp_abs(gy - f[kHeadYaw] - f[kDriftYaw], ey) - eye_y) * ke, eye_y);
  eye_p = sel(moving, eye_p + (clamp_abs(gp - f[kHeadPitch], ep) - eye_p) * ke, eye_p);
  f[kEyeYaw] = eye_y;
  f[kEyePitch] = eye_p;
  // Breathing.
  const V phase = f[kBreathPhase] + f[kBreathStep];
  f[kBreathPhase] = sel(ge(phase, splat(1.0f, phase)), sel(lt(phase, splat(1e6f, phase)), frac_pos(phase), zero), phase);
  const V gain = f[kBreathGain] + (f[kDialBreath] - f[kBreathGain]) * f[kKBreath];
  f[kBreathGain] = sel(mand(le(f[kDialBreath], zero), lt(gain, splat(1e-3f, gain))), zero, gain);
  // What apply() adds to Breath: amplitude x gain x (0.5 - 0.5 cos 2 pi phase).
  const V tri = sel(lt(f[kBreathPhase], splat(0.5f, phase)), 2.0f * f[kBreathPhase], splat(2.0f, phase) - 2.0f * f[kBreathPhase]);
  f[kBreathAdd] = kBreathAmplitude * f[kBreathGain] * lanes::ease(tri);
  // What apply() has to write: with the layer off and no look-at, the turns stop once
  // eyes, head and drift are home (set exactly to rest).
  const V a = vabs(f[kEyeYaw]) + vabs(f[kEyePitch]) + vabs(f[kHeadYaw]) + vabs(f[kHeadPitch]) +
              vabs(f[kDriftYaw]) + vabs(f[kDriftMid]);
  const V v = vabs(f[kHeadYawV]) + vabs(f[kHeadPitchV]);
  const V eps = splat(kRestEpsilon, a);
  const auto home = mand(mnot(gt(f[kKeepTurns], zero)), mand(lt(a, eps), lt(v, eps)));
  for (const Field k : {kEyeYaw, kEyePitch, kHeadYaw, kHeadPitch, kHeadYawV, kHeadPitchV, kDriftYaw, kDriftMid})
    f[k] = sel(home, zero, f[k]);
  const auto turns = mnot(home);
  f[kTurns] = ones_where(turns);
  f[kActive] = ones_where(mor(turns, mor(gt(f[kBlinking], zero), gt(f[kBreathGain], zero))));
}

}  // namespace

void prepare(State& s, const LivelinessOptions& o, const Context& c, float dt) noexcept {
  if (!(dt >= 0.0f) || !(dt < 1e30f)) dt = 0.0f;
  if (dt > kMaxStep) dt = kMaxStep;  // a longer step (a pause) counts as one second
  if (dt != s.coef_dt) refresh(s, o, dt);
  // The options themselves are read only at events (a blink starting or ending, a new
  // fixation, a microsaccade); every step reads what refresh() kept in the state.
  const BlinkStatistics& bo = o.blinks;
  const GazeOptions& g = o.gaze_options;
  const float gaze_dial = s.f[kDialGaze], head_dial = s.f[kDialHead];

  // --- blinks ---------------------------------------------------------------------
  if (s.blink_t >= 0.0f) {  // an event in progress always finishes (no jump)
    const BlinkShape sh = shape_of(s, s.double_blink);
    s.blink_t += dt;
    if (s.double_blink && !s.second_counted && s.blink_t >= sh.one + sh.gap) {
      ++s.blinks;
      s.second_counted = true;
    }
    if (s.blink_t >= sh.total) {
      s.blink_t = -1.0f;
      s.blink_rest = nonneg(bo.min_interval_seconds);
    }
  } else if (s.blink_rest > 0.0f) {
    s.blink_rest -= dt;
  }
  float rate = c.speaking ? s.f[kBlinkRateSpeaking] : s.f[kBlinkRateRest];  // per minute, times the dial
  if (c.surprised) rate *= s.blink_surprised;
  s.blink_wait -= s.blink_step * rate;
  if (s.blink_wait < -1.0f) s.blink_wait = -1.0f;  // bounded even while suppressed
  if (rate > 0.0f && s.blink_t < 0.0f && s.blink_wait <= 0.0f && s.blink_rest <= 0.0f &&
      !(c.eyes_closed > bo.suppress_above)) {
    s.blink_t = 0.0f;
    s.blink_rest = 0.0f;
    ++s.blinks;
    s.double_blink = rnd::uniform01(s.rng) < clamp01(bo.double_share);
    s.second_counted = false;
    s.blink_wait = lognormal_unit(s.rng, nonneg(bo.interval_sigma));
  }

  // --- idle gaze schedule -----------------------------------------------------------
  if (gaze_dial > 0.0f) {
    s.fixation_wait -= dt;
    if (s.fixation_wait <= 0.0f) new_fixation(s, o, c, gaze_dial);
    if (c.look_at && !s.eye_contact) s.eye_contact = true, s.f[kAwayYaw] = s.f[kAwayPitch] = 0.0f;
    s.micro_wait -= dt;
    if (s.micro_wait <= 0.0f) {
      s.micro_wait = std::max(s.micro_wait + kMicroMinSeconds + rnd::exponential(s.rng, kMicroMeanSeconds),
                              kMicroMinSeconds);
      const float m = nonneg(g.microsaccade_degrees);
      s.f[kMicroYaw] = m * (2.0f * rnd::uniform01(s.rng) - 1.0f);
      s.f[kMicroPitch] = m * (2.0f * rnd::uniform01(s.rng) - 1.0f);
    }
  } else {  // no idle gaze: on the viewer (or the target), no jitter
    s.eye_contact = true;
    s.f[kAwayYaw] = s.f[kAwayPitch] = s.f[kMicroYaw] = s.f[kMicroPitch] = 0.0f;
  }
  s.look_at = c.look_at;

  // --- head drift's schedule ----------------------------------------------------------
  if (head_dial > 0.0f) {
    s.drift_wait -= dt;
    if (s.drift_wait <= 0.0f) {
      s.drift_wait = std::max(s.drift_wait + kDriftMinWait + kDriftWaitSpread * rnd::uniform01(s.rng), kDriftMinWait);
      s.f[kDriftTarget] = 2.0f * rnd::uniform01(s.rng) - 1.0f;
    }
  }

  // --- what the filters read this step ------------------------------------------------
  s.f[kLookYaw] = c.look_at ? finite_or_zero(c.look_yaw) : 0.0f;
  s.f[kLookPitch] = c.look_at ? finite_or_zero(c.look_pitch) : 0.0f;
  s.f[kDt] = dt;
  s.f[kKeepTurns] = s.enabled || c.look_at ? 1.0f : 0.0f;
  s.f[kBlinking] = s.blink_t >= 0.0f ? 1.0f : 0.0f;
}

void filters(State& s) noexcept { run_filters<float>(s.f.data()); }

void filters_wide(State* const* states) noexcept {
#if MIEN_LANES_SSE2
  using V = lanes::Wide;
  constexpr std::size_t W = lanes::kWidth;
  // Transpose: field k of agent i -> lane i of f[k], four fields at a time (the
  // fields the filters read; those past kFilterFields are prepare's and apply's).
  V f[kFields];
  for (std::size_t k = 0; k < kFilterFields; k += 4) {
    __m128 r[W];
    for (std::size_t i = 0; i < W; ++i) r[i] = _mm_load_ps(states[i]->f.data() + k);
    for (std::size_t i = 0; i < W; i += 4) _MM_TRANSPOSE4_PS(r[i], r[i + 1], r[i + 2], r[i + 3]);
#if MIEN_LANES_AVX2
    for (std::size_t j = 0; j < 4; ++j) f[k + j].v = _mm256_insertf128_ps(_mm256_castps128_ps256(r[j]), r[4 + j], 1);
#else
    for (std::size_t j = 0; j < 4; ++j) f[k + j].v = r[j];
#endif
  }
  run_filters<V>(f);
  for (std::size_t k = 0; k < kWrittenFields; k += 4) {
    __m128 r[W];
#if MIEN_LANES_AVX2
    for (std::size_t j = 0; j < 4; ++j) r[j] = _mm256_castps256_ps128(f[k + j].v), r[4 + j] = _mm256_extractf128_ps(f[k + j].v, 1);
#else
    for (std::size_t j = 0; j < 4; ++j) r[j] = f[k + j].v;
#endif
    for (std::size_t i = 0; i < W; i += 4) _MM_TRANSPOSE4_PS(r[i], r[i + 1], r[i + 2], r[i + 3]);
    for (std::size_t i = 0; i < W; ++i) _mm_store_ps(states[i]->f.data() + k, r[i]);
  }
#else
  for (std::size_t i = 0; i < lanes::kWidth; ++i) filters(*states[i]);
#endif
}

void step(State& s, const LivelinessOptions& o, const Context& c, float dt) noexcept {
  prepare(s, o, c, dt);
  filters(s);
}

void apply(const State& s, const Controls& k, float* weights) noexcept {  // the options' values: in s (refresh)
  if (s.f[kActive] == 0.0f || weights == nullptr) return;
  // Blink: over the Blink controls, holding the lids back for its duration only.
  const float b = blink_curve(s);
  if (b > 0.0f) {
    for (const int i : k.index[static_cast<std::size_t>(Role::Blink)])
      if (i >= 0) weights[i] = std::max(weights[i], b);
    for (const Role r : {Role::LidRaise, Role::LidTighten, Role::LidDroop})
      for (const int i : k.index[static_cast<std::size_t>(r)])
        if (i >= 0) weights[i] *= 1.0f - b;
  }
  if (s.f[kTurns] != 0.0f) {
    const float offset[4] = {s.f[kEyeYaw] * s.f[kInvEyeYaw], s.f[kEyePitch] * s.f[kInvEyePitch],
                             (s.f[kHeadYaw] + s.f[kDriftYaw]) * s.f[kInvHeadYaw], s.f[kHeadPitch] * s.f[kInvHeadPitch]};
    add_to_turn_pairs(weights, k, offset);
  }
  if (s.f[kBreathGain] > 0.0f) {
    const float add = s.f[kBreathAdd];  // the filters' kBreathAmplitude x gain x ease(tri(phase))
    for (const int i : k.index[static_cast<std::size_t>(Role::Breath)])
      if (i >= 0) weights[i] = std::min(1.0f, weights[i] + add);
  }
}

LivelinessStatus status(const State& s) noexcept {
  LivelinessStatus st;
  st.blinks = s.blinks;
  st.blinking = s.blink_t >= 0.0f;
  st.eye_contact = s.eye_contact && !s.look_at;
  st.eye_yaw = s.f[kEyeYaw];
  st.eye_pitch = s.f[kEyePitch];
  st.head_yaw = s.f[kHeadYaw] + s.f[kDriftYaw];
  st.head_pitch = s.f[kHeadPitch];
  return st;
}

}  // namespace mien::live
