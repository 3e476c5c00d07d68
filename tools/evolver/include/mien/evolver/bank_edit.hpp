// mien/evolver/bank_edit.hpp — editing banks as a whole: merging several banks into
// one (controls united by name, duplicate variants dropped, clashing ids renamed) and
// removing variants by id. The logic behind `mien-evolver bank merge|remove`.
#pragma once

#include <string>
#include <vector>

#include "mien/bank/writer.hpp"

namespace mien::evolver {

struct MergeReport {
  int variants = 0;      // in the result
  int duplicates = 0;    // identical variants (same id and keyframes) dropped
  int renamed = 0;       // variants whose id clashed and got a suffix
};

// Merges `banks` (in order; `names` label them in errors). The result has the union of
// the controls (first bank's order, new ones appended), the first bank's name and
// timing, and every variant mapped onto the united controls. Throws bank::BankError
// when the timings differ (the variants would play differently) or nothing is given.
bank::BankSpec merge_banks(const std::vector<bank::BankSpec>& banks, const std::vector<std::string>& names,
                           MergeReport* report = nullptr);

// Removes the variants with these ids (of any emotion); emotions left empty are
// dropped. Throws bank::BankError naming the first id the bank does not have.
int remove_variants(bank::BankSpec& spec, const std::vector<std::string>& ids, const std::string& name);

}  // namespace mien::evolver
