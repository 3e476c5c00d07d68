// mien/rig/gif.hpp — animated GIF output through giflib: frames are quantised to 256
// colours each (local colour tables) and the file loops forever.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "mien/rig/image.hpp"

namespace mien::rig {

// Writes `frames` (all the same size) with `delay_cs` hundredths of a second per frame.
// Throws RigError naming the path on failure.
void write_gif(const std::filesystem::path& path, const std::vector<Image>& frames, int delay_cs);

// The same GIF written frame by frame, so a long animation needs one frame in memory:
// the constructor creates the file, add() appends a frame of the given size, finish()
// closes it (a writer destroyed unfinished closes what it wrote). Throws RigError
// naming the path on failure.
class GifWriter {
 public:
  GifWriter(const std::filesystem::path& path, int width, int height, int delay_cs);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;
  void add(const Image& frame);
  void finish();
  std::size_t frames() const { return frames_; }

 private:
  struct State;
  std::unique_ptr<State> state_;
  std::size_t frames_ = 0;
};

}  // namespace mien::rig
