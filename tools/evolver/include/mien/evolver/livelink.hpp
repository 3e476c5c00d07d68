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

// Head angles: degrees each head turn control shows at weight 1, the runtime's look-at
// calibration of the default head (mien::GazeOptions: AU51/52 22, AU53/54 20); AU55/56
// tilt the default head 20 deg (tools/rig/src/head.cpp). No public take of the app
// with head tracking on was found to fit these against (docs/livelink.md).
// Eye angles: radians per unit of the row's own EyeLook curves, fitted on six takes the
// app recorded (15,333 rows, least squares without intercept, both eyes pooled;
// tests/evolver/data/livelink/fit_scales.py, docs/livelink.md "Eye angles").
struct LiveLinkAngles {
  float head_yaw = GazeOptions{}.head_yaw_degrees;
  float head_pitch = GazeOptions{}.head_pitch_degrees;
  float head_roll = 20.0f;
  float eye_out = 0.727f;   // |yaw| per unit of EyeLookOut (fit: left 0.737, right 0.716)
  float eye_in = 0.428f;    // |yaw| per unit of EyeLookIn (left 0.405, right 0.451)
  float eye_up = 0.448f;    // |pitch| per unit of EyeLookUp (left 0.448, right 0.449)
  float eye_down = 0.612f;  // |pitch| per unit of EyeLookDown (left 0.612, right 0.611)
};

// The rate Live Link Face's timecode counts frames at, whatever the take's rate: its
// 30 fps takes step the frame field 00, 02, ..., 58 (docs/livelink.md "Timecode").
inline constexpr int kLiveLinkTimecodeRate = 60;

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

// Live Link Face's timecode of row `frame` of a take at `fps` rows per second:
// "HH:MM:SS:FF.mmm", the SMPTE time of t = frame / fps counted at the app's timecode rate
// kLiveLinkTimecodeRate (60), then the sub-frame in thousandths of a 60th. At 60 fps FF
// steps by 1 with .000; at 30 fps by 2 (00, 02, ..., 58) as in the app's takes; at 24
// or 50 fps rows fall between timecode frames and carry the fraction (.500, .200 ...).
std::string livelink_timecode(std::size_t frame, int fps);

// The CSV text: the header line, then one line per frame (Timecode, BlendShapeCount =
// 61, the 61 values with 10 decimals as the app writes them), '\n' line ends.
void write_livelink_csv(std::ostream& out, const LiveLinkTake& take);

// The same into a file by mien::write_file_atomic (mien/tools/write_file.hpp): a failed or
// interrupted write leaves any existing file as it was, a non-regular file at `path` is
// refused. Throws mien::FileWriteError (a std::runtime_error) naming the file.
void save_livelink_csv(const std::filesystem::path& path, const LiveLinkTake& take);

}  // namespace mien::evolver
