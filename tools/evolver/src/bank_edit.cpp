// bank_edit.cpp — merging banks and removing variants (see bank_edit.hpp).
#include "mien/evolver/bank_edit.hpp"

#include <algorithm>
#include <set>

#include "mien/evolver/controls.hpp"

namespace mien::evolver {

bank::BankSpec merge_banks(const std::vector<bank::BankSpec>& banks, const std::vector<std::string>& names,
                           MergeReport* report) {
  if (banks.empty()) throw bank::BankError("merge needs at least one bank");
  MergeReport rep;
  bank::BankSpec out;
  out.name = banks[0].name;
  out.timing = banks[0].timing;
  for (const auto& b : banks)
    for (const auto& c : b.controls)
      if (control_index(out.controls, c) < 0) out.controls.push_back(c);
  std::set<std::string> ids;
  for (std::size_t bi = 0; bi < banks.size(); ++bi) {
    const auto& b = banks[bi];
    const std::string what = bi < names.size() ? names[bi] : "bank " + std::to_string(bi + 1);
    if (b.timing.fps != out.timing.fps || b.timing.frames_per_key != out.timing.frames_per_key ||
        b.timing.hold_frames != out.timing.hold_frames)
      throw bank::BankError(what + ": its timing differs from the first bank's; its variants would play differently");
    std::vector<int> map(b.controls.size());
    for (std::size_t i = 0; i < b.controls.size(); ++i) map[i] = control_index(out.controls, b.controls[i]);
    for (const auto& [emotion, variants] : b.emotions) {
      auto& dest = out.emotions[emotion];
      for (const auto& v : variants) {
        bank::VariantSpec m = v;
        for (auto& key : m.keyframes) {
          std::vector<float> k(out.controls.size(), 0.0f);
          for (std::size_t i = 0; i < key.size() && i < map.size(); ++i) k[static_cast<std::size_t>(map[i])] = key[i];
          key = std::move(k);
        }
        auto same = std::find_if(dest.begin(), dest.end(), [&](const bank::VariantSpec& d) {
          return d.id == m.id && d.keyframes == m.keyframes;
        });
        if (same != dest.end()) {
          ++rep.duplicates;
          continue;
        }
        if (ids.count(m.id)) {
          const std::string base = m.id;
          for (int n = 2; ids.count(m.id); ++n) m.id = base + "-" + std::to_string(n);
          ++rep.renamed;
        }
        ids.insert(m.id);
        dest.push_back(std::move(m));
        ++rep.variants;
      }
    }
  }
  if (report) *report = rep;
  return out;
}

int remove_variants(bank::BankSpec& spec, const std::vector<std::string>& ids, const std::string& name) {
  int removed = 0;
  for (const auto& id : ids) {
    bool found = false;
    for (auto& [emotion, variants] : spec.emotions) {
      const auto before = variants.size();
      std::erase_if(variants, [&](const bank::VariantSpec& v) { return v.id == id; });
      if (variants.size() != before) {
        found = true;
        removed += static_cast<int>(before - variants.size());
      }
    }
    if (!found) throw bank::BankError(name + ": no variant '" + id + "'");
  }
  std::erase_if(spec.emotions, [](const auto& kv) { return kv.second.empty(); });
  return removed;
}

}  // namespace mien::evolver
