// server.cpp — the studio's HTTP server (see server.hpp, docs/studio.md).
#include "mien/studio/server.hpp"

#include <httplib.h>

#include <cstdio>
#include <random>

#include "mien/bank/writer.hpp"
#include "mien/evolver/store.hpp"

namespace mien::studio {

using nlohmann::json;

std::filesystem::path default_web_root() { return MIEN_STUDIO_WEB_DIR; }

std::string random_token() {
  std::random_device rd;
  static const char* hex = "0123456789abcdef";
  std::string t;
  for (int i = 0; i < 32; ++i) t.push_back(hex[rd() & 15u]);
  return t;
}

namespace {

constexpr const char* kTokenHeader = "X-Mien-Token";
constexpr auto kLongPoll = std::chrono::seconds(20);

bool same(const std::string& a, const std::string& b) {  // constant-time for equal lengths
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

void send_json(httplib::Response& res, int status, const json& j) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, status, {{"error", message}});
}

json parse_body(const httplib::Request& req) {
  if (req.body.find_first_not_of(" \t\r\n") == std::string::npos) return json::object();
  try {
    return json::parse(req.body);
  } catch (const json::parse_error& e) {
    throw ApiError(400, std::string("malformed JSON: ") + e.what());
  }
}

// Runs `f` and answers with its JSON, or with the error it throws.
template <class F>
void answer(httplib::Response& res, F&& f) {
  try {
    send_json(res, 200, f());
  } catch (const ApiError& e) {
    send_error(res, e.status, e.what());
  } catch (const evolver::StoreError& e) {
    send_error(res, 500, std::string("project store: ") + e.what());
  } catch (const bank::BankError& e) {
    send_error(res, 500, std::string("bank: ") + e.what());
  } catch (const json::exception& e) {
    send_error(res, 400, std::string("bad request: ") + e.what());
  } catch (const std::exception& e) {
    send_error(res, 500, e.what());
  }
}

template <class F>
void answer_bytes(httplib::Response& res, const char* type, const char* filename, F&& f) {
  try {
    const std::vector<std::uint8_t> bytes = f();
    res.status = 200;
    res.set_header("Cache-Control", "no-store");
    if (filename) res.set_header("Content-Disposition", std::string("attachment; filename=\"") + filename + "\"");
    res.set_content(reinterpret_cast<const char*>(bytes.data()), bytes.size(), type);
  } catch (const ApiError& e) {
    send_error(res, e.status, e.what());
  } catch (const std::exception& e) {
    send_error(res, 500, e.what());
  }
}

}  // namespace

struct Server::Impl {
  Studio& studio;
  ServerOptions options;
  httplib::Server http;
  int port = 0;
  std::string url;

  Impl(Studio& s, ServerOptions o) : studio(s), options(std::move(o)) {}

  bool authorised(const httplib::Request& req) const {
    if (req.has_header(kTokenHeader)) return same(req.get_header_value(kTokenHeader), options.token);
    if (req.has_param("token")) return same(req.get_param_value("token"), options.token);
    return false;
  }

