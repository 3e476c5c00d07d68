// mien/evolver/apex.hpp — an animation's apex pose (the face at its strongest: per
// control, the maximum over its keyframes, composites folded into the AUs they
// drive) and the distance between two apex poses as a viewer compares them. One
// definition for the `mien` strategy's diversity rule, the discerning user's
// duplicate complaint, the per-run designer model's features and the experiment's
// diversity figure.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mien/evolver/controls.hpp"

namespace mien::evolver {

// Near-duplicate threshold: two shown candidates whose apex poses are closer than this
// (L2 over the effective AU weights) read as the same face. 0.25 is one AU a quarter
// of its range apart, or three AUs about 0.15 each — the smallest change of the
// default head that reads at contact-sheet size.
inline constexpr double kDistinctApexDistance = 0.25;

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

}  // namespace mien::evolver
