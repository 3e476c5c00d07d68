// speech.cpp — the text-timed viseme layer (see speech.hpp).
//
// Grouping: Preston Blair's mouth chart (Blair, "Advanced Animation", Walter Foster,
// 1947; the ten-shape set animators still use: A/I, E, O, U, C-D-G-K-N-R-S-Th-Y-Z,
// F/V, L, M/B/P, W/Q, rest). Each shape is drawn with FACS mouth AUs: AU26 jaw drop and
// AU25 lips part for the open vowels, AU18 lip pucker and AU22 funneler for the rounded
// ones (o, u, w, q), AU24 lip pressor with the lips shut for m/b/p, a light AU10 upper
// lip raiser and AU16 lower lip depressor for f/v (the lower lip against the upper
// teeth), a light AU20 lip stretcher for e. Coarticulation follows the idea of Cohen &
// Massaro (1993, "Modeling coarticulation in synthetic visual speech"): a sound's shape
// leans toward its neighbours', except the dominant ones (m/b/p must close, f/v must
// touch the teeth). Then every boundary is eased with a cosine over up to 70 ms and the
// whole curve is slew-limited (kMaxSpeed per second), so at any frame rate the mouth
// never snaps.
#include "speech.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "mien/emotion.hpp"
#include "mien/regions.hpp"

