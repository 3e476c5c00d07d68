// livelink.cpp — a bank variant as a Live Link Face CSV (see mien/evolver/livelink.hpp).
#include "mien/evolver/livelink.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"
#include "mien/tools/write_file.hpp"

namespace mien::evolver {

namespace {

// Live Link Face's CSV columns after Timecode and BlendShapeCount, in the app's order.
// Source: takes recorded by the app itself, e.g. anim/alex_rom_3.csv in
// github.com/alexdjulin/LiveLinkFace-CSV-Retarget-For-Motionbuilder (BlendShapeCount 61 on
// every row); the same header is hard-coded by importers of the app's CSV
// (nmfisher/blender_livelinkface bpylivelinkface.py, nikorummukainen/simple-Live-Link-
// Face-CSV-Importer). Note the app's order differs from ARKit's enum in two places:
// JawRight before JawLeft, MouthRight before MouthLeft.
constexpr std::array<std::string_view, kLiveLinkCurves> kCurves = {
    "EyeBlinkLeft",     "EyeLookDownLeft",    "EyeLookInLeft",     "EyeLookOutLeft",      "EyeLookUpLeft",
    "EyeSquintLeft",    "EyeWideLeft",        "EyeBlinkRight",     "EyeLookDownRight",    "EyeLookInRight",
    "EyeLookOutRight",  "EyeLookUpRight",     "EyeSquintRight",    "EyeWideRight",        "JawForward",
    "JawRight",         "JawLeft",            "JawOpen",           "MouthClose",          "MouthFunnel",
    "MouthPucker",      "MouthRight",         "MouthLeft",         "MouthSmileLeft",      "MouthSmileRight",
    "MouthFrownLeft",   "MouthFrownRight",    "MouthDimpleLeft",   "MouthDimpleRight",    "MouthStretchLeft",
    "MouthStretchRight", "MouthRollLower",    "MouthRollUpper",    "MouthShrugLower",     "MouthShrugUpper",
    "MouthPressLeft",   "MouthPressRight",    "MouthLowerDownLeft", "MouthLowerDownRight", "MouthUpperUpLeft",
    "MouthUpperUpRight", "BrowDownLeft",      "BrowDownRight",     "BrowInnerUp",         "BrowOuterUpLeft",
    "BrowOuterUpRight", "CheekPuff",          "CheekSquintLeft",   "CheekSquintRight",    "NoseSneerLeft",
    "NoseSneerRight",   "TongueOut",
    // the rotations (radians, see docs/livelink.md)
    "HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll", "RightEyeYaw",
    "RightEyePitch", "RightEyeRoll"};

constexpr std::size_t kHeadYaw = kLiveLinkBlendShapes, kHeadPitch = kHeadYaw + 1, kHeadRoll = kHeadYaw + 2,
                      kLeftEyeYaw = kHeadYaw + 3, kLeftEyePitch = kHeadYaw + 4, kRightEyeYaw = kHeadYaw + 6,
                      kRightEyePitch = kHeadYaw + 7;
// The EyeLook curves in kCurves.
constexpr std::size_t kLookDownLeft = 1, kLookInLeft = 2, kLookOutLeft = 3, kLookUpLeft = 4, kLookDownRight = 8,
                      kLookInRight = 9, kLookOutRight = 10, kLookUpRight = 11;

// A take longer than this is refused (bounded memory for any bank timing).
constexpr double kMaxTakeSeconds = 3600.0;

constexpr double kPi = 3.14159265358979323846;

// One turn axis: the control turning one way minus the one turning the other.
struct Axis {
  int positive = -1, negative = -1;  // control indices, -1 when the bank lacks them
  float radians_per_unit = 0.0f;

