// image.cpp — Image basics and PNG output through Debian's libstb (stb_image_write).
#include "mien/rig/image.hpp"

#include <algorithm>
#include <string>

#include <stb/stb_image_write.h>

#include "mien/rig/rig.hpp"
#include "mien/tools/write_file.hpp"

namespace mien::rig {

Image::Image(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b)
    : width(w), height(h), rgb(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3) {
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
}

void write_png(const Image& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw RigError(path.string() + ": cannot write an empty or malformed image");
  std::string png;
  const auto append = [](void* to, void* data, int size) {
    static_cast<std::string*>(to)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &png, image.width, image.height, 3, image.rgb.data(), image.width * 3))
    throw RigError(path.string() + ": cannot encode PNG");
  try {
    write_file_atomic(path, png);  // mien/tools/write_file.hpp
  } catch (const FileWriteError& e) {
    throw RigError(e.what());
  }
}

void blit(Image& dst, const Image& src, int x, int y) {
  for (int j = 0; j < src.height; ++j) {
    const int dy = y + j;
    if (dy < 0 || dy >= dst.height) continue;
    for (int i = 0; i < src.width; ++i) {
      const int dx = x + i;
      if (dx < 0 || dx >= dst.width) continue;
      std::copy_n(src.at(i, j), 3, dst.at(dx, dy));
    }
  }
}

}  // namespace mien::rig
