// sheet.cpp — contact sheets and text labels (stb_easy_font from Debian's libstb-dev
// emits quads for each glyph; they are filled here as pixel rectangles).
#include "mien/rig/sheet.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <stb/stb_easy_font.h>

namespace mien::rig {

void draw_text(Image& image, int x, int y, const std::string& text, int scale, unsigned char r,
               unsigned char g, unsigned char b) {
  std::vector<char> buf(text.size() * 300 + 1024);
  std::string t = text;
  const int quads = stb_easy_font_print(0, 0, t.data(), nullptr, buf.data(), static_cast<int>(buf.size()));
  for (int q = 0; q < quads; ++q) {
    float qx0 = 1e9f, qy0 = 1e9f, qx1 = -1e9f, qy1 = -1e9f;
    for (int v = 0; v < 4; ++v) {
      const float* f = reinterpret_cast<const float*>(buf.data() + (q * 4 + v) * 16);
      qx0 = std::min(qx0, f[0]);
      qx1 = std::max(qx1, f[0]);
      qy0 = std::min(qy0, f[1]);
      qy1 = std::max(qy1, f[1]);
    }
    const int X0 = x + static_cast<int>(std::lround(qx0 * scale)), X1 = x + static_cast<int>(std::lround(qx1 * scale));
    const int Y0 = y + static_cast<int>(std::lround(qy0 * scale)), Y1 = y + static_cast<int>(std::lround(qy1 * scale));
    for (int yy = std::max(0, Y0); yy < std::min(image.height, Y1); ++yy)
      for (int xx = std::max(0, X0); xx < std::min(image.width, X1); ++xx) {
        std::uint8_t* p = image.at(xx, yy);
        p[0] = r;
        p[1] = g;
        p[2] = b;
      }
  }
}

int text_width(const std::string& text, int scale) {
  std::string t = text;
  return stb_easy_font_width(t.data()) * scale;
}

Image contact_sheet(const std::vector<Image>& cells, const std::vector<std::string>& labels, int columns) {
  if (cells.empty()) return Image(1, 1, 255, 255, 255);
  const int n = static_cast<int>(cells.size());
  const int cols = columns > 0 ? std::min(columns, n) : static_cast<int>(std::ceil(std::sqrt(double(n))));
  const int rows = (n + cols - 1) / cols;
  int cw = 0, ch = 0;
  for (const auto& c : cells) {
    cw = std::max(cw, c.width);
    ch = std::max(ch, c.height);
  }
  const int scale = std::max(1, cw / 140);
  const int label_h = 12 * scale + 8, pad = 6;
  Image sheet(cols * (cw + pad) + pad, rows * (ch + label_h + pad) + pad, 255, 255, 255);
  for (int i = 0; i < n; ++i) {
    const int cx = pad + (i % cols) * (cw + pad), cy = pad + (i / cols) * (ch + label_h + pad);
    blit(sheet, cells[static_cast<std::size_t>(i)], cx + (cw - cells[static_cast<std::size_t>(i)].width) / 2, cy);
    if (static_cast<std::size_t>(i) < labels.size()) {
      const std::string& l = labels[static_cast<std::size_t>(i)];
      const int tw = text_width(l, scale);
      draw_text(sheet, cx + std::max(0, (cw - tw) / 2), cy + ch + 4, l, scale, 20, 20, 30);
    }
  }
  return sheet;
}

}  // namespace mien::rig
