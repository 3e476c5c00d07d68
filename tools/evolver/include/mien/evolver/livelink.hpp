// mien/evolver/livelink.hpp — one bank variant as the CSV Epic's Live Link Face app
// records on an iPhone (one row per frame: a timecode, the 52 ARKit blendshape curves,
// the head and eye rotations), so a variant goes wherever a Live Link Face take goes
// (Unreal / MetaHuman pipelines, Blender and Maya importers). The weights are the
// runtime's own: one play of mien::sample_preview (neutral, the keys, the hold, back to
// neutral) mapped by a mien::RigMap onto the 52 ARKit names; the turn controls (AU51-56,
// AU61-64) become the rotation columns. docs/livelink.md describes the layout and its
// sources.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "mien/bank.hpp"
#include "mien/emotion.hpp"
#include "mien/liveliness.hpp"

namespace mien::evolver {

inline constexpr std::size_t kLiveLinkBlendShapes = 52;  // the ARKit-52 curves
inline constexpr std::size_t kLiveLinkRotations = 9;     // head, left eye, right eye: yaw pitch roll
inline constexpr std::size_t kLiveLinkCurves = kLiveLinkBlendShapes + kLiveLinkRotations;  // BlendShapeCount

// The 61 curve names in Live Link Face's column order (after Timecode, BlendShapeCount).
const std::array<std::string_view, kLiveLinkCurves>& livelink_curve_names();

// Degrees each turn control shows at weight 1. The defaults are the runtime's look-at
// calibration of the default head (mien::GazeOptions: AU51/52 22, AU53/54 20, AU61/62
// 26, AU63/64 20); the default head has no tilt, and head_roll is mien's choice.
struct LiveLinkAngles {
  float head_yaw = GazeOptions{}.head_yaw_degrees;
  float head_pitch = GazeOptions{}.head_pitch_degrees;
  float head_roll = 20.0f;
  float eye_yaw = GazeOptions{}.eye_yaw_degrees;
  float eye_pitch = GazeOptions{}.eye_pitch_degrees;
};

struct LiveLinkOptions {
  int fps = 60;  // rows per second and the timecode's frame rate (Live Link Face records 60)
  LiveLinkAngles angles{};
};

inline constexpr int kLiveLinkMaxFps = 240;

// One take: frame f is at f / fps seconds.
struct LiveLinkTake {
  int fps = 60;
  std::vector<std::array<float, kLiveLinkCurves>> frames;
};

// Variant `index` of `emotion`, one play from neutral back to neutral: frames 0..N with
// N = ceil(preview_cycle_seconds * fps); frame f < N holds RigMap(sample_preview(f/fps))
// and frame N (the play is over) neutral. Throws std::invalid_argument naming the fault
// (fps outside 1..kLiveLinkMaxFps, an emotion the bank lacks, an index past the
// emotion's variants saying how many there are, a bank the ARKit map cannot take).
LiveLinkTake livelink_take(const Bank& bank, Emotion emotion, std::size_t index, const LiveLinkOptions& options = {});

// Live Link Face's timecode of frame `frame` at `fps`: "HH:MM:SS:FF.mmm" (SMPTE
// hours:minutes:seconds:frames, then the sub-frame in thousandths, .000 here).
std::string livelink_timecode(std::size_t frame, int fps);

// The CSV text: the header line, then one line per frame (Timecode, BlendShapeCount =
// 61, the 61 values with 10 decimals as the app writes them), '\n' line ends.
void write_livelink_csv(std::ostream& out, const LiveLinkTake& take);

// The same into a file, written atomically (a failed or interrupted write leaves any
// existing file as it was). Throws std::runtime_error naming the file.
void save_livelink_csv(const std::filesystem::path& path, const LiveLinkTake& take);

}  // namespace mien::evolver
