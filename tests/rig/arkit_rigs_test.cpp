// arkit_rigs_test.cpp — the built-in AU -> ARKit table (runtime/data/arkit_map.tsv) on the
// real ARKit rigs in ../shared/assets: each EMFACS prototype, given as its composite control
// and mapped by RigMap, moves the regions FACS describes by at least a stated amount on
// ICT-FaceKit (measured with the runtime deformer at the 68 iBUG landmarks the asset ships
// in vertex_indices.json); the eyeballs mien adds are placed in the sockets, symmetric, and
// turned by the eyeLook targets; the brows mien paints on them sit above the eyes and
// move with the brow targets in the renderer, and ride in the rig's .glb as COLOR_0 for the
// studio. Skips when ../shared is absent.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mien/deformer.hpp"
#include "mien/facs.hpp"
#include "mien/rig/brows.hpp"
#include "mien/rig/eyes.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"
#include "mien/rig/render.hpp"
#include "mien/rig_map.hpp"

namespace mien::rig {
namespace {

const std::filesystem::path kAssets = std::filesystem::path(MIEN_SHARED_DIR) / "assets";
const std::filesystem::path kIct = kAssets / "ict-facekit/ict_facekit_expressions.glb";
const std::filesystem::path kFaceCap = kAssets / "facecap/facecap_decoded.glb";

#define REQUIRE_FILE(p) \
  if (!std::filesystem::exists(p)) GTEST_SKIP() << "no " << (p) << " (../shared absent)"

const Rig& ict() {
  static const Rig r = load_gltf(kIct);
  return r;
}

// iBUG-68 landmark vertex indices of the ICT mesh (vertex_indices.json, shipped with it).
std::vector<int> ict_landmarks() {
  std::ifstream in(kIct.parent_path() / "vertex_indices.json");
  const auto j = nlohmann::json::parse(in);
  return j.at("idx_to_landmark_verts").get<std::vector<int>>();
}

// The rig posed by one control at weight 1 through RigMap (default controls).
std::vector<glm::vec3> pose(const Rig& rig, std::string_view control) {
  std::vector<std::string_view> controls;
  for (const auto& c : facs::kDefaultControls) controls.push_back(c.code);
  const auto names = rig.target_names();
  const std::vector<std::string_view> targets(names.begin(), names.end());
  const auto map = RigMap::build(controls, targets);
  EXPECT_TRUE(map.ok());
  std::vector<float> cw(controls.size(), 0.0f), tw(targets.size(), 0.0f);
  for (std::size_t i = 0; i < controls.size(); ++i)
    if (controls[i] == control) cw[i] = 1.0f;
  map->apply(cw, tw);
  std::vector<glm::vec3> pos(rig.vertex_count()), nrm(rig.vertex_count());
  const auto views = rig.views();
  EXPECT_TRUE(deform({rig.positions, rig.normals, views, tw, pos, nrm}).ok());
  return pos;
}

// Landmark measurements in millimetres, averaged over the two sides where there are two.
struct Face {
  float inner_brow_y, mid_brow_y, brow_gap, upper_lid_y, lower_lid_y, eye_open, corner_y, mouth_width, lip_red,
      mouth_open, nose_y, upper_lip_y;
};

Face measure(const std::vector<glm::vec3>& p, const std::vector<int>& lm) {
  auto at = [&](int k) { return p[static_cast<std::size_t>(lm[static_cast<std::size_t>(k)])] * 1000.0f; };
  auto avg_y = [&](int a, int b) { return 0.5f * (at(a).y + at(b).y); };
  Face f{};
  f.inner_brow_y = avg_y(21, 22);
  f.mid_brow_y = avg_y(19, 24);
  f.brow_gap = std::abs(at(21).x - at(22).x);
  f.upper_lid_y = 0.25f * (at(37).y + at(38).y + at(43).y + at(44).y);
  f.lower_lid_y = 0.25f * (at(40).y + at(41).y + at(46).y + at(47).y);
  f.eye_open = f.upper_lid_y - f.lower_lid_y;
  f.corner_y = avg_y(48, 54);
  f.mouth_width = glm::length(at(48) - at(54));
  f.lip_red = at(51).y - at(57).y;   // outer upper lip to outer lower lip
  f.mouth_open = at(62).y - at(66).y;  // inner lips apart
  f.nose_y = avg_y(31, 35);
  f.upper_lip_y = at(51).y;
  return f;
}

struct Delta {
  Face neutral, posed;
  float operator()(float Face::*m) const { return posed.*m - neutral.*m; }
};

Delta prototype(std::string_view composite) {
  const auto lm = ict_landmarks();
  return {measure(ict().positions, lm), measure(pose(ict(), composite), lm)};
}

TEST(ArkitRigs, IctSadnessRaisesInnerBrowsAndPullsCornersDown) {
  REQUIRE_FILE(kIct);
  const Delta d = prototype("Sadness");
  EXPECT_GE(d(&Face::inner_brow_y), 3.5f) << "AU1: inner brows up";
  EXPECT_GE(d(&Face::inner_brow_y) - d(&Face::mid_brow_y), 2.5f) << "1+4: oblique brows, inner ends highest";
  EXPECT_LE(d(&Face::brow_gap), -0.5f) << "AU4: brows drawn together";
  EXPECT_LE(d(&Face::corner_y), -3.5f) << "AU15: lip corners down";
}

TEST(ArkitRigs, IctAngerLowersBrowsTightensLidsAndPressesLips) {
  REQUIRE_FILE(kIct);
  const Delta d = prototype("Anger");
  EXPECT_LE(d(&Face::mid_brow_y), -2.5f) << "AU4: brows down";
  EXPECT_LE(d(&Face::inner_brow_y), -2.0f) << "AU4: inner brows down";
  EXPECT_LE(d(&Face::brow_gap), -3.5f) << "AU4: brows together";
  EXPECT_GE(d(&Face::lower_lid_y), 2.0f) << "AU7: lower lids up";
  EXPECT_LE(d(&Face::lip_red), -4.0f) << "AU23: lips pressed and narrowed";
}

TEST(ArkitRigs, IctFearRaisesBrowsWidensEyesStretchesLipsOpensMouth) {
  REQUIRE_FILE(kIct);
  const Delta d = prototype("Fear");
  EXPECT_GE(d(&Face::inner_brow_y), 4.0f) << "AU1+2: brows up";
  // (brows drawn together, AU4, does not show on ICT: AU1 holds browDown back, see the table)
  EXPECT_GE(d(&Face::upper_lid_y), 2.5f) << "AU5: upper lids raised";
  EXPECT_GE(d(&Face::mouth_width), 8.0f) << "AU20: lips stretched";
  EXPECT_GE(d(&Face::mouth_open), 10.0f) << "AU26: jaw dropped";
}

TEST(ArkitRigs, IctSurpriseRaisesBrowsWidensEyesDropsJaw) {
  REQUIRE_FILE(kIct);
  const Delta d = prototype("Surprise");
  EXPECT_GE(d(&Face::inner_brow_y), 6.0f) << "AU1: brows up";
  EXPECT_GE(d(&Face::mid_brow_y), 7.0f) << "AU2: brows up";
  EXPECT_GE(d(&Face::upper_lid_y), 3.0f) << "AU5: upper lids raised";
  EXPECT_GE(d(&Face::eye_open), 2.5f) << "AU5: eyes wider";
  EXPECT_GE(d(&Face::mouth_open), 15.0f) << "AU26: jaw dropped";
}

TEST(ArkitRigs, IctDisgustWrinklesNoseAndRaisesUpperLip) {
  REQUIRE_FILE(kIct);
  const Delta d = prototype("Disgust");
  EXPECT_GE(d(&Face::nose_y), 6.0f) << "AU9: alae up";
  EXPECT_GE(d(&Face::upper_lip_y), 5.0f) << "AU9: upper lip up";
  EXPECT_LE(d(&Face::inner_brow_y), -2.0f) << "AU9: inner brows pulled down";
  EXPECT_GE(d(&Face::lip_red), 8.0f) << "AU16: lower lip down, lips apart";
}

TEST(ArkitRigs, IctHappinessSmilesAndRaisesCheeks) {
  REQUIRE_FILE(kIct);
  const Delta d = prototype("Happiness");
  EXPECT_GE(d(&Face::corner_y), 9.0f) << "AU12: corners up";
  EXPECT_GE(d(&Face::mouth_width), 12.0f) << "AU12: corners out";
  EXPECT_GE(d(&Face::lower_lid_y), 2.0f) << "AU6: lower lids pushed up";
  EXPECT_LE(d(&Face::eye_open), -2.5f) << "AU6: eyes narrowed";
}

// --- eyeballs -------------------------------------------------------------------------

TEST(ArkitRigs, IctEyeballsSitInTheSocketsSymmetrically) {
  REQUIRE_FILE(kIct);
  const EyePlacement p = find_eyes(ict(), kIct);
  ASSERT_EQ(p.eyes.size(), 2u) << p.source;
  const auto lm = ict_landmarks();
  auto at = [&](int k) { return ict().positions[static_cast<std::size_t>(lm[static_cast<std::size_t>(k)])]; };
  for (const Eyeball& e : p.eyes) {
    SCOPED_TRACE(e.side);
    // iBUG 36-41: the subject's right eye; 42-47: the left.
    const int first = e.side == "left" ? 42 : 36;
    glm::vec3 lo(1e9f), hi(-1e9f);
    for (int k = first; k < first + 6; ++k) {
      lo = glm::min(lo, at(k));
      hi = glm::max(hi, at(k));
    }
    EXPECT_GT(e.centre.x, lo.x) << "centre inside the eye's corners";
    EXPECT_LT(e.centre.x, hi.x);
    EXPECT_GT(e.centre.y, lo.y - 0.004f) << "centre at the height of the opening";
    EXPECT_LT(e.centre.y, hi.y + 0.004f);
    EXPECT_LT(e.centre.z, lo.z) << "centre behind the lids";
    EXPECT_GT(e.radius, 0.010f) << "an eyeball 2-3.5 cm across";
    EXPECT_LT(e.radius, 0.0175f);
    // the front of the eyeball just behind the lid margin (within 6 mm)
    const float front = e.centre.z + e.radius;
    EXPECT_LT(std::abs(front - 0.5f * (lo.z + hi.z)), 0.006f);
    EXPECT_EQ(e.look.size(), 4u) << "eyeLookIn/Out/Up/Down";
  }
  const Eyeball& l = p.eyes[0].side == "left" ? p.eyes[0] : p.eyes[1];
  const Eyeball& r = p.eyes[0].side == "left" ? p.eyes[1] : p.eyes[0];
  EXPECT_GT(l.centre.x, 0.0f) << "ARKit Left is the subject's left, +x";
  EXPECT_NEAR(l.centre.x, -r.centre.x, 0.001f) << "mirror-symmetric within 1 mm";
  EXPECT_NEAR(l.centre.y, r.centre.y, 0.001f);
  EXPECT_NEAR(l.centre.z, r.centre.z, 0.001f);
  EXPECT_NEAR(l.radius, r.radius, 0.0005f);
  EXPECT_GT(l.centre.x - r.centre.x, 0.05f) << "interpupillary distance 5-7.5 cm";
  EXPECT_LT(l.centre.x - r.centre.x, 0.075f);
}

TEST(ArkitRigs, EyeballsFollowTheEyeLookTargets) {
  REQUIRE_FILE(kIct);
  Rig r = ict();
  const std::size_t before = r.vertex_count();
  const EyePlacement p = find_eyes(r, kIct);
  ASSERT_EQ(p.eyes.size(), 2u);
  add_eyeballs(r, p);
  ASSERT_GT(r.vertex_count(), before);
  EXPECT_NO_THROW(check_rig(r, "ict + eyeballs"));
  // The pupil centre (the first vertex of each eyeball) turns with eyeLookOut_L / Up_L.
  const std::size_t per_eye = (r.vertex_count() - before) / 2;
  const Eyeball& left = p.eyes[0].side == "left" ? p.eyes[0] : p.eyes[1];
  const std::size_t pupil = before + (p.eyes[0].side == "left" ? 0 : per_eye);
  auto posed = [&](const char* target) {
    std::vector<float> w(r.targets.size(), 0.0f);
    w[static_cast<std::size_t>(r.target_index(target))] = 1.0f;
    std::vector<glm::vec3> pos(r.vertex_count()), nrm(r.vertex_count());
    const auto views = r.views();
    EXPECT_TRUE(deform({r.positions, r.normals, views, w, pos, nrm}).ok());
    return glm::normalize(pos[pupil] - left.centre);
  };
  const glm::vec3 out = posed("eyeLookOut_L"), up = posed("eyeLookUp_L"), in = posed("eyeLookIn_L");
  EXPECT_NEAR(glm::degrees(std::atan2(out.x, out.z)), kEyeLookYawDeg, 0.5f) << "out = towards +x for the left eye";
  EXPECT_NEAR(glm::degrees(std::atan2(in.x, in.z)), -kEyeLookYawDeg, 0.5f);
  EXPECT_NEAR(glm::degrees(std::asin(up.y)), kEyeLookPitchDeg, 0.5f);
  // the eyeball shows in a render: sclera-white pixels where the eye was a hole
  RenderOptions o;
  o.width = o.height = 160;
  // pixels that changed and are now near-white (sclera) or near-black (pupil)
  const Image before_img = render(ict(), {}, o), after_img = render(r, {}, o);
  int sclera = 0, pupils = 0;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      const auto *a = before_img.at(x, y), *b = after_img.at(x, y);
      if (std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) < 30) continue;
      sclera += b[0] > 170 && b[1] > 165 && b[2] > 155 && std::abs(b[0] - b[2]) < 40;
      pupils += b[0] < 50 && b[1] < 50 && b[2] < 50;
    }
  EXPECT_GE(sclera, 6) << "sclera shows between the lids";
  EXPECT_GE(pupils, 2) << "pupils show";
}

