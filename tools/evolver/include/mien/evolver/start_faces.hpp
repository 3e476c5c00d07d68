// mien/evolver/start_faces.hpp — the faces a new `mien` run starts around besides the
// emotion's credible faces: the emotion's variants already in the run's bank and the
// positive samples the designer (or earlier runs' ratings) added to the project —
// each as its apex pose over the run's controls. The result is stored with the run
// (RunSettings::start), so a resumed run needs neither the bank nor the samples.
#pragma once

#include <filesystem>
#include <vector>

#include "mien/emotion.hpp"
#include "mien/evolver/samples.hpp"
#include "mien/evolver/strategy.hpp"

namespace mien::evolver {

// At most this many start faces: the bank's variants first, then the newest samples.
inline constexpr std::size_t kMaxStartFaces = 16;

// `bank` may be empty or name a file that does not exist yet (no bank faces). Bank
// controls are matched to `controls` by name; controls the run lacks are dropped.
// Samples whose source starts with "starter:" are synthetic and skipped.
// Throws mien::bank::BankError for an unreadable bank.
std::vector<StartFace> start_faces(Emotion e, const std::vector<std::string>& controls,
                                   const std::filesystem::path& bank, const std::vector<FaceSample>& samples);

}  // namespace mien::evolver
