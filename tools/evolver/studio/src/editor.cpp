// editor.cpp — the manual editor: the project's hand-made animations (list, save,
// delete, export to the bank) and the preview of keyframes on the rig on show (see
// views.hpp).
#include <optional>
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

json manual_json(const evolver::ManualAnimation& a) {
  return {{"id", a.id},
          {"emotion", std::string(name_of(a.emotion))},
          {"name", a.name},
          {"keyframes", keys_json(a.keyframes)},
          {"created_unix", a.created_unix},
          {"updated_unix", a.updated_unix},
          {"exported", a.exported.empty() ? json() : json(a.exported)}};
}

json manual_list_locked(Context& ctx) {
  json list = json::array();
  for (const auto& a : ctx.store.manual_animations()) list.push_back(manual_json(a));
  return {{"animations", list}};
}

Timing default_timing() {
  const evolver::RunSettings s;
  return Timing{s.fps, static_cast<std::uint16_t>(s.frames_per_key), static_cast<std::uint16_t>(s.hold_frames)};
}
}  // namespace

json manual_list(Context& ctx) {
  std::lock_guard lk(ctx.mu);
  return manual_list_locked(ctx);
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
  return {{"animation", manual_json(*ctx.store.manual_animation(id))}};
}

json manual_delete(Context& ctx, const json& body) {
  require_object(body);
  const auto id = int_field(body, "id", 1, (1LL << 53));
  if (!id) bad("id is required");
  std::lock_guard lk(ctx.mu);
  if (!ctx.store.delete_manual(*id)) throw ApiError(404, "no manual animation " + std::to_string(*id));
  ctx.changed_locked();
  return manual_list_locked(ctx);
}

json manual_export(Context& ctx, const json& body) {
  require_object(body);
  const auto id = int_field(body, "id", 1, (1LL << 53));
  if (!id) bad("id is required");
  std::optional<evolver::ManualAnimation> a;
  {
    std::lock_guard lk(ctx.mu);
    a = ctx.store.manual_animation(*id);
  }
  if (!a) throw ApiError(404, "no manual animation " + std::to_string(*id));
  std::string bank_id;
  {
    std::lock_guard bl(ctx.bank_mu);
    try {
      bank_id = evolver::export_manual(ctx.options.bank, evolver::RunSettings{}, *a);
    } catch (const bank::BankError& e) {
      throw ApiError(409, e.what());
    }
  }
  std::lock_guard lk(ctx.mu);
  ctx.store.set_manual_exported(*id, bank_id);
  ctx.changed_locked();
  const auto now = ctx.store.manual_animation(*id);
  if (!now)
    throw ApiError(
        404, "manual animation " + std::to_string(*id) + " was deleted meanwhile (the bank has it as " + bank_id + ")");
  return {{"bank_id", bank_id}, {"animation", manual_json(*now)}};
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
