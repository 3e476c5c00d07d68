// mien/evolver/apex.hpp — an animation's apex pose (the face at its strongest: per
// control, the maximum over its keyframes, composites folded into the AUs they
// drive) and the distance between two apex poses as a viewer compares them. One
// definition for the `mien` strategy's diversity rule, the discerning user's
// duplicate complaint, the per-run designer model's features and the experiment's
// diversity figure.
#pragma once

#include <string>
#include <vector>

namespace mien::evolver {

// Near-duplicate threshold: two shown candidates whose apex poses are closer than this
// (L2 over the effective AU weights) read as the same face. 0.25 is one AU a quarter
// of its range apart, or three AUs about 0.15 each — the smallest change of the
// default head that reads at contact-sheet size.
inline constexpr double kDistinctApexDistance = 0.25;

// Per control, the maximum over `keyframes` of the effective face (effective_face()).
std::vector<float> apex_pose(const std::vector<std::string>& controls,
                             const std::vector<std::vector<float>>& keyframes);

// L2 distance between two poses of equal size.
double pose_distance(const std::vector<float>& a, const std::vector<float>& b);

// The smallest pairwise pose_distance of `poses` (infinity for fewer than two).
double min_pairwise_distance(const std::vector<std::vector<float>>& poses);

}  // namespace mien::evolver
