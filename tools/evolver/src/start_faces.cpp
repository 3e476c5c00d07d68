// start_faces.cpp — a mien run's start faces from the bank and the samples (see start_faces.hpp).
#include "mien/evolver/start_faces.hpp"

#include <algorithm>

#include "mien/bank/writer.hpp"
#include "mien/evolver/apex.hpp"
#include "mien/evolver/controls.hpp"

namespace mien::evolver {

std::vector<StartFace> start_faces(Emotion e, const std::vector<std::string>& controls,
                                   const std::filesystem::path& bank, const std::vector<FaceSample>& samples) {
  std::vector<StartFace> out;
  std::error_code ec;
  if (!bank.empty() && std::filesystem::exists(bank, ec)) {
    const auto spec = bank::load_bank(bank);
    std::vector<int> to_run(spec.controls.size());
    for (std::size_t i = 0; i < spec.controls.size(); ++i) to_run[i] = control_index(controls, spec.controls[i]);
    if (auto it = spec.emotions.find(e); it != spec.emotions.end()) {
      for (const auto& v : it->second) {
        if (out.size() >= kMaxStartFaces) break;
        std::vector<std::vector<float>> keys;
        for (const auto& k : v.keyframes) {
          std::vector<float> w(controls.size(), 0.0f);
          for (std::size_t i = 0; i < k.size() && i < to_run.size(); ++i)
            if (to_run[i] >= 0) w[static_cast<std::size_t>(to_run[i])] = k[i];
          keys.push_back(std::move(w));
        }
        if (!keys.empty()) out.push_back({"bank:" + v.id, apex_pose(controls, keys)});
      }
    }
  }
  for (auto it = samples.rbegin(); it != samples.rend() && out.size() < kMaxStartFaces; ++it) {
    if (!it->positive || it->source.rfind("starter:", 0) == 0 || it->w.size() != controls.size()) continue;
    out.push_back({"sample:" + it->source, apex_pose(controls, {it->w})});
  }
  return out;
}

}  // namespace mien::evolver
