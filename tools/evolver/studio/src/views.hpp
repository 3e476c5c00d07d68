// views.hpp — the studio's views that need no run: the bank file and its export
// (bank_view.cpp), the stats of every run and surrogate (stats_view.cpp), and the manual
// editor with its preview (editor.cpp), and Study mode (study_view.cpp). Each takes the context and its own locks (mu
// before bank_mu), takes a parsed JSON body where it has one, and returns the answer or
// throws ApiError.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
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

// --- study_view.cpp: Study mode. The designer's side (the studio token's API) ...
nlohmann::json studies_view(Context& ctx);                                 // GET /api/studies
nlohmann::json study_create(Context& ctx, const nlohmann::json& body);     // POST /api/study
nlohmann::json study_participant(Context& ctx, const nlohmann::json& body);  // POST /api/study/participant
nlohmann::json study_report(Context& ctx, std::int64_t study);             // GET /api/study/report
Studio::AnswersFile study_answers_csv(Context& ctx, std::int64_t study);           // GET /api/study/answers.csv
// ... and the participant's, behind their link's key (/take/<key>/; 404 for an unknown key).
nlohmann::json take_study(Context& ctx, const std::string& key);           // study.json with the session
nlohmann::json take_answer(Context& ctx, const std::string& key, const nlohmann::json& body);
std::vector<std::uint8_t> take_face(Context& ctx, const std::string& key);  // face.glb
// index.html, study.js, study.css, vendor/... ("" is index.html); nullopt for another path.
std::optional<std::string> take_file(Context& ctx, const std::string& key, const std::string& path);

}  // namespace mien::studio
