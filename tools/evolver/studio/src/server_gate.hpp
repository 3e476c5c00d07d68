// server_gate.hpp — the studio server's connection handling (server_gate.cpp), apart from
// its route table (server_routes.cpp) and the Server that joins them (server.cpp).
//
// Connections do not go to cpp-httplib's thread pool. The accept loop hands each socket
// to a Gate, whose one triage thread reads every connection's request (headers, then a
// body of Content-Length bytes) with poll() under one deadline, holding no worker while a
// client idles, trickles or drips a body. A complete request is then refused there (a
// foreign or second Host, a body it cannot bound), parked (a long poll, answered when the
// state moves or its time is up), or queued for one of two small pools: one for requests
// carrying the token, one for the rest, so a request with the token never waits behind
// ones without it. Workers run cpp-httplib's own request processing
// (Server::process_request) over the bytes the triage read, then hand a kept-alive
// connection back to the triage.
#pragma once

#include <httplib.h>

#include <memory>
#include <string>

#include "mien/studio/server.hpp"

namespace mien::studio::detail {

inline constexpr const char* kTokenHeader = "X-Mien-Token";
inline constexpr int kMaxRequestsPerConnection = 1000;

// Compares a given token with the studio's, in constant time for equal lengths.
bool same(const std::string& a, const std::string& b);

// On a worker: the connection of the request it runs closes after the answer (an error
// answer: a refused request's body may be unread).
void close_after_answer();

class Gate;  // server_gate.cpp
struct GateDeleter {
  void operator()(Gate* g) const;
};

// cpp-httplib's server with its per-connection processing replaced by handing the socket
// to the gate, and its request processing opened to the gate's workers.
class HttpCore final : public httplib::Server {
 public:
  HttpCore();
  ~HttpCore() override;
  // Connections go to a gate from now on (before listening). The references outlive it.
  void use_gate(Studio& studio, const ServerOptions& options, const std::string& token, const int& port);
  bool serve(httplib::Stream& s, bool close, bool& closed) { return process_request(s, close, closed, nullptr); }
  // cpp-httplib 0.11 listens with a backlog of 5: a burst of connections would wait out
  // SYN retries (a second or more) before the accept loop saw them.
  void widen_backlog();

 private:
  bool process_and_close_socket(socket_t sock) override;
  std::unique_ptr<Gate, GateDeleter> gate_;
};

}  // namespace mien::studio::detail
