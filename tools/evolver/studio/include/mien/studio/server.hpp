// mien/studio/server.hpp — the studio's HTTP server (cpp-httplib): the API of
// docs/studio.md over a Studio, bound to 127.0.0.1 only; every /api/ request must
// carry the session token (403 otherwise, before anything runs); static files from the
// web root (the page and three.js), paths outside it refused; JSON errors throughout;
// requests whose Host is not this loopback server's refused (421), and the limits of
// docs/studio.md, "Limits and hostile clients", against idle, slow and greedy clients.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "mien/studio/studio.hpp"

namespace mien::studio {

struct ServerOptions {
  int port = 8480;                    // 0: any free port
  std::filesystem::path web_root;     // empty: the build tree's web root
  std::size_t max_body = 1 << 20;     // bytes; larger bodies get 413 before they are read
  std::string token;                  // empty: a fresh random token
  // Limits against a hostile or broken client (docs/studio.md, "Limits and hostile clients").
  std::chrono::milliseconds header_timeout{10'000};  // a request's headers and body must
                                                     // arrive within this (also how long a
                                                     // kept-alive connection may idle)
  std::chrono::milliseconds io_timeout{5'000};       // each wait to write an answer
  std::chrono::milliseconds long_poll{20'000};       // GET /api/state?since=V waits at most this
  int max_connections_per_client = 64;  // open connections from one address; more get 503
  int api_threads = 4;                  // workers for requests that carry the token
  int public_threads = 4;               // workers for the rest (static files, refusals)
};

// The web root the build made (page + three.js), compiled in.
std::filesystem::path default_web_root();
// 32 hex digits from std::random_device.
std::string random_token();

class Server {
 public:
  // Binds 127.0.0.1:port (SO_REUSEADDR, never SO_REUSEPORT: a port another socket listens
  // on is refused). Throws std::runtime_error when the port is taken or the web root is
  // missing.
  Server(Studio& studio, ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  const std::string& token() const;
  std::string url() const;  // http://127.0.0.1:PORT/?token=TOKEN
  void run();               // serves until stop()
  bool running() const;     // run() has begun listening (stop() works from then on)
  void stop();              // thread-safe; run() returns (after Studio::shutdown(), at
                            // once; otherwise parked long polls may hold it up to long_poll)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mien::studio
