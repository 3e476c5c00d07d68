// bank_export.cpp — adding evolved variants to a bank (see bank_export.hpp).
#include "mien/evolver/bank_export.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "mien/bank/writer.hpp"
#include "mien/evolver/controls.hpp"

namespace mien::evolver {

namespace {

double distance(const RatedCandidate& a, const RatedCandidate& b) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < std::min(a.keyframes.size(), b.keyframes.size()); ++k)
    for (std::size_t c = 0; c < std::min(a.keyframes[k].size(), b.keyframes[k].size()); ++c, ++n)
      sum += std::fabs(a.keyframes[k][c] - b.keyframes[k][c]);
  return n ? sum / static_cast<double>(n) : 0.0;
}

// The intensity the variant shows: the strongest key's mean prototype activation.
float natural_intensity(const std::vector<std::string>& controls, Emotion e,
                        const std::vector<std::vector<float>>& keys) {
  const auto proto = prototype_indices(controls, e);
  float best = 0;
  for (const auto& k : keys) {
    const auto eff = effective_face(controls, k.data());
    float sum = 0;
    for (int i : proto) sum += eff[static_cast<std::size_t>(i)];
    if (!proto.empty()) best = std::max(best, sum / static_cast<float>(proto.size()));
  }
  return std::clamp(best, 0.05f, 1.0f);
}

}  // namespace

std::vector<RatedCandidate> pick_distinct(const RunOutcome& outcome, const ExportOptions& options) {
  std::vector<RatedCandidate> out;
  if (!outcome.best) return out;
  out.push_back(*outcome.best);
  if (!options.also.empty()) {
    for (const auto& id : options.also) {
      if (std::any_of(out.begin(), out.end(), [&](const RatedCandidate& o) { return o.id == id; })) continue;
      auto it = std::find_if(outcome.rated.rbegin(), outcome.rated.rend(),
                             [&](const RatedCandidate& c) { return c.id == id; });
      if (it == outcome.rated.rend())
        throw std::invalid_argument("candidate '" + id + "' was not rated in run " + outcome.run_id);
      out.push_back(*it);
    }
    return out;
  }
  std::vector<RatedCandidate> pool = outcome.rated;
  std::stable_sort(pool.begin(), pool.end(), [](const RatedCandidate& a, const RatedCandidate& b) {
    return a.rating != b.rating ? a.rating > b.rating : a.generation > b.generation;
  });
  for (const auto& c : pool) {
    if (static_cast<int>(out.size()) >= options.top_k) break;
    if (c.rating < options.min_rating) break;
    bool far = true;
    for (const auto& o : out) far = far && distance(c, o) >= options.min_distance;
    if (far) out.push_back(c);
  }
  return out;
}

namespace {

// The bank at `bank` (or a new one with the run's controls and timing); refuses a bank
// whose timing differs from the run's.
bank::BankSpec open_for(const std::filesystem::path& bank, const RunSettings& settings,
                        const std::vector<std::string>& controls, const ExportOptions& options) {
  bank::BankSpec spec;
  if (std::filesystem::exists(bank)) {
    spec = bank::load_bank(bank);
    if (spec.timing.fps != settings.fps || spec.timing.frames_per_key != settings.frames_per_key ||
        spec.timing.hold_frames != settings.hold_frames)
      throw bank::BankError(bank.string() + ": the bank's timing differs from the run's (" +
                            std::to_string(settings.frames_per_key) + " frames per key, hold " +
                            std::to_string(settings.hold_frames) + "); its variants would play differently");
  } else {
    spec.name = options.bank_name.empty() ? bank.stem().string() : options.bank_name;
    spec.controls = controls;
    spec.timing.fps = settings.fps;
    spec.timing.frames_per_key = static_cast<std::uint16_t>(settings.frames_per_key);
    spec.timing.hold_frames = static_cast<std::uint16_t>(settings.hold_frames);
  }
  return spec;
}

// Keyframes over `controls` mapped onto the bank's controls by name.
std::vector<std::vector<float>> onto_bank(const bank::BankSpec& spec, const std::vector<std::string>& controls,
                                          const std::vector<std::vector<float>>& keys,
                                          const std::filesystem::path& bank, const std::string& id) {
  std::vector<int> to_bank(controls.size(), -1);
  for (std::size_t i = 0; i < controls.size(); ++i) to_bank[i] = control_index(spec.controls, controls[i]);
  std::vector<std::vector<float>> out;
  for (const auto& key : keys) {
    std::vector<float> k(spec.controls.size(), 0.0f);
    for (std::size_t i = 0; i < key.size() && i < to_bank.size(); ++i) {
      if (to_bank[i] >= 0) k[static_cast<std::size_t>(to_bank[i])] = std::clamp(key[i], 0.0f, 1.0f);
      else if (key[i] > 0.0f)
        throw bank::BankError(bank.string() + ": the bank has no control '" + controls[i] +
                              "', which variant " + id + " uses");
    }
    out.push_back(std::move(k));
  }
  return out;
}

std::string unique_id(const std::vector<bank::VariantSpec>& variants, const std::string& base) {
  std::set<std::string> ids;
  for (const auto& v : variants) ids.insert(v.id);
  std::string id = base;
  for (int n = 2; ids.count(id); ++n) id = base + "-" + std::to_string(n);
  return id;
}

// Removes the temporary files an interrupted save of `bank` left behind: the bank
// writer names them `.<file name>.XXXXXX` (mkstemp) next to the bank.
void remove_stale_temp_files(const std::filesystem::path& bank) {
  const std::filesystem::path dir = bank.has_parent_path() ? bank.parent_path() : std::filesystem::path(".");
  const std::string prefix = "." + bank.filename().string() + ".";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != prefix.size() + 6 || name.compare(0, prefix.size(), prefix) != 0) continue;
    if (!entry.is_regular_file(ec)) continue;
    std::filesystem::remove(entry.path(), ec);
  }
}

