// mien/evolver/signature.hpp — each emotion's signature: the AUs without which its face
// does not read as that emotion (disgust: AU9 or AU10; anger: AU4 with AU5/AU7 or
// AU23/AU24; ...). The table is data — tools/evolver/data/signatures.tsv, every row
// with its source (EMFACS, Friesen & Ekman 1983; the dissertation's Table 5, Matsumoto
// & Ekman 2008) — compiled into the evolver. The `mien` strategy repairs every
// candidate it makes so that it carries its emotion's signature; `mien-evolver bank
// lint` reports variants that do not.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mien/emotion.hpp"
#include "mien/evolver/controls.hpp"

namespace mien::evolver {

class PlausibilityChecker;

// One row: a clause of one form of an emotion's signature.
struct SignatureClause {
  Emotion emotion = Emotion::Neutral;
  std::string form;           // clauses with the same form must all hold
  std::vector<int> any_of;    // AU numbers; the clause holds when one is >= level
  float level = 0.3f;
  std::string source;
  std::string describe() const;  // "AU9|AU10 >= 0.40"
};

// The compiled-in table, parsed once (thread-safe). Throws std::runtime_error if the
// embedded data is malformed (a build problem, caught by the tests).
std::span<const SignatureClause> signature_table();

// Parses the table's TSV form (a header row, '#' comments); throws std::invalid_argument
// naming the line on bad input (unknown emotion or AU, level outside (0,1], no AUs).
std::vector<SignatureClause> parse_signatures(std::string_view tsv);

// The table bound to one rig and emotion: AUs resolved to control indices once
// (alternatives the rig lacks drop out; a clause left with none drops out). An emotion
// without rows (neutral) always carries its signature.
class SignatureChecker {
 public:
  SignatureChecker(const std::vector<std::string>& controls, Emotion emotion,
                   std::span<const SignatureClause> rules = signature_table());

  // True when one of the emotion's forms holds in `face` (one weight per control,
  // composites folded in first). Throws std::invalid_argument for a wrong size.
  bool carries(std::span<const float> face) const;
  // The clauses of the form nearest to holding (least total raise) that `face` misses;
  // empty when carries(face).
  std::vector<const SignatureClause*> missing(std::span<const float> face) const;

  // Repairs `face` in place (composite controls left alone; the evolver never evolves
  // them) so that carries(face): for the form that needs the least total raise, each
  // clause it misses gets its strongest alternative among `allowed` (control indices;
  // empty: any) raised to the clause's level, preferring alternatives that raise no
  // violation of `plausible` (when given). `scale` (one per control, or empty for 1s):
  // the face is seen as face × scale (the evolver's rendered keys reach each AU's apex
  // times its region's peak envelope), so a raise sets a weight to level / scale.
  // Returns the number of weights changed; a clause with no allowed alternative stays
  // missed.
  int repair(std::span<float> face, std::span<const int> allowed = {},
             const PlausibilityChecker* plausible = nullptr, std::span<const float> scale = {}) const;

  // The signature's AUs (all forms), for code that keeps them (mutation's "one AU less").
  std::vector<int> aus() const;

 private:
  struct Bound {
    const SignatureClause* clause;
    std::vector<int> controls;  // any_of as control indices the rig has
  };
  struct Form {
    std::vector<Bound> clauses;
  };
  // The total raise `face` (folded) needs for form f to hold.
  double shortfall(const Form& f, std::span<const float> eff) const;
  std::size_t nearest(std::span<const float> eff) const;

  std::vector<std::string> controls_;
  CompositeFold fold_;
  std::vector<Form> forms_;
};

}  // namespace mien::evolver
