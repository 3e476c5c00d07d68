// server_routes.hpp — the studio's route table (server_routes.cpp): the API of
// docs/studio.md over a Studio, the participant's /take/ pages and the static files,
// with their JSON replies and errors. Connection handling (the triage of requests, the
// pools, long-poll parking) is server.cpp's; below is what the two share.
#pragma once

#include <httplib.h>

#include <string>

#include "mien/studio/server.hpp"

namespace mien::studio::detail {

// Adds every route, the token check for /api/, the error and exception handlers and the
// static mounts to `http`. Throws std::runtime_error when the web root is missing.
void add_routes(httplib::Server& http, Studio& studio, const ServerOptions& options);

// --- shared with the connection handling (server.cpp) ---------------------------------

inline constexpr const char* kTokenHeader = "X-Mien-Token";
inline constexpr int kMaxRequestsPerConnection = 1000;

// Compares a given token with the studio's, in constant time for equal lengths.
bool same(const std::string& a, const std::string& b);

// On a worker: the connection of the request it runs closes after the answer (an error
// answer: a refused request's body may be unread).
void close_after_answer();

}  // namespace mien::studio::detail
