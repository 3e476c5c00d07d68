// rig_choice.hpp — the rigs the studio shows candidates on: loaded once at set-up, the
// one on show picked by name (a run's "rig" or POST /api/rig) and kept as a project
// setting, and the glTF the page loads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "context.hpp"

namespace mien::studio {

// Loads ctx.options.rigs (none: the default head) and the project's chosen one. Throws
// rig::RigError / std::runtime_error naming the file when a rig cannot be used.
void load_rigs(Context& ctx);
// Puts rig `name` on show and stores the choice; ApiError 404 when there is none.
void select_rig_locked(Context& ctx, const std::string& name);
// The rig on show as a .glb (with the brows painted in where the rig shows none). The
// default head's is made at the first call (12 MB; most studio sessions ask for it once,
// many tests never) and kept in ctx.default_glb.
std::vector<std::uint8_t> rig_glb_locked(Context& ctx);

}  // namespace mien::studio