  void routes() {
    auto& h = http;
    h.new_task_queue = [] { return new httplib::ThreadPool(32); };  // long polls hold a thread each
    h.set_payload_max_length(options.max_body);
    // Short: an idle keep-alive connection holds a worker, and Ctrl-C waits for it.
    h.set_keep_alive_timeout(2);
    h.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (req.path.rfind("/api/", 0) != 0) return httplib::Server::HandlerResponse::Unhandled;
      if (authorised(req)) return httplib::Server::HandlerResponse::Unhandled;
      send_error(res, 403, "this studio needs its session token: open the URL it printed (with ?token=...)");
      return httplib::Server::HandlerResponse::Handled;
    });
    h.set_error_handler(httplib::Server::HandlerWithResponse([this](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
      std::string m = res.status == 413 ? "the request body is larger than " + std::to_string(options.max_body) + " bytes"
                    : res.status == 404 ? "not found"
                    : "HTTP " + std::to_string(res.status);
      send_error(res, res.status, m);
      return httplib::Server::HandlerResponse::Handled;
    }));
    h.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
      try {
        if (ep) std::rethrow_exception(ep);
      } catch (const std::exception& e) {
        send_error(res, 500, e.what());
        return;
      }
      send_error(res, 500, "unknown failure");
    });

    Studio& s = studio;
    h.Get("/api/state", [&s](const httplib::Request& req, httplib::Response& res) {
      answer(res, [&] {
        if (!req.has_param("since")) return s.state();
        const auto v = req.get_param_value("since");
        if (v.empty() || v.find_first_not_of("0123456789") != std::string::npos || v.size() > 18)
          throw ApiError(400, "since must be a state version (a whole number)");
        return s.wait_state(std::stoull(v), kLongPoll);
      });
    });
    auto post = [&h](const char* path, std::function<json(const json&)> f) {
      h.Post(path, [f](const httplib::Request& req, httplib::Response& res) {
        answer(res, [&] { return f(parse_body(req)); });
      });
    };
    post("/api/run", [&s](const json& b) { return s.start_run(b); });
    post("/api/rate", [&s](const json& b) { return s.rate(b); });
    post("/api/sample", [&s](const json& b) { return s.add_sample(b); });
    post("/api/sample/remove", [&s](const json& b) { return s.remove_sample(b); });
    post("/api/retrain", [&s](const json&) { return s.retrain(); });
    post("/api/next", [&s](const json&) { return s.next(); });
    post("/api/satisfied", [&s](const json& b) { return s.satisfied(b); });
    post("/api/abort", [&s](const json&) { return s.abort(); });
    post("/api/rig", [&s](const json& b) { return s.choose_rig(b); });
    post("/api/bank/delete", [&s](const json& b) { return s.bank_delete(b); });
    post("/api/manual", [&s](const json& b) { return s.manual_save(b); });
    post("/api/manual/delete", [&s](const json& b) { return s.manual_delete(b); });
    post("/api/manual/export", [&s](const json& b) { return s.manual_export(b); });
    post("/api/preview", [&s](const json& b) { return s.preview(b); });
    h.Get("/api/bank", [&s](const httplib::Request&, httplib::Response& res) { answer(res, [&] { return s.bank(); }); });
    h.Get("/api/stats", [&s](const httplib::Request&, httplib::Response& res) { answer(res, [&] { return s.stats(); }); });
    h.Get("/api/manual", [&s](const httplib::Request&, httplib::Response& res) { answer(res, [&] { return s.manual(); }); });
    h.Get("/api/rig.glb", [&s](const httplib::Request&, httplib::Response& res) {
      answer_bytes(res, "model/gltf-binary", nullptr, [&] { return s.rig_glb(); });
    });
    h.Get("/api/bank/file", [&s](const httplib::Request&, httplib::Response& res) {
      answer_bytes(res, "application/octet-stream", "mien.mienbank", [&] { return s.bank_file(); });
    });
    // Unknown API paths: a JSON 404 (static files never shadow /api/).
    h.Get("/api/.*", [](const httplib::Request& req, httplib::Response& res) { send_error(res, 404, "no API " + req.path); });
    h.Post("/api/.*", [](const httplib::Request& req, httplib::Response& res) { send_error(res, 404, "no API " + req.path); });

    // Static files. cpp-httplib refuses paths with ".." segments and serves index.html for "/".
    const auto root = options.web_root.empty() ? default_web_root() : options.web_root;
    if (!std::filesystem::exists(root / "index.html"))
      throw std::runtime_error(root.string() + ": no index.html (the studio's web root; build target mien_studio_web)");
    const auto vendor = std::filesystem::exists(root / "vendor") ? root / "vendor" : default_web_root() / "vendor";
    if (!std::filesystem::exists(vendor / "three" / "three.module.js"))
      throw std::runtime_error(vendor.string() + ": three.js is missing (npm ci, then build target mien_studio_web)");
    h.set_file_extension_and_mimetype_mapping("js", "text/javascript");
    h.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
    if (!h.set_mount_point("/vendor", vendor.string()) || !h.set_mount_point("/", root.string()))
      throw std::runtime_error(root.string() + ": cannot serve the web root");
  }
};

Server::Server(Studio& studio, ServerOptions options) : impl_(std::make_unique<Impl>(studio, std::move(options))) {
  if (impl_->options.token.empty()) impl_->options.token = random_token();
  impl_->routes();
  if (impl_->options.port == 0) {
    impl_->port = impl_->http.bind_to_any_port("127.0.0.1");
  } else {
    impl_->port = impl_->http.bind_to_port("127.0.0.1", impl_->options.port) ? impl_->options.port : -1;
  }
  if (impl_->port <= 0)
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(impl_->options.port) +
                             " (in use? try --port 0 for any free port)");
  impl_->url = "http://127.0.0.1:" + std::to_string(impl_->port) + "/?token=" + impl_->options.token;
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->port; }
const std::string& Server::token() const { return impl_->options.token; }
std::string Server::url() const { return impl_->url; }
void Server::run() { impl_->http.listen_after_bind(); }
bool Server::running() const { return impl_->http.is_running(); }
void Server::stop() { impl_->http.stop(); }

}  // namespace mien::studio