TEST(ArkitRigs, FaceCapEyeballsCoverItsUntexturedEyes) {
  REQUIRE_FILE(kFaceCap);
  const Rig r = load_gltf(kFaceCap);
  const EyePlacement p = find_eyes(r, kFaceCap);
  ASSERT_EQ(p.eyes.size(), 2u) << p.source;
  EXPECT_NE(p.source.find("fitted"), std::string::npos) << p.source;
  // Face Cap's head is not centred on x = 0 exactly: compare the eyes' size and height
  EXPECT_NEAR(p.eyes[0].centre.y, p.eyes[1].centre.y, 0.15f * p.eyes[0].radius);
  EXPECT_GT(p.eyes[0].centre.x, p.eyes[1].centre.x) << "left eye at +x";
  EXPECT_NEAR(p.eyes[0].radius, p.eyes[1].radius, 0.05f * p.eyes[0].radius);
}

TEST(ArkitRigs, TheDefaultHeadKeepsItsOwnEyes) {
  EXPECT_TRUE(find_eyes(default_rig()).eyes.empty()) << "its eyeballs are coloured and turn with AU61-AU64";
}

// ---- brows on rigs without brows of their own -----------------------------------------

// Where the painted brows show in a render of `rig` with control `control` at weight 1:
// the mean image row (0 top) of the pixels that differ from the same render without them.
struct BrowPixels {
  int count = 0;
  float row = 0;
};
BrowPixels brow_pixels(const Rig& bare, const Rig& browed, std::string_view control) {
  RenderOptions o;
  o.width = o.height = 240;
  o.camera = frame_face(bare);
  auto weights = [&](const Rig& r) {
    std::vector<std::string_view> controls;
    for (const auto& c : facs::kDefaultControls) controls.push_back(c.code);
    const auto names = r.target_names();
    const std::vector<std::string_view> targets(names.begin(), names.end());
    const auto map = RigMap::build(controls, targets);
    std::vector<float> cw(controls.size(), 0.0f), tw(targets.size(), 0.0f);
    for (std::size_t i = 0; i < controls.size(); ++i)
      if (controls[i] == control) cw[i] = 1.0f;
    map->apply(cw, tw);
    return tw;
  };
  const Image a = render(bare, weights(bare), o), b = render(browed, weights(browed), o);
  BrowPixels px;
  double rows = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t *p = a.at(x, y), *q = b.at(x, y);
      if (std::abs(int(p[0]) - int(q[0])) + std::abs(int(p[1]) - int(q[1])) + std::abs(int(p[2]) - int(q[2])) > 60) {
        ++px.count;
        rows += y;
      }
    }
  px.row = px.count ? float(rows / px.count) : 0.0f;
  return px;
}

