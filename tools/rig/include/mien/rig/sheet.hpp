// mien/rig/sheet.hpp — contact sheets: a labelled grid of images (poses, keyframes),
// labels drawn with stb_easy_font's tiny bitmap font.
#pragma once

#include <string>
#include <vector>

#include "mien/rig/image.hpp"

namespace mien::rig {

// Lays `cells` out in `columns` columns (0 = near-square grid) with `labels[i]` under
// cell i (missing labels are blank). Cells may differ in size; the grid uses the largest.
Image contact_sheet(const std::vector<Image>& cells, const std::vector<std::string>& labels, int columns = 0);

// Draws `text` with its top-left corner at (x, y), each font pixel `scale` pixels wide.
void draw_text(Image& image, int x, int y, const std::string& text, int scale, unsigned char r,
               unsigned char g, unsigned char b);

// Width in pixels of `text` drawn at `scale`.
int text_width(const std::string& text, int scale);

}  // namespace mien::rig
