// head.cpp — the default FACS head generator. The skin is a grid over (azimuth theta,
// height y) wrapped on a head-shaped profile, with two "slits" (rows whose vertices are
// doubled over part of their length) for the eyes and the mouth, so that lids and lips
// can open. Every morph target is the difference between the skin evaluated with one
// action unit at full strength and the neutral skin: lid AUs change the parametric lid
// opening (lids then re-drape over the eyeballs), the others are smooth, compactly
// supported displacement fields placed where FACS says the muscle acts. Eyeballs, teeth
// and the mouth interior are separate closed parts of the same mesh.
#include "mien/rig/head.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <glm/geometric.hpp>

#include "mien/facs.hpp"

namespace mien::rig {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- layout (metres; +y up, +z out of the face, +x the subject's left) --------------
constexpr double kEyeY = 0.0;      // eye slit row
constexpr double kEyeX = 0.031;    // eye centre, |x|
constexpr double kEyeHalfW = 0.0145;
constexpr double kEyeR = 0.0122;   // eyeball radius
constexpr double kLidT = 0.0011;   // lid thickness over the eyeball
constexpr double kMouthY = -0.076; // mouth slit row
// The jaw's underside: where the front profile turns under the chin and where it meets
// the neck (prof_zf; the neck's baked shadow is darkest at the junction).
constexpr double kJawUnderTop = -0.120, kJawNeck = -0.142;
constexpr double kMouthHalfW = 0.0245;
constexpr double kRowStep = 0.002; // row spacing over the face
constexpr double kBrowRowsLo = 0.010, kBrowRowsHi = 0.034;  // where the brows lie at rest and raised (finer rows)
constexpr int kCols = 168;

double clamp01(double v) { return v < 0 ? 0 : (v > 1 ? 1 : v); }
double smoothstep(double e0, double e1, double x) {
  const double t = clamp01((x - e0) / (e1 - e0));
  return t * t * (3 - 2 * t);
}
double lerp(double a, double b, double t) { return a + (b - a) * t; }
double sgnpow(double v, double p) { return v < 0 ? -std::pow(-v, p) : std::pow(v, p); }
// Compact smooth bump: 1 at the centre, 0 from the ellipse (rx, ry) outwards.
double bump(double dx, double dy, double rx, double ry) {
  const double r2 = (dx / rx) * (dx / rx) + (dy / ry) * (dy / ry);
  if (r2 >= 1) return 0;
  const double u = 1 - r2;
  return u * u * u;
}
double gauss(double d, double s) { return std::exp(-(d * d) / (2 * s * s)); }

// The nasolabial line, from beside the ala down and out past the mouth corner, in
// neutral (|x|, y): s = signed distance from it (> 0 on the cheek side), u = position
// along it (0 at the ala, 1 at its lower end).
struct FoldCoord {
  double s, u;
};
FoldCoord nasolabial(double ax, double y) {
  const double ax0 = 0.0165, y0 = -0.037, ax1 = 0.0330, y1 = -0.083;
  const double len = std::hypot(ax1 - ax0, y1 - y0);
  const double dx = (ax1 - ax0) / len, dy = (y1 - y0) / len;
  const double rx = ax - ax0, ry = y - y0;
  return {rx * -dy + ry * dx, (rx * dx + ry * dy) / len};
}
// A crease along the nasolabial line (1 on the line) between u0 and u1.
double nasolabial_groove(double ax, double y, double u0, double u1, double width) {
  const FoldCoord f = nasolabial(ax, y);
  return bump(f.s, 0, 2.5 * width, 1) * smoothstep(u0 - 0.15, u0 + 0.1, f.u) * smoothstep(u1 + 0.15, u1 - 0.1, f.u);
}
// The cheek just lateral of the nasolabial line (rises from 0 on the line).
double nasolabial_cheek(double ax, double y, double u0, double u1) {
  const FoldCoord f = nasolabial(ax, y);
  return smoothstep(0.0005, 0.006, f.s) * std::exp(-std::max(0.0, f.s) / 0.016) * smoothstep(0.045, 0.030, f.s) *
         smoothstep(u0 - 0.2, u0 + 0.1, f.u) * smoothstep(u1 + 0.2, u1 - 0.1, f.u);
}
// Horizontal forehead wrinkles (AU1, AU2): 1 in the troughs, 6.8 mm apart from 36 mm above
// the eyes; AU1 and AU2 share the phase, so that 1+2 wrinkles the whole forehead.
double forehead_wrinkles(double y) { return 0.5 + 0.5 * std::cos(2 * kPi * (y - 0.036) / 0.0068); }

// Lips compressed towards the mouth line: the vertical offset that maps a height d over
// (d > 0) or under the line to d * (1 - k) up to |d| = h, fading back to no motion by
// |d| = h + fade. Monotonic for k < 1, so the lip skin never folds over itself.
double lip_squeeze(double d, double k, double h, double fade) {
  const double a = std::abs(d), sg = d < 0 ? -1.0 : 1.0;
  if (a <= h) return -k * d;
  return -k * h * sg * (1 - smoothstep(h, h + fade, a));
}

// ---- head profile: horizontal cross-sections -------------------------------------------
double cap(double y) {
  const double u = (y - 0.02) / 0.098;
  return std::sqrt(std::max(0.0, 1 - u * u));
}
double prof_rx(double y) {
  if (y >= 0.02) return 0.076 * cap(y);
  const double mid = 0.076 - 0.3 * (y - 0.02) * (y - 0.02);
  if (y >= -0.04) return mid;
  const double jaw = lerp(0.0749, 0.050, std::pow(smoothstep(-0.035, -0.128, y), 1.3));
  if (y >= -0.125) return jaw;
  return lerp(0.050, 0.053, smoothstep(-0.125, -0.15, y));
}
double prof_zf(double y) {
  if (y >= 0.02) return -0.005 + 0.098 * cap(y);
  double z = 0.093 - 0.005 * smoothstep(-0.09, -0.125, y);
  if (y < kJawUnderTop) z = lerp(z, 0.034, smoothstep(kJawUnderTop, kJawNeck, y));
  return z;
}
double prof_zb(double y) {
  if (y >= 0.02) return -0.005 - 0.100 * cap(y);
  return lerp(-0.105, -0.050, smoothstep(0.0, -0.14, y));
}

// Column azimuths: denser over the face.
double col_theta(int c) {
  const double t = -1.0 + 2.0 * c / kCols;
  return kPi * (0.45 * t + 0.55 * t * t * t);
}

struct Sec {
  double x, z;
};
Sec section(double th, double y) {
  const double rx = prof_rx(y), zf = prof_zf(y), zb = prof_zb(y);
  const double cz = 0.5 * (zf + zb), rz = 0.5 * (zf - zb);
  return {rx * sgnpow(std::sin(th), 0.85), cz + rz * sgnpow(std::cos(th), 0.85)};
}

// Face relief added in z on the front (eye sockets, brow ridge, nose, cheeks, lips, chin).
double relief(double x, double y, double front) {
  if (front <= 0) return 0;
  const double ax = std::abs(x);
  double dz = 0;
  dz -= 0.0078 * gauss(ax - kEyeX, 0.014) * gauss(y - 0.002, 0.011);                 // sockets
  dz += 0.0038 * gauss(y - 0.021, 0.007) * smoothstep(0.064, 0.045, ax);             // brow ridge
  // nose: bridge to tip, then under the tip back to the lip; the bridge fades out into
  // the glabella above 16 mm (no ledge at the nose root)
  if (y < 0.028 && y > -0.052) {
    const double tip = -0.036;
    double h;
    if (y >= 0.016) h = 0.22 * smoothstep(0.028, 0.016, y);
    else if (y > tip) h = lerp(0.22, 1.0, std::pow(clamp01((0.016 - y) / (0.016 - tip)), 1.6));
    else h = 1.0 - smoothstep(tip, -0.045, y);  // the underside turns back to the lip in 9 mm
    const double w = lerp(0.0062, 0.0105, clamp01((0.016 - y) / (0.016 - tip)));
    dz += 0.024 * h * gauss(x, w);
  }
  dz += 0.0075 * gauss(ax - 0.0125, 0.0055) * gauss(y + 0.040, y < -0.040 ? 0.0035 : 0.0055);  // alae: their rims turn under sooner
  dz += 0.0065 * gauss(ax - 0.040, 0.016) * gauss(y + 0.030, 0.014);                 // cheeks
  dz += 0.0058 * gauss(x, 0.016) * gauss(y - (kMouthY + 0.0045), 0.0045);            // upper lip
  dz += 0.0068 * gauss(x, 0.015) * gauss(y - (kMouthY - 0.0055), 0.0048);            // lower lip
  dz -= 0.0030 * gauss(x, 0.018) * gauss(y - (kMouthY - 0.0150), 0.0040);            // labiomental groove
  dz += 0.0075 * gauss(x, 0.016) * gauss(y + 0.112, 0.012);                          // chin
  dz -= 0.0008 * gauss(x, 0.0030) * gauss(y - (kMouthY + 0.012), 0.005);             // philtrum
  return dz * smoothstep(0.0, 0.35, front);
}

// Lid opening profiles (t = -1 .. 1 across the eye): upper lid above, lower below.
// Resting upper lid (FACS manual, Ekman, Friesen & Hager 2002: in a neutral face the
// upper lid covers the top of the iris; sclera above the iris is the AU5 sign): the
// margin rests at 5.0 mm over the slit, ~0.6 mm under the iris top (5.6 mm), and the lower
// lid at the bottom of the iris: a calm, open eye, neither the narrowed lids of AU7 nor
// the white of AU5.
double lid_up(double t) { return 0.0050 * std::pow(std::max(0.0, 1 - t * t), 0.65); }
double lid_low(double t) { return 0.0049 * std::pow(std::max(0.0, 1 - t * t), 0.75); }

// Parametric lid state relative to neutral (same for both eyes).
struct Lids {
  double A = 0;  // upper lid: opening a*(1+A) + b*B
  double B = 0;
  double C = 0;  // lower lid: opening b*(1+C)
};

enum Slit : int { kSlitNone = 0, kSlitEyeL = 1, kSlitEyeR = 2, kSlitMouth = 3 };

struct SkinVertex {
  double th, y;
  int side;  // +1 upper copy of a slit vertex, -1 lower copy, 0 otherwise
};

struct Eyeball {
  glm::dvec3 c;
};

class Head {
 public:
  Head() { build(); }

  Rig rig;

 private:
  std::vector<SkinVertex> skin_;
  std::array<Eyeball, 2> eyes_{};
  double rx_eye_row_ = 0;     // rx at the eye row (column x there)
  double rx_mouth_row_ = 0;
  std::size_t skin_count_ = 0;
  // Non-skin parts: [begin, end) vertex ranges.
  std::size_t eye_begin_[2] = {0, 0}, eye_end_[2] = {0, 0};
  std::size_t teeth_up_begin_ = 0, teeth_up_end_ = 0, teeth_lo_begin_ = 0, teeth_lo_end_ = 0;
  std::size_t tongue_begin_ = 0, tongue_end_ = 0;
  std::size_t bag_begin_ = 0, bag_end_ = 0;
  std::size_t ears_begin_ = 0, ears_end_ = 0;
  std::vector<glm::dvec3> part_colors_;  // colours of the non-skin vertices, from skin_count_ on
  std::vector<glm::dvec3> neutral_;
  // The skin at rest, the pole too (neutral_ moves the pole), and the rest lids' offset in
  // it: the surface pose() starts from wherever an AU's lids leave a vertex where it was,
  // computed once with the neutral (the surface's pow, exp and sin per vertex were most of
  // the head's making, once per AU)
  std::vector<glm::dvec3> rest_skin_;
  std::vector<double> rest_lid_dy_;

  double col_x_at(double th, double rx_row) const { return rx_row * sgnpow(std::sin(th), 0.85); }

  // Base surface plus relief at (theta, y), before draping.
  glm::dvec3 surface(double th, double y) const {
    const Sec s = section(th, y);
    const double front = std::cos(th);
    return {s.x, y, s.z + relief(s.x, y, front)};
  }

  double lid_offset(const SkinVertex& v, const Lids& L) const {
    if (std::cos(v.th) <= 0.3) return 0;
    const double xc = col_x_at(v.th, rx_eye_row_);
    const double t = (std::abs(xc) - kEyeX) / kEyeHalfW;
    if (std::abs(t) >= 1) return 0;
    const double d = v.y - kEyeY;
    const bool upper = d > 0 || (d == 0 && v.side > 0);
    if (upper) {
      const double k = std::pow(std::max(0.0, 1 - d / 0.014), 2);
      return (lid_up(t) * (1 + L.A) + lid_low(t) * L.B) * k;
    }
    const double k = std::pow(std::max(0.0, 1 + d / 0.011), 2);
    return -lid_low(t) * (1 + L.C) * k;
  }

  static double smax(double a, double b, double k) {
    const double h = clamp01(0.5 + 0.5 * (b - a) / k);
    return lerp(a, b, h) + k * h * (1 - h);
  }

  // The skin point of v drawn at height y (v.y moved by the lids' offset, lid_offset).
  glm::dvec3 skin_point_at(const SkinVertex& v, double y) const {
    glm::dvec3 p = surface(v.th, y);
    for (const auto& e : eyes_) {
      const double dx = p.x - e.c.x, dy = p.y - e.c.y;
      const double rr = kEyeR + kLidT;
      const double q = rr * rr - dx * dx - dy * dy;
      if (q > 0 && std::cos(v.th) > 0.3) p.z = smax(p.z, e.c.z + std::sqrt(q), 0.0015);
    }
    // lips roll in at the mouth line so the closed mouth shows a crease
    const double xm = col_x_at(v.th, rx_mouth_row_);
    if (std::cos(v.th) > 0.5 && std::abs(xm) < kMouthHalfW * 1.25) {
      const double roll = 0.0028 * gauss(v.y - kMouthY, 0.0017) * smoothstep(kMouthHalfW * 1.25, kMouthHalfW * 0.7, std::abs(xm));
      p.z -= roll;
    }
    return p;
  }

  // Weight of "moves with the upper (+1) / lower (-1) lip" for a skin vertex, continuous
  // around the mouth corners and discontinuous only across the open slit.
  double mouth_side(const SkinVertex& v, int want, double y0) const {
    const double outside = smoothstep(kMouthY - 0.004, kMouthY + 0.004, y0);  // 1 above
    const double s_out = want > 0 ? outside : 1 - outside;
    const double xm = std::abs(col_x_at(v.th, rx_mouth_row_));
    if (xm >= kMouthHalfW || std::cos(v.th) < 0.3) return s_out;
    const bool upper = y0 > kMouthY || (y0 == kMouthY && v.side > 0);
    const double inside = (upper == (want > 0)) ? 1.0 : 0.0;
    const double corner = smoothstep(0.55 * kMouthHalfW, kMouthHalfW, xm);
    return lerp(inside, s_out, corner);
  }

  // --- the AUs -----------------------------------------------------------------------
  struct AuEffect {
    Lids lids;
    double jaw_deg = 0;
    double head_yaw_deg = 0;
    double head_pitch_deg = 0;  // > 0: the face turns down
    double head_roll_deg = 0;   // > 0: the top of the head towards the subject's right
    double eye_yaw_deg = 0, eye_pitch_deg = 0;
  };

  static AuEffect au_effect(int au) {
    AuEffect e;
    switch (au) {
      case 4: e.lids.A = -0.22; break;                     // lowered brows push the upper lids down
      case 5: e.lids.A = 0.85; break;                      // white shows above the iris
      case 6: e.lids.A = -0.10; e.lids.C = -0.55; break;   // skin pushed towards the eye narrows it
      case 7: e.lids.A = -0.20; e.lids.C = -0.65; break;   // lower lid raised and tightened
      case 9: e.lids.C = -0.45; e.lids.A = -0.20; break;
      case 26: e.jaw_deg = 11; break;
      case 27: e.jaw_deg = 24; break;
      case 41: e.lids.A = -0.50; break;
      case 43: e.lids.A = -1.0; e.lids.B = -0.80; e.lids.C = -0.20; break;
      case 51: e.head_yaw_deg = 22; break;
      case 52: e.head_yaw_deg = -22; break;
      // head up and down as far as the runtime's look-at calibration assumes
      // (mien::GazeOptions::head_pitch_degrees, 20 deg); a tilt brings an ear towards
      // its shoulder by 20 deg, the roll Live Link export writes for it
      // (mien::evolver::LiveLinkAngles::head_roll) (FACS AU55 and AU56: the head tilts to
      // the subject's left or right)
      case 53: e.head_pitch_deg = -20; break;
      case 54: e.head_pitch_deg = 20; break;
      case 55: e.head_roll_deg = -20; break;
      case 56: e.head_roll_deg = 20; break;
      case 61: e.eye_yaw_deg = 26; break;
      case 62: e.eye_yaw_deg = -26; break;
      case 63: e.eye_pitch_deg = 20; e.lids.A = 0.25; break;
      case 64: e.eye_pitch_deg = -20; e.lids.A = -0.35; e.lids.C = 0.10; break;
      default: break;
    }
    return e;
  }

  // Skin vertex i's weights that every AU's field uses and no AU changes, computed once
  // for all AUs (set_up_fields) from its neutral position.
  struct FieldBase {
    double front;   // 0 at the back of the head
    double up, lo;  // mouth_side(+1) and mouth_side(-1)
  };
  std::vector<FieldBase> field_base_;

  void set_up_fields() {
    field_base_.resize(skin_count_);
    for (std::size_t i = 0; i < skin_count_; ++i) {
      const SkinVertex& v = skin_[i];
      const double y0 = neutral_[i].y;
      field_base_[i] = {smoothstep(0.2, 0.5, std::cos(v.th)), mouth_side(v, +1, y0), mouth_side(v, -1, y0)};
    }
  }

  // Displacement field of an AU on skin vertex i (neutral position p0 = neutral_[i]).
  glm::dvec3 skin_field(int au, std::size_t i) const {
    const SkinVertex& v = skin_[i];
    const glm::dvec3& p0 = neutral_[i];
    // sx: the side (+1 the subject's left), ramped through 0 over the 3 mm either side of
    // the mid-plane so that sideways motions vanish there and both halves stay mirror images
    const double x0 = p0.x, y0 = p0.y, ax = std::abs(x0), sx = std::clamp(x0 / 0.003, -1.0, 1.0);
    const double front = field_base_[i].front;
    if (front <= 0) return {};
    const double brow_gate = smoothstep(kEyeY + 0.003, kEyeY + 0.013, y0);
    const double lid_gate = smoothstep(kEyeY + 0.002, kEyeY + 0.010, y0);
    const double Ym = kMouthY, mw = kMouthHalfW;
    const double up = field_base_[i].up, lo = field_base_[i].lo;
    glm::dvec3 d(0);
    switch (au) {
      case 1:
        // FACS manual (Ekman, Friesen & Hager 2002), AU1: the inner corners of the brows are
        // pulled up (the brow becomes oblique, its inner end higher) and the skin of the centre
        // of the forehead bunches into horizontal wrinkles that do not run across all of it.
        // The inner raise (10.5 mm) outweighs AU4's lowering of the inner brow (6 mm), so that in
        // 1+4 (sadness) and 1+2+4 (fear) the inner brow ends up higher, not lower, than at rest.
        d = glm::dvec3(-sx * 0.0006, 0.0105, 0.0004) * bump(ax - 0.011, y0 - 0.024, 0.030, 0.030) * brow_gate;
        d += glm::dvec3(0, 0, -0.00085) * forehead_wrinkles(y0) * bump(x0, y0 - 0.047, 0.026, 0.018);
        break;
      case 2:
        // FACS manual, AU2: the lateral parts of the brows are pulled up, the brow arches, and
        // the lateral forehead may wrinkle horizontally (1+2: wrinkles across the whole forehead).
        // Its field overlaps AU1's over the middle of the brow, so that 1+2 lifts the whole brow
        // in one curve instead of two separate humps.
        d = glm::dvec3(sx * 0.0010, 0.0082, 0.0) * bump(ax - 0.045, y0 - 0.024, 0.026, 0.030) * brow_gate;
        d += glm::dvec3(0, 0, -0.00065) * forehead_wrinkles(y0) * bump(ax - 0.040, y0 - 0.045, 0.020, 0.016);
        break;
      case 4:
        // FACS manual (Ekman, Friesen & Hager 2002), AU4: brows lowered and drawn together,
        // vertical wrinkles and bunching between the brows (glabella), the upper lid pushed down.
        // The pull towards the midline fades to nothing there so the skin never folds over it.
        // Amplitudes are moderate (brows ~6 mm down, ~4 mm in, a 1 mm bulge) so that with AU1
        // and AU2 at similar weights (fear 1+2+4) the raise wins: FACS describes 1+2+4 as brows
        // raised and drawn together, straightened, with horizontal wrinkles in the centre of the
        // forehead, not as a lowered brow.
        d = glm::dvec3(-sx * 0.0042 * smoothstep(0.0, 0.016, ax), -0.0062, 0.0009) *
            bump(ax - 0.016, y0 - 0.021, 0.042, 0.024) * lid_gate;
        d += glm::dvec3(0, 0, 0.0011) * bump(x0, y0 - 0.018, 0.011, 0.014);
        // bunching: the medial brow heads bulge, two vertical furrows between them
        d += glm::dvec3(0, 0, 0.0010) * bump(ax - 0.012, y0 - 0.019, 0.007, 0.010) * lid_gate;
        d += glm::dvec3(0, 0, -0.0013) * gauss(ax - 0.0055, 0.0013) * bump(0, y0 - 0.020, 1, 0.012) * lid_gate;
        break;
      case 5: break;  // lids only
      case 6:
      {
        // FACS manual (Ekman, Friesen & Hager 2002), AU6: the skin of the cheeks and of the
        // crow's-feet region is drawn up towards the eye; the infraorbital triangle and the
        // cheeks rise, the lower-lid skin bags and bulges, the eye opening narrows from below,
        // the lateral brow may come down a little.
        const double below = 1 - smoothstep(kEyeY - 0.006, kEyeY - 0.001, y0);
        d = glm::dvec3(sx * 0.0006, 0.0064, 0.0036) * bump(ax - 0.035, y0 + 0.024, 0.028, 0.024) * below;
        // crow's-feet region lateral of the eye pushed up and in, with the crow's-feet
        // wrinkles: five shallow furrows fanning out from the outer eye corner
        d += glm::dvec3(-sx * 0.0012, 0.0035, 0.0010) * bump(ax - 0.052, y0 + 0.004, 0.012, 0.014);
        {
          const double cx = ax - (kEyeX + kEyeHalfW - 0.001), cy = y0 - kEyeY;
          const double r = std::hypot(cx, cy), phi = std::atan2(cy, std::max(cx, 1e-9));
          const double fan = smoothstep(0.004, 0.007, r) * smoothstep(0.017, 0.011, r) * smoothstep(1.2, 0.8, std::abs(phi)) *
                             smoothstep(-0.001, 0.002, cx);
          d += glm::dvec3(0, 0, -0.00045) * fan * (0.5 + 0.5 * std::cos(phi * 12.0));
        }
        // lower-lid bulge under the margin, a furrow under the bulge
        if (y0 < kEyeY || (y0 == kEyeY && v.side < 0)) {
          d += glm::dvec3(0, 0.0008, 0.0028) * bump(ax - kEyeX, y0 - (kEyeY - 0.0070), 0.017, 0.0060);
          d += glm::dvec3(0, 0, -0.0010) * bump(ax - kEyeX - 0.002, y0 - (kEyeY - 0.0135), 0.016, 0.0035);
        }
        d += glm::dvec3(0, -0.0018, 0) * bump(ax - 0.049, y0 - 0.012, 0.016, 0.016);
        break;
      }
      case 7:
        // FACS manual (Ekman, Friesen & Hager 2002), AU7: the lids tighten, the lower lid is
        // raised and straightened and its skin bulges; the eye opening narrows.
        if (y0 < kEyeY || (y0 == kEyeY && v.side < 0))
          d = glm::dvec3(0, 0.0010, 0.0018) * bump(ax - kEyeX, y0 - (kEyeY - 0.005), 0.018, 0.007);
        break;
      case 9:
      {
        // FACS manual (Ekman, Friesen & Hager 2002), AU9: the skin along the sides of the
        // nose is pulled up towards the root, wrinkles appear across the root and along the
        // sides of the nose, the nostril wings and the infraorbital triangle rise, the lower
        // lids are pushed up, the inner brows are drawn down, the upper lip is raised and the
        // upper nasolabial furrow deepens.
        d = glm::dvec3(0, 0.0065, 0.0010) * bump(ax - 0.011, y0 + 0.032, 0.016, 0.028);
        d += glm::dvec3(0, -0.0026, -0.0008) * bump(x0, y0 - 0.006, 0.012, 0.012);
        // transverse wrinkles across the root and down the sides (troughs 4.8 mm apart)
        const double ph = (y0 + 0.45 * ax - 0.0012) / 0.0048;
        const double ripple = 0.5 + 0.5 * std::cos(2 * kPi * ph);
        d += glm::dvec3(0, 0, -0.0017) * ripple * bump(ax * 0.85, y0 + 0.004, 0.015, 0.013);
        d += glm::dvec3(0, -0.0050, 0) * bump(ax - 0.015, y0 - 0.020, 0.018, 0.016) * brow_gate;
        d += glm::dvec3(0, 0.0062, 0.0010) * bump(x0, y0 - (Ym + 0.006), 0.028, 0.018) * up;
        d += glm::dvec3(0, 0.0030, 0.0014) * bump(ax - 0.028, y0 + 0.026, 0.020, 0.020);
        d += glm::dvec3(0, 0.0020, 0.0010) * bump(ax - 0.0125, y0 + 0.040, 0.008, 0.007);  // alae up
        d += glm::dvec3(0, 0, -0.0016) * nasolabial_groove(ax, y0, 0.0, 0.55, 0.0016);
        break;
      }
      case 10:
        // FACS manual (Ekman, Friesen & Hager 2002), AU10: the upper lip is drawn straight up,
        // its centre highest (an angular shape), the nostril wings widen and rise, the
        // nasolabial furrow deepens and its upper part rises, the infraorbital skin is pushed up.
        d = glm::dvec3(0, 0.0068, 0.0014) * bump(x0, y0 - Ym, 0.032, 0.022) * up;
        d += glm::dvec3(0, 0.0012, 0) * bump(x0, y0 - Ym, 0.012, 0.012) * up;
        d += glm::dvec3(sx * 0.0010, 0.0022, 0.0004) * bump(ax - 0.013, y0 + 0.042, 0.010, 0.010);
        d += glm::dvec3(0, 0.0016, 0.0012) * bump(ax - 0.027, y0 + 0.030, 0.016, 0.016);
        d += glm::dvec3(0, 0, -0.0016) * nasolabial_groove(ax, y0, 0.0, 0.75, 0.0016);
        break;
      case 11: d = glm::dvec3(sx * 0.0010, 0.0022, -0.0016) * bump(ax - 0.027, y0 - (Ym + 0.018), 0.011, 0.017); break;
      case 12:
      {
        // FACS manual (Ekman, Friesen & Hager 2002), AU12: the lip corners are pulled back and
        // up obliquely, along the line of zygomaticus major towards the cheekbone, so that the
        // lips take an upward curve and stretch (the mouth widens); the nasolabial furrow
        // deepens moderately, the skin lateral of it is pushed up and out, the infraorbital
        // skin rises. Across the lips the lift grows with the square of the distance from the
        // midline (a crescent, level at the centre), the sideways pull linearly (the red of
        // the lips stretches evenly); beyond the corners it fades over the cheek, more slowly
        // upwards (the skin bunches towards the cheekbone) than downwards.
        const double t = ax / mw;
        const double in_lips = ax <= mw ? 1.0 : 0.0;
        const double fall = ax <= mw ? 1.0 : bump(ax - mw, 0, 0.030, 1);
        const double lift = (in_lips ? 0.15 + 0.85 * t * t : 1.0) * fall;
        const double pull = (in_lips ? t : 1.0) * fall;
        const double wy = y0 >= Ym ? bump(0, y0 - Ym, 1, 0.030) : bump(0, y0 - Ym, 1, 0.021);
        d = glm::dvec3(sx * 0.0085 * pull, 0.0108 * lift, -0.0052 * pull * pull) * wy;
        d += glm::dvec3(0, 0.0028, 0.0024) * bump(ax - 0.036, y0 - (Ym + 0.032), 0.022, 0.022);
        // (the crease stops above the corner's level: the corner moves out to meet the line,
        // and a crease around it reads as a bracket, not a smile)
        d += glm::dvec3(sx * 0.0006, 0.0020, 0.0026) * nasolabial_cheek(ax, y0, 0.05, 0.85);
        d += glm::dvec3(0, 0, -0.0010) * nasolabial_groove(ax, y0, 0.05, 0.72, 0.0024);
        // the corner sinks a little (the buccinator/zygomatic node), no dimple
        d += glm::dvec3(0, 0, -0.0008) * bump(ax - mw - 0.002, y0 - Ym, 0.005, 0.005);
        break;
      }
      case 13: d = glm::dvec3(sx * 0.0018, 0.0072, -0.0010) * bump(ax - mw, y0 - Ym, 0.014, 0.015); break;
      case 14:
        d = glm::dvec3(-sx * 0.0020, 0.0010, -0.0050) * bump(ax - mw, y0 - Ym, 0.014, 0.012);
        d += glm::dvec3(0, 0, -0.0022) * bump(ax - mw - 0.008, y0 - Ym, 0.005, 0.006);
        break;
      case 15: d = glm::dvec3(sx * 0.0020, -0.0075, -0.0010) * bump(ax - mw, y0 - Ym, 0.027, 0.023); break;
      case 16: d = glm::dvec3(0, -0.0058, 0.0018) * bump(x0, y0 - (Ym - 0.004), 0.027, 0.017) * lo; break;
      case 17:
        d = glm::dvec3(0, 0.0045, 0.0030) * bump(x0, y0 - (Ym - 0.030), 0.028, 0.022) * lo;
        d += glm::dvec3(0, 0.0016, 0.0025) * bump(x0, y0 - (Ym - 0.005), 0.024, 0.009) * lo;
        d += glm::dvec3(0, -0.0020, 0) * bump(ax - mw, y0 - Ym, 0.012, 0.012);
        break;
      case 18: d = glm::dvec3(-x0 * 0.35, 0, 0.0080) * bump(x0, y0 - Ym, 0.037, 0.022); break;
      case 20:
        d = glm::dvec3(sx * 0.0085, -0.0018, -0.0020) * bump(ax - mw, y0 - Ym, 0.030, 0.022);
        d += glm::dvec3(0, 0, -0.0014) * bump(x0, y0 - Ym, 0.030, 0.012);
        break;
      case 22:
        d = glm::dvec3(-x0 * 0.18, 0, 0.0065) * bump(x0, y0 - Ym, 0.034, 0.020);
        d += glm::dvec3(0, 0.0026, 0) * bump(x0, y0 - Ym, 0.021, 0.014) * up;
        d += glm::dvec3(0, -0.0030, 0) * bump(x0, y0 - Ym, 0.021, 0.014) * lo;
        break;
      case 23:
      {
        // FACS manual (Ekman, Friesen & Hager 2002), AU23: the lips tighten, their red parts
        // narrow and may roll in a little, the lip margins flatten, the mouth narrows slightly.
        const double gx = smoothstep(1.3 * mw, 0.7 * mw, ax);
        d = glm::dvec3(-x0 * 0.07 * smoothstep(1.4 * mw, 0.9 * mw, ax) * bump(0, y0 - Ym, 1, 0.018), lip_squeeze(y0 - Ym, 0.60, 0.0085, 0.010) * gx, 0);
        d += glm::dvec3(0, 0, -0.0016) * bump(x0, y0 - Ym, 0.026, 0.009);
        break;
      }
      case 24:
      {
        // FACS manual (Ekman, Friesen & Hager 2002), AU24: the lips are pressed together and
        // back; the red parts narrow, the skin above and below the lips bulges.
        const double gx = smoothstep(1.3 * mw, 0.7 * mw, ax);
        d = glm::dvec3(0, lip_squeeze(y0 - Ym, 0.38, 0.0085, 0.010) * gx, 0);
        d += glm::dvec3(0, 0, -0.0018) * bump(x0, y0 - Ym, 0.030, 0.011);
        d += glm::dvec3(0, 0, 0.0017) * bump(x0, y0 - (Ym + 0.014), 0.022, 0.006);
        d += glm::dvec3(0, 0, 0.0017) * bump(x0, y0 - (Ym - 0.016), 0.022, 0.006);
        break;
      }
      case 25:
        d = glm::dvec3(0, 0.0032, 0.0) * bump(x0, y0 - Ym, 0.027, 0.016) * up;
        d += glm::dvec3(0, -0.0044, 0.0005) * bump(x0, y0 - Ym, 0.027, 0.018) * lo;
        break;
      case 27: d = glm::dvec3(-x0 * 0.15, 0, 0) * bump(x0, y0 - Ym, 0.036, 0.030); break;
      case 28:
        // lips rolled in over the teeth: back only as far as the incisors' labial face allows
        d = glm::dvec3(0, -(y0 - Ym) * 0.5, -0.0026) * bump(x0, y0 - Ym, 0.029, 0.013);
        break;
      case 38: d = glm::dvec3(sx * 0.0026, 0.0005, 0.0005) * bump(ax - 0.013, y0 + 0.041, 0.009, 0.009); break;
      default: break;
    }
    return d * front;
  }

  // Weight of the jaw rotation on a skin vertex.
  double jaw_weight(const SkinVertex& v, const glm::dvec3& p0) const {
    const double lateral = smoothstep(kMouthY + 0.010, kMouthY - 0.030, p0.y);
    double w = lateral;
    const double xm = std::abs(col_x_at(v.th, rx_mouth_row_));
    if (xm < kMouthHalfW && std::cos(v.th) > 0.3) {
      const bool upper = p0.y > kMouthY || (p0.y == kMouthY && v.side > 0);
      const double corner = smoothstep(0.55 * kMouthHalfW, kMouthHalfW, xm);
      w = upper ? corner * lateral : lerp(1.0, lateral, corner);
    }
    w *= smoothstep(-0.060, -0.010, p0.z);   // nothing behind the ears moves
    w *= smoothstep(-0.200, -0.140, p0.y);   // the neck stays
    return w;
  }

  static glm::dvec3 rot_x(const glm::dvec3& p, const glm::dvec3& c, double deg) {
    const double a = deg * kPi / 180, ca = std::cos(a), sa = std::sin(a);
    const glm::dvec3 r = p - c;
    return c + glm::dvec3(r.x, r.y * ca - r.z * sa, r.y * sa + r.z * ca);
  }
  // about the z axis (towards the viewer): deg > 0 turns +y towards -x
  static glm::dvec3 rot_z(const glm::dvec3& p, const glm::dvec3& c, double deg) {
    const double a = deg * kPi / 180, ca = std::cos(a), sa = std::sin(a);
    const glm::dvec3 r = p - c;
    return c + glm::dvec3(r.x * ca - r.y * sa, r.x * sa + r.y * ca, r.z);
  }
  static glm::dvec3 rot_y(const glm::dvec3& p, const glm::dvec3& c, double deg) {
    const double a = deg * kPi / 180, ca = std::cos(a), sa = std::sin(a);
    const glm::dvec3 r = p - c;
    return c + glm::dvec3(r.x * ca + r.z * sa, r.y, -r.x * sa + r.z * ca);
  }

  static constexpr glm::dvec3 kJawPivot{0.0, -0.018, -0.030};
  static constexpr glm::dvec3 kNeckPivot{0.0, -0.100, -0.010};
  static constexpr glm::dvec3 kTiltPivot{0.0, -0.165, -0.010};

  // All vertex positions with one AU at weight 1 (au == 0: neutral), into `out` (resized
  // to the mesh). The AUs' fields need set_up_fields() first.
  void pose(int au, std::vector<glm::dvec3>& out) const {
    const AuEffect e = au_effect(au);
    // most AUs leave the lids alone: their skin starts from the rest surface (rest_skin_)
    const bool rest_lids = e.lids.A == 0 && e.lids.B == 0 && e.lids.C == 0;
    out.resize(neutral_.size());
    for (std::size_t i = 0; i < skin_count_; ++i) {
      const SkinVertex& v = skin_[i];
      glm::dvec3 p;
      if (rest_lids) {
        p = rest_skin_[i];
      } else {
        // the lids move only the skin round the eyes: elsewhere the offset is the rest one
        const double dy = lid_offset(v, e.lids);
        p = dy == rest_lid_dy_[i] ? rest_skin_[i] : skin_point_at(v, v.y + dy);
      }
      if (au != 0) p += skin_field(au, i);
      if (e.jaw_deg != 0) {
        const double w = jaw_weight(v, neutral_[i]);
        p += w * (rot_x(neutral_[i], kJawPivot, e.jaw_deg) - neutral_[i]);
      }
      out[i] = p;
    }
    for (std::size_t i = skin_count_; i < neutral_.size(); ++i) out[i] = neutral_[i];
    for (int k = 0; k < 2; ++k)
      for (std::size_t i = eye_begin_[k]; i < eye_end_[k]; ++i) {
        glm::dvec3 p = neutral_[i];
        if (e.eye_yaw_deg != 0) p = rot_y(p, eyes_[static_cast<std::size_t>(k)].c, e.eye_yaw_deg);
        if (e.eye_pitch_deg != 0) p = rot_x(p, eyes_[static_cast<std::size_t>(k)].c, -e.eye_pitch_deg);
        out[i] = p;
      }
    if (e.jaw_deg != 0) {
      // the lower teeth and the tongue ride on the jaw; the cavity's floor follows it
      for (std::size_t i = teeth_lo_begin_; i < teeth_lo_end_; ++i)
        out[i] = rot_x(neutral_[i], kJawPivot, e.jaw_deg);
      for (std::size_t i = tongue_begin_; i < tongue_end_; ++i)
        out[i] = rot_x(neutral_[i], kJawPivot, e.jaw_deg);
      for (std::size_t i = bag_begin_; i < bag_end_; ++i) {
        const double w = smoothstep(kMouthY + 0.004, kMouthY - 0.008, neutral_[i].y);
        out[i] = neutral_[i] + w * (rot_x(neutral_[i], kJawPivot, e.jaw_deg) - neutral_[i]);
      }
    }
    // head turns, nods and tilts: the head rotates about a pivot in the neck, the neck
    // bending over its height and staying put at its base
    if (e.head_yaw_deg != 0 || e.head_pitch_deg != 0 || e.head_roll_deg != 0)
      for (std::size_t i = 0; i < out.size(); ++i) {
        const double w = smoothstep(-0.20, -0.125, neutral_[i].y);
        glm::dvec3 q = out[i];
        if (e.head_yaw_deg != 0) q = rot_y(q, kNeckPivot, e.head_yaw_deg);
        if (e.head_pitch_deg != 0) q = rot_x(q, kNeckPivot, e.head_pitch_deg);
        out[i] += w * (q - out[i]);
        // a tilt bends the neck lower down (its pivot under the jaw, the bend over the
        // whole neck), so the jaw and cheeks turn with the skull instead of shearing
        if (e.head_roll_deg != 0) {
          const double wr = smoothstep(-0.215, -0.105, neutral_[i].y);
          out[i] += wr * (rot_z(out[i], kTiltPivot, e.head_roll_deg) - out[i]);
        }
      }
  }

  // ---- construction ---------------------------------------------------------------------
  void add_tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    rig.triangles.insert(rig.triangles.end(), {a, b, c});
  }
  // A quad p00 p01 (one row) over p10 p11 (the next): split along p00-p11 when `first`,
  // else along p01-p10 (the mirror image of the first split).
  void add_quad(std::uint32_t p00, std::uint32_t p01, std::uint32_t p10, std::uint32_t p11, bool first) {
    if (first) {
      add_tri(p00, p01, p11);
      add_tri(p00, p11, p10);
    } else {
      add_tri(p00, p01, p10);
      add_tri(p01, p11, p10);
    }
  }
  // The same, wound so that the normals point away from `centre` (or towards it, `inward`).
  void add_quad_out(std::uint32_t p00, std::uint32_t p01, std::uint32_t p10, std::uint32_t p11, bool first,
                    const glm::dvec3& centre, bool inward = false) {
    auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      const glm::dvec3 n = glm::cross(neutral_[b] - neutral_[a], neutral_[c] - neutral_[a]);
      if (glm::dot(n, n) < 1e-24) return;  // degenerate (a pole)
      if ((glm::dot(n, (neutral_[a] + neutral_[b] + neutral_[c]) / 3.0 - centre) < 0) != inward) std::swap(b, c);
      add_tri(a, b, c);
    };
    if (first) {
      tri(p00, p01, p11);
      tri(p00, p11, p10);
    } else {
      tri(p00, p01, p10);
      tri(p01, p11, p10);
    }
  }
  // Splits a quad by the side of the face it lies on (x of its centre), so mirror-image
  // quads get mirror-image splits.
  bool right_side(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) const {
    return neutral_[a].x + neutral_[b].x + neutral_[c].x + neutral_[d].x < 0;
  }
  // Adds a triangle wound so that its normal points away from `centre`.
  void add_tri_out(std::uint32_t a, std::uint32_t b, std::uint32_t c, const glm::dvec3& centre) {
    const glm::dvec3 n = glm::cross(neutral_[b] - neutral_[a], neutral_[c] - neutral_[a]);
    if (glm::dot(n, (neutral_[a] + neutral_[b] + neutral_[c]) / 3.0 - centre) < 0) std::swap(b, c);
    add_tri(a, b, c);
  }

