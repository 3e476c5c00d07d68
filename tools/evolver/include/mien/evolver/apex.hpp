// mien/evolver/apex.hpp — an animation's apex pose (the face at its strongest: per
// control, the maximum over its keyframes, composites folded into the AUs they
// drive) and the distance between two apex poses as a viewer compares them. One
// definition for the `mien` strategy's diversity rule, the discerning user's
// duplicate complaint, the per-run designer model's features and the experiment's
// diversity figure. Whether two faces look different to a viewer is VisibleMeasure's
// (landmark displacement on the rig's mesh), not the L2 distance over control weights.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mien/evolver/controls.hpp"

namespace mien::rig {
struct Rig;
}

namespace mien::evolver {

// The former near-duplicate threshold in AU space (L2 over the effective AU weights):
// 0.25 is one AU a quarter of its range apart. Kept as a figure only (the experiment
// reports the share of eights pairwise this far apart beside the visible share); it is
// not what a viewer sees: a quarter of AU5's range barely moves the mesh, a quarter of
// AU26's moves the chin 16 mm.
inline constexpr double kDistinctApexDistance = 0.25;

// Visibly different faces (VisibleMeasure below): two apex poses read as different faces
// when the rig's facial landmarks, seen from the front, lie at least this far apart
// between them (root sum of squares of the landmarks' image-plane displacements, in face
// heights, brows to chin). 0.02 is one landmark moving 3 px on a face 150 px tall, the
// smallest face a studio cell shows (issue 22: >= 150 px at 1024 px wide), or several
// features each moving less (four by 1.5 px). Calibration and measurements: docs/evolver.md,
// "Visibly different faces".
inline constexpr double kDistinctVisible = 0.02;

// Per control, the maximum over `keyframes` of the effective face (effective_face()).
std::vector<float> apex_pose(const std::vector<std::string>& controls,
                             const std::vector<std::vector<float>>& keyframes);
// The same with the rig's composites resolved once (for code that sees many animations).
std::vector<float> apex_pose(const CompositeFold& fold, const std::vector<std::vector<float>>& keyframes);

// The index of the strongest of `keyframes` (the largest sum of weights; the first on a
// tie), or 0 for none: the key a rated animation contributes as a sample, and the one a
// contact sheet shows.
std::size_t strongest_key(const std::vector<std::vector<float>>& keyframes);

// L2 distance between two poses of equal size.
double pose_distance(const std::vector<float>& a, const std::vector<float>& b);

// The smallest pairwise pose_distance of `poses` (infinity for fewer than two).
double min_pairwise_distance(const std::vector<std::vector<float>>& poses);

// One landmark of a rig: the vertex a control moves most in the front view's image
// plane (x, y), on one side of the face (x >= 0 or x < 0).
struct Landmark {
  std::uint32_t vertex = 0;
  int control = -1;        // the control whose motion chose it
  float x = 0, y = 0;      // rest position (metres)
};

// What a viewer sees change between two apex poses (issue 22 item 3): the displacement,
// in the image plane of the front camera (x, y; the rig faces +z), of the rig's facial
// landmarks, in face heights. Blendshapes are linear, so the landmarks' displacement is
// a fixed linear map D (2 rows per landmark, one column per control) built once from the
// rig's targets through mien::RigMap; the distance of poses a and b is
//   || D (a - b) ||   (L2 over all landmarks' x and y, / face height)
// — a viewer takes in the whole face, so a change spread over several features (both lip
// corners, a brow's three landmarks) counts as much as one feature moving further. Landmarks are
// chosen from the rig, not listed: per control, the vertex it moves most on each side of
// the midline (brows, lids, cheeks, nose, lip corners, lips, chin, jaw ... as the rig's
// targets define them). The face height is the vertical extent of the landmarks at rest
// (brows to chin on a face rig). Poses are apex poses (apex_pose: composites folded into
// their AUs), so composite controls' columns are zero. Target weights are not clamped
// (RigMap::apply clamps at 1; apex weights are in [0,1] and map 1:1 on FACS rigs).
class VisibleMeasure {
 public:
  VisibleMeasure(const std::vector<std::string>& controls, const rig::Rig& rig);

  std::size_t control_count() const { return controls_; }
  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  double face_height() const { return face_height_; }

  // D pose: the landmarks' displacement from rest, in face heights (x, y per landmark).
  // `pose` has control_count() weights.
  std::vector<float> project(std::span<const float> pose) const;
  // The same for a pose over some controls only: pose[k] is the weight of control columns[k].
  std::vector<float> project(std::span<const float> pose, std::span<const int> columns) const;
  // The distance of two projected poses: || pa - pb || (L2 over all landmarks).
  static double between(std::span<const float> pa, std::span<const float> pb);
  // between(project(a), project(b)).
  double distance(std::span<const float> a, std::span<const float> b) const;
  // The smallest pairwise distance of `poses` (infinity for fewer than two).
  double min_pairwise(const std::vector<std::vector<float>>& poses) const;

 private:
  std::size_t controls_ = 0;
  std::vector<Landmark> landmarks_;
  double face_height_ = 1;
  std::vector<float> d_;  // column-major: column c is 2 * landmarks floats, in face heights
};

// The measure on the default head (mien::rig::default_rig(), built at run time, so it
// follows the head generator), for these controls; built once per control list per
// process (thread-safe) and shared read-only.
const VisibleMeasure& visible_measure(const std::vector<std::string>& controls);

}  // namespace mien::evolver