namespace mien::eca {
namespace {

// Channel order: AU10, AU16, AU18, AU20, AU22, AU24, AU25, AU26, closure.
constexpr std::array<const char*, 8> kChannelAus = {"AU10", "AU16", "AU18", "AU20", "AU22", "AU24", "AU25", "AU26"};
constexpr std::size_t kPress = 5;    // AU24
constexpr std::size_t kClosure = 8;
using Shape = std::array<float, 9>;

// Per viseme, in Viseme order. Gap is computed from its neighbours.
constexpr std::array<Shape, kVisemeCount> kShapes = {{
    //  AU10  AU16  AU18  AU20  AU22  AU24  AU25  AU26  closure
    {0, 0, 0, 0, 0, 0, 0, 0, 0},                        // Rest
    {0, 0, 0, 0, 0, 0, 0, 0, 0},                        // Gap (from neighbours)
    {0, 0, 0, 0, 0, 0, 0.70f, 0.55f, 0},                // AI: jaw open, lips apart
    {0.10f, 0, 0, 0.25f, 0, 0, 0.60f, 0.35f, 0},        // E: less jaw, lips spread a little
    {0, 0, 0.30f, 0, 0.50f, 0, 0.50f, 0.35f, 0},        // O: rounded and open
    {0, 0, 0.60f, 0, 0.35f, 0, 0.30f, 0.15f, 0},        // U: rounded, pushed forward, nearly closed
    {0, 0, 0, 0.10f, 0, 0, 0.35f, 0.15f, 0},            // Etc: teeth close, lips a little apart
    {0.25f, 0.15f, 0, 0, 0, 0, 0.20f, 0.08f, 0},        // FV: lower lip to the upper teeth
    {0, 0, 0, 0, 0, 0, 0.45f, 0.25f, 0},                // L: open, tongue behind the teeth
    {0, 0, 0, 0, 0, 0.45f, 0, 0, 1.0f},                 // MBP: lips pressed shut
    {0, 0, 0.70f, 0, 0.30f, 0, 0.20f, 0.08f, 0},        // WQ: tight pucker
}};

constexpr float kGapShare = 0.3f;       // a word gap keeps 30% of its neighbours' opening
constexpr float kNeighbourShare = 0.2f; // coarticulation: each neighbour's share
constexpr float kBlendSeconds = 0.07f;  // cosine ease across a boundary (at most)
constexpr float kTailSeconds = 0.25f;   // rest after the last letter, mouth settles
constexpr float kCommaPause = 0.25f;    // , ; :
constexpr float kStopPause = 0.45f;     // . ! ?
constexpr float kLinePause = 0.30f;     // a line break

bool dominant(Viseme v) { return v == Viseme::MBP || v == Viseme::FV; }

float ease(float f) {
  f = std::clamp(f, 0.0f, 1.0f);
  return 0.5f - 0.5f * std::cos(3.14159265f * f);
}

}  // namespace

std::string_view name_of(Viseme v) {
  static constexpr std::array<std::string_view, kVisemeCount> names = {
      "rest", "gap", "A/I", "E", "O", "U", "C/D/G/K/N/R/S/Th/Y/Z", "F/V", "L", "M/B/P", "W/Q"};
  const auto i = static_cast<std::size_t>(v);
  return i < names.size() ? names[i] : "?";
}

Viseme viseme_of(char c) {
  switch (c) {
    case 'a': case 'i': return Viseme::AI;
    case 'e': return Viseme::E;
    case 'o': return Viseme::O;
    case 'u': return Viseme::U;
    case 'w': case 'q': return Viseme::WQ;
    case 'm': case 'b': case 'p': return Viseme::MBP;
    case 'f': case 'v': return Viseme::FV;
    case 'l': return Viseme::L;
    default: break;
  }
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ? Viseme::Etc : Viseme::Rest;
}

namespace {
std::vector<std::string> control_names_of(const Bank& bank) {
  std::vector<std::string> names;
  for (std::size_t c = 0; c < bank.control_count(); ++c) names.emplace_back(bank.control(c));
  return names;
}
}  // namespace

Speech::Speech(const Bank& bank) : Speech(control_names_of(bank)) {}

Speech::Speech(std::vector<std::string> control_names) : names_(std::move(control_names)) {
  channel_control_.fill(-1);
  for (std::size_t c = 0; c < names_.size(); ++c) {
    if (classify_control(names_[c]).region != Region::Mouth) continue;
    mouth_.push_back(c);
    mouth_channel_.push_back(-1);
    for (std::size_t k = 0; k < kChannelAus.size(); ++k)
      if (channel_control_[k] < 0 && iequals(names_[c], kChannelAus[k])) {
        channel_control_[k] = static_cast<int>(c);
        mouth_channel_.back() = static_cast<int>(k);
      }
    mouth_opens_.push_back(iequals(names_[c], "AU25") || iequals(names_[c], "AU26") || iequals(names_[c], "AU27"));
  }
}

void Speech::start(std::string_view text, float rate) {
  if (!std::isfinite(rate) || rate <= 0.0f) rate = kDefaultCharsPerSecond;
  rate = std::clamp(rate, 2.0f, 40.0f);
  const float letter = 1.0f / rate;
  segments_.clear();
  samples_.clear();
  letter_time_.assign(text.size(), 0.0f);
  duration_ = 0;

  // 1. Letters to timed visemes; spaces to gaps, punctuation to pauses.
  auto push = [&](Viseme v, float seconds) {
    const float t = segments_.empty() ? 0.0f : segments_.back().end;
    segments_.push_back({t, t + seconds, v});
  };
  auto last = [&]() { return segments_.empty() ? Viseme::Rest : segments_.back().viseme; };
  auto pause = [&](float seconds) {
    if (segments_.empty()) return;  // nothing said yet
    if (last() == Viseme::Gap) segments_.back().viseme = Viseme::Rest;
    if (last() == Viseme::Rest) {
      Segment& s = segments_.back();
      s.end = s.start + std::max(s.end - s.start, seconds);
    } else {
      push(Viseme::Rest, seconds);
    }
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    letter_time_[i] = segments_.empty() ? 0.0f : segments_.back().end;
    const auto u = static_cast<unsigned char>(text[i]);
    const char c = static_cast<char>(u >= 'A' && u <= 'Z' ? u + ('a' - 'A') : u);
    const char next = i + 1 < text.size() ? static_cast<char>(std::tolower(static_cast<unsigned char>(text[i + 1]))) : '\0';
    const char prev = i > 0 ? static_cast<char>(std::tolower(static_cast<unsigned char>(text[i - 1]))) : '\0';
    if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) {
      Viseme v = viseme_of(c);
      if ((c == 'p' && next == 'h') || (c == 'h' && prev == 'p')) v = Viseme::FV;  // "ph" is an f
      else if (c == 'u' && prev == 'q') v = Viseme::WQ;                            // "qu" is a kw
      else if (c == 'o' && (next == 'o' || prev == 'o')) v = Viseme::U;            // "oo" is a u
      push(v, letter);
    } else if (u >= 0xC0) {
      push(Viseme::Etc, letter);  // the lead byte of a non-ASCII letter; continuation bytes add nothing
    } else if (c == ' ' || c == '\t' || c == '-' || c == '/') {
      if (!segments_.empty() && last() != Viseme::Gap && last() != Viseme::Rest) push(Viseme::Gap, letter);
    } else if (c == ',' || c == ';' || c == ':') {
      pause(kCommaPause);
    } else if (c == '.' || c == '!' || c == '?') {
      pause(kStopPause);
    } else if (c == '\n') {
      pause(kLinePause);
    }
    // anything else (quotes, apostrophes, brackets, symbols) is silent and takes no time
  }
  while (!segments_.empty() && (last() == Viseme::Gap || last() == Viseme::Rest)) segments_.pop_back();
  if (segments_.empty()) {
    letter_time_.assign(text.size(), 0.0f);
    return;
  }
  for (float& t : letter_time_) t = std::min(t, segments_.back().end);

