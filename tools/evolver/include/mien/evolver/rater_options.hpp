// mien/evolver/rater_options.hpp — the one `key=value` option parser of the simulated
// raters' specs ("sim:seed=3,threshold=7", "discerning:seed=2, noise=0.5").
//
// A rater declares each option once, as a row: its name, the field it sets (whose type
// is the option's: a seed, a whole number, a number or a 0/1 switch; the field's value
// before parsing is the default), the allowed range and what a special value means.
// The rules, the same for every rater:
//  - the spec is "<kind>" (every option at its default) or "<kind>:k=v,k=v,...";
//  - spaces around the spec, each item, each key and each value are ignored;
//  - every item is key=value; an unknown key, a key given twice, an empty item or a
//    value that is not of the option's type or outside its range is an error;
//  - seeds are whole numbers >= 0 (a '-' is an error, never a wrap-around);
//  - numbers are finite; switches are 0 or 1.
// Errors are std::invalid_argument with one line naming the option, the value given
// and what the option allows, e.g.
//   "sim option threshold=11 is out of range: a whole number in 0..10 (0: the user's own, drawn in 6..8)".
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>

namespace mien::evolver {

struct RaterOption {
  std::string_view name;
  // The field the option sets; its value before parsing is the default.
  std::variant<std::uint64_t*, int*, double*, bool*> field;
  // Allowed range, inclusive; the defaults mean no bound (a seed uses only max, a switch
  // neither). Rows are written with designated initializers: {.name = "patience", .field = &o.patience, .min = 1}.
  double min = std::numeric_limits<double>::lowest();
  double max = std::numeric_limits<double>::max();
  bool min_exclusive = false;  // min itself is not allowed ("> 0")
  std::string_view note = {};  // what a special value means, e.g. "< 0: the user's own"
};

// Parses `spec` for a rater of `kind` into the fields of `options` (see the rules above).
void parse_rater_options(std::string_view spec, std::string_view kind, std::span<const RaterOption> options);

// "a whole number in 1..10", "a number > 0", "0 or 1", ... (with the note), as errors say it.
std::string describe_range(const RaterOption& option);

}  // namespace mien::evolver
