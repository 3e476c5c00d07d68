// server_test.cpp — the studio's HTTP server under a hostile client: foreign Host headers
// refused (DNS rebinding), idle and trickling connections and many long polls never
// keeping a request with the token from its answer, the per-client connection cap, the
// header timeout, and kept-alive and pipelined requests still served.
#include <gtest/gtest.h>
#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "mien/studio/server.hpp"
#include "mien/studio/studio.hpp"
#include "../evolver/test_util.hpp"

namespace {

using nlohmann::json;
using mien::evolver::test::TempDir;
using namespace std::chrono_literals;

// Far beyond any client timeout below: a server that let a worker wait on an idle
// connection or a long poll would keep the request under test from its answer.
constexpr auto kForever = std::chrono::milliseconds(600'000);
// How long a test client waits for an answer before it counts as not answered.
constexpr time_t kClientWaitS = 10;

mien::studio::ServerOptions hostile_options() {
  mien::studio::ServerOptions o;
  o.port = 0;
  o.header_timeout = kForever;
  o.io_timeout = kForever;
  o.long_poll = kForever;
  o.api_threads = 2;
  o.public_threads = 2;
  return o;
}

// A studio and its server on a free port, serving on a thread.
class HostileRunning {
 public:
  HostileRunning(const TempDir& dir, mien::studio::ServerOptions sv) {
    mien::studio::StudioOptions so;
    so.project = dir / "p.db";
    so.bank = dir / "p.mienbank";
    studio_ = std::make_unique<mien::studio::Studio>(so);
    server_ = std::make_unique<mien::studio::Server>(*studio_, sv);
    thread_ = std::thread([this] { server_->run(); });
    while (!server_->running()) std::this_thread::sleep_for(1ms);
  }
  ~HostileRunning() {
    studio_->shutdown();
    server_->stop();
    thread_.join();
  }
  int port() const { return server_->port(); }
  const std::string& token() const { return server_->token(); }
  std::string host() const { return "127.0.0.1:" + std::to_string(port()); }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port());
    c.set_connection_timeout(kClientWaitS, 0);
    c.set_read_timeout(kClientWaitS, 0);
    return c;
  }
  httplib::Headers with_token(httplib::Headers h = {}) const {
    h.emplace("X-Mien-Token", token());
    return h;
  }

 private:
  std::unique_ptr<mien::studio::Studio> studio_;
  std::unique_ptr<mien::studio::Server> server_;
  std::thread thread_;
};

