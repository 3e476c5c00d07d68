// mien/rig/image.hpp — the tools' 8-bit RGB image: what the renderer produces and the
// contact sheet and GIF writer consume, plus PNG output (stb_image_write).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace mien::rig {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3 bytes, rows top to bottom

  Image() = default;
  Image(int w, int h, std::uint8_t r = 0, std::uint8_t g = 0, std::uint8_t b = 0);
  std::uint8_t* at(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* at(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

// Writes a PNG; throws mien::rig::RigError naming the path on failure.
void write_png(const Image& image, const std::filesystem::path& path);

// Copies `src` into `dst` with its top-left corner at (x, y), clipped.
void blit(Image& dst, const Image& src, int x, int y);

}  // namespace mien::rig
