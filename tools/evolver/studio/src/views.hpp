// views.hpp — the studio's views that need no run: the bank file and its export
// (bank_view.cpp), the stats of every run and surrogate (stats_view.cpp), and the manual
// editor with its preview (editor.cpp). Each takes the context and its own locks (mu
// before bank_mu), takes a parsed JSON body where it has one, and returns the answer or
// throws ApiError.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "context.hpp"

namespace mien::studio {

// --- bank_view.cpp
nlohmann::json bank_view(Context& ctx);                                // GET /api/bank
nlohmann::json bank_delete(Context& ctx, const nlohmann::json& body);  // then bank_view
std::vector<std::uint8_t> bank_file(Context& ctx);                     // the .mienbank bytes

// --- stats_view.cpp (ctx.mu held): every run's figures and each emotion's surrogate.
nlohmann::json stats_view_locked(Context& ctx);

// --- editor.cpp
nlohmann::json manual_list(Context& ctx);
nlohmann::json manual_save(Context& ctx, const nlohmann::json& body);
nlohmann::json manual_delete(Context& ctx, const nlohmann::json& body);
nlohmann::json manual_export(Context& ctx, const nlohmann::json& body);
nlohmann::json preview(Context& ctx, const nlohmann::json& body);

}  // namespace mien::studio
