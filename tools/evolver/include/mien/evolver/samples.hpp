// mien/evolver/samples.hpp — face samples (one face, positive or negative for one
// emotion, with where it came from) and the deterministic synthetic starter set made
// from the FACS facts. The starter set is synthetic: no face in it was made or rated
// by a person (docs/evolver.md, "Starter training data").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mien/emotion.hpp"

namespace mien::evolver {

struct FaceSample {
  std::vector<float> w;     // one weight per control
  bool positive = false;
  std::string source;       // "starter:<kind>" or "run:<id>/g<G>/<candidate>/k<K>"
};

struct StarterOptions {
  int count = 1000;                // samples per emotion
  double positive_fraction = 0.15; // minority of positives, like the dissertation's 4-37%
  std::uint64_t seed = 2012;
};

// The starter set for `e` over `controls` (the default 39 or any list naming AUs and
// composites). Same options → same samples. Positives: the EMFACS prototype at
// intensity 0.35-1, jittered, sometimes through the composite control, with optional
// other Table-5 AUs and up to two weak plausible extras. Negatives: other emotions'
// prototypes (30%), near-neutral faces (10%), the prototype too faint (5%) or with
// half its AUs missing (10%), random faces (15%), the prototype spoiled by an
// implausible pair or the emotion's conflicting AUs (15%), and the emotion's target
// AUs at random with 3-7 strong random other controls (15%).
std::vector<FaceSample> starter_samples(Emotion e, const std::vector<std::string>& controls,
                                        const StarterOptions& options = {});

}  // namespace mien::evolver