  // 2. Each segment's shape: its viseme's, leaning toward its neighbours'.
  const std::size_t n = segments_.size();
  auto base = [&](std::size_t i) -> Shape { return kShapes[static_cast<std::size_t>(segments_[i].viseme)]; };
  std::vector<Shape> shape(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Viseme v = segments_[i].viseme;
    const Shape own = base(i);
    const Shape prev = i > 0 ? base(i - 1) : kShapes[0];
    const Shape next = i + 1 < n ? base(i + 1) : kShapes[0];
    Shape s{};
    for (std::size_t k = 0; k < s.size(); ++k) {
      if (v == Viseme::Rest) s[k] = 0.0f;
      else if (v == Viseme::Gap) s[k] = k == kClosure ? 0.0f : kGapShare * 0.5f * (prev[k] + next[k]);
      else if (dominant(v) || k == kPress || k == kClosure) s[k] = own[k];  // no pressing lips that are apart
      else s[k] = (1.0f - 2.0f * kNeighbourShare) * own[k] + kNeighbourShare * (prev[k] + next[k]);
      if (k == kClosure && v != Viseme::MBP) s[k] = 0.0f;
    }
    shape[i] = s;
  }

  // 3. Sample: cosine eases across boundaries, then a slew limit.
  const float end = segments_.back().end;
  duration_ = end + kTailSeconds;
  const std::size_t count = static_cast<std::size_t>(std::ceil(duration_ * kSampleRate)) + 2;
  samples_.assign(count, Shape{});
  auto duration_of = [&](std::size_t i) { return segments_[i].end - segments_[i].start; };
  // Half-width of the ease at the boundary before segment i (i == n: the end).
  auto half = [&](std::size_t i) {
    const float before = i > 0 ? duration_of(i - 1) : kBlendSeconds;
    const float after = i < n ? duration_of(i) : kTailSeconds;
    return 0.5f * std::min({kBlendSeconds, before, after});
  };
  const Shape rest{};
  std::size_t seg = 0;
  const float step = kMaxSpeed / kSampleRate;
  Shape prev_sample{};
  for (std::size_t k = 0; k < count; ++k) {
    const float t = static_cast<float>(k) / kSampleRate;
    while (seg < n && t >= segments_[seg].end) ++seg;
    Shape raw{};
    if (seg < n) {
      const Segment& s = segments_[seg];
      raw = shape[seg];
      const float h0 = half(seg);
      const float h1 = half(seg + 1);
      if (t < s.start + h0) {  // easing in from the previous segment
        const Shape& from = seg > 0 ? shape[seg - 1] : rest;
        const float f = ease((t - (s.start - h0)) / (2.0f * h0));
        for (std::size_t c = 0; c < raw.size(); ++c) raw[c] = from[c] + (shape[seg][c] - from[c]) * f;
      } else if (t > s.end - h1) {  // easing out into the next
        const Shape& to = seg + 1 < n ? shape[seg + 1] : rest;
        const float f = ease((t - (s.end - h1)) / (2.0f * h1));
        for (std::size_t c = 0; c < raw.size(); ++c) raw[c] = shape[seg][c] + (to[c] - shape[seg][c]) * f;
      }
    } else if (n > 0 && t < end + half(n)) {  // the last ease into rest
      const float h = half(n);
      const float f = ease((t - (end - h)) / (2.0f * h));
      for (std::size_t c = 0; c < raw.size(); ++c) raw[c] = shape[n - 1][c] * (1.0f - f);
    }
    Shape out{};  // the first sample is the closed mouth the speech starts from
    if (k > 0)
      for (std::size_t c = 0; c < raw.size(); ++c)
        out[c] = prev_sample[c] + std::clamp(raw[c] - prev_sample[c], -step, step);
    samples_[k] = out;
    prev_sample = out;
  }
}

void Speech::mouth(float t, std::span<float> controls, std::span<const float> baseline) const {
  if (controls.size() < names_.size() || (!baseline.empty() && baseline.size() < names_.size())) return;
  Shape v{};
  if (!samples_.empty() && t >= 0.0f && t < duration_) {
    const float x = t * kSampleRate;
    const std::size_t k = std::min(static_cast<std::size_t>(x), samples_.size() - 2);
    const float f = std::clamp(x - static_cast<float>(k), 0.0f, 1.0f);
    for (std::size_t c = 0; c < v.size(); ++c) v[c] = samples_[k][c] + (samples_[k + 1][c] - samples_[k][c]) * f;
  }
  const float open_scale = 1.0f - std::clamp(v[kClosure], 0.0f, 1.0f);
  for (std::size_t i = 0; i < mouth_.size(); ++i) {
    const std::size_t c = mouth_[i];
    float value = mouth_channel_[i] >= 0 ? v[static_cast<std::size_t>(mouth_channel_[i])] : 0.0f;
    if (!baseline.empty()) {
      float b = std::isfinite(baseline[c]) ? baseline[c] : 0.0f;
      if (mouth_opens_[i]) b *= open_scale;  // AU25/AU26/AU27 shut while the lips close
      value = std::max(value, b);
    }
    controls[c] = std::clamp(value, 0.0f, 1.0f);
  }
}

float Speech::time_of(std::size_t offset) const {
  if (offset >= letter_time_.size()) return segments_.empty() ? 0.0f : segments_.back().end;
  return letter_time_[offset];
}

}  // namespace mien::eca