TEST(ArkitRigs, IctBrowsAreFoundAboveTheEyesAndMoveWithTheBrowTargets) {
  REQUIRE_FILE(kIct);
  const BrowPlacement p = find_brows(ict());
  ASSERT_EQ(p.brows.size(), 2u) << p.source;
  const EyePlacement e = find_eyes(ict(), kIct);
  ASSERT_EQ(e.eyes.size(), 2u);
  for (int s = 0; s < 2; ++s) {
    const Brow& b = p.brows[static_cast<std::size_t>(s)];
    const Eyeball& eye = e.eyes[static_cast<std::size_t>(s)];
    EXPECT_EQ(b.side, eye.side);
    ASSERT_GE(b.line.size(), 5u);
    EXPECT_GT(b.vertices.size(), 40u) << b.side;
    // the line runs over the eye, from the nose side to beyond the eye's outer half,
    // between one and three eyeball radii above its centre
    const float sx = eye.centre.x > 0 ? 1.0f : -1.0f;
    EXPECT_LT(b.line.front().x * sx, eye.centre.x * sx) << b.side << ": inner end inside the eye centre";
    EXPECT_GT(b.line.back().x * sx, eye.centre.x * sx) << b.side << ": outer end outside it";
    for (const auto& q : b.line) {
      EXPECT_GT(q.y, eye.centre.y + eye.radius) << b.side;
      EXPECT_LT(q.y, eye.centre.y + 3.0f * eye.radius) << b.side;
    }
  }
  // mirror images of each other (ICT is centred on x = 0)
  const float span = e.eyes[0].centre.x - e.eyes[1].centre.x;
  EXPECT_NEAR(p.brows[0].line[2].x, -p.brows[1].line[2].x, 0.05f * span);
  EXPECT_NEAR(p.brows[0].line[2].y, p.brows[1].line[2].y, 0.05f * span);

  // In the render: painted brows show (many pixels differ from the bare rig), anger's
  // lowered brows show lower and surprise's raised brows higher than at rest (measured:
  // rows 66.7 at rest, 68.2 anger, 60.4 surprise, of 240).
  Rig browed = ict();
  add_brows(browed, p);
  const BrowPixels rest = brow_pixels(ict(), browed, ""), anger = brow_pixels(ict(), browed, "Anger"),
                   surprise = brow_pixels(ict(), browed, "Surprise");
  EXPECT_GT(rest.count, 100) << "brows show at rest";  // 211 pixels at 240 px (head and shoulders framed)
  EXPECT_GT(anger.row, rest.row + 1.0f) << "anger lowers them: rows " << rest.row << " -> " << anger.row;
  EXPECT_LT(surprise.row, rest.row - 3.0f) << "surprise raises them: rows " << rest.row << " -> " << surprise.row;
}

