// tests/evolver/study_bank_spec.hpp — the bank the study tests draw from: `evolved`
// evolved and `manual` manual variants (provenance.manual) of every basic emotion,
// each 3 keys of the default controls, ids "<emotion>-evo-<i>" and "<emotion>-hand-<i>".
#pragma once

#include <string>
#include <vector>

#include "mien/bank/writer.hpp"
#include "mien/emotion.hpp"

namespace mien::evolver::test {

inline mien::bank::BankSpec study_bank_spec(int evolved, int manual) {
  mien::bank::BankSpec spec;
  spec.name = "study-test";
  spec.controls = mien::bank::default_controls();
  for (Emotion e : mien::kBasicEmotions)
    for (int i = 0; i < evolved + manual; ++i) {
      mien::bank::VariantSpec v;
      const bool is_manual = i >= evolved;
      v.id = std::string(mien::name_of(e)) + (is_manual ? "-hand-" : "-evo-") + std::to_string(i);
      v.provenance.manual = is_manual;
      v.provenance.strategy = is_manual ? "manual" : "mien";
      for (int k = 0; k < 3; ++k) v.keyframes.push_back(std::vector<float>(spec.controls.size(), 0.1f * k));
      spec.emotions[e].push_back(v);
    }
  return spec;
}

}  // namespace mien::evolver::test
