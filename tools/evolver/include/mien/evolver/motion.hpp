// mien/evolver/motion.hpp — the `mien` strategy's genome: an expression's motion
// rather than n independent keyframes. A face leaves neutral, reaches its apex at
// `onset` (a fraction of the animation), and settles to `settle` × the apex by the
// last (held) key; each face region (brows, eyes and lids, mid-face, mouth and jaw,
// head and gaze) may start later than the others by its own `lead` delay, so the
// brows may lead the mouth. Every curve is a smoothstep, so no control snaps. The
// motion is rendered into the bank's keyframe format (keys every frames_per_key after
// a neutral start), so the runtime and the schema do not change.
//
// Sources: onset-apex-offset as the phases of a facial action (the FACS manual's
// "onset, apex, offset", Ekman, Friesen & Hager 2002); expressions are not
// synchronous across the face (Cohn & Schmidt 2004 on spontaneous smiles; Greta's
// per-signal attack/sustain/decay envelopes, Pelachaud 2009).
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

namespace mien::evolver {

enum class Region { Brows, Eyes, MidFace, Mouth, Head };
inline constexpr int kRegionCount = 5;

// The region of a control by name ("AU12" -> Mouth); composites and unknown names:
// MidFace (they never evolve under `mien`). Table in motion.cpp, one row per AU.
Region region_of(const std::string& control);

// Timing ranges, as data: onset in [kOnsetMin, kOnsetMax] keeps the fastest rise to
// about half the apex per key at 5 keys (no snap), settle in [kSettleMin, 1], lead in
// [0, kLeadMax].
inline constexpr float kOnsetMin = 0.4f, kOnsetMax = 0.9f;
inline constexpr float kSettleMin = 0.7f;
inline constexpr float kLeadMax = 0.2f;

// A motion, flattened into Chromosome::motion as
// [apex_0 .. apex_{C-1}, onset, settle, lead_0 .. lead_4].
struct Motion {
  std::vector<float> apex;              // one weight per control, the face at its strongest
  float onset = 0.6f;
  float settle = 0.9f;
  std::array<float, kRegionCount> lead{};

  std::vector<float> flatten() const;
  // Throws std::invalid_argument when `flat` does not hold `controls` apex weights + 7.
  static Motion unflatten(std::span<const float> flat, std::size_t controls);
  // Clamps every field into its range (apex into [0,1]).
  void clamp();
};

// Renders the motion into `genes` keyframes (key k at time k/genes, k = 1..genes; the
// neutral start is implicit), gene-major into `out` (genes × apex.size()). `regions`
// gives each control's region (precomputed with region_of).
void render(const Motion& m, int genes, std::span<const Region> regions, std::span<float> out);

// Per control, the largest envelope render() gives it over the `genes` keys (its
// region's peak as sampled, <= 1): the apex of the rendered keys is apex × this.
std::vector<float> peak_envelope(const Motion& m, int genes, std::span<const Region> regions);

}  // namespace mien::evolver