  std::vector<double> rows() const {
    std::vector<double> ys;
    for (double y = -0.215; y < -0.139; y += 0.008) ys.push_back(y);
    for (int k = 0; k <= 100; ++k) {
      const double y = -0.140 + kRowStep * k;  // -0.14 .. 0.06
      ys.push_back(y);
      // over the lips and the brows a row between each two: the lips' red border and the
      // brows are drawn by vertex colour, and at 2 mm rows their outlines stepped along
      // the rows in the focus view
      const bool lips = y >= kMouthY - 0.014 && y < kMouthY + 0.012;
      const bool brows = y >= kBrowRowsLo && y < kBrowRowsHi;
      if (k < 100 && (lips || brows)) ys.push_back(y + 0.5 * kRowStep);
    }
    const double psi0 = std::asin((0.060 - 0.02) / 0.098);
    for (int k = 1; k <= 18; ++k) {
      const double psi = psi0 + (kPi / 2 - psi0) * k / 19.0;
      ys.push_back(0.02 + 0.098 * std::sin(psi));
    }
    // snap the slit rows exactly
    for (double& y : ys) {
      if (std::abs(y - kEyeY) < 1e-6) y = kEyeY;
      if (std::abs(y - kMouthY) < 1e-6) y = kMouthY;
    }
    return ys;
  }