TEST(ArkitRigs, FaceCapBrowsAreFound) {
  REQUIRE_FILE(kFaceCap);
  const Rig r = load_gltf(kFaceCap);
  const BrowPlacement p = find_brows(r);
  ASSERT_EQ(p.brows.size(), 2u) << p.source;
  EXPECT_GT(p.brows[0].line.front().x, p.brows[1].line.front().x) << "left brow at +x";
  EXPECT_NEAR(p.brows[0].line[2].y, p.brows[1].line[2].y,
              0.1f * (p.brows[0].line.back().x - p.brows[1].line.back().x));
}

std::vector<std::uint8_t> file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The rig file with the brows painted in as COLOR_0 (what the studio page loads), read
// back: the same mesh (positions, targets) and the colours of the rig with add_brows (these
// rigs give no colour, so the loader's skin tone, and the brow colour mixed in by each
// brow vertex's weight); on Face Cap (four meshes, the brows in the third) the vertex
// numbering of the painted primitive lines up with the rig's.
void expect_painted_glb(const std::filesystem::path& path, const Rig& rig) {
  const BrowPlacement p = find_brows(rig);
  ASSERT_EQ(p.brows.size(), 2u) << p.source;
  const std::vector<std::uint8_t> file = file_bytes(path);
  const std::vector<std::uint8_t> painted = glb_with_brows(file, rig, p);
  ASSERT_GT(painted.size(), file.size()) << "COLOR_0 appended";
  const auto out = std::filesystem::temp_directory_path() / ("mien_brows_" + path.filename().string());
  {
    std::ofstream o(out, std::ios::binary);
    o.write(reinterpret_cast<const char*>(painted.data()), std::streamsize(painted.size()));
  }
  const Rig back = load_gltf(out);
  std::filesystem::remove(out);
  ASSERT_EQ(back.vertex_count(), rig.vertex_count());
  ASSERT_EQ(back.target_names(), rig.target_names());
  for (std::size_t v = 0; v < rig.vertex_count(); v += 97) EXPECT_EQ(back.positions[v], rig.positions[v]);
  // The painted file loads as the rig with the brows added: the colours the renderer shows
  // (these rigs give none, so the loader's skin tone) with the brows mixed in, and a
  // viewer of the file (the studio page) gets the same colours.
  Rig want = rig;
  add_brows(want, p);
  std::vector<float> w(rig.vertex_count(), 0.0f);
  for (const Brow& b : p.brows)
    for (std::size_t k = 0; k < b.vertices.size(); ++k) w[b.vertices[k]] = b.weights[k];
  std::size_t painted_count = 0, kept = 0;
  for (std::size_t v = 0; v < rig.vertex_count(); ++v) {
    if (glm::length(back.colors[v] - want.colors[v]) > 1e-5f) {
      ADD_FAILURE() << "vertex " << v << (w[v] > 0 ? " (brow)" : "") << ": colour (" << back.colors[v].x << ", "
                    << back.colors[v].y << ", " << back.colors[v].z << "), the renderer's (" << want.colors[v].x << ", "
                    << want.colors[v].y << ", " << want.colors[v].z << ")";
      return;
    }
    if (w[v] > 0) ++painted_count;
    else if (back.colors[v] == rig.colors[v] && back.colors[v] != glm::vec3(1.0f)) ++kept;
  }
  EXPECT_EQ(painted_count, p.brows[0].vertices.size() + p.brows[1].vertices.size());
  EXPECT_GT(kept, painted_count) << "the rest of the painted primitive has the rig's colours, not white";
  // a file that is not the rig's (another vertex count) and a rig without brows: unchanged
  EXPECT_EQ(glb_with_brows(file, default_rig(), p), file);
  EXPECT_EQ(glb_with_brows(file, rig, BrowPlacement{}), file);
}