  float angle(const std::vector<float>& w) const {
    const float p = positive >= 0 ? w[static_cast<std::size_t>(positive)] : 0.0f;
    const float n = negative >= 0 ? w[static_cast<std::size_t>(negative)] : 0.0f;
    return (p - n) * radians_per_unit;
  }
};

// Signs as measured in the app's own takes (docs/livelink.md): a yaw toward the subject's
// left and a pitch up are negative. The first AU of each pair (51 left, 53 up, 55 tilt
// left, 61 left, 63 up) therefore counts negative.
Axis axis(const Bank& bank, const char* toward_negative, const char* toward_positive, float degrees) {
  return {bank.find_control(toward_positive), bank.find_control(toward_negative),
          static_cast<float>(degrees * kPi / 180.0)};
}

}  // namespace

const std::array<std::string_view, kLiveLinkCurves>& livelink_curve_names() { return kCurves; }

LiveLinkTake livelink_take(const Bank& bank, Emotion emotion, std::size_t index, const LiveLinkOptions& options) {
  if (options.fps < 1 || options.fps > kLiveLinkMaxFps)
    throw std::invalid_argument("fps " + std::to_string(options.fps) + " is outside 1.." +
                                std::to_string(kLiveLinkMaxFps));
  const std::size_t count = bank.variant_count(emotion);
  if (count == 0) throw std::invalid_argument("the bank has no " + std::string(name_of(emotion)) + " variants");
  if (index >= count)
    throw std::invalid_argument("variant " + std::to_string(index) + " does not exist: the bank has " +
                                std::to_string(count) + " " + std::string(name_of(emotion)) + " variant" +
                                (count == 1 ? "" : "s") + " (0.." + std::to_string(count - 1) + ")");

  const Timing& timing = bank.timing();
  const VariantView v = bank.variant(emotion, index);
  // One cycle of the preview in the bank's whole frames: the keys, the hold, the way back.
  const double cycle_frames = (double(v.key_count) + 1.0) * timing.frames_per_key + timing.hold_frames;
  const double seconds = cycle_frames / double(timing.fps);
  if (!(seconds <= kMaxTakeSeconds))
    throw std::invalid_argument("variant " + std::to_string(index) + " plays " + std::to_string(seconds) +
                                " s, longer than the " + std::to_string(int(kMaxTakeSeconds)) + " s a take may last");
  // Frame n is the first at or after the end of the play (tolerating rounding).
  const auto n = static_cast<std::size_t>(std::ceil(seconds * options.fps - 1e-6));

  const std::vector<std::string_view> targets(kCurves.begin(), kCurves.begin() + kLiveLinkBlendShapes);
  RigMapOptions map_options;
  map_options.arkit = true;
  const auto map = RigMap::build(bank, targets, map_options);
  if (!map) throw std::invalid_argument("cannot map the bank's controls to ARKit: " + std::string(map.error().what()));

  const LiveLinkAngles& a = options.angles;
  const Axis head_yaw = axis(bank, "AU51", "AU52", a.head_yaw), head_pitch = axis(bank, "AU53", "AU54", a.head_pitch),
             head_roll = axis(bank, "AU55", "AU56", a.head_roll);

  const std::size_t C = bank.control_count();
  std::vector<float> keys(std::size_t(v.key_count) * C), w(C, 0.0f);
  for (std::size_t k = 0; k < v.key_count; ++k)
    for (std::size_t c = 0; c < C; ++c) keys[k * C + c] = v.weight(k, c, C);

  LiveLinkTake take;
  take.fps = options.fps;
  take.frames.resize(n + 1);
  for (std::size_t f = 0; f <= n; ++f) {
    auto& row = take.frames[f];
    row.fill(0.0f);
    if (f == n) break;  // the play is over: neutral
    sample_preview(keys, v.key_count, C, timing, static_cast<float>(double(f) / options.fps), true, w);
    map->apply(w, std::span<float>(row.data(), kLiveLinkBlendShapes));
    row[kHeadYaw] = head_yaw.angle(w);
    row[kHeadPitch] = head_pitch.angle(w);
    row[kHeadRoll] = head_roll.angle(w);
    // The eyes as the app records them: each eye's angles follow its own EyeLook curves
    // (fitted scales, docs/livelink.md). Toward the subject's left and up are negative:
    // the left eye looking out turns left, the right eye looking out turns right.
    row[kLeftEyeYaw] = a.eye_in * row[kLookInLeft] - a.eye_out * row[kLookOutLeft];
    row[kRightEyeYaw] = a.eye_out * row[kLookOutRight] - a.eye_in * row[kLookInRight];
    row[kLeftEyePitch] = a.eye_down * row[kLookDownLeft] - a.eye_up * row[kLookUpLeft];
    row[kRightEyePitch] = a.eye_down * row[kLookDownRight] - a.eye_up * row[kLookUpRight];
  }
  return take;
}

std::string livelink_timecode(std::size_t frame, int fps) {
  const std::uint64_t rate = fps > 0 ? static_cast<std::uint64_t>(fps) : 1;
  // t = frame / fps in thousandths of a timecode frame, exactly (integers, no drift).
  const std::uint64_t milli = std::uint64_t(frame) * kLiveLinkTimecodeRate * 1000 / rate;
  const std::uint64_t tc = milli / 1000, s = tc / kLiveLinkTimecodeRate;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%02llu:%02llu:%02llu:%02llu.%03llu", static_cast<unsigned long long>(s / 3600),
                static_cast<unsigned long long>(s / 60 % 60), static_cast<unsigned long long>(s % 60),
                static_cast<unsigned long long>(tc % kLiveLinkTimecodeRate),
                static_cast<unsigned long long>(milli % 1000));
  return buf;
}

void write_livelink_csv(std::ostream& out, const LiveLinkTake& take) {
  out << "Timecode,BlendShapeCount";
  for (auto name : kCurves) out << ',' << name;
  out << '\n';
  char buf[32];
  for (std::size_t f = 0; f < take.frames.size(); ++f) {
    out << livelink_timecode(f, take.fps) << ',' << kLiveLinkCurves;
    for (float x : take.frames[f]) {
      std::snprintf(buf, sizeof buf, ",%.10f", double(x));
      out << buf;
    }
    out << '\n';
  }
}

void save_livelink_csv(const std::filesystem::path& path, const LiveLinkTake& take) {
  std::ostringstream text;
  write_livelink_csv(text, take);
  write_file_atomic(path, text.str());  // mien/tools/write_file.hpp: throws FileWriteError
}

}  // namespace mien::evolver
