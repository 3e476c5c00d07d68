// mien/evolver/face_facts.hpp — facial plausibility facts the evolver's synthetic
// parts (starter training data, simulated users) share, beyond FACS Table 5 and the
// EMFACS prototypes: AUs that plausibly accompany an emotion, AUs that contradict it,
// and pairs of controls no face shows together at strength. These lists are mien's
// own judgement (documented in docs/evolver.md), not taken from a FACS table.
#pragma once

#include <span>
#include <utility>

#include "mien/emotion.hpp"

namespace mien::evolver {

// AUs that may accompany the emotion weakly without spoiling it.
std::span<const int> plausible_extra_aus(Emotion e);

// AUs whose strong activation contradicts the emotion (e.g. AU1+AU4 for happiness).
std::span<const int> conflicting_aus(Emotion e);

// Table 5's alternatives: pairs of target AUs of which one suffices ("5 and/or 7",
// "25 or 26").
std::span<const std::pair<int, int>> alternative_aus(Emotion e);

// Pairs of AUs that cannot both be strong at once (eyes left and right, ...).
std::span<const std::pair<int, int>> implausible_pairs();

// The AUs synthetic faces move at random beside their emotion's own (the starter data's
// small harmless movements and GA-like extras): the face's actions, eye turns and the
// head turn AU51/AU52, in the default controls' order, but not the nods and tilts
// AU53-AU56 (BML and the living face drive those; designers lock head positions, as the
// dissertation recommends, and a random nod changes no emotion).
std::span<const int> random_movement_aus();

}  // namespace mien::evolver
