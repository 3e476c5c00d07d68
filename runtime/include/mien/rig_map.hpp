// mien/rig_map.hpp — turns bank control weights into a rig's morph-target weights.
// Built once at set-up from names: exact FACS codes, the built-in ARKit-52 table
// (runtime/data/arkit_map.tsv, compiled in; both "browDownLeft" and "browDown_L" spellings), composites expanded into their
// AUs where the rig has no composite shape, and user tables given as data. Applying
// it is a fixed list of (control, target, weight) pairs: no allocation, no lookup.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "mien/bank.hpp"
#include "mien/limits.hpp"
#include "mien/result.hpp"

namespace mien {

// One user mapping row: control `from` drives target `to` at `weight`.
struct MappingRow {
  std::string_view from;
  std::string_view to;
  float weight = 1.0f;
};

struct RigMapOptions {
  bool arkit = true;                 // use the built-in AU -> ARKit-52 table
  bool expand_composites = true;     // composite without its own shape -> its AUs
  // Rows for controls named here replace every built-in rule for those controls.
  std::span<const MappingRow> user = {};
};

// How a control found its targets.
enum class MatchKind : std::uint8_t { None, Exact, Arkit, Composite, User };

struct RigMapEntry {
  std::uint16_t control;
  std::uint16_t target;
  float weight;
};

class RigMap {
 public:
  using Entries = std::array<RigMapEntry, kMaxRigMapEntries>;
  RigMap() = default;

  // `controls`: the bank's control names in order; `targets`: the rig's morph target
  // names in order. Fails on capacity overflow, or a user row naming a target the rig
  // does not have or a control the bank does not have (nor an AU of one of its
  // composites), or with a weight that is not finite. Controls that map to nothing are reported by unmapped_controls().
  static Result<RigMap> build(std::span<const std::string_view> controls,
                              std::span<const std::string_view> targets,
                              const RigMapOptions& options = {}) noexcept;
  static Result<RigMap> build(const Bank& bank, std::span<const std::string_view> targets,
                              const RigMapOptions& options = {}) noexcept;

  // target_weights[t] = clamp(sum of weight * control_weights[c], 0, 1) for every
  // target; targets nothing drives get 0. Spans shorter than control_count() /
  // target_count() are a caller error: the call then writes nothing.
  void apply(std::span<const float> control_weights, std::span<float> target_weights) const noexcept;

  std::size_t control_count() const noexcept { return control_count_; }
  std::size_t target_count() const noexcept { return target_count_; }
  std::span<const RigMapEntry> entries() const noexcept { return {entries_.data(), entry_count_}; }
  MatchKind match(std::size_t control) const noexcept {
    return control < control_count_ ? match_[control] : MatchKind::None;
  }
  // Bank controls that drive no target (e.g. AU51 head turn on a blendshape-only rig).
  std::span<const std::uint16_t> unmapped_controls() const noexcept { return {unmapped_.data(), unmapped_count_}; }
  // Rig targets no control drives (e.g. ARKit tongueOut).
  std::span<const std::uint16_t> undriven_targets() const noexcept { return {undriven_.data(), undriven_count_}; }

 private:
  Entries entries_{};
  std::array<MatchKind, kMaxControls> match_{};
  std::array<std::uint16_t, kMaxControls> unmapped_{};
  std::array<std::uint16_t, kMaxRigTargets> undriven_{};
  std::uint16_t entry_count_ = 0;
  std::uint16_t control_count_ = 0;
  std::uint16_t target_count_ = 0;
  std::uint16_t unmapped_count_ = 0;
  std::uint16_t undriven_count_ = 0;
};

// One row of the built-in AU -> ARKit table (runtime/data/arkit_map.tsv, compiled in):
// AU `au` drives the ARKit shape `target` (a base name; unsided names cover both _L/_R
// shapes) at `gain` per unit of AU weight; `reason` is the row's justification.
struct ArkitRule {
  int au = 0;
  std::string_view target;
  float gain = 0.0f;
  std::string_view reason;
};

// The built-in table, in file order (static storage; no allocation).
std::span<const ArkitRule> arkit_table() noexcept;

// The normalised form used for name matching: lower case, separators removed,
// "_L"/"_R"/".L"/"Left" suffixes spelled "left"/"right", any "prefix." dropped
// ("blendShape1.browDown_L" -> "browdownleft"). Writes at most out.size()-1 chars
// plus a NUL and returns the length written.
std::size_t normalize_target_name(std::string_view name, std::span<char> out) noexcept;

}  // namespace mien