TEST(ArkitRigs, TheGlbCarriesThePaintedBrows) {
  REQUIRE_FILE(kIct);
  expect_painted_glb(kIct, ict());
  REQUIRE_FILE(kFaceCap);
  expect_painted_glb(kFaceCap, load_gltf(kFaceCap));
}

TEST(ArkitRigs, TheDefaultHeadKeepsItsOwnBrows) {
  EXPECT_TRUE(find_brows(default_rig()).brows.empty()) << "it has painted brows and FACS targets";
  // a rig whose skin over the brows is not one colour has brows of its own
  REQUIRE_FILE(kIct);
  Rig r = ict();
  const BrowPlacement p = find_brows(r);
  ASSERT_EQ(p.brows.size(), 2u);
  add_brows(r, p);
  EXPECT_TRUE(find_brows(r).brows.empty()) << find_brows(r).source;
}

TEST(ArkitRigs, SidecarOverridesAndCanTurnEyesOff) {
  REQUIRE_FILE(kIct);
  const auto dir = std::filesystem::temp_directory_path() / "mien_eyes_sidecar_test";
  std::filesystem::create_directories(dir);
  const auto side = dir / "ict.eyes.json";
  std::ofstream(side) << R"({"eyes": [{"side": "left", "centre": [0.03, 0.035, 0.08], "radius": 0.012},
                                     {"side": "right", "centre": [-0.03, 0.035, 0.08], "radius": 0.012}],
                           "iris_deg": 25, "pupil_deg": 9})";
  EyePlacement p = find_eyes(ict(), {}, side);
  ASSERT_EQ(p.eyes.size(), 2u);
  EXPECT_FLOAT_EQ(p.eyes[0].radius, 0.012f);
  EXPECT_FLOAT_EQ(p.iris_deg, 25.0f);
  EXPECT_EQ(p.eyes[0].look.size(), 4u);
  // found beside the rig file by its stem
  std::ofstream(dir / "head.eyes.json") << R"({"eyes": []})";
  p = find_eyes(ict(), dir / "head.glb");
  EXPECT_TRUE(p.eyes.empty());
  std::ofstream(dir / "bad.eyes.json") << R"({"eyes": [{"side": "middle", "centre": [0, 0, 0], "radius": 1}]})";
  EXPECT_THROW(find_eyes(ict(), {}, dir / "bad.eyes.json"), RigError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mien::rig