  static int slit_of(double th, double y, double rx_eye, double rx_mouth) {
    if (std::cos(th) <= 0.3) return kSlitNone;
    if (y == kEyeY) {
      const double x = rx_eye * sgnpow(std::sin(th), 0.85);
      if (std::abs(std::abs(x) - kEyeX) < kEyeHalfW) return x > 0 ? kSlitEyeL : kSlitEyeR;
    }
    if (y == kMouthY) {
      const double x = rx_mouth * sgnpow(std::sin(th), 0.85);
      if (std::abs(x) < kMouthHalfW) return kSlitMouth;
    }
    return kSlitNone;
  }

  void build_skin() {
    const std::vector<double> ys = rows();
    const int nr = static_cast<int>(ys.size());
    rx_eye_row_ = prof_rx(kEyeY);
    rx_mouth_row_ = prof_rx(kMouthY);
    // eyeballs sit so that their front is a little proud of the socket
    for (int k = 0; k < 2; ++k) {
      const double x = k == 0 ? kEyeX : -kEyeX;
      const double th = std::asin(std::clamp(sgnpow(x / rx_eye_row_, 1 / 0.85), -1.0, 1.0));
      const glm::dvec3 s = surface(th, kEyeY);
      eyes_[static_cast<std::size_t>(k)].c = glm::dvec3(x, kEyeY + 0.0004, s.z - kEyeR + 0.0034);
    }
    std::vector<std::vector<std::uint32_t>> up(static_cast<std::size_t>(nr)), dn(static_cast<std::size_t>(nr));
    for (int r = 0; r < nr; ++r) {
      up[static_cast<std::size_t>(r)].resize(kCols);
      dn[static_cast<std::size_t>(r)].resize(kCols);
      for (int c = 0; c < kCols; ++c) {
        const double th = col_theta(c);
        const double y = ys[static_cast<std::size_t>(r)];
        const bool slit = slit_of(th, y, rx_eye_row_, rx_mouth_row_) != kSlitNone;
        const auto id = static_cast<std::uint32_t>(skin_.size());
        skin_.push_back({th, y, slit ? +1 : 0});
        up[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = id;
        if (slit) {
          dn[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = static_cast<std::uint32_t>(skin_.size());
          skin_.push_back({th, y, -1});
        } else {
          dn[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = id;
        }
      }
    }
    const auto pole = static_cast<std::uint32_t>(skin_.size());
    skin_.push_back({0.0, 0.02 + 0.098, 0});
    skin_count_ = skin_.size();
    rest_skin_.resize(skin_count_);
    rest_lid_dy_.resize(skin_count_);
    for (std::size_t i = 0; i < skin_count_; ++i) {
      rest_lid_dy_[i] = lid_offset(skin_[i], Lids{});
      rest_skin_[i] = skin_point_at(skin_[i], skin_[i].y + rest_lid_dy_[i]);
    }
    neutral_ = rest_skin_;
    neutral_[pole] = glm::dvec3(0, 0.118, -0.005);
    for (int r = 0; r + 1 < nr; ++r)
      for (int c = 0; c < kCols; ++c) {
        const int c1 = (c + 1) % kCols;
        const auto ru = static_cast<std::size_t>(r), rn = static_cast<std::size_t>(r + 1);
        const std::uint32_t p00 = up[ru][static_cast<std::size_t>(c)], p01 = up[ru][static_cast<std::size_t>(c1)];
        const std::uint32_t p10 = dn[rn][static_cast<std::size_t>(c)], p11 = dn[rn][static_cast<std::size_t>(c1)];
        // quads on the subject's right (x < 0) split along one diagonal, their mirror
        // images on the left along the other, so that the mesh, its normals and the fold
        // shading they give are mirror-symmetric
        add_quad(p00, p01, p10, p11, c < kCols / 2);
      }
    const auto top = static_cast<std::size_t>(nr - 1);
    for (int c = 0; c < kCols; ++c)
      add_tri(up[top][static_cast<std::size_t>(c)], up[top][static_cast<std::size_t>((c + 1) % kCols)], pole);
  }

  void build_eye(int k) {
    const glm::dvec3 c = eyes_[static_cast<std::size_t>(k)].c;
    const int rings = 30, segs = 32;
    const auto base = static_cast<std::uint32_t>(neutral_.size());
    eye_begin_[k] = neutral_.size();
    neutral_.push_back(c + glm::dvec3(0, 0, kEyeR));
    for (int j = 1; j < rings; ++j) {
      const double a = kPi * std::pow(static_cast<double>(j) / rings, 1.35);
      for (int s = 0; s < segs; ++s) {
        const double b = 2 * kPi * s / segs;
        neutral_.push_back(c + kEyeR * glm::dvec3(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a)));
      }
    }
    neutral_.push_back(c + glm::dvec3(0, 0, -kEyeR));
    const auto back = static_cast<std::uint32_t>(neutral_.size() - 1);
    eye_end_[k] = neutral_.size();
    auto ring = [&](int j, int s) { return base + 1 + static_cast<std::uint32_t>((j - 1) * segs + (s % segs)); };
    for (int s = 0; s < segs; ++s) add_tri_out(base, ring(1, s), ring(1, s + 1), c);
    for (int j = 1; j + 1 < rings; ++j)
      for (int s = 0; s < segs; ++s) {
        const std::uint32_t a = ring(j, s), b = ring(j, s + 1), c0 = ring(j + 1, s), d = ring(j + 1, s + 1);
        add_quad_out(a, b, c0, d, right_side(a, b, c0, d), c);
      }
    for (int s = 0; s < segs; ++s) add_tri_out(ring(rings - 1, s), back, ring(rings - 1, s + 1), c);
  }

  // ---- the mouth interior ------------------------------------------------------------
  // Labial surface of the upper central incisors at the midline (z), behind the lips.
  double teeth_front_z() const { return surface(0, kMouthY).z - 0.0065; }

  // A dental arch: a tube swept along a half-ellipse in the horizontal plane (front at
  // `z0`, half width `X`, depth `Z`), its cross-section a wedge (thin biting edge, thick
  // root), one row of crowns in gums. `up`: the upper row (edge at the bottom). Teeth are
  // told apart by grooves between them, embrasures at the edge and a pointed canine;
  // widths (mm from the midline along the arch) follow the permanent dentition (central
  // and lateral incisor, canine, two premolars, first molar). Colours: ivory crowns,
  // pink gums, both darker towards the back of the mouth (baked occlusion: little light
  // reaches the inside of a mouth).
  void build_arch(bool up, double y_edge, double z0, double X, double Z, const std::array<double, 6>& widths_mm,
                  const std::array<double, 6>& crown_mm, std::size_t& begin, std::size_t& end) {
    // arc length along the ellipse x = X sin u, z = z0 - Z (1 - cos u)
    const int fine = 2000;
    const double umax = 1.45;
    std::vector<double> arc(fine + 1, 0.0);
    for (int k = 1; k <= fine; ++k) {
      const double ua = umax * (k - 1) / fine, ub = umax * k / fine;
      arc[static_cast<std::size_t>(k)] = arc[static_cast<std::size_t>(k - 1)] +
          std::hypot(X * (std::sin(ub) - std::sin(ua)), Z * (std::cos(ub) - std::cos(ua)));
    }
    auto u_of = [&](double sl) {
      const auto it = std::lower_bound(arc.begin(), arc.end(), sl);
      const auto k = std::clamp<std::ptrdiff_t>(it - arc.begin(), 1, fine);
      const double a = arc[static_cast<std::size_t>(k - 1)], b = arc[static_cast<std::size_t>(k)];
      return umax * ((k - 1) + (sl - a) / std::max(1e-12, b - a)) / fine;
    };
    std::array<double, 7> bound{};  // tooth boundaries along the arch (m)
    for (int k = 0; k < 6; ++k) bound[static_cast<std::size_t>(k + 1)] = bound[static_cast<std::size_t>(k)] + 0.001 * widths_mm[static_cast<std::size_t>(k)];
    const double S = bound[6];
    const int C = 2 * static_cast<int>(std::lround(S / 0.0005));  // columns, even: one at the midline
    const int K = 22;                                             // points around the section
    begin = neutral_.size();
    const double sy = up ? 1.0 : -1.0;  // from the edge towards the root
    for (int c = 0; c <= C; ++c) {
      const double sl = -S + 2 * S * c / C, as = std::abs(sl);
      const double u = u_of(as) * (sl < 0 ? -1 : 1);
      const glm::dvec3 A(X * std::sin(u), 0, z0 - Z * (1 - std::cos(u)));
      const glm::dvec3 N = glm::normalize(glm::dvec3(std::sin(u) / X, 0, std::cos(u) / Z));  // outward, horizontal
      // which tooth, where in it (q 0..1), its kind
      int tooth = 0;
      while (tooth < 5 && as > bound[static_cast<std::size_t>(tooth + 1)]) ++tooth;
      const double w = bound[static_cast<std::size_t>(tooth + 1)] - bound[static_cast<std::size_t>(tooth)];
      const double q = (as - bound[static_cast<std::size_t>(tooth)]) / w;
      double groove = 0, embrasure = 0;
      for (double b : bound) {
        groove += gauss(as - b, 0.00045);
        embrasure += gauss(as - b, 0.0009);
      }
      const double crown = 0.001 * crown_mm[static_cast<std::size_t>(tooth)] * (tooth == 2 ? 0.88 + 0.12 * (1 - std::abs(2 * q - 1)) : 1.0);
      const double ye = y_edge + sy * 0.0004 * embrasure;          // the biting edge
      const double yg = y_edge + sy * (crown - 0.0016 * std::pow(1 - std::sin(kPi * q), 3));  // gum line
      const double yr = y_edge + sy * (0.001 * crown_mm[0] + 0.0035);                    // top of the gums
      const double back = smoothstep(0.013, 0.024, as);                                    // premolars on
      const double te = lerp(0.0013, 0.0072, back), tr = lerp(0.0065, 0.0085, back);     // thickness at edge, root
      const double depth = A.z - z0;                                                       // <= 0
      const double dark = 1 - 0.55 * smoothstep(-0.004, -0.024, depth);
      for (int k = 0; k < K; ++k) {
        // the section, anticlockwise seen along the arch: labial face from root to edge,
        // the rounded edge, the lingual face back to the root, the gum ridge over the top
        double n = 0, y = 0, m = 0;  // offset along N, height, 0 crown / 1 gum
        bool lingual = false;
        if (k <= 8) {
          const double t = k / 8.0;  // root -> edge
          y = lerp(yr, ye + sy * 0.0006, t);
          const double h = clamp01((y - ye) * sy / std::max(1e-6, (yr - ye) * sy));  // 0 edge, 1 root
          // convex crown; the labial face leans back towards the root (the gums stay well
          // behind the lips and the skin above and below them)
          n = 0.0006 * std::sin(kPi * h) + 0.0004 * std::sin(kPi * q) - 0.0005 * groove - 0.0030 * h * h;
        } else if (k <= 11) {
          const double t = (k - 8) / 3.0;  // across the edge
          y = ye + sy * 0.0006 * (1 - std::sin(kPi * t));
          n = -te * t;
        } else if (k <= 19) {
          const double t = (k - 11) / 8.0;  // edge -> root
          y = lerp(ye + sy * 0.0006, yr, t);
          n = -lerp(te, tr, std::pow(t, 0.6)) + 0.0004 * groove - 0.0030 * t * t;
          lingual = true;
        } else {
          const double t = (k - 19) / 3.0;  // over the gum ridge, lingual -> labial
          y = yr + sy * 0.0012 * std::sin(kPi * t);
          n = -tr * (1 - t) - 0.0030;
          lingual = true;
        }
        m = (y - yg) * sy > 0 ? smoothstep(0.0, 0.0004, (y - yg) * sy) : 0.0;
        if (k > 19) m = 1;
        const glm::dvec3 P = A + n * N + glm::dvec3(0, y, 0);
        neutral_.push_back(P);
        const glm::dvec3 enamel = glm::mix(glm::dvec3(0.93, 0.91, 0.84), glm::dvec3(0.82, 0.77, 0.64),
                                           0.6 * smoothstep(0.3 * crown, crown, (y - y_edge) * sy));
        const glm::dvec3 gum(0.74, 0.38, 0.40);
        glm::dvec3 col = glm::mix(enamel, gum, m) * (1 - 0.25 * groove);
        part_colors_.push_back(col * dark * (lingual ? 0.7 : 1.0));
      }
    }
    end = neutral_.size();
    const auto base = static_cast<std::uint32_t>(begin);
    auto at = [&](int c, int k) { return base + static_cast<std::uint32_t>(c * K + (k % K)); };
    for (int c = 0; c < C; ++c)
      for (int k = 0; k < K; ++k) {
        // centre of the section: behind the labial face, half way up
        const double sl = -S + 2 * S * (c + 0.5) / C;
        const double u = u_of(std::abs(sl)) * (sl < 0 ? -1 : 1);
        const glm::dvec3 A(X * std::sin(u), 0, z0 - Z * (1 - std::cos(u)));
        const glm::dvec3 N = glm::normalize(glm::dvec3(std::sin(u) / X, 0, std::cos(u) / Z));
        const glm::dvec3 centre = A - 0.003 * N + glm::dvec3(0, y_edge + sy * 0.006, 0);
        add_quad_out(at(c, k), at(c, k + 1), at(c + 1, k), at(c + 1, k + 1), c < C / 2, centre);
      }
  }

  // An ellipsoid (poles on the z axis), `inward`: normals towards its centre (a cavity
  // seen from inside). Vertices pass through `shape` before they are stored.
  template <class Shape>
  void build_ellipsoid(const glm::dvec3& c, const glm::dvec3& r, int rings, int segs, bool inward, Shape shape,
                       std::size_t& begin, std::size_t& end, int open_front_rings = 0) {
    begin = neutral_.size();
    const auto base = static_cast<std::uint32_t>(begin);
    neutral_.push_back(shape(c + glm::dvec3(0, 0, r.z)));
    for (int j = 1; j < rings; ++j) {
      const double a = kPi * j / rings;
      for (int s2 = 0; s2 < segs; ++s2) {
        const double b = 2 * kPi * s2 / segs;
        neutral_.push_back(shape(c + r * glm::dvec3(std::sin(a) * std::cos(b), std::sin(a) * std::sin(b), std::cos(a))));
      }
    }
    neutral_.push_back(shape(c - glm::dvec3(0, 0, r.z)));
    end = neutral_.size();
    const auto back = static_cast<std::uint32_t>(end - 1);
    auto ring = [&](int j, int s2) { return base + 1 + static_cast<std::uint32_t>((j - 1) * segs + (s2 % segs)); };
    auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t d) {
      const glm::dvec3 n = glm::cross(neutral_[b] - neutral_[a], neutral_[d] - neutral_[a]);
      if ((glm::dot(n, (neutral_[a] + neutral_[b] + neutral_[d]) / 3.0 - c) < 0) != inward) std::swap(b, d);
      add_tri(a, b, d);
    };
    if (open_front_rings == 0)
      for (int s2 = 0; s2 < segs; ++s2) tri(base, ring(1, s2), ring(1, s2 + 1));
    for (int j = std::max(1, open_front_rings); j + 1 < rings; ++j)
      for (int s2 = 0; s2 < segs; ++s2) {
        const std::uint32_t a = ring(j, s2), b = ring(j, s2 + 1), d0 = ring(j + 1, s2), d1 = ring(j + 1, s2 + 1);
        add_quad_out(a, b, d0, d1, right_side(a, b, d0, d1), c, inward);
      }
    for (int s2 = 0; s2 < segs; ++s2) tri(ring(rings - 1, s2), back, ring(rings - 1, s2 + 1));
  }

  // The mouth cavity: a dark bowl, normals inwards, around teeth and tongue, open towards
  // the lips (its front cap left out, so that it hides nothing in front of the teeth, and a
  // renderer that culls back faces sees into it), its rim wider than the open mouth and
  // kept behind the skin of the lips and cheeks (3 mm under the surface, more at the
  // rolled-in mouth line) so that it shows only through the open mouth. Its lower half
  // follows the jaw.
  void build_cavity() {
    const double zf = teeth_front_z();
    const glm::dvec3 c(0, kMouthY - 0.002, zf - 0.030);
    const glm::dvec3 r(0.035, 0.021, 0.032);
    auto behind_skin = [&](glm::dvec3 p) {
      const double th = std::asin(std::clamp(sgnpow(p.x / prof_rx(p.y), 1 / 0.85), -1.0, 1.0));
      const double zs = surface(th, p.y).z - 0.0032 - 0.0030 * gauss(p.y - kMouthY, 0.0025);
      if (p.z > zs) p.z = zs;
      return p;
    };
    build_ellipsoid(c, r, 18, 32, true, behind_skin, bag_begin_, bag_end_, 5);
    for (std::size_t i = bag_begin_; i < bag_end_; ++i) {
      const double back = smoothstep(zf - 0.004, zf - 0.040, neutral_[i].z);
      part_colors_.push_back(glm::mix(glm::dvec3(0.56, 0.22, 0.22), glm::dvec3(0.32, 0.09, 0.10), back));
    }
  }

  // The tongue: a flattened ellipsoid on the floor of the mouth behind the lower incisors,
  // its top with a shallow median groove; it follows the jaw.
  void build_tongue() {
    const double zf = teeth_front_z();
    const glm::dvec3 c(0, kMouthY - 0.0098, zf - 0.0335);
    const glm::dvec3 r(0.0185, 0.0068, 0.0245);
    auto groove = [&](glm::dvec3 p) {
      if (p.y > c.y) p.y -= 0.0009 * gauss(p.x, 0.0035) * smoothstep(c.y, c.y + r.y, p.y);
      return p;
    };
    build_ellipsoid(c, r, 16, 32, false, groove, tongue_begin_, tongue_end_);
    for (std::size_t i = tongue_begin_; i < tongue_end_; ++i) {
      const double back = smoothstep(c.z + r.z, c.z - 0.4 * r.z, neutral_[i].z);
      part_colors_.push_back(glm::mix(glm::dvec3(0.66, 0.30, 0.32), glm::dvec3(0.30, 0.11, 0.12), back));
    }
  }

  // Ears: flattened ellipsoids on the sides of the head, their back half sunk in the skull;
  // the right ear is the mirror image of the left (vertex for vertex).
  void build_ears() {
    ears_begin_ = neutral_.size();
    const int rings = 12, segs = 20;
    const glm::dvec3 c(0.0745, -0.010, -0.014);
    const glm::dvec3 r(0.0085, 0.029, 0.017);
    std::vector<glm::dvec3> left;
    for (int j = 0; j <= rings; ++j) {
      const double a = kPi * j / rings;
      const int n_s = (j == 0 || j == rings) ? 1 : segs;
      for (int s2 = 0; s2 < n_s; ++s2) {
        const double b = 2 * kPi * s2 / segs;
        glm::dvec3 q(std::cos(a), std::sin(a) * std::cos(b), std::sin(a) * std::sin(b));  // pole along x
        q = r * q;
        const double tilt = 0.25;  // tilted back a little
        const glm::dvec3 t(q.x, q.y * std::cos(tilt) - q.z * std::sin(tilt), q.y * std::sin(tilt) + q.z * std::cos(tilt));
        left.push_back(c + glm::dvec3(std::abs(t.x) * (t.x >= 0 ? 1.0 : 0.3), t.y, t.z));
      }
    }
    auto at = [&](std::uint32_t base, int j, int s2) {
      if (j == 0) return base;
      if (j == rings) return base + static_cast<std::uint32_t>(1 + (rings - 1) * segs);
      return base + 1 + static_cast<std::uint32_t>((j - 1) * segs + (s2 % segs));
    };
    for (int side : {+1, -1}) {
      const auto base = static_cast<std::uint32_t>(neutral_.size());
      for (const auto& p : left) neutral_.push_back({side * p.x, p.y, p.z});
      const glm::dvec3 cc(side * c.x, c.y, c.z);
      for (int s2 = 0; s2 < segs; ++s2) add_tri_out(at(base, 0, 0), at(base, 1, s2), at(base, 1, s2 + 1), cc);
      for (int j = 1; j + 1 < rings; ++j)
        for (int s2 = 0; s2 < segs; ++s2)
          add_quad_out(at(base, j, s2), at(base, j, s2 + 1), at(base, j + 1, s2), at(base, j + 1, s2 + 1), true, cc);
      for (int s2 = 0; s2 < segs; ++s2)
        add_tri_out(at(base, rings - 1, s2), at(base, rings, 0), at(base, rings - 1, s2 + 1), cc);
    }
    ears_end_ = neutral_.size();
    for (std::size_t i = ears_begin_; i < ears_end_; ++i) part_colors_.push_back(glm::dvec3(0.84, 0.60, 0.50));
  }

  glm::dvec3 skin_color(const SkinVertex& v, const glm::dvec3& p) const {
    const glm::dvec3 skin(0.84, 0.63, 0.52), lip(0.66, 0.30, 0.30), brow(0.16, 0.10, 0.07),
        hair(0.14, 0.09, 0.06), lash(0.065, 0.045, 0.04), nostril(0.42, 0.22, 0.19);
    const double x = p.x, y = v.y, ax = std::abs(x);
    const double front = std::cos(v.th);
    glm::dvec3 col = skin;
    // cheeks a little warmer
    col = glm::mix(col, glm::dvec3(0.86, 0.56, 0.48), 0.5 * gauss(ax - 0.040, 0.013) * gauss(y + 0.03, 0.012) * (front > 0));
    if (front > 0.3) {
      // lips
      const double xm = std::abs(col_x_at(v.th, rx_mouth_row_));
      const double t = xm / (kMouthHalfW * 1.02);
      if (t < 1) {
        const double hu = 0.0070 * std::pow(1 - t * t, 0.55) + 0.0010 * gauss(xm - 0.0055, 0.003) - 0.0009 * gauss(xm, 0.0025);
        const double hl = 0.0088 * std::pow(1 - t * t, 0.6);
        const double d = y - kMouthY;
        double m = 0;
        if (d > 0 || (d == 0 && v.side > 0)) m = smoothstep(hu + 0.0012, hu - 0.0010, d);
        else m = smoothstep(hl + 0.0012, hl - 0.0010, -d);
        col = glm::mix(col, lip, m);
      }
      // brows
      // A relaxed brow: on the brow ridge ~23 mm over the eye, a gentle arch peaking at
      // about half its length, the tail a little above the head, tapering from 4 mm to 2.4 mm
      // (thick enough to read at 200 px, not a heavy bar), heads 18 mm apart. Its ends are
      // rounded, not cut: the head a round cap, a little sparser than the body, the tail
      // narrowing to a rounded point.
      if (y > 0.008 && y < 0.042 && ax > 0.006 && ax < 0.064) {
        const double u = clamp01((ax - 0.010) / 0.050);
        const double yb = 0.0213 + 0.0045 * std::sin(kPi * (0.12 + 0.74 * u));
        const double cap = std::sqrt(clamp01((ax - 0.0085) / 0.0045)) * std::sqrt(clamp01((0.0625 - ax) / 0.0085));
        const double hb = lerp(0.0040, 0.0024, u) * cap;
        const double m = hb > 0 ? smoothstep(hb, hb * 0.55, std::abs(y - yb)) * lerp(0.8, 1.0, smoothstep(0.0085, 0.017, ax)) : 0;
        col = glm::mix(col, brow, m);
      }
      // lash line on the upper lid margin (a row and a half, thicker towards the outer
      // corner, so that it reads at 200 px without narrowing the eye), lighter on the lower
      const double xe = std::abs(col_x_at(v.th, rx_eye_row_));
      const double te = (xe - kEyeX) / kEyeHalfW;
      if (std::abs(te) < 1.2) {
        const double d = y - kEyeY;
        const bool upper = d > 0 || (d == 0 && v.side > 0);
        const double edge = smoothstep(1.2, 0.92, std::abs(te));
        const double w = 0.0031 + 0.0011 * smoothstep(0.0, 1.0, te);
        if (upper) col = glm::mix(col, lash, edge * smoothstep(w, w - 0.0025, d));
        else col = glm::mix(col, glm::dvec3(0.52, 0.38, 0.33), 0.7 * edge * smoothstep(0.0018, 0.0, -d));
      }
      // nostrils
      col = glm::mix(col, nostril, 0.65 * gauss(ax - 0.0075, 0.0024) * gauss(y + 0.0445, 0.0018));
    }
    // the neck under the jaw lies in the jaw's shadow (baked occlusion, as the mouth's):
    // darkest at the jaw-neck junction (kJawNeck, where prof_zf's underside ends), fading
    // down the neck, so that the dark underside of the jaw reads as a shadow falling on
    // the neck, not as a band above a lit neck
    const double under_jaw = smoothstep(kJawNeck - 0.073, kJawNeck, y) * (1 - smoothstep(kJawNeck, kJawNeck + 0.010, y));
    col *= 1 - 0.35 * under_jaw * std::sqrt(std::max(0.0, front));
    // hair: hairline high on the forehead, down to the nape at the back
    const double ath = std::abs(v.th);
    const double line = ath < 0.55 ? 0.071 + 0.006 * (ath / 0.55) * (ath / 0.55)
                                   : lerp(0.077, -0.070, smoothstep(0.55, 2.4, ath));
    const double hm = smoothstep(line - 0.003, line + 0.004, y);
    col = glm::mix(col, hair, hm);
    return col;
  }

  void build() {
    // parts in order, each a contiguous range of vertices and of triangles: skin (with
    // the ears), eyes, teeth, tongue, mouth (the cavity)
    auto mark = [&](const char* name, float roughness) {
      const auto v = static_cast<std::uint32_t>(neutral_.size()), ix = static_cast<std::uint32_t>(rig.triangles.size());
      std::uint32_t v0 = 0, i0 = 0;
      if (!rig.parts.empty()) {
        v0 = rig.parts.back().first_vertex + rig.parts.back().vertex_count;
        i0 = rig.parts.back().first_index + rig.parts.back().index_count;
      }
      rig.parts.push_back(RigPart{name, v0, v - v0, i0, ix - i0, glm::vec3(1.0f), roughness});
    };
    build_skin();
    build_ears();
    mark("skin", 0.6f);
    build_eye(0);
    build_eye(1);
    mark("eyes", 0.25f);
    // upper and lower rows: the lower incisors close behind the upper ones (overjet ~1.5 mm,
    // overbite ~3 mm); the upper edge 2 mm under the mouth line, so that parted lips show it; widths and crown heights in mm per tooth from the midline
    const double zf = teeth_front_z();
    build_arch(true, kMouthY - 0.0022, zf, 0.0255, 0.031, {8.5, 6.5, 7.5, 7.0, 6.5, 10.0},
               {10.5, 9.0, 10.0, 8.0, 7.5, 7.0}, teeth_up_begin_, teeth_up_end_);
    build_arch(false, kMouthY + 0.0010, zf - 0.0016, 0.0235, 0.030, {5.0, 5.5, 6.5, 7.0, 7.0, 11.0},
               {9.0, 9.0, 10.0, 8.0, 8.0, 7.0}, teeth_lo_begin_, teeth_lo_end_);
    mark("teeth", 0.35f);
    build_tongue();
    mark("tongue", 0.45f);
    build_cavity();
    mark("mouth", 0.9f);

    const std::size_t n = neutral_.size();
    rig.name = "mien default head";
    rig.positions.resize(n);
    for (std::size_t i = 0; i < n; ++i) rig.positions[i] = glm::vec3(neutral_[i]);
    rig.normals = smooth_normals(rig.positions, rig.triangles);
    rig.colors.resize(n);
    for (std::size_t i = 0; i < skin_count_; ++i) rig.colors[i] = glm::vec3(skin_color(skin_[i], neutral_[i]));
    // the parts built with their colours (ears, teeth, tongue, cavity)
    {
      std::size_t k = 0;
      auto take = [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) rig.colors[i] = glm::vec3(part_colors_[k++]);
      };
      take(ears_begin_, ears_end_);
      take(teeth_up_begin_, teeth_up_end_);
      take(teeth_lo_begin_, teeth_lo_end_);
      take(tongue_begin_, tongue_end_);
      take(bag_begin_, bag_end_);
    }
    for (int k = 0; k < 2; ++k) {
      const glm::dvec3 c = eyes_[static_cast<std::size_t>(k)].c;
      for (std::size_t i = eye_begin_[k]; i < eye_end_[k]; ++i) {
        const double a = std::acos(std::clamp((neutral_[i].z - c.z) / kEyeR, -1.0, 1.0));
        glm::dvec3 col(0.93, 0.91, 0.88);
        col = glm::mix(col, glm::dvec3(0.30, 0.19, 0.11), smoothstep(0.52, 0.46, a));
        col = glm::mix(col, glm::dvec3(0.02, 0.02, 0.02), smoothstep(0.22, 0.17, a));
        rig.colors[i] = glm::vec3(col);
      }
    }

    // targets: the 37 AUs, then the composites as sums of their AUs. An AU moves a
    // region of the face, so its normals change only on the triangles round the vertices
    // it moves: those are summed again, per vertex in the order smooth_normals() sums
    // them, and the deltas are kept sparse (the same values as a whole-mesh recompute).
    std::vector<std::uint32_t> first(n + 1, 0), corner_tri;
    for (const std::uint32_t v : rig.triangles) ++first[v + 1];
    for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
    corner_tri.resize(rig.triangles.size());
    {
      std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
      for (std::size_t c = 0; c < rig.triangles.size(); ++c)
        corner_tri[fill[rig.triangles[c]]++] = static_cast<std::uint32_t>(c / 3);
    }
    set_up_fields();
    std::vector<glm::vec3> pf(rig.positions);
    std::vector<std::uint8_t> near(n, 0);
    std::vector<std::uint32_t> moved;
    std::vector<glm::dvec3> p;
    std::map<int, MorphTarget> sparse;
    for (const auto& info : facs::kDefaultControls) {
      if (info.au == 0) continue;
      pose(info.au, p);
      moved.clear();
      for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3 q(p[i]);
        if (q == rig.positions[i]) continue;
        pf[i] = q;
        moved.push_back(static_cast<std::uint32_t>(i));
        for (std::uint32_t k = first[i]; k < first[i + 1]; ++k)
          for (int c = 0; c < 3; ++c) near[rig.triangles[3 * std::size_t{corner_tri[k]} + c]] = 1;
      }
      MorphTarget& t = sparse[info.au];
      for (std::size_t i = 0; i < n; ++i) {
        glm::vec3 dp(p[i] - neutral_[i]), dn(0.0f);
        if (near[i]) {
          near[i] = 0;
          glm::vec3 acc(0.0f);
          for (std::uint32_t k = first[i]; k < first[i + 1]; ++k) {
            const std::size_t tri = 3 * std::size_t{corner_tri[k]};
            const auto a = rig.triangles[tri], b = rig.triangles[tri + 1], c = rig.triangles[tri + 2];
            acc += glm::cross(pf[b] - pf[a], pf[c] - pf[a]);
          }
          dn = vertex_normal(acc) - rig.normals[i];
        }
        if (glm::length(dp) <= 1e-7f && glm::length(dn) <= 1e-5f) continue;
        t.indices.push_back(static_cast<std::uint32_t>(i));
        t.position_deltas.push_back(dp);
        t.normal_deltas.push_back(dn);
      }
      for (const std::uint32_t i : moved) pf[i] = rig.positions[i];
    }
    std::vector<glm::vec3> sum_dp(n), sum_dn(n);
    for (const auto& info : facs::kDefaultControls) {
      MorphTarget t;
      if (info.au != 0) {
        t = sparse.at(info.au);
      } else {
        std::fill(sum_dp.begin(), sum_dp.end(), glm::vec3(0));
        std::fill(sum_dn.begin(), sum_dn.end(), glm::vec3(0));
        for (int au : facs::composite_aus(info.composite)) {
          const MorphTarget& d = sparse.at(au);
          for (std::size_t j = 0; j < d.indices.size(); ++j) {
            sum_dp[d.indices[j]] += d.position_deltas[j];
            sum_dn[d.indices[j]] += d.normal_deltas[j];
          }
        }
        for (std::size_t i = 0; i < n; ++i) {
          if (sum_dp[i] == glm::vec3(0) && sum_dn[i] == glm::vec3(0)) continue;
          t.indices.push_back(static_cast<std::uint32_t>(i));
          t.position_deltas.push_back(sum_dp[i]);
          t.normal_deltas.push_back(sum_dn[i]);
        }
      }
      t.name = std::string(info.code);
      rig.targets.push_back(std::move(t));
    }
  }
};

}  // namespace

Rig make_default_head() {
  Head h;
  return std::move(h.rig);
}

const Rig& default_rig() {
  static const Rig rig = make_default_head();
  return rig;
}

}  // namespace mien::rig