std::int64_t now_unix() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

std::vector<std::string> export_to_bank(const std::filesystem::path& bank, const RunSettings& settings,
                                        const RunOutcome& outcome, const std::string& rater,
                                        const ExportOptions& options) {
  const auto& controls = settings.controls.empty() ? default_controls() : settings.controls;
  bank::BankSpec spec = open_for(bank, settings, controls, options);
  const Emotion e = settings.ga.emotion;
  auto& variants = spec.emotions[e];
  const auto now = now_unix();
  std::vector<std::string> added;
  for (const auto& c : pick_distinct(outcome, options)) {
    bank::VariantSpec v;
    const std::string base = std::string(name_of(e)) + "-" +
                             (outcome.run_id.empty() ? "s" + std::to_string(settings.ga.seed) : outcome.run_id) +
                             "-g" + std::to_string(c.generation) + "-" + c.id;
    if (options.skip_existing &&
        std::any_of(variants.begin(), variants.end(), [&](const bank::VariantSpec& x) { return x.id == base; })) {
      added.push_back(base);
      continue;
    }
    v.id = unique_id(variants, base);
    v.keyframes = onto_bank(spec, controls, c.keyframes, bank, v.id);
    v.natural_intensity = natural_intensity(controls, e, c.keyframes);
    v.rating = static_cast<float>(c.rating);
    v.surrogate_score = c.surrogate;
    v.provenance.strategy = to_string(settings.ga.strategy);
    v.provenance.manual = false;
    v.provenance.parameters_json = settings.to_json().dump();
    v.provenance.seed = settings.ga.seed;
    v.provenance.generation = static_cast<std::uint32_t>(c.generation);
    v.provenance.run_id = outcome.run_id;
    v.provenance.rater = rater;
    v.provenance.created_unix = now;
    added.push_back(v.id);
    variants.push_back(std::move(v));
  }
  remove_stale_temp_files(bank);
  bank::save_bank(bank, spec);
  return added;
}

std::string export_manual(const std::filesystem::path& bank, const RunSettings& settings,
                          const ManualAnimation& animation, const ExportOptions& options) {
  const auto& controls = settings.controls.empty() ? default_controls() : settings.controls;
  if (animation.emotion == Emotion::Neutral) throw bank::BankError("a manual animation needs an emotion, not Neutral");
  bank::BankSpec spec = open_for(bank, settings, controls, options);
  auto& variants = spec.emotions[animation.emotion];
  bank::VariantSpec v;
  v.id = unique_id(variants, std::string(name_of(animation.emotion)) + "-manual-" + std::to_string(animation.id));
  v.keyframes = onto_bank(spec, controls, animation.keyframes, bank, v.id);
  v.natural_intensity = natural_intensity(controls, animation.emotion, animation.keyframes);
  v.rating = 0.0f;
  v.surrogate_score = -1.0f;
  v.provenance.strategy = "manual";
  v.provenance.manual = true;
  v.provenance.parameters_json = nlohmann::json{{"name", animation.name}, {"manual_id", animation.id}}.dump();
  v.provenance.rater = "studio";
  v.provenance.created_unix = now_unix();
  const std::string id = v.id;
  variants.push_back(std::move(v));
  remove_stale_temp_files(bank);
  bank::save_bank(bank, spec);
  return id;
}

}  // namespace mien::evolver
