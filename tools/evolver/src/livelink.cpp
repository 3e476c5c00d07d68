// livelink.cpp — a bank variant as a Live Link Face CSV (see mien/evolver/livelink.hpp).
#include "mien/evolver/livelink.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "mien/bank/writer.hpp"
#include "mien/rig_map.hpp"
#include "mien/tools/preview.hpp"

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
             head_roll = axis(bank, "AU55", "AU56", a.head_roll), eye_yaw = axis(bank, "AU61", "AU62", a.eye_yaw),
             eye_pitch = axis(bank, "AU63", "AU64", a.eye_pitch);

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
    row[kLeftEyeYaw] = row[kRightEyeYaw] = eye_yaw.angle(w);
    row[kLeftEyePitch] = row[kRightEyePitch] = eye_pitch.angle(w);
  }
  return take;
}

std::string livelink_timecode(std::size_t frame, int fps) {
  const std::size_t rate = fps > 0 ? static_cast<std::size_t>(fps) : 1;
  const std::size_t s = frame / rate;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%02zu:%02zu:%02zu:%02zu.000", s / 3600, s / 60 % 60, s % 60, frame % rate);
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
  const std::string s = text.str();
  try {
    bank::save_file_atomic(path, {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  } catch (const bank::BankError& e) {
    throw std::runtime_error(e.what());
  }
}

}  // namespace mien::evolver