// A raw TCP connection to the server, closed with the object.
class Socket {
 public:
  explicit Socket(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = fd_ >= 0 && ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  bool connected() const { return connected_; }
  bool send(const std::string& s) const {
    return ::send(fd_, s.data(), s.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(s.size());
  }
  // Everything until the server closes, or until nothing came for kClientWaitS.
  std::string read_to_end() const {
    std::string out;
    char buf[4096];
    pollfd p{fd_, POLLIN, 0};
    while (::poll(&p, 1, kClientWaitS * 1000) > 0) {
      const auto n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  // One answer (headers and Content-Length bytes of body), or what came before a stall.
  std::string read_answer() {
    char buf[4096];
    pollfd p{fd_, POLLIN, 0};
    for (;;) {
      const auto end = pending_.find("\r\n\r\n");
      if (end != std::string::npos) {
        const auto cl = pending_.find("Content-Length: ");
        const std::size_t len = cl < end ? std::stoul(pending_.substr(cl + 16)) : 0;
        if (pending_.size() >= end + 4 + len) {
          std::string a = pending_.substr(0, end + 4 + len);
          pending_.erase(0, end + 4 + len);
          return a;
        }
      }
      if (::poll(&p, 1, kClientWaitS * 1000) <= 0) return pending_;
      const auto n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) return pending_;
      pending_.append(buf, static_cast<std::size_t>(n));
    }
  }
  // The server has closed this connection (or sent something unasked).
  bool readable_now() const {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, 0) > 0;
  }

 private:
  int fd_;
  bool connected_ = false;
  std::string pending_;
};

int status_of(const std::string& answer) {
  if (answer.rfind("HTTP/1.1 ", 0) != 0 || answer.size() < 12) return 0;
  return std::stoi(answer.substr(9, 3));
}

json body_of(const std::string& answer) {
  const auto end = answer.find("\r\n\r\n");
  return end == std::string::npos ? json() : json::parse(answer.substr(end + 4), nullptr, false);
}

TEST(StudioServer, AForeignHostIsRefusedAndTheLoopbackNamesAreServed) {
  TempDir dir;
  HostileRunning s(dir, hostile_options());
  auto c = s.client();
  const std::string port = std::to_string(s.port());
  const std::vector<std::string> foreign = {"evil.example", "evil.example:" + port, "localhost:1", "127.0.0.1",
                                            "127.0.0.1.evil.example:" + port, "localhost.:" + port};
  for (const auto& host : foreign) {
    auto api = c.Get("/api/state", s.with_token({{"Host", host}}));
    ASSERT_TRUE(api) << host;
    EXPECT_EQ(api->status, 421) << host;
    const auto j = json::parse(api->body, nullptr, false);
    ASSERT_TRUE(j.contains("error")) << api->body;
    EXPECT_NE(j["error"].get<std::string>().find("Host"), std::string::npos) << api->body;
    auto page = c.Get("/", {{"Host", host}});
    ASSERT_TRUE(page) << host;
    EXPECT_EQ(page->status, 421) << host;
  }
  // A refused action does nothing.
  const json run = {{"emotion", "anger"}, {"population", 30}, {"genes", 3}, {"max_generations", 4}};
  auto post = c.Post("/api/run", s.with_token({{"Host", "evil.example"}}), run.dump(), "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 421);
  auto st = c.Get("/api/state", s.with_token());
  ASSERT_TRUE(st);
  EXPECT_TRUE(json::parse(st->body)["run"].is_null());
  // No Host at all (HTTP/1.0) is refused too.
  Socket raw(s.port());
  ASSERT_TRUE(raw.send("GET / HTTP/1.0\r\n\r\n"));
  EXPECT_EQ(status_of(raw.read_to_end()), 421);

  const std::vector<std::string> ours = {"localhost:" + port, "LocalHost:" + port, "127.0.0.1:" + port,
                                         "[::1]:" + port};
  for (const auto& host : ours) {
    auto api = c.Get("/api/state", s.with_token({{"Host", host}}));
    ASSERT_TRUE(api) << host;
    EXPECT_EQ(api->status, 200) << host;
    auto page = c.Get("/", {{"Host", host}});
    ASSERT_TRUE(page) << host;
    EXPECT_EQ(page->status, 200) << host;
  }
}

TEST(StudioServer, IdleAndTricklingConnectionsBeyondThePoolDoNotDelayARequest) {
  TempDir dir;
  HostileRunning s(dir, hostile_options());  // 2 + 2 workers, headers may take 10 minutes
  std::vector<std::unique_ptr<Socket>> idle;
  for (int i = 0; i < 40; ++i) {
    idle.push_back(std::make_unique<Socket>(s.port()));
    ASSERT_TRUE(idle.back()->connected());
    if (i % 2) {
      ASSERT_TRUE(idle.back()->send("GET / HTTP/1.1\r\nHost: " + s.host() + "\r\n"));  // never ends
    }
  }
  auto c = s.client();
  auto api = c.Get("/api/state", s.with_token());
  ASSERT_TRUE(api) << "a request with the token got no answer behind 40 idle connections";
  EXPECT_EQ(api->status, 200);
  EXPECT_TRUE(json::parse(api->body, nullptr, false).contains("version"));
  auto page = c.Get("/");  // and the page itself (no token) is served as well
  ASSERT_TRUE(page) << "the page got no answer behind 40 idle connections";
  EXPECT_EQ(page->status, 200);
  for (const auto& i : idle) {
    EXPECT_FALSE(i->readable_now());  // still open, still waited for
  }
}

TEST(StudioServer, ManyLongPollsDoNotDelayARequestAndAllFollowTheChange) {
  TempDir dir;
  HostileRunning s(dir, hostile_options());  // long polls may wait 10 minutes
  auto c = s.client();
  auto first = c.Get("/api/state", s.with_token());
  ASSERT_TRUE(first);
  const auto v = json::parse(first->body)["version"].get<std::uint64_t>();
  std::vector<std::unique_ptr<Socket>> polls;
  for (int i = 0; i < 40; ++i) {
    polls.push_back(std::make_unique<Socket>(s.port()));
    ASSERT_TRUE(polls.back()->connected());
    ASSERT_TRUE(polls.back()->send("GET /api/state?since=" + std::to_string(v) + " HTTP/1.1\r\nHost: " + s.host() +
                                   "\r\nX-Mien-Token: " + s.token() + "\r\n\r\n"));
  }
  auto api = c.Get("/api/stats", s.with_token());
  ASSERT_TRUE(api) << "a request with the token got no answer behind 40 long polls";
  EXPECT_EQ(api->status, 200);
  for (const auto& p : polls) {
    EXPECT_FALSE(p->readable_now());  // nothing new yet: they wait
  }
  // A change answers every one of them with the new state.
  const json run = {{"emotion", "anger"}, {"population", 30}, {"genes", 3}, {"max_generations", 4}, {"seed", 7}};
  auto started = c.Post("/api/run", s.with_token(), run.dump(), "application/json");
  ASSERT_TRUE(started);
  ASSERT_EQ(started->status, 200) << started->body;
  for (const auto& p : polls) {
    const auto a = p->read_answer();
    ASSERT_EQ(status_of(a), 200) << a.substr(0, 200);
    EXPECT_GT(body_of(a)["version"].get<std::uint64_t>(), v);
  }
}

TEST(StudioServer, TheConnectionCapRefusesTheExtraConnections) {
  TempDir dir;
  auto o = hostile_options();
  o.max_connections_per_client = 4;
  HostileRunning s(dir, o);
  std::vector<std::unique_ptr<Socket>> held;
  for (int i = 0; i < 4; ++i) {
    held.push_back(std::make_unique<Socket>(s.port()));
    ASSERT_TRUE(held.back()->connected());
  }
  Socket extra(s.port());
  const auto refused = extra.read_to_end();
  EXPECT_EQ(status_of(refused), 503) << refused;
  EXPECT_NE(body_of(refused)["error"].get<std::string>().find("too many connections"), std::string::npos);
  auto c = s.client();
  auto r = c.Get("/api/state", s.with_token());
  EXPECT_TRUE(!r || r->status == 503);  // refused (or closed before its answer), never served
  for (const auto& h : held) {
    EXPECT_FALSE(h->readable_now());  // the four are kept
  }

  // A held connection still works, and once one closes a new one is let in.
  ASSERT_TRUE(held[0]->send("GET /api/state HTTP/1.1\r\nHost: " + s.host() + "\r\nX-Mien-Token: " + s.token() +
                            "\r\n\r\n"));
  EXPECT_EQ(status_of(held[0]->read_answer()), 200);
  held.pop_back();
  int status = 0;
  for (int i = 0; i < 500 && status != 200; ++i) {  // the server sees the close soon
    auto again = c.Get("/api/state", s.with_token());
    status = again ? again->status : 0;
    if (status != 200) std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(status, 200);
}

TEST(StudioServer, HeadersThatDoNotArriveInTimeAreRefusedAndIdleConnectionsClosed) {
  TempDir dir;
  auto o = hostile_options();
  o.header_timeout = 300ms;
  HostileRunning s(dir, o);
  Socket trickle(s.port());
  ASSERT_TRUE(trickle.send("GET / HTTP/1.1\r\nHost: " + s.host() + "\r\n"));
  const auto a = trickle.read_to_end();  // (kClientWaitS is far above the 300 ms)
  EXPECT_EQ(status_of(a), 408) << a;
  Socket idle(s.port());
  EXPECT_EQ(idle.read_to_end(), "");  // closed without a word
}

// Issue 27 item 4: request bodies dripping a byte at a time used to hold a worker each
// for as long as they dripped, so four of them stalled every page without the token.
// Bodies are read by the triage like headers: more slow bodies than workers (with and
// without the token) keep neither the page, a participant's study.json nor the API from
// their answers, a body sent in pieces still reaches its route whole, and a body that does
// not arrive within the header timeout is refused (408) and its connection closed.
TEST(StudioServer, SlowRequestBodiesBeyondThePoolDoNotDelayARequestAndAreRefusedAtTheDeadline) {
  TempDir dir;
  {
    HostileRunning s(dir, hostile_options());  // 2 + 2 workers, a request may take 10 minutes
    const std::string key(32, 'a');
    std::vector<std::unique_ptr<Socket>> slow;
    for (int i = 0; i < 12; ++i) {
      slow.push_back(std::make_unique<Socket>(s.port()));
      ASSERT_TRUE(slow.back()->connected());
      const std::string target = i % 3 == 0 ? "/api/rate" : "/take/" + key + "/answer";
      const std::string token = i % 3 == 0 ? "X-Mien-Token: " + s.token() + "\r\n" : "";
      ASSERT_TRUE(slow.back()->send("POST " + target + " HTTP/1.1\r\nHost: " + s.host() + "\r\n" + token +
                                    "Content-Type: application/json\r\nContent-Length: 100000\r\n\r\n{"));
    }
    for (const auto& c : slow) ASSERT_TRUE(c->send(" "));  // a drip more
    auto c = s.client();
    auto page = c.Get("/");
    ASSERT_TRUE(page) << "the page got no answer behind 12 slow request bodies";
    EXPECT_EQ(page->status, 200);
    auto study = c.Get("/take/" + key + "/study.json");
    ASSERT_TRUE(study) << "a participant's study.json got no answer behind 12 slow request bodies";
    EXPECT_EQ(study->status, 404) << study->body;  // no study has this key
    EXPECT_TRUE(json::parse(study->body, nullptr, false).contains("error")) << study->body;
    auto api = c.Get("/api/state", s.with_token());
    ASSERT_TRUE(api) << "a request with the token got no answer behind 12 slow request bodies";
    EXPECT_EQ(api->status, 200);
    // A body that comes in pieces reaches its route whole.
    Socket pieces(s.port());
    const json run = {{"emotion", "anger"}, {"population", 30}, {"genes", 3}, {"max_generations", 4}, {"seed", 7}};
    const std::string body = run.dump();
    ASSERT_TRUE(pieces.send("POST /api/run HTTP/1.1\r\nHost: " + s.host() + "\r\nX-Mien-Token: " + s.token() +
                            "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                            "\r\n\r\n" + body.substr(0, 10)));
    ASSERT_TRUE(pieces.send(body.substr(10)));
    const auto started = pieces.read_answer();
    EXPECT_EQ(status_of(started), 200) << started.substr(0, 300);
    for (const auto& c : slow) EXPECT_FALSE(c->readable_now());  // still open, still waited for
  }
  auto o = hostile_options();
  o.header_timeout = 300ms;
  HostileRunning s(dir, o);
  Socket drip(s.port());
  ASSERT_TRUE(drip.send("POST /take/" + std::string(32, 'b') + "/answer HTTP/1.1\r\nHost: " + s.host() +
                        "\r\nContent-Type: application/json\r\nContent-Length: 100000\r\n\r\n{"));
  const auto a = drip.read_to_end();  // (kClientWaitS is far above the 300 ms)
  EXPECT_EQ(status_of(a), 408) << a;
  EXPECT_NE(body_of(a)["error"].get<std::string>().find("the request's body did not arrive within 300 ms"),
            std::string::npos) << a;
}

// What the triage refuses of a request before any of its body is read: two Host headers
// (issue 27 item 15: the valid one first used to be answered 200), a body without a length,
// a length that is not a number, and a body longer than the limit; each in one line.
TEST(StudioServer, TwoHostHeadersAndBodiesItCannotBoundAreRefusedBeforeTheBody) {
  TempDir dir;
  HostileRunning s(dir, hostile_options());
  struct Case {
    std::string headers;
    int status;
    std::string says;
  };
  const std::string host = "Host: " + s.host() + "\r\n";
  const std::vector<Case> cases = {
      {host + "Host: evil.example\r\n", 400, "2 Host headers"},
      {host + host, 400, "2 Host headers"},
      {host + "Transfer-Encoding: chunked\r\n", 411, "Content-Length"},
      {host + "Content-Length: 12abc\r\n", 400, "Content-Length"},
      {host + "Content-Length: 5\r\nContent-Length: 6\r\n", 400, "Content-Length"},
      {host + "Content-Length: 2000000\r\n", 413, "larger than 1048576 bytes"},
  };
  for (const auto& k : cases) {
    Socket c(s.port());
    ASSERT_TRUE(c.send("POST /api/rate HTTP/1.1\r\nX-Mien-Token: " + s.token() + "\r\n" + k.headers + "\r\n"));
    const auto a = c.read_to_end();
    EXPECT_EQ(status_of(a), k.status) << k.headers << a;
    const auto e = body_of(a)["error"].get<std::string>();
    EXPECT_NE(e.find(k.says), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

TEST(StudioServer, KeptAliveAndPipelinedRequestsAreAllAnswered) {
  TempDir dir;
  HostileRunning s(dir, hostile_options());
  Socket k(s.port());
  const std::string get = "GET /api/state HTTP/1.1\r\nHost: " + s.host() + "\r\nX-Mien-Token: " + s.token() + "\r\n\r\n";
  ASSERT_TRUE(k.send(get));
  EXPECT_EQ(status_of(k.read_answer()), 200);
  ASSERT_TRUE(k.send(get + "GET / HTTP/1.1\r\nHost: " + s.host() + "\r\n\r\n" + get));
  EXPECT_EQ(status_of(k.read_answer()), 200);
  EXPECT_EQ(status_of(k.read_answer()), 200);
  const auto last = k.read_answer();
  EXPECT_EQ(status_of(last), 200);
  EXPECT_TRUE(body_of(last).contains("version"));
  // An error answer closes the connection (a refused body may still be unread).
  ASSERT_TRUE(k.send("GET /api/state HTTP/1.1\r\nHost: " + s.host() + "\r\n\r\n"));
  const auto denied = k.read_to_end();
  EXPECT_EQ(status_of(denied), 403);
}

// cpp-httplib's default socket options set SO_REUSEPORT, with which a second studio bound
// the same port and took part of its connections: now a second bind is refused in one line,
// while a studio restarted on its port (its connections in TIME_WAIT) binds it again.
TEST(StudioServer, ASecondServerOnTheSamePortIsRefusedAndARestartedOneGetsThePortBack) {
  TempDir a, b;
  mien::studio::StudioOptions so;
  so.project = b / "p.db";
  so.bank = b / "p.mienbank";
  mien::studio::Studio other(so);
  int port = 0;
  {
    HostileRunning first(a, hostile_options());
    port = first.port();
    auto sv = hostile_options();
    sv.port = port;
    try {
      mien::studio::Server second(other, sv);
      ADD_FAILURE() << "two servers bound 127.0.0.1:" << port;
    } catch (const std::runtime_error& e) {
      const std::string why = e.what();
      EXPECT_EQ(why, "cannot listen on 127.0.0.1:" + std::to_string(port) +
                         ": the port is in use (another studio? --port 0 takes any free port)");
    }
    // Every connection still reaches the first one.
    for (int i = 0; i < 8; ++i) {
      auto c = first.client();
      const auto r = c.Get("/api/state", first.with_token());
      ASSERT_TRUE(r);
      EXPECT_EQ(r->status, 200);
    }
  }
  auto sv = hostile_options();
  sv.port = port;
  EXPECT_NO_THROW(mien::studio::Server again(other, sv)) << "the port is free again once the first stops";
}

}  // namespace
