// tests/studio/running.hpp — a studio and its server on a free port, serving on a
// thread, with calls that carry the token (the studio's API tests share it).
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "mien/studio/server.hpp"
#include "mien/studio/studio.hpp"
#include "../evolver/test_util.hpp"

namespace mien::studio::test {

using nlohmann::json;

class Running {
 public:
  explicit Running(const mien::evolver::test::TempDir& dir, mien::evolver::RunStop::Hook stop_hook = {}) {
    mien::studio::StudioOptions so;
    so.project = dir / "p.db";
    so.bank = dir / "p.mienbank";
    so.stop_hook = std::move(stop_hook);
    studio_ = std::make_unique<mien::studio::Studio>(so);
    mien::studio::ServerOptions sv;
    sv.port = 0;
    server_ = std::make_unique<mien::studio::Server>(*studio_, sv);
    thread_ = std::thread([this] { server_->run(); });
    while (!server_->running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~Running() { stop(); }
  void stop() {
    if (!server_) return;
    studio_->shutdown();
    server_->stop();
    thread_.join();
    server_.reset();
    studio_.reset();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", server_->port());
    c.set_read_timeout(60, 0);
    return c;
  }
  const std::string& token() const { return server_->token(); }

  // Calls the API with the token; returns {status, parsed body}.
  std::pair<int, json> call(const std::string& path, const json* body = nullptr) const {
    auto c = client();
    httplib::Headers h{{"X-Mien-Token", token()}};
    auto r = body ? c.Post(path.c_str(), h, body->dump(), "application/json") : c.Get(path.c_str(), h);
    if (!r) return {0, json()};
    return {r->status, json::parse(r->body, nullptr, false)};
  }
  std::pair<int, json> post(const std::string& path, const json& body) const { return call(path, &body); }
  json ok(const std::string& path, const json& body) const {
    auto [st, j] = call(path, &body);
    EXPECT_EQ(st, 200) << path << ": " << j.dump();
    return j;
  }
  json state() const { return call("/api/state").second; }
  json raw_post(const std::string& path, const std::string& body, int expect) const {
    auto c = client();
    auto r = c.Post(path.c_str(), httplib::Headers{{"X-Mien-Token", token()}}, body, "application/json");
    EXPECT_TRUE(r);
    if (!r) return json();
    EXPECT_EQ(r->status, expect) << path << " " << body.substr(0, 40);
    return json::parse(r->body, nullptr, false);
  }

 private:
  std::unique_ptr<mien::studio::Studio> studio_;
  std::unique_ptr<mien::studio::Server> server_;
  std::thread thread_;
};

}  // namespace mien::studio::test
