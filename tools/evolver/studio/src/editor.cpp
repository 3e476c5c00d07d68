// editor.cpp — the manual editor: the project's hand-made animations (list, save,
// delete, export to the bank) and the preview of keyframes on the rig on show (see
// views.hpp).
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "fields.hpp"
#include "mien/bank/writer.hpp"
#include "mien/evolver/bank_export.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/evolver/session.hpp"
#include "views.hpp"

namespace mien::studio {

using nlohmann::json;

namespace {
constexpr std::size_t kMaxNameLength = 100;

// The ids the bank file holds now (none when there is no file yet); nullopt when the
// file cannot be read (the bank view says why). bank_mu held.
std::optional<std::set<std::string>> bank_ids_locked(Context& ctx) {
  std::set<std::string> ids;
  try {
    if (!std::filesystem::exists(ctx.options.bank)) return ids;
    for (const auto& [e, variants] : bank::load_bank(ctx.options.bank).emotions)
      for (const auto& v : variants) ids.insert(v.id);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return ids;
}

// `exported` is the bank variant the animation became, while the bank still has it (a
// variant deleted from the bank, here or by `mien-evolver bank`, is not shown; an
// unreadable bank leaves the store's word).
json manual_json(const evolver::ManualAnimation& a, const std::optional<std::set<std::string>>& in_bank) {
  const bool shown = !a.exported.empty() && (!in_bank || in_bank->contains(a.exported));
  return {{"id", a.id},
          {"emotion", std::string(name_of(a.emotion))},
          {"name", a.name},
          {"keyframes", keys_json(a.keyframes)},
          {"created_unix", a.created_unix},
          {"updated_unix", a.updated_unix},
          {"exported", shown ? json(a.exported) : json()}};
}

Timing default_timing() {
  const evolver::RunSettings s;
  return Timing{s.fps, static_cast<std::uint16_t>(s.frames_per_key), static_cast<std::uint16_t>(s.hold_frames)};
}
}  // namespace

json manual_list(Context& ctx) {
  std::vector<evolver::ManualAnimation> all;
  {
    std::lock_guard lk(ctx.mu);
    all = ctx.store.manual_animations();
  }
  std::lock_guard bl(ctx.bank_mu);
  const auto in_bank = bank_ids_locked(ctx);
  json list = json::array();
  for (const auto& a : all) list.push_back(manual_json(a, in_bank));
  return {{"animations", list}};
}

json manual_save(Context& ctx, const json& body) {
  require_object(body);
  evolver::ManualAnimation a;
  if (auto id = int_field(body, "id", 0, (1LL << 53))) a.id = *id;
  a.emotion = emotion_field(body, "emotion");
  a.name = string_field(body, "name");
  if (a.name.empty() || a.name.size() > kMaxNameLength)
    bad("name must have 1 to " + std::to_string(kMaxNameLength) + " characters");
  a.keyframes = keys_field(body, evolver::default_controls().size());
  std::lock_guard lk(ctx.mu);
  if (a.id != 0 && !ctx.store.manual_animation(a.id))
    throw ApiError(404, "no manual animation " + std::to_string(a.id));
  const auto id = ctx.store.save_manual(a);
  ctx.changed_locked();
  return {{"animation", manual_json(*ctx.store.manual_animation(id), std::nullopt)}};
}

json manual_delete(Context& ctx, const json& body) {
  require_object(body);
  const auto id = int_field(body, "id", 1, (1LL << 53));
  if (!id) bad("id is required");
  {
    std::lock_guard lk(ctx.mu);
    if (!ctx.store.delete_manual(*id)) throw ApiError(404, "no manual animation " + std::to_string(*id));
    ctx.changed_locked();
  }
  return manual_list(ctx);
}

// Both locks (mu before bank_mu) for the whole export, so two clicks on Export cannot
// both find the animation not yet exported.
json manual_export(Context& ctx, const json& body) {
  require_object(body);
  const auto id = int_field(body, "id", 1, (1LL << 53));
  if (!id) bad("id is required");
  std::lock_guard lk(ctx.mu);
  const auto a = ctx.store.manual_animation(*id);
  if (!a) throw ApiError(404, "no manual animation " + std::to_string(*id));
  std::lock_guard bl(ctx.bank_mu);
  // Unchanged since its export (a save clears `exported`) and still in the bank: nothing
  // is added (a second copy would count as another manual variant in a study).
  if (const auto ids = bank_ids_locked(ctx); !a->exported.empty() && ids && ids->contains(a->exported))
    return {{"bank_id", a->exported},
            {"already", true},
            {"message", "\"" + a->name + "\" is unchanged since its export: the bank has it already as " +
                            a->exported + ", nothing was added"},
            {"animation", manual_json(*a, std::nullopt)}};
  std::string bank_id;
  try {
    bank_id = evolver::export_manual(ctx.options.bank, evolver::RunSettings{}, *a);
  } catch (const bank::BankError& e) {
    throw ApiError(409, e.what());
  }
  ctx.store.set_manual_exported(*id, bank_id);
  ctx.changed_locked();
  return {{"bank_id", bank_id}, {"already", false}, {"animation", manual_json(*ctx.store.manual_animation(*id), std::nullopt)}};
}

json preview(Context& ctx, const json& body) {
  require_object(body);
  const auto keys = keys_field(body, evolver::default_controls().size());
  std::lock_guard lk(ctx.mu);
  const auto rf = ctx.rig_frames_locked(evolver::default_controls());
  const auto t = default_timing();
  return {{"frames", rf.frames(keys, t)},
          {"keys", rf.key_poses(keys)},
          {"timing", {{"fps", t.fps}, {"frames_per_key", t.frames_per_key}, {"hold_frames", t.hold_frames}}}};
}

}  // namespace mien::studio
