// rig_choice.cpp — loading the studio's rigs and picking the one on show (see rig_choice.hpp).
#include "rig_choice.hpp"

#include <algorithm>
#include <stdexcept>

#include "mien/bank/writer.hpp"
#include "mien/evolver/controls.hpp"
#include "mien/rig/brows.hpp"
#include "mien/rig/eyes.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"

namespace mien::studio {

namespace {
constexpr const char* kDefaultRigName = "default head";
constexpr const char* kRigSetting = "studio.rig";
}  // namespace

void load_rigs(Context& ctx) {
  auto& options = ctx.options;
  if (options.rigs.empty()) options.rigs.push_back({kDefaultRigName, {}});
  for (const auto& c : options.rigs) {
    Rig r{c, {}, {}, {}};
    if (c.path.empty()) {
      r.targets = rig::default_rig().target_names();
      r.eyes = nlohmann::json::parse(rig::eyes_json(rig::find_eyes(rig::default_rig())));
    } else {
      const rig::Rig loaded = rig::load_gltf(c.path);
      r.targets = loaded.target_names();
      // Where the rig's eyes show nothing (ARKit rigs), the page draws eyeballs here.
      r.eyes = nlohmann::json::parse(rig::eyes_json(rig::find_eyes(loaded, c.path), loaded.vertex_count()));
      // Where its skin shows no brows (ARKit rigs), the page gets the file with brows
      // painted along its brow targets as vertex colours (as `render` paints them).
      if (const rig::BrowPlacement brows = rig::find_brows(loaded); !brows.brows.empty()) {
        std::vector<std::uint8_t> file = bank::read_file(c.path);
        r.glb = rig::glb_with_brows(file, loaded, brows);
        if (r.glb == file) r.glb.clear();  // not a .glb it can paint: served as it is
      }
    }
    if (r.targets.empty()) throw std::runtime_error(c.path.string() + ": the rig has no morph targets");
    RigFrames check(evolver::default_controls(), r.targets);  // throws when it cannot be mapped
    ctx.rigs.push_back(std::move(r));
  }
  if (auto s = ctx.store.setting(kRigSetting))
    for (std::size_t i = 0; i < ctx.rigs.size(); ++i)
      if (ctx.rigs[i].choice.name == *s) ctx.rig = i;
}

void select_rig_locked(Context& ctx, const std::string& name) {
  auto it = std::find_if(ctx.rigs.begin(), ctx.rigs.end(), [&](const Rig& r) { return r.choice.name == name; });
  if (it == ctx.rigs.end()) throw ApiError(404, "no rig '" + name + "'");
  ctx.rig = static_cast<std::size_t>(it - ctx.rigs.begin());
  ctx.store.set_setting(kRigSetting, name);
}

std::vector<std::uint8_t> rig_glb_locked(Context& ctx) {
  const auto& r = ctx.rig_locked();
  if (r.choice.path.empty()) {
    if (ctx.default_glb.empty()) ctx.default_glb = rig::glb_bytes(rig::default_rig());
    return ctx.default_glb;
  }
  if (!r.glb.empty()) return r.glb;
  return bank::read_file(r.choice.path);
}

}  // namespace mien::studio
