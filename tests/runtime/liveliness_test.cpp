// tests/runtime/liveliness_test.cpp — the living-face engine (runtime/src/
// liveliness_engine.hpp) on its own: which bank controls it drives, blink statistics
// over long simulated runs (rate, double blinks, the log-normal intervals), speaking and
// surprise, suppression while the eyes are closed, blinks over the lids, the eye-contact
// share, look-at (convergence, eyes leading the head, the limits), continuity,
// determinism, the dials at 0, and controls the bank lacks. Simulated time only.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "liveliness_engine.hpp"
#include "random.hpp"
#include "test_banks.hpp"

namespace mien {
namespace {

using live::Context;
using live::Controls;
using live::State;

constexpr float kFps60 = 1.0f / 60.0f;

struct Fixture {
  test::Blob blob;
  Bank bank;
  Controls k;
  explicit Fixture(test::Blob b) : blob(std::move(b)) {
    auto r = blob.open();
    if (!r.ok()) ADD_FAILURE() << r.error().what();
    else bank = r.value();
    k = live::resolve(bank);
  }
  int at(const char* name) const { return bank.find_control(name); }
};

// The 43 default controls (prototype bank).
Fixture default_bank() { return Fixture(test::prototype_blob()); }

// A one-variant bank over the given control names.
Fixture bank_of(std::vector<std::string> controls) {
  bank::BankSpec spec;
  spec.name = "live";
  spec.controls = std::move(controls);
  bank::VariantSpec v;
  v.id = "h";
  v.keyframes.push_back(std::vector<float>(spec.controls.size(), 0.0f));
  spec.emotions[Emotion::Happiness].push_back(v);
  return Fixture(test::Blob(bank::write_bank(spec)));
}

int role(const Controls& k, Role r, std::size_t j = 0) { return k.index[static_cast<std::size_t>(r)][j]; }

LivelinessOptions on() {
  LivelinessOptions o;
  o.enabled = true;
  return o;
}

// One agent: state, options, context, an expression (base) and the weights after apply().
struct Sim {
  State s;
  LivelinessOptions o;
  Context c;
  const Controls* k;
  std::vector<float> base, w;
  Sim(const Fixture& f, LivelinessOptions opts, std::uint64_t seed = 1)
      : o(opts), k(&f.k), base(f.bank.control_count(), 0.0f), w(base) {
    live::init(s, seed, o);
  }
  void step(float dt) {
    live::step(s, o, c, dt);
    w = base;
    live::apply(s, *k, w.data());
  }
  LivelinessStatus st() const { return live::status(s); }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Blink events over a run: onset times and how many blinks each had.
struct BlinkRun {
  std::uint32_t blinks = 0;
  std::vector<double> onsets;
  int doubles = 0;
};
BlinkRun run_blinks(Sim& sim, double seconds, float dt = kFps60) {
  BlinkRun r;
  const std::uint32_t b0 = sim.st().blinks;
  bool was = sim.st().blinking;
  std::uint32_t at_onset = b0;
  const long steps = std::lround(seconds / dt);
  for (long i = 1; i <= steps; ++i) {
    live::step(sim.s, sim.o, sim.c, dt);
    const LivelinessStatus st = live::status(sim.s);
    if (st.blinking && !was) {
      r.onsets.push_back(static_cast<double>(i) * dt);
      at_onset = st.blinks;
    }
    if (!st.blinking && was && st.blinks - at_onset >= 1) ++r.doubles;  // the event had a second blink
    was = st.blinking;
  }
  r.blinks = sim.st().blinks - b0;
  return r;
}

// --- which controls ----------------------------------------------------------------

TEST(Liveliness, ResolvesTheDefaultControlsRoles) {
  const Fixture f = default_bank();
  ASSERT_EQ(f.bank.control_count(), 43u);
  EXPECT_EQ(role(f.k, Role::Blink), f.at("AU43"));  // no AU45 on the default head
  EXPECT_EQ(role(f.k, Role::Blink, 1), -1);
  EXPECT_EQ(role(f.k, Role::LidRaise), f.at("AU5"));
  EXPECT_EQ(role(f.k, Role::LidTighten), f.at("AU7"));
  EXPECT_EQ(role(f.k, Role::LidDroop), f.at("AU41"));
  EXPECT_EQ(role(f.k, Role::EyesLeft), f.at("AU61"));
  EXPECT_EQ(role(f.k, Role::EyesRight), f.at("AU62"));
  EXPECT_EQ(role(f.k, Role::EyesUp), f.at("AU63"));
  EXPECT_EQ(role(f.k, Role::EyesDown), f.at("AU64"));
  EXPECT_EQ(role(f.k, Role::HeadLeft), f.at("AU51"));
  EXPECT_EQ(role(f.k, Role::HeadRight), f.at("AU52"));
  EXPECT_EQ(role(f.k, Role::HeadUp), f.at("AU53"));
  EXPECT_EQ(role(f.k, Role::HeadDown), f.at("AU54"));
  EXPECT_EQ(role(f.k, Role::Breath), f.at("AU38"));
}

TEST(Liveliness, PrefersAU45OverAU43AndTakesBothSidesOfArkit) {
  const Fixture f = bank_of({"AU43", "AU45", "AU61"});
  EXPECT_EQ(role(f.k, Role::Blink), f.at("AU45"));
  EXPECT_EQ(role(f.k, Role::Blink, 1), -1);
  const Fixture a = bank_of({"eyeBlinkLeft", "eyeBlinkRight", "eyeLookInLeft", "eyeLookInRight", "eyeLookOutLeft",
                             "eyeLookOutRight", "eyeLookUpLeft", "eyeLookUpRight", "eyeSquintLeft", "eyeWideLeft",
                             "jawOpen"});
  EXPECT_EQ(role(a.k, Role::Blink), a.at("eyeBlinkLeft"));
  EXPECT_EQ(role(a.k, Role::Blink, 1), a.at("eyeBlinkRight"));
  EXPECT_EQ(role(a.k, Role::EyesLeft), a.at("eyeLookInRight"));
  EXPECT_EQ(role(a.k, Role::EyesLeft, 1), a.at("eyeLookOutLeft"));
  EXPECT_EQ(role(a.k, Role::EyesRight), a.at("eyeLookInLeft"));
  EXPECT_EQ(role(a.k, Role::EyesRight, 1), a.at("eyeLookOutRight"));
  EXPECT_EQ(role(a.k, Role::EyesUp, 1), a.at("eyeLookUpRight"));
  EXPECT_EQ(role(a.k, Role::LidTighten), a.at("eyeSquintLeft"));
  EXPECT_EQ(role(a.k, Role::LidRaise), a.at("eyeWideLeft"));
  EXPECT_FALSE(a.k.has(Role::Breath));
}

// --- blinks ------------------------------------------------------------------------

// Two simulated hours at 60 fps: the rate counts every blink; events start at
// log-normal intervals with median (1 + double_share) 60 / rate exp(-sigma^2 / 2).
TEST(Liveliness, BlinkRateDoubleShareAndLogNormalIntervalsOverTwoHours) {
  const Fixture f = default_bank();
  Sim sim(f, on(), 42);
  const BlinkStatistics& b = sim.o.blinks;
  const BlinkRun r = run_blinks(sim, 2 * 3600.0);
  const double minutes = 120.0;
  const double rate = r.blinks / minutes;
  const double share = static_cast<double>(r.doubles) / static_cast<double>(r.onsets.size());
  std::vector<double> logs;
  std::vector<double> intervals;
  for (std::size_t i = 1; i < r.onsets.size(); ++i) {
    intervals.push_back(r.onsets[i] - r.onsets[i - 1]);
    logs.push_back(std::log(intervals.back()));
  }
  double mean = 0.0, var = 0.0;
  for (double x : logs) mean += x;
  mean /= static_cast<double>(logs.size());
  for (double x : logs) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / static_cast<double>(logs.size() - 1));
  const double want_median =
      (1.0 + b.double_share) * 60.0 / b.rest_per_minute * std::exp(-0.5 * b.interval_sigma * b.interval_sigma);
  const double got_median = median(intervals);
  std::printf("[ figures ] rest: %.2f blinks/min (want %.1f), double share %.3f (want %.2f), %zu events, "
              "interval median %.3f s (want %.3f), sd(ln) %.3f (want %.2f), shortest %.3f s\n",
              rate, b.rest_per_minute, share, b.double_share, r.onsets.size(), got_median, want_median, sd,
              b.interval_sigma, *std::min_element(intervals.begin(), intervals.end()));
  EXPECT_NEAR(rate, b.rest_per_minute, 0.10 * b.rest_per_minute);
  EXPECT_NEAR(share, b.double_share, 0.03);
  EXPECT_NEAR(got_median, want_median, 0.10 * want_median);
  EXPECT_NEAR(sd, b.interval_sigma, 0.10 * b.interval_sigma);
  // No event starts sooner than the last blink's end + min_interval_seconds.
  const double one = b.close_seconds + b.closed_seconds + b.open_seconds;
  EXPECT_GE(*std::min_element(intervals.begin(), intervals.end()), one + b.min_interval_seconds - 0.02);
}

TEST(Liveliness, SpeakingAndSurpriseRaiseTheBlinkRate) {
  const Fixture f = default_bank();
  Sim rest(f, on(), 5), speaking(f, on(), 5), surprised(f, on(), 5);
  speaking.c.speaking = true;
  surprised.c.surprised = true;
  const double hour = 3600.0;
  const double r_rest = run_blinks(rest, hour).blinks / 60.0;
  const double r_speak = run_blinks(speaking, hour).blinks / 60.0;
  const double r_surp = run_blinks(surprised, hour).blinks / 60.0;
  const BlinkStatistics& b = rest.o.blinks;
  std::printf("[ figures ] blinks/min over one hour: rest %.2f, speaking %.2f (want %.1f), surprised %.2f (want %.1f)\n",
              r_rest, r_speak, b.speaking_per_minute, r_surp, b.rest_per_minute * b.surprised_factor);
  EXPECT_GT(r_speak, r_rest * 1.25);
  EXPECT_NEAR(r_speak, b.speaking_per_minute, 0.10 * b.speaking_per_minute);
  EXPECT_NEAR(r_surp, b.rest_per_minute * b.surprised_factor, 0.10 * b.rest_per_minute * b.surprised_factor);
}

TEST(Liveliness, NoBlinkStartsWhileTheEyesAreClosed) {
  const Fixture f = default_bank();
  Sim sim(f, on(), 9);
  sim.c.eyes_closed = 0.8f;  // above suppress_above (0.5)
  EXPECT_EQ(run_blinks(sim, 600.0).blinks, 0u);
  sim.c.eyes_closed = sim.o.blinks.suppress_above;  // not above: blinks come back
  const BlinkRun back = run_blinks(sim, 600.0);
  ASSERT_FALSE(back.onsets.empty());
  EXPECT_LT(back.onsets.front(), 0.05);  // the wait elapsed long ago: at once
  EXPECT_NEAR(back.blinks / 10.0, sim.o.blinks.rest_per_minute, 0.15 * sim.o.blinks.rest_per_minute);
  // Closing the eyes mid-run: the blink in progress ends, no new one starts.
  for (int i = 0; i < 20; ++i) {
    while (!sim.st().blinking) sim.step(kFps60);
    sim.c.eyes_closed = 0.9f;
    const BlinkRun r = run_blinks(sim, 30.0);
    EXPECT_TRUE(r.onsets.empty());
    EXPECT_FALSE(sim.st().blinking);
    sim.c.eyes_closed = 0.0f;
  }
}

TEST(Liveliness, ABlinkOverridesTheLidsOnlyWhileItLasts) {
  const Fixture f = default_bank();
  Sim sim(f, on(), 3);
  const int blink = f.at("AU43"), raise = f.at("AU5"), tighten = f.at("AU7"), droop = f.at("AU41");
  sim.base[blink] = 0.1f;
  sim.base[raise] = 0.4f;
  sim.base[tighten] = 0.3f;
  sim.base[droop] = 0.2f;
  float deepest = 0.0f, lowest_lid = 1.0f;
  for (int i = 0; i < 60 * 120; ++i) {
    sim.step(kFps60);
    const float w = sim.w[blink];
    if (sim.st().blinking) {
      const float b = w > 0.1f ? w : 0.0f;  // the curve where it shows above the expression
      deepest = std::max(deepest, w);
      lowest_lid = std::min(lowest_lid, sim.w[raise]);
      if (b > 0.0f) {
        EXPECT_NEAR(sim.w[raise], 0.4f * (1.0f - b), 1e-5f);
        EXPECT_NEAR(sim.w[tighten], 0.3f * (1.0f - b), 1e-5f);
        EXPECT_NEAR(sim.w[droop], 0.2f * (1.0f - b), 1e-5f);
      }
    } else {  // outside a blink: the expression exactly
      ASSERT_EQ(w, 0.1f) << "frame " << i;
      ASSERT_EQ(sim.w[raise], 0.4f);
      ASSERT_EQ(sim.w[tighten], 0.3f);
      ASSERT_EQ(sim.w[droop], 0.2f);
    }
    EXPECT_GE(w, 0.1f);  // max(expression, blink): never below the expression
  }
  EXPECT_GT(sim.st().blinks, 20u);
  EXPECT_EQ(deepest, 1.0f);     // closed all the way
  EXPECT_EQ(lowest_lid, 0.0f);  // lids fully held back while closed
}

// --- gaze --------------------------------------------------------------------------

// The share of time on the viewer, by the status flag and by where the eyes point.
void expect_eye_contact(bool speaking, float want) {
  const Fixture f = default_bank();
  Sim sim(f, on(), speaking ? 21 : 20);
  sim.c.speaking = speaking;
  long n = 0, flag = 0, near = 0;
  for (long i = 0; i < 2L * 3600 * 60; ++i) {
    live::step(sim.s, sim.o, sim.c, kFps60);
    const LivelinessStatus st = live::status(sim.s);
    ++n;
    flag += st.eye_contact;
    near += std::fabs(st.eye_yaw + st.head_yaw) < 2.0f && std::fabs(st.eye_pitch + st.head_pitch) < 2.0f;
  }
  const double s_flag = static_cast<double>(flag) / n, s_near = static_cast<double>(near) / n;
  std::printf("[ figures ] eye contact %s: %.3f of the time by status, %.3f with the gaze within 2 deg (want %.2f)\n",
              speaking ? "speaking" : "listening", s_flag, s_near, want);
  EXPECT_NEAR(s_flag, want, 0.08);
  EXPECT_NEAR(s_near, want, 0.08);
}
TEST(Liveliness, EyeContactShareMatchesTheConfigListening) { expect_eye_contact(false, 0.75f); }
TEST(Liveliness, EyeContactShareMatchesTheConfigSpeaking) { expect_eye_contact(true, 0.40f); }

TEST(Liveliness, GlancesAwayAreAboutAwayDegreesAndMicrosaccadesSmall) {
  const Fixture f = default_bank();
  Sim sim(f, on(), 4);
  double away_sum = 0.0;
  long away_n = 0;
  float micro_max = 0.0f;
  bool contact = true;
  float away_yaw = 0.0f, away_pitch = 0.0f, since = 0.0f;  // seconds on the current fixation
  for (long i = 0; i < 3600L * 60; ++i) {
    live::step(sim.s, sim.o, sim.c, kFps60);
    const LivelinessStatus st = live::status(sim.s);
    if (st.eye_contact != contact || sim.s.f[live::kAwayYaw] != away_yaw || sim.s.f[live::kAwayPitch] != away_pitch) {
      contact = st.eye_contact, away_yaw = sim.s.f[live::kAwayYaw], away_pitch = sim.s.f[live::kAwayPitch], since = 0.0f;
      if (!contact) {  // one sample per glance: its size
        away_sum += std::hypot(away_yaw, 2.0f * away_pitch);
        ++away_n;
      }
    }
    since += kFps60;
    if (since < 0.3f) continue;  // the eyes are still on their way
    const float yaw = st.eye_yaw + st.head_yaw, pitch = st.eye_pitch + st.head_pitch;
    if (contact) micro_max = std::max({micro_max, std::fabs(yaw), std::fabs(pitch)});
    else EXPECT_LT(std::hypot(yaw - away_yaw, pitch - away_pitch), 1.5f * sim.o.gaze_options.microsaccade_degrees);
  }
  ASSERT_GT(away_n, 500);  // ~3000 fixations an hour, a quarter of them away
  const double away_mean = away_sum / away_n;
  std::printf("[ figures ] glance away: mean size %.2f deg (away_degrees %.1f); eye-contact jitter within %.2f deg\n",
              away_mean, sim.o.gaze_options.away_degrees, micro_max);
  EXPECT_NEAR(away_mean, sim.o.gaze_options.away_degrees, 0.15 * sim.o.gaze_options.away_degrees);
  EXPECT_LE(micro_max, sim.o.gaze_options.microsaccade_degrees + 0.05f);
  EXPECT_GT(micro_max, 0.5f * sim.o.gaze_options.microsaccade_degrees);
}

// --- look-at -----------------------------------------------------------------------

TEST(Liveliness, LookAtConvergesWithTheEyesLeadingTheHead) {
  const Fixture f = default_bank();
  LivelinessOptions o;  // enabled = false: look-at alone
  Sim sim(f, o, 2);
  const GazeOptions& g = o.gaze_options;
  sim.base[f.at("AU12")] = 0.5f;
  sim.c.look_at = true;
  sim.c.look_yaw = 30.0f;
  sim.c.look_pitch = 10.0f;
  // Expected rest: the head takes the part beyond the comfort range, the eyes the rest.
  const float head_want = 30.0f - g.eye_comfort_degrees, eye_want = g.eye_comfort_degrees;
  float t_eye = -1.0f, t_head = -1.0f, eye_peak = 0.0f;
  for (int i = 1; i <= 3 * 60; ++i) {
    sim.step(kFps60);
    const LivelinessStatus st = sim.st();
    eye_peak = std::max(eye_peak, st.eye_yaw);
    if (t_eye < 0 && st.eye_yaw >= 0.9f * eye_want) t_eye = i * kFps60;
    if (t_head < 0 && st.head_yaw >= 0.9f * head_want) t_head = i * kFps60;
  }
  const LivelinessStatus st = sim.st();
  std::printf("[ figures ] look-at 30/10 deg: eyes at 90%% of their part after %.3f s, head after %.3f s; eye peak "
              "%.1f deg then %.2f; head %.2f; pitch eyes %.2f head %.2f\n",
              t_eye, t_head, eye_peak, st.eye_yaw, st.head_yaw, st.eye_pitch, st.head_pitch);
  EXPECT_NEAR(st.eye_yaw + st.head_yaw, 30.0f, 0.05f);
  EXPECT_NEAR(st.head_yaw, head_want, 0.05f);
  EXPECT_NEAR(st.eye_yaw, eye_want, 0.05f);
  EXPECT_NEAR(st.eye_pitch, 10.0f, 0.05f);  // within the comfort range: eyes only
  EXPECT_NEAR(st.head_pitch, 0.0f, 0.05f);
  ASSERT_GT(t_eye, 0.0f);
  ASSERT_GT(t_head, 0.0f);
  EXPECT_LT(t_eye, t_head);                  // the eyes lead
  EXPECT_GT(eye_peak, 0.8f * g.eye_yaw_degrees);  // first toward all they can reach,
  EXPECT_GT(eye_peak, eye_want + 5.0f);           // then back as the head arrives
  // Weights: the turns as signed pairs; nothing else is written with the layer off.
  EXPECT_NEAR(sim.w[f.at("AU61")], eye_want / g.eye_yaw_degrees, 1e-3f);
  EXPECT_EQ(sim.w[f.at("AU62")], 0.0f);
  EXPECT_NEAR(sim.w[f.at("AU51")], head_want / g.head_yaw_degrees, 1e-3f);
  EXPECT_NEAR(sim.w[f.at("AU63")], 10.0f / g.eye_pitch_degrees, 1e-3f);
  EXPECT_EQ(sim.w[f.at("AU12")], 0.5f);
  EXPECT_EQ(sim.w[f.at("AU43")], 0.0f);
  EXPECT_EQ(sim.w[f.at("AU38")], 0.0f);
  EXPECT_EQ(sim.st().blinks, 0u);
  // Dropping the target: eyes and head go home, then apply() writes nothing at all.
  sim.c.look_at = false;
  sim.base[f.at("AU61")] = 0.25f;
  sim.base[f.at("AU52")] = 0.125f;
  for (int i = 0; i < 5 * 60; ++i) sim.step(kFps60);
  EXPECT_FALSE(live::active(sim.s));
  EXPECT_EQ(std::memcmp(sim.w.data(), sim.base.data(), sim.w.size() * sizeof(float)), 0);
}

TEST(Liveliness, LookAtWithTheLayerOnStaysOnTheTarget) {
  const Fixture f = default_bank();
  Sim sim(f, on(), 8);
  sim.c.look_at = true;
  sim.c.look_yaw = -20.0f;
  sim.c.look_pitch = 5.0f;
  double yaw = 0.0, pitch = 0.0;
  float worst = 0.0f;
  const int settle = 3 * 60, frames = 60 * 60;
  for (int i = 0; i < settle + frames; ++i) {
    sim.step(kFps60);
    if (i < settle) continue;
    const LivelinessStatus st = sim.st();
    yaw += st.eye_yaw + st.head_yaw;
    pitch += st.eye_pitch + st.head_pitch;
    worst = std::max(worst, std::fabs(st.eye_yaw + st.head_yaw + 20.0f));
    EXPECT_FALSE(st.eye_contact);  // on the target, not the viewer
  }
  EXPECT_NEAR(yaw / frames, -20.0, 0.2);  // glances stop; microsaccades and drift remain
  EXPECT_NEAR(pitch / frames, 5.0, 0.2);
  EXPECT_LT(worst, sim.o.gaze_options.microsaccade_degrees + 0.2f);
}

TEST(Liveliness, LookAtIsClampedAtTheEyePlusHeadRange) {
  const Fixture f = default_bank();
  const GazeOptions g{};
  struct Case {
    float yaw, pitch;
  };
  for (const Case c : {Case{80.0f, 70.0f}, Case{-80.0f, -70.0f}, Case{40.0f, -30.0f}, Case{1e9f, -1e9f}}) {
    Sim sim(f, LivelinessOptions{}, 1);
    sim.c.look_at = true;
    sim.c.look_yaw = c.yaw;
    sim.c.look_pitch = c.pitch;
    for (int i = 0; i < 4 * 60; ++i) sim.step(kFps60);
    const LivelinessStatus st = sim.st();
    const float gy = std::clamp(c.yaw, -(g.eye_yaw_degrees + g.head_yaw_degrees), g.eye_yaw_degrees + g.head_yaw_degrees);
    const float gp =
        std::clamp(c.pitch, -(g.eye_pitch_degrees + g.head_pitch_degrees), g.eye_pitch_degrees + g.head_pitch_degrees);
    const float hy = std::copysign(std::min(std::fabs(gy) - g.eye_comfort_degrees, g.head_yaw_degrees), gy);
    const float hp = std::copysign(std::min(std::fabs(gp) - g.eye_comfort_degrees, g.head_pitch_degrees), gp);
    EXPECT_NEAR(st.head_yaw, hy, 0.05f) << c.yaw;
    EXPECT_NEAR(st.eye_yaw, gy - hy, 0.05f) << c.yaw;
    EXPECT_NEAR(st.head_pitch, hp, 0.05f) << c.pitch;
    EXPECT_NEAR(st.eye_pitch, gp - hp, 0.05f) << c.pitch;
    EXPECT_LE(std::fabs(st.eye_yaw), g.eye_yaw_degrees + 1e-3f);
    EXPECT_LE(std::fabs(st.head_yaw), g.head_yaw_degrees + 1e-3f);
    if (std::fabs(c.yaw) >= 80.0f) {  // beyond the range: both at their limit
      EXPECT_NEAR(sim.w[f.at(c.yaw > 0 ? "AU61" : "AU62")], 1.0f, 1e-4f);
      EXPECT_NEAR(sim.w[f.at(c.yaw > 0 ? "AU51" : "AU52")], 1.0f, 1e-4f);
      EXPECT_NEAR(sim.w[f.at(c.pitch > 0 ? "AU63" : "AU64")], 1.0f, 1e-4f);
      EXPECT_EQ(sim.w[f.at(c.yaw > 0 ? "AU62" : "AU61")], 0.0f);
    }
    for (float w : sim.w) {
      EXPECT_GE(w, 0.0f);
      EXPECT_LE(w, 1.0f);
    }
  }
}

TEST(Liveliness, TurnsAddToTheExpressionsOwnTurns) {
  const Fixture f = default_bank();
  Sim sim(f, LivelinessOptions{}, 1);
  const int left = f.at("AU61"), right = f.at("AU62");
  sim.base[left] = 0.3f;
  sim.c.look_at = true;
  sim.c.look_yaw = 10.0f;  // within comfort: eyes only
  for (int i = 0; i < 2 * 60; ++i) sim.step(kFps60);
  EXPECT_NEAR(sim.w[left], 0.3f + 10.0f / 26.0f, 1e-3f);
  sim.c.look_yaw = -20.0f;  // eyes 15 right: 0.3 - 15/26 < 0, the rest goes to the right turn
  for (int i = 0; i < 3 * 60; ++i) sim.step(kFps60);
  EXPECT_EQ(sim.w[left], 0.0f);
  EXPECT_NEAR(sim.w[right], 15.0f / 26.0f - 0.3f, 1e-3f);
}

// --- continuity, determinism, dials, missing controls --------------------------------

// A busy scenario: look-at jumps across the whole range, speaking, surprise, eye
// closure, dials and stillness jumping, the layer switched off and on. Every control's
// change per step stays within (bound x dt): the eye turns 2 / eye_seconds (first order
// over at most twice their range) plus the head's counter-rotation, everything else
// pi / (2 close_seconds) (the blink's steepest slope, above the head's and breathing's).
void expect_bounded_change(float dt) {
  const Fixture f = default_bank();
  Sim sim(f, on(), 77);
  for (std::size_t c = 0; c < sim.base.size(); ++c) sim.base[c] = 0.05f * static_cast<float>(c % 9);
  const GazeOptions& g = sim.o.gaze_options;
  // The eyes' filter (2E per eye_seconds) plus undoing the head's step: the head's
  // speed stays below 2H omega (critically damped over at most 2H, omega = 1/head_seconds).
  const float eye_bound = (2.0f / g.eye_seconds + 2.0f * g.head_yaw_degrees / (g.head_seconds * g.eye_yaw_degrees)) * 1.001f;
  const float other_bound = std::numbers::pi_v<float> / (2.0f * sim.o.blinks.close_seconds) * 1.001f;
  std::vector<bool> eye(sim.base.size(), false);
  for (const Role r : {Role::EyesLeft, Role::EyesRight, Role::EyesUp, Role::EyesDown})
    for (int i : f.k.index[static_cast<std::size_t>(r)])
      if (i >= 0) eye[static_cast<std::size_t>(i)] = true;
  std::uint64_t rng = 99;
  const auto u = [&rng] { return rnd::uniform01(rng); };
  sim.step(dt);
  std::vector<float> prev = sim.w;
  float worst_eye = 0.0f, worst_other = 0.0f;
  float next_event = 0.0f;
  const long steps = std::lround(600.0 / dt);
  for (long i = 0; i < steps; ++i) {
    const float t = static_cast<float>(i) * dt;
    if (t >= next_event) {
      next_event = t + 0.2f + 2.0f * u();
      switch (static_cast<int>(u() * 8.0f)) {
        case 0: sim.c.look_at = !sim.c.look_at; [[fallthrough]];
        case 1: sim.c.look_yaw = 180.0f * u() - 90.0f, sim.c.look_pitch = 120.0f * u() - 60.0f; break;
        case 2: sim.c.speaking = !sim.c.speaking, sim.c.surprised = u() < 0.3f; break;
        case 3: sim.c.eyes_closed = u() < 0.5f ? 0.0f : u(); break;
        case 4: sim.o.stillness = u() < 0.5f ? 0.0f : u(); break;
        case 5: sim.o.gaze = u(), sim.o.breathing = u(), sim.o.head_motion = u(), sim.o.blink = u(); break;
        case 6: sim.o.enabled = u() < 0.7f; break;
        default: break;
      }
      live::options_changed(sim.s, sim.o);  // as Expresser::set_liveliness does
    }
    sim.step(dt);
    for (std::size_t c = 0; c < prev.size(); ++c) {
      const float d = std::fabs(sim.w[c] - prev[c]);
      ASSERT_GE(sim.w[c], 0.0f);
      ASSERT_LE(sim.w[c], 1.0f);
      if (eye[c]) worst_eye = std::max(worst_eye, d / dt);
      else worst_other = std::max(worst_other, d / dt);
    }
    prev = sim.w;
  }
  std::printf("[ figures ] dt %.4f s: largest change per second: eye turns %.1f (bound %.1f), others %.2f (bound %.2f)\n",
              dt, worst_eye, eye_bound, worst_other, other_bound);
  EXPECT_LE(worst_eye, eye_bound);
  EXPECT_LE(worst_other, other_bound);
  EXPECT_GT(sim.st().blinks, 10u);
}
TEST(Liveliness, PerFrameChangeIsBoundedAt60Fps) { expect_bounded_change(kFps60); }
TEST(Liveliness, PerFrameChangeIsBoundedAt1000Fps) { expect_bounded_change(0.001f); }

TEST(Liveliness, SameSeedSameWeightsDifferentSeedDiffers) {
  const Fixture f = default_bank();
  Sim a(f, on(), 1234), b(f, on(), 1234), c(f, on(), 1235);
  bool differs = false;
  for (int i = 0; i < 5 * 60 * 60; ++i) {
    const bool speak = (i / 600) % 2 == 1;
    for (Sim* s : {&a, &b, &c}) {
      s->c.speaking = speak;
      s->c.look_at = (i / 900) % 3 == 2;
      s->c.look_yaw = 25.0f;
      s->step(kFps60);
    }
    ASSERT_EQ(std::memcmp(a.w.data(), b.w.data(), a.w.size() * sizeof(float)), 0) << "frame " << i;
    differs = differs || std::memcmp(a.w.data(), c.w.data(), a.w.size() * sizeof(float)) != 0;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.st().blinks, b.st().blinks);
}

TEST(Liveliness, DialsAtZeroOrFullStillnessMeanNoMotion) {
  const Fixture f = default_bank();
  LivelinessOptions zero = on();
  zero.blink = zero.gaze = zero.breathing = zero.head_motion = 0.0f;
  LivelinessOptions still = on();
  still.stillness = 1.0f;
  LivelinessOptions off;  // enabled = false, no look-at
  for (const LivelinessOptions& o : {zero, still, off}) {
    Sim sim(f, o, 6);
    for (std::size_t c = 0; c < sim.base.size(); ++c) sim.base[c] = 0.1f + 0.02f * static_cast<float>(c % 11);
    for (int i = 0; i < 10 * 60 * 60; ++i) {
      sim.c.speaking = (i / 1000) % 2 == 1;
      sim.step(kFps60);
      ASSERT_EQ(std::memcmp(sim.w.data(), sim.base.data(), sim.w.size() * sizeof(float)), 0) << "frame " << i;
    }
    const LivelinessStatus st = sim.st();
    EXPECT_EQ(st.blinks, 0u);
    EXPECT_EQ(st.eye_yaw, 0.0f);
    EXPECT_EQ(st.head_yaw, 0.0f);
    EXPECT_TRUE(st.eye_contact);
  }
}

TEST(Liveliness, TheBlinkDialScalesTheRate) {
  const Fixture f = default_bank();
  LivelinessOptions half = on();
  half.blink = 0.5f;
  Sim sim(f, half, 13);
  const double rate = run_blinks(sim, 3600.0).blinks / 60.0;
  std::printf("[ figures ] blink dial 0.5: %.2f blinks/min (want %.2f)\n", rate, 0.5 * half.blinks.rest_per_minute);
  EXPECT_NEAR(rate, 0.5 * half.blinks.rest_per_minute, 0.1 * 0.5 * half.blinks.rest_per_minute);
}

TEST(Liveliness, ControlsTheBankLacksAreNeverWritten) {
  // No role at all: nothing is written, even with everything on and a look-at.
  {
    const Fixture f = bank_of({"AU1", "AU2", "AU4", "AU12", "AU25", "Happiness"});
    for (const auto& r : f.k.index) EXPECT_EQ(r[0], -1);
    Sim sim(f, on(), 3);
    sim.c.look_at = true;
    sim.c.look_yaw = 40.0f;
    std::vector<float> buf(f.bank.control_count() + 4, std::numeric_limits<float>::quiet_NaN());
    for (std::size_t c = 0; c < f.bank.control_count(); ++c) buf[c] = 0.3f;
    for (int i = 0; i < 120 * 60; ++i) {
      live::step(sim.s, sim.o, sim.c, kFps60);
      live::apply(sim.s, f.k, buf.data());
    }
    for (std::size_t c = 0; c < f.bank.control_count(); ++c) EXPECT_EQ(buf[c], 0.3f);
    for (std::size_t c = f.bank.control_count(); c < buf.size(); ++c) EXPECT_TRUE(std::isnan(buf[c]));
    EXPECT_GT(sim.st().blinks, 10u);  // the layer ran: blinked, looked
    EXPECT_GT(sim.st().head_yaw, 20.0f);
  }
  // Some roles: only those controls move; the left turn alone takes no right turn.
  {
    const Fixture f = bank_of({"AU1", "AU45", "AU12", "AU61", "AU26"});
    Sim sim(f, on(), 3);
    for (std::size_t c = 0; c < sim.base.size(); ++c) sim.base[c] = 0.2f;
    sim.c.look_at = true;
    sim.c.look_yaw = -30.0f;
    bool blinked = false;
    for (int i = 0; i < 120 * 60; ++i) {
      sim.step(kFps60);
      EXPECT_EQ(sim.w[f.at("AU1")], 0.2f);
      EXPECT_EQ(sim.w[f.at("AU12")], 0.2f);
      EXPECT_EQ(sim.w[f.at("AU26")], 0.2f);
      blinked = blinked || sim.w[f.at("AU45")] > 0.9f;
    }
    EXPECT_TRUE(blinked);
    EXPECT_EQ(sim.w[f.at("AU61")], 0.0f);  // 0.2 - 15/26 < 0, and there is no AU62 to take the rest
  }
}


// apply() reads and writes the turn pairs of a slot where all eight turn roles have a
// control without a test per control (Controls::full_turn_slots); the weights must be
// those of the checked path, bit for bit, whatever the expression's own turns are.
TEST(Liveliness, TurnPairsUncheckedEqualTheCheckedPath) {
  const Fixture f = default_bank();
  ASSERT_EQ(f.k.full_turn_slots & 1u, 1u) << "the default controls have every turn role";
  Controls checked = f.k;
  checked.full_turn_slots = 0;
  Sim sim(f, on(), 5);
  std::uint64_t rng = 17;
  std::size_t turned = 0;
  for (int i = 0; i < 20 * 60; ++i) {
    if (i % 45 == 0) {
      sim.c.look_at = i % 90 == 0;
      sim.c.look_yaw = 120.0f * rnd::uniform01(rng) - 60.0f;
      sim.c.look_pitch = 60.0f * rnd::uniform01(rng) - 30.0f;
      for (float& b : sim.base) b = rnd::uniform01(rng) < 0.5f ? 0.0f : rnd::uniform01(rng);
    }
    sim.step(kFps60);  // sim.w: the unchecked path (the default controls' Controls)
    std::vector<float> w = sim.base;
    live::apply(sim.s, checked, w.data());
    ASSERT_EQ(std::memcmp(w.data(), sim.w.data(), w.size() * sizeof(float)), 0) << "frame " << i;
    turned += std::fabs(sim.st().head_yaw) > 5.0f;
  }
  EXPECT_GT(turned, 200u);  // the head did turn: the pairs were written
}

}  // namespace
}  // namespace mien
