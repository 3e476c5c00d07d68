// mien/evolver/evaluation_jspsych.hpp — the participant evaluation (evaluation.hpp) as a
// self-contained jsPsych 8 experiment, and its data back. export_jspsych writes a
// directory that any static web host (or Pavlovia) serves as is: index.html,
// study.js, study.css (tools/evolver/participant/web, compiled in), face_shading.js (the
// studio's face shading, compiled in), study.json (each participant's order as blind animation names,
// the question wording), face.glb (the rig with one morph animation per rated stimulus
// and per side of each pair, named "a0".."aN" in a seeded random order) and vendor/
// (jsPsych, its plugins and three.js, copied from node_modules: no network needed).
// One page load runs the study for the participant the URL names (?participant=N).
// import_jspsych_csv reads the page's `jsPsych.data.get().csv()` back into Ratings and
// Preferences. docs/evaluation.md, "The jsPsych experiment", says how to host it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/bank.hpp"
#include "mien/evolver/evaluation.hpp"

namespace mien::rig {
struct Rig;
}

namespace mien::evolver::evaluation {

struct JspsychOptions {
  std::uint64_t seed = 1;     // the study seed: present(design, seed, p) orders participant p
  int participants = 8;       // participant indices 0..participants-1 (the dissertation: 8)
  const rig::Rig* rig = nullptr;  // the face; nullptr: mien::rig::default_rig()
  // Where `npm ci` installed the pinned jspsych, @jspsych/plugin-survey-html-form,
  // @jspsych/plugin-html-button-response and three (the source tree's node_modules).
  std::filesystem::path node_modules;
  double pause_seconds = 1.0;  // the neutral pause after each loop of an animation
  // For a JATOS server (jatos.org): index.html loads the jatos.js JATOS serves, the
  // participant id falls back to jatos.workerId, and at the end the CSV goes to JATOS
  // (jatos.submitResultData, then jatos.endStudy) instead of a download.
  bool jatos = false;
};

struct JspsychExport {
  std::size_t animations = 0;              // in face.glb
  std::vector<std::filesystem::path> files;  // every file written, relative to the directory
};

// Writes the experiment into `dir` (created; refused if it exists and is not empty).
// Each stimulus's variant is looked up by emotion and id in the first of `banks` that
// has it and baked as in `mien-evolver export gltf`: one loop of the runtime's preview
// (mien::sample_preview) at the bank's fps, mapped onto the rig by RigMap. Nothing the
// page loads names a source, a variant id or (outside the pair task) an emotion.
// Throws std::invalid_argument for a variant no bank has, participants < 1, an empty
// design or a rig without morph targets; std::runtime_error naming the file for a
// missing node_modules file (run `npm ci`) or a file that cannot be written.
JspsychExport export_jspsych(const std::filesystem::path& dir, std::span<const Bank> banks, const Design& design,
                             const JspsychOptions& options);

// The answers in a CSV the page saved (one participant's or several under one header;
// a repeated header line, as from concatenated files, is skipped). Rows of other trials
// (instructions) are ignored. Animation names map back to design indices, and the
// left/right choice to a Source, through present(design, seed, participant); the
// participant of a Rating or Preference is the id the URL gave. Every answer passes
// check(). Throws std::invalid_argument "line N: ..." for malformed CSV, a missing
// column, an unknown animation name, an answer that is not what that participant was
// shown at that position, a value out of range or an answer given twice.
struct JspsychAnswers {
  std::vector<Rating> ratings;
  std::vector<Preference> preferences;
};
JspsychAnswers import_jspsych_csv(std::string_view csv, const Design& design, std::uint64_t seed, int participants);

// --- the same page served by the studio's Study mode (docs/studio.md): one participant
// per link, each answer posted and stored as it is given.

// face.glb of export_jspsych, in memory (the same throws for the design and the rig).
std::vector<std::uint8_t> jspsych_face_glb(std::span<const Bank> banks, const Design& design,
                                           const JspsychOptions& options);
// study.json for participant `number` alone: "orders" holds only their order and
// "participant" their number. Throws std::invalid_argument for a negative number.
nlohmann::json jspsych_participant_json(const Design& design, const JspsychOptions& options, int number);
// A file of the page by its path in the export directory (index.html, study.js,
// study.css, face_shading.js, vendor/...; vendored ones read from `node_modules`, std::runtime_error when
// missing); nullopt for any other path.
std::optional<std::string> jspsych_page_file(std::string_view path, const std::filesystem::path& node_modules);

// One trial's answer read from its fields as the page records them (a CSV row's columns;
// the studio's posted answer): `field(column)` gives a column's text and throws
// std::invalid_argument when there is none. Checked against what participant number
// `participant` was shown at the trial's position (present(design, seed, participant));
// throws std::invalid_argument saying what does not fit.
using Answer = std::variant<Rating, Preference>;
using TrialFields = std::function<std::string(const std::string& column)>;
Answer read_jspsych_trial(const TrialFields& field, const Design& design, std::uint64_t seed, int participant,
                          const std::string& participant_id);

}  // namespace mien::evolver::evaluation
