// mien/rig/gif.hpp — animated GIF output through giflib: frames are quantised to 256
// colours each (local colour tables) and the file loops forever.
#pragma once

#include <filesystem>
#include <vector>

#include "mien/rig/image.hpp"

namespace mien::rig {

// Writes `frames` (all the same size) with `delay_cs` hundredths of a second per frame.
// Throws RigError naming the path on failure.
void write_gif(const std::filesystem::path& path, const std::vector<Image>& frames, int delay_cs);

}  // namespace mien::rig
