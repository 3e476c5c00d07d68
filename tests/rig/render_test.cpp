// render_test.cpp — the software renderer, contact sheet, PNG and GIF output.
#include <algorithm>
#include <cstring>

#include <gif_lib.h>
#include <gtest/gtest.h>

#include "mien/rig/gif.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig/render.hpp"
#include "mien/rig/sheet.hpp"
#include "rig_test_util.hpp"

namespace mien::rig {
namespace {

int count(const Image& img, int x0, int y0, int x1, int y1, bool (*pred)(const std::uint8_t*)) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += pred(img.at(x, y)) ? 1 : 0;
  return n;
}
bool not_background(const std::uint8_t* p) { return !(p[0] > 230 && p[1] > 230 && p[2] > 235); }
bool dark(const std::uint8_t* p) { return p[0] + p[1] + p[2] < 150; }

std::vector<float> pose(const std::string& name, float w = 1.0f) {
  std::vector<float> v(default_rig().targets.size(), 0.0f);
  v[static_cast<std::size_t>(default_rig().target_index(name))] = w;
  return v;
}

TEST(Render, NeutralHeadFillsTheFrame) {
  RenderOptions o;
  o.width = o.height = 128;
  const Image img = render(default_rig(), {}, o);
  ASSERT_EQ(img.width, 128);
  const float c = float(count(img, 0, 0, 128, 128, not_background)) / (128 * 128);
  EXPECT_GT(c, 0.25f);
  EXPECT_LT(c, 0.9f);
  EXPECT_TRUE(not_background(img.at(64, 64))) << "the face is in the middle";
}

TEST(Render, JawDropShowsTheDarkMouthInterior) {
  RenderOptions o;
  o.width = o.height = 160;
  const Image neutral = render(default_rig(), {}, o), open = render(default_rig(), pose("AU26"), o);
  // the lower middle of the frame is where the mouth is
  const int n0 = count(neutral, 50, 90, 110, 150, dark), n1 = count(open, 50, 90, 110, 150, dark);
  EXPECT_GT(n1, n0 + 100) << "neutral " << n0 << " dark pixels, AU26 " << n1;
}

TEST(Render, EyesClosedHidesTheWhitesOfTheEyes) {
  RenderOptions o;
  o.width = o.height = 200;
  // the eyes are in this band of the framed face; skin is never this bright and grey
  auto sclera = [](const std::uint8_t* p) {
    return std::min({p[0], p[1], p[2]}) > 150 && std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) < 30;
  };
  const Image open = render(default_rig(), {}, o), closed = render(default_rig(), pose("AU43"), o);
  const int eyes_open = count(open, 55, 80, 145, 110, sclera), eyes_closed = count(closed, 55, 80, 145, 110, sclera);
  EXPECT_GT(eyes_open, 20);
  EXPECT_LT(eyes_closed, eyes_open / 5) << "open " << eyes_open << ", closed " << eyes_closed;
}

TEST(Render, WrongWeightCountIsAnError) {
  std::vector<float> w(3, 0.0f);
  EXPECT_THROW((void)render(default_rig(), w), RigError);
}

// A quad filling the frame, its two triangles drawn `copies` times over.
Rig stacked_quads(int copies) {
  Rig r;
  r.name = "quads";
  r.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  r.normals.assign(4, glm::vec3(0, 0, 1));
  r.colors.assign(4, glm::vec3(0.3f));
  for (int i = 0; i < copies; ++i) r.triangles.insert(r.triangles.end(), {0, 1, 2, 0, 2, 3});
  return r;
}

TEST(Render, ManyLargeOverlappingTrianglesAreRefusedUpFront) {
  RenderOptions o;
  o.width = o.height = 32;
  o.supersample = 1;
  // each copy's two boxes cover the frame about twice: 20 copies ~40x renders ...
  const Image img = render(stacked_quads(20), {}, o);
  EXPECT_TRUE(not_background(img.at(16, 16)));
  // ... 2000 copies (~4000x the frame, a fan across a face does the like) is refused
  try {
    (void)render(stacked_quads(2000), {}, o);
    ADD_FAILURE() << "rendered";
  } catch (const RigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("quads: render refused"), std::string::npos) << m;
    EXPECT_NE(m.find("at most " + std::to_string(kMaxOverdraw)), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(Sheet, LaysOutAGridWithLabels) {
  std::vector<Image> cells(7, Image(100, 80, 200, 10, 10));
  std::vector<std::string> labels = {"neutral", "happiness", "sadness", "anger", "fear", "surprise", "disgust"};
  const Image s = contact_sheet(cells, labels, 4);
  EXPECT_EQ(s.width, 4 * (100 + 6) + 6);
  EXPECT_GT(s.height, 2 * 80);
  // label strip under the first cell has dark text pixels; a cell itself is red
  EXPECT_GT(count(s, 6, 6 + 80, 106, 6 + 80 + 16, dark), 10);
  EXPECT_EQ(s.at(10, 10)[0], 200);
  EXPECT_GT(text_width("happiness", 2), text_width("fear", 2));
}

TEST(Png, WritesAValidHeader) {
  const test::TempDir dir("png");
  write_png(Image(33, 17, 1, 2, 3), dir / "x.png");
  const auto b = test::read_bytes(dir / "x.png");
  ASSERT_GT(b.size(), 24u);
  EXPECT_EQ(std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8), 0);
  EXPECT_EQ(test::le32(&b[16]), 33u << 24);  // big-endian width
  EXPECT_THROW(write_png(Image(), dir / "empty.png"), RigError);
}

TEST(Gif, HasOneImagePerFrameAndLoops) {
  const test::TempDir dir("gif");
  std::vector<Image> frames = {Image(40, 30, 255, 0, 0), Image(40, 30, 0, 255, 0), Image(40, 30, 0, 0, 255)};
  write_gif(dir / "a.gif", frames, 4);
  int err = 0;
  GifFileType* g = DGifOpenFileName((dir / "a.gif").string().c_str(), &err);
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(DGifSlurp(g), GIF_OK);
  EXPECT_EQ(g->ImageCount, 3);
  EXPECT_EQ(g->SWidth, 40);
  GraphicsControlBlock gcb;
  ASSERT_EQ(DGifSavedExtensionToGCB(g, 1, &gcb), GIF_OK);
  EXPECT_EQ(gcb.DelayTime, 4);
  // second frame is green
  const auto& im = g->SavedImages[1];
  const GifColorType c = im.ImageDesc.ColorMap->Colors[im.RasterBits[0]];
  EXPECT_GT(c.Green, 200);
  EXPECT_LT(c.Red, 50);
  DGifCloseFile(g, &err);
  EXPECT_THROW(write_gif(dir / "b.gif", {Image(4, 4), Image(5, 5)}, 4), RigError);
  // Frame by frame (a long animation in one frame of memory): the same file.
  GifWriter w(dir / "c.gif", 40, 30, 4);
  for (const Image& f : frames) w.add(f);
  EXPECT_THROW(w.add(Image(4, 4)), RigError);
  w.finish();
  EXPECT_EQ(w.frames(), 3u);
  EXPECT_EQ(test::read_bytes(dir / "c.gif"), test::read_bytes(dir / "a.gif"));
}


}  // namespace
}  // namespace mien::rig
