// server_routes.cpp — the studio's route table (see server_routes.hpp): the token check,
// the API, the participant's pages and the static files, each answered in JSON (errors
// as {"error": "..."}). Connections reach these through server.cpp's triage.
#include "server_routes.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mien/bank/writer.hpp"
#include "mien/evolver/store.hpp"
#include "mien/tools/quoted.hpp"

namespace mien::studio::detail {

using nlohmann::json;

namespace {

// Sets an answer's body as it is, uncompressed. Debian's cpp-httplib (0.11, built with
// Brotli) compresses every text answer with Brotli at its highest quality when the
// browser offers "br", as Chromium does: 2.4 s of CPU for three.js's 1.4 MB core module,
// on every page load. A studio on this machine or its network gains nothing from that.
// cpp-httplib leaves alone a body of known length that a content provider gives.
void set_body(httplib::Response& res, std::string body, const std::string& type) {
  auto shared = std::make_shared<const std::string>(std::move(body));
  res.body.clear();
  res.headers.erase("Content-Type");  // set_content_provider sets it (once)
  res.set_content_provider(shared->size(), type,
                           [shared](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             if (offset < shared->size())
                               sink.write(shared->data() + offset, std::min(length, shared->size() - offset));
                             return true;
                           });
}

void send_json(httplib::Response& res, int status, const json& j) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  set_body(res, j.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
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
    set_body(res, std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()), type);
  } catch (const ApiError& e) {
    send_error(res, e.status, e.what());
  } catch (const std::exception& e) {
    send_error(res, 500, e.what());
  }
}

}  // namespace

void add_routes(httplib::Server& h, Studio& studio, const ServerOptions& options) {
  // Every /api/ request carries the token (header or token=), or is answered 403 before
  // anything runs. (The gate's triage looked at it too, only to choose a pool.)
  h.set_pre_routing_handler([token = options.token](const httplib::Request& req, httplib::Response& res) {
    if (req.path.rfind("/api/", 0) != 0) return httplib::Server::HandlerResponse::Unhandled;
    const bool authorised = req.has_header(kTokenHeader) ? same(req.get_header_value(kTokenHeader), token)
                          : req.has_param("token")       ? same(req.get_param_value("token"), token)
                                                         : false;
    if (authorised) return httplib::Server::HandlerResponse::Unhandled;
    send_error(res, 403, "this studio needs its session token: open the URL it printed (with ?token=...)");
    return httplib::Server::HandlerResponse::Handled;
  });
  h.set_error_handler(httplib::Server::HandlerWithResponse([max_body = options.max_body](const httplib::Request&,
                                                                                        httplib::Response& res) {
    // An error answer ends the connection: a refused request's body may still be unread.
    close_after_answer();
    res.set_header("Connection", "close");
    if (res.has_header("Content-Type")) return httplib::Server::HandlerResponse::Unhandled;  // a route's own answer
    std::string m = res.status == 413 ? "the request body is larger than " + std::to_string(max_body) + " bytes"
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
      return s.wait_state(std::stoull(v), std::chrono::milliseconds(0));  // the gate waited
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
  // Study mode: the designer's side.
  auto study_param = [](const httplib::Request& req) -> std::int64_t {
    const auto v = req.has_param("study") ? req.get_param_value("study") : std::string();
    if (v.empty() || v.size() > 18 || v.find_first_not_of("0123456789") != std::string::npos)
      throw ApiError(400, "study must be a study id (a whole number)");
    return std::stoll(v);
  };
  h.Get("/api/studies", [&s](const httplib::Request&, httplib::Response& res) { answer(res, [&] { return s.studies(); }); });
  post("/api/study", [&s](const json& b) { return s.study_create(b); });
  post("/api/study/participant", [&s](const json& b) { return s.study_participant(b); });
  h.Get("/api/study/report", [&s, study_param](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] { return s.study_report(study_param(req)); });
  });
  h.Get("/api/study/answers.csv", [&s, study_param](const httplib::Request& req, httplib::Response& res) {
    answer_bytes(res, "text/csv", nullptr, [&] {
      const auto a = s.study_answers_csv(study_param(req));  // its name is made of [a-z0-9-] only
      res.set_header("Content-Disposition", "attachment; filename=\"" + a.filename + "\"");
      return std::vector<std::uint8_t>(a.csv.begin(), a.csv.end());
    });
  });
  // ... and the participant's: their link's key instead of the studio token. The page
  // and its libraries, study.json (their order and what they answered) and face.glb,
  // and each answer as it is given.
  h.Get(R"(/take/([0-9a-f]{32}))", [](const httplib::Request& req, httplib::Response& res) {
    res.set_redirect(req.path + "/");
  });
  h.Get(R"(/take/([0-9a-f]{32})/study\.json)", [&s](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] { return s.take_study(req.matches[1]); });
  });
  h.Get(R"(/take/([0-9a-f]{32})/face\.glb)", [&s](const httplib::Request& req, httplib::Response& res) {
    answer_bytes(res, "model/gltf-binary", nullptr, [&] { return s.take_face(req.matches[1]); });
  });
  h.Post(R"(/take/([0-9a-f]{32})/answer)", [&s](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] { return s.take_answer(req.matches[1], parse_body(req)); });
  });
  h.Get(R"(/take/([0-9a-f]{32})/(.*))", [&s](const httplib::Request& req, httplib::Response& res) {
    const std::string path = req.matches[2];
    try {
      const auto text = s.take_file(req.matches[1], path);
      if (!text) return send_error(res, 404, "not found");
      const auto dot = path.rfind('.');
      const std::string ext = path.empty() ? "html" : dot == std::string::npos ? "" : path.substr(dot + 1);
      const char* type = ext == "html" ? "text/html" : ext == "js" ? "text/javascript" : ext == "css" ? "text/css"
                       : ext == "json" ? "application/json" : "text/plain";
      res.set_header("Cache-Control", "no-store");
      set_body(res, *text, type);
    } catch (const ApiError& e) {
      send_error(res, e.status, e.what());
    } catch (const std::exception& e) {
      send_error(res, 500, e.what());
    }
  });

  // Unknown API paths: a JSON 404 (static files never shadow /api/).
  h.Get("/api/.*", [](const httplib::Request& req, httplib::Response& res) { send_error(res, 404, "no API " + mien::quoted(req.path)); });
  h.Post("/api/.*", [](const httplib::Request& req, httplib::Response& res) { send_error(res, 404, "no API " + mien::quoted(req.path)); });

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
  // the file cpp-httplib read, served uncompressed (set_body)
  h.set_file_request_handler([](const httplib::Request&, httplib::Response& res) {
    set_body(res, std::move(res.body), res.get_header_value("Content-Type"));
  });
}

}  // namespace mien::studio::detail
