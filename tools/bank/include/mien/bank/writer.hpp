// mien/bank/writer.hpp — the tools' side of the bank contract: an editable, owning
// description of a variant bank (BankSpec), serialisation to a verified, checksummed
// FlatBuffers blob (schemas/bank.fbs), reading a blob back into a BankSpec, and
// atomic saving (temp file + rename). Tools only: may allocate and throw.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mien/emotion.hpp"

namespace mien::bank {

// Thrown for invalid specs, unreadable or corrupt files; what() is one line that
// names the file (where there is one) and the fault.
struct BankError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TimingSpec {
  float fps = 24.0f;                // frames per second of the animation
  std::uint16_t frames_per_key = 4; // frames from one keyframe to the next
  std::uint16_t hold_frames = 8;    // frames the last keyframe is held before looping
};

struct ProvenanceSpec {
  std::string strategy = "manual";  // "seed", "mien", "manual", "prototype", ...
  bool manual = true;               // made by hand (true) or evolved (false)
  std::string parameters_json = "{}";  // the run's parameters as a JSON object text
  std::uint64_t seed = 0;           // RNG seed of the run
  std::uint32_t generation = 0;     // generation the variant was taken from
  std::string run_id;               // project-store id of the run, if any
  std::string rater;                // who rated: "studio", "sim:seed=3", "cmd:...", ...
  std::int64_t created_unix = 0;    // seconds since 1970-01-01 UTC
};

struct VariantSpec {
  std::string id;                              // unique within the bank
  std::vector<std::vector<float>> keyframes;   // [key][control] weights in [0,1]
  float natural_intensity = 1.0f;              // intensity the variant shows as stored, (0,1]
  float rating = 0.0f;                         // subjective rating 1..10, 0 = unrated
  float surrogate_score = 0.0f;                // surrogate fitness 0..key count, <0 = none
  ProvenanceSpec provenance;
};

struct BankSpec {
  std::string name;                            // free text, e.g. project name
  std::vector<std::string> controls;           // control names, e.g. "AU12", "Anger"
  TimingSpec timing;
  std::map<Emotion, std::vector<VariantSpec>> emotions;  // no Neutral entry
};

// The 43 default controls (mien::facs::kDefaultControls; docs/design.md, "FACS facts
// the code relies on"), in order.
std::vector<std::string> default_controls();

// Checks the spec (control names unique and non-empty, <= mien::kMaxControls, every
// keyframe has one weight per control, weights finite and in [0,1] (tiny excursions
// are clamped), ids unique, natural intensity in (0,1], ratings 0 or 1..10) and
// serialises it. Throws BankError naming the first problem.
std::vector<std::uint8_t> write_bank(const BankSpec& spec);

// Finishes a bank buffer in place: writes its byte_size and then its CRC-32 (over the
// buffer with the checksum field taken as zero). write_bank() ends with it; tools and
// tests that edit a blob's fields on purpose call it to make the blob consistent again.
void seal(std::span<std::uint8_t> blob);

// Opens a blob with the runtime's verifier and copies it into a BankSpec.
// `what` names the source in error messages (a path, usually).
BankSpec read_bank(std::span<const std::uint8_t> blob, const std::string& what);

// File helpers: whole-file read; atomic write (same-directory temp file, fsync,
// rename) so a crash never leaves a half-written bank.
std::vector<std::uint8_t> read_file(const std::filesystem::path& path);
void save_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
BankSpec load_bank(const std::filesystem::path& path);
void save_bank(const std::filesystem::path& path, const BankSpec& spec);

// Quantisation used by the format: q = round(w * 65535), w' = q / 65535, so the
// round-trip error is at most 0.5/65535 (about 7.6e-6) per weight.
std::uint16_t quantize(float w);
float dequantize(std::uint16_t q);

}  // namespace mien::bank
