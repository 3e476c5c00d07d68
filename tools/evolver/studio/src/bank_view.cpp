// bank_view.cpp — the bank file as the page shows it, deleting a variant, and the file
// itself for download (see views.hpp).
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "fields.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/bank_edit.hpp"
#include "views.hpp"

namespace mien::studio {

using nlohmann::json;

// Lock order everywhere: mu before bank_mu (never the other way round).
json bank_view(Context& ctx) {
  std::vector<std::string> targets;
  {
    std::lock_guard lk(ctx.mu);
    targets = ctx.rig_locked().targets;
  }
  const auto& path = ctx.options.bank;
  std::lock_guard bl(ctx.bank_mu);
  json out{{"path", std::filesystem::absolute(path).string()}, {"exists", false}, {"emotions", json::object()}};
  if (!std::filesystem::exists(path)) return out;
  const auto spec = bank::load_bank(path);
  std::optional<RigFrames> maybe;
  try {
    maybe.emplace(spec.controls, targets);
  } catch (const std::runtime_error& e) {
    throw ApiError(409, std::string("the bank cannot be shown on this rig: ") + e.what());
  }
  const RigFrames& rf = *maybe;
  const Timing timing{spec.timing.fps, spec.timing.frames_per_key, spec.timing.hold_frames};
  out["exists"] = true;
  out["name"] = spec.name;
  out["controls"] = spec.controls;
  out["timing"] = {{"fps", spec.timing.fps},
                   {"frames_per_key", spec.timing.frames_per_key},
                   {"hold_frames", spec.timing.hold_frames}};
  for (const auto& [e, variants] : spec.emotions) {
    json list = json::array();
    for (const auto& v : variants) {
      const auto& p = v.provenance;
      json params = json::parse(p.parameters_json, nullptr, false);
      list.push_back({{"id", v.id},
                      {"rating", v.rating},
                      {"surrogate_score", v.surrogate_score},
                      {"natural_intensity", v.natural_intensity},
                      {"provenance",
                       {{"strategy", p.strategy},
                        {"manual", p.manual},
                        {"parameters", params.is_discarded() ? json(p.parameters_json) : params},
                        {"seed", p.seed},
                        {"generation", p.generation},
                        {"run_id", p.run_id},
                        {"rater", p.rater},
                        {"created_unix", p.created_unix}}},
                      {"keyframes", keys_json(v.keyframes)},
                      {"frames", rf.frames(v.keyframes, timing)}});
    }
    out["emotions"][std::string(name_of(e))] = list;
  }
  return out;
}

json bank_delete(Context& ctx, const json& body) {
  require_object(body);
  const auto id = string_field(body, "id");
  const auto& path = ctx.options.bank;
  {
    std::lock_guard bl(ctx.bank_mu);
    if (!std::filesystem::exists(path)) throw ApiError(404, "the bank has no variants yet");
    auto spec = bank::load_bank(path);
    bool found = false;
    for (const auto& [e, variants] : spec.emotions)
      for (const auto& v : variants) found = found || v.id == id;
    if (!found) throw ApiError(404, "the bank has no variant '" + id + "'");
    evolver::remove_variants(spec, {id}, path.string());
    bank::save_bank(path, spec);
  }
  {
    std::lock_guard lk(ctx.mu);
    ctx.changed_locked();
  }
  return bank_view(ctx);
}

std::vector<std::uint8_t> bank_file(Context& ctx) {
  std::lock_guard bl(ctx.bank_mu);
  if (!std::filesystem::exists(ctx.options.bank)) throw ApiError(404, "the bank has no variants yet");
  return bank::read_file(ctx.options.bank);
}

}  // namespace mien::studio
