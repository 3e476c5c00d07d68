// server.cpp — the studio's HTTP server (see server.hpp, docs/studio.md): its connection
// handling; the route table is server_routes.cpp's.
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
#include "mien/studio/server.hpp"

#include <httplib.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string_view>
#include <thread>
#include <vector>

#include "mien/text.hpp"  // trim, iequals
#include "mien/tools/quoted.hpp"
#include "server_routes.hpp"

namespace mien::studio {
namespace detail {

using nlohmann::json;

bool same(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxHeaderBytes = 32 * 1024;  // a request line and headers, at most
constexpr std::chrono::milliseconds kLinger{1000};   // a refused request's body is dropped this long

// Set (close_after_answer) by the error handler on the worker that writes an error
// answer: the connection closes after it.
thread_local bool t_close_after = false;

// One client connection: owned by the gate while its next request's headers arrive or
// while it is a parked long poll, by a worker while a request runs.
struct Conn {
  int fd = -1;
  std::string peer;           // the client's address (the per-client cap's key)
  std::string buf;            // bytes read and not yet consumed by a request
  std::size_t used = 0;       // bytes of buf the running request has consumed
  std::size_t scanned = 0;    // bytes of buf already searched for the headers' end
  std::size_t need = 0;       // once the headers are in: the bytes of buf the whole
                              // request (headers and body) takes; 0 before
  bool draining = false;      // refused: the body it still sends is read and dropped (at
                              // most kLinger), so the refusal is not lost to a reset (a
                              // close with unread bytes sends RST)
  std::size_t drain_left = 0; // the bytes of that body still to come (SIZE_MAX: unknown)
  Clock::time_point deadline;
  int requests = 0;
  std::uint64_t since = 0;    // a parked long poll: the version it waits to pass
};
using ConnPtr = std::unique_ptr<Conn>;

std::string address_of(const sockaddr_storage& a, int* port) {
  char ip[INET6_ADDRSTRLEN] = "";
  if (a.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
    inet_ntop(AF_INET, &v4.sin_addr, ip, sizeof ip);
    if (port) *port = ntohs(v4.sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
    inet_ntop(AF_INET6, &v6.sin6_addr, ip, sizeof ip);
    if (port) *port = ntohs(v6.sin6_port);
  }
  return ip;
}

std::string peer_of(int fd, int* port = nullptr) {
  sockaddr_storage a{};
  socklen_t n = sizeof a;
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&a), &n) != 0) return "?";
  return address_of(a, port);
}

// Waits up to `ms` for `events` on fd; true when they (or a hang-up) came.
bool wait_fd(int fd, short events, int ms) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int r = ::poll(&p, 1, ms);
    if (r < 0 && errno == EINTR) continue;
    return r > 0;
  }
}

// cpp-httplib's view of a connection: the bytes the triage read first, then the socket,
// every wait bounded by the io timeout.
class ConnStream final : public httplib::Stream {
 public:
  ConnStream(Conn& c, int timeout_ms) : c_(c), ms_(timeout_ms) {}
  bool is_readable() const override { return c_.used < c_.buf.size() || wait_fd(c_.fd, POLLIN, ms_); }
  bool is_writable() const override { return wait_fd(c_.fd, POLLOUT, ms_); }
  ssize_t read(char* p, size_t n) override {
    if (c_.used < c_.buf.size()) {
      n = std::min(n, c_.buf.size() - c_.used);
      std::memcpy(p, c_.buf.data() + c_.used, n);
      c_.used += n;
      return static_cast<ssize_t>(n);
    }
    if (!wait_fd(c_.fd, POLLIN, ms_)) return -1;
    return ::recv(c_.fd, p, n, MSG_DONTWAIT);
  }
  ssize_t write(const char* p, size_t n) override {
    if (!wait_fd(c_.fd, POLLOUT, ms_)) return -1;
    return ::send(c_.fd, p, n, MSG_DONTWAIT | MSG_NOSIGNAL);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { ip = peer_of(c_.fd, &port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t n = sizeof a;
    if (getsockname(c_.fd, reinterpret_cast<sockaddr*>(&a), &n) == 0) ip = address_of(a, &port);
  }
  socket_t socket() const override { return c_.fd; }

 private:
  Conn& c_;
  int ms_;
};

// An answer the gate writes itself (never blocking): one JSON line, then the connection
// closes.
void send_refusal(int fd, int status, const char* reason, const std::string& message) {
  const std::string body = json{{"error", message}}.dump(-1, ' ', false, json::error_handler_t::replace);
  const std::string r = "HTTP/1.1 " + std::to_string(status) + " " + reason +
                        "\r\nContent-Type: application/json\r\nCache-Control: no-store\r\n"
                        "Connection: close\r\nContent-Length: " + std::to_string(body.size()) +
                        "\r\n\r\n" + body;
  [[maybe_unused]] const auto n = ::send(fd, r.data(), r.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  ::shutdown(fd, SHUT_WR);
}

std::string percent_decoded(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) && std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

// What the triage needs of a request: its line, Host, where the token may be, and how
// long its body is.
struct Head {
  std::string_view method, path, query;
  std::optional<std::string_view> host, token;
  int hosts = 0;                // Host headers seen (more than one is refused)
  std::size_t body = 0;         // Content-Length
  int lengths = 0;              // Content-Length headers seen
  bool bad_length = false;      // a Content-Length that is not a whole number
  bool chunked = false;         // a Transfer-Encoding (refused: the triage needs the length)
  bool expect_continue = false; // Expect: 100-continue
};

Head parse_head(std::string_view h) {
  Head r;
  std::size_t eol = h.find("\r\n");
  std::string_view line = h.substr(0, eol);
  const auto sp1 = line.find(' ');
  const auto sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 != std::string_view::npos) {
    r.method = line.substr(0, sp1);
    const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
    const auto q = target.find('?');
    r.path = target.substr(0, q);
    if (q != std::string_view::npos) r.query = target.substr(q + 1);
  }
  while (eol != std::string_view::npos) {
    const auto start = eol + 2;
    eol = h.find("\r\n", start);
    const std::string_view l = h.substr(start, eol == std::string_view::npos ? h.npos : eol - start);
    const auto colon = l.find(':');
    if (colon == std::string_view::npos) continue;
    const auto name = trim(l.substr(0, colon));
    const auto value = trim(l.substr(colon + 1));
    if (iequals(name, "Host")) {
      if (!r.hosts++) r.host = value;
    } else if (iequals(name, kTokenHeader) && !r.token) {
      r.token = value;
    } else if (iequals(name, "Content-Length")) {
      std::size_t n = 0;
      const bool digits = !value.empty() && value.size() <= 18 && value.find_first_not_of("0123456789") == value.npos;
      if (digits) n = std::stoull(std::string(value));
      if (!digits || (r.lengths && n != r.body)) r.bad_length = true;
      r.body = n;
      ++r.lengths;
    } else if (iequals(name, "Transfer-Encoding")) {
      r.chunked = true;
    } else if (iequals(name, "Expect") && iequals(value, "100-continue")) {
      r.expect_continue = true;
    }
  }
  return r;
}

// The value of `key` in a query string, if it is there.
std::optional<std::string> query_param(std::string_view query, std::string_view key) {
  while (!query.empty()) {
    const auto amp = query.find('&');
    const auto kv = query.substr(0, amp);
    const auto eq = kv.find('=');
    if (kv.substr(0, eq) == key) return percent_decoded(eq == kv.npos ? std::string_view() : kv.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

class Gate;

// cpp-httplib's server with its per-connection processing replaced by handing the socket
// to the gate, and its request processing opened to the gate's workers.
class HttpCore final : public httplib::Server {
 public:
  // Connections go to a gate from now on (before listening). The references outlive it.
  void use_gate(Studio& studio, const ServerOptions& options, const std::string& token, const int& port);
  bool serve(httplib::Stream& s, bool close, bool& closed) { return process_request(s, close, closed, nullptr); }
  // cpp-httplib 0.11 listens with a backlog of 5: a burst of connections would wait out
  // SYN retries (a second or more) before the accept loop saw them.
  void widen_backlog() { ::listen(svr_sock_, SOMAXCONN); }

 private:
  bool process_and_close_socket(socket_t sock) override;
  std::unique_ptr<Gate> gate_;
};

// The triage, the pools and the long polls (see the top of this file); owned by the HttpCore.
class Gate {
 public:
  Gate(HttpCore& http, Studio& studio, const ServerOptions& o, const std::string& token, const int& port)
      : http_(http), studio_(studio), o_(o), token_(token), port_(port) {}
  ~Gate() { stop(); }

  void start() {
    std::lock_guard lk(mu_);
    if (running_) return;
    running_ = true;
    stopping_ = false;
    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (wake_fd_ < 0) throw std::runtime_error(std::string("studio server: eventfd: ") + std::strerror(errno));
    triage_ = std::thread([this] { triage_loop(); });
    watcher_ = std::thread([this] { watch_loop(); });
    api_.start(std::max(1, o_.api_threads), [this](ConnPtr c) { work(std::move(c)); });
    public_.start(std::max(1, o_.public_threads), [this](ConnPtr c) { work(std::move(c)); });
  }

  // Ends the threads; every connection is closed. A worker finishes its request first.
  void stop() {
    {
      std::lock_guard lk(mu_);
      if (!running_) return;
      stopping_ = true;
    }
    cv_.notify_all();
    wake();
    triage_.join();
    for (auto& c : api_.stop()) close_conn(std::move(c));
    for (auto& c : public_.stop()) close_conn(std::move(c));
    watcher_.join();
    std::vector<ConnPtr> rest;
    {
      std::lock_guard lk(mu_);
      for (auto& c : incoming_) rest.push_back(std::move(c));
      for (auto& c : parked_) rest.push_back(std::move(c));
      incoming_.clear();
      parked_.clear();
      running_ = false;
    }
    for (auto& c : rest) close_conn(std::move(c));
    ::close(wake_fd_);
    wake_fd_ = -1;
  }

  // On the accept thread: counts the connection against its client's cap, or refuses it.
  void admit(int fd) {
    auto c = std::make_unique<Conn>();
    c->fd = fd;
    c->peer = peer_of(fd);
    c->deadline = Clock::now() + o_.header_timeout;
    {
      std::lock_guard lk(mu_);
      if (!stopping_) {
        int& n = per_client_[c->peer];
        if (n < o_.max_connections_per_client) {
          ++n;
          incoming_.push_back(std::move(c));
        }
      }
    }
    if (!c) return wake();
    send_refusal(fd, 503, "Service Unavailable",
                 "too many connections from " + c->peer + " (this studio allows " +
                     std::to_string(o_.max_connections_per_client) + " per client at a time)");
    ::close(fd);
  }

 private:
  // A fixed set of workers over one queue of connections whose request is complete.
  class Pool {
   public:
    void start(int n, std::function<void(ConnPtr)> f) {
      stop_ = false;
      for (int i = 0; i < n; ++i) threads_.emplace_back([this, f] {
        for (;;) {
          ConnPtr c;
          {
            std::unique_lock lk(mu_);
            cv_.wait(lk, [&] { return stop_ || !queue_.empty(); });
            if (stop_) return;
            c = std::move(queue_.front());
            queue_.pop_front();
          }
          f(std::move(c));
        }
      });
    }
    // False (and `c` untouched) once stopping.
    bool push(ConnPtr& c) {
      {
        std::lock_guard lk(mu_);
        if (stop_) return false;
        queue_.push_back(std::move(c));
      }
      cv_.notify_one();
      return true;
    }
    std::deque<ConnPtr> stop() {
      {
        std::lock_guard lk(mu_);
        stop_ = true;
      }
      cv_.notify_all();
      for (auto& t : threads_) t.join();
      threads_.clear();
      std::lock_guard lk(mu_);
      return std::move(queue_);
    }

   private:
    std::mutex mu_;
    std::condition_variable cv_;
    std::deque<ConnPtr> queue_;
    std::vector<std::thread> threads_;
    bool stop_ = false;
  };

  void wake() {
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto n = ::write(wake_fd_, &one, sizeof one);
  }

  void close_conn(ConnPtr c) {
    ::close(c->fd);
    std::lock_guard lk(mu_);
    auto it = per_client_.find(c->peer);
    if (it != per_client_.end() && --it->second <= 0) per_client_.erase(it);
  }

  void refuse(ConnPtr c, int status, const char* reason, const std::string& message) {
    send_refusal(c->fd, status, reason, message);
    close_conn(std::move(c));
  }

  void to_pool(Pool& p, ConnPtr c) {
    if (!p.push(c)) close_conn(std::move(c));
  }

  // The end of the headers in c's buffer (npos while they are incomplete).
  static std::size_t head_end(Conn& c) {
    const std::size_t from = c.scanned > 3 ? c.scanned - 3 : 0;
    const auto e = c.buf.find("\r\n\r\n", from);
    c.scanned = c.buf.size();
    return e;
  }

  bool host_ok(std::string_view host) const {
    const std::string p = ":" + std::to_string(port_);
    for (const char* name : {"localhost", "127.0.0.1", "[::1]"}) {
      if (iequals(host, std::string(name) + p)) return true;
      if (port_ == 80 && iequals(host, name)) return true;
    }
    return false;
  }

  // On the triage thread: what came of c's request so far. Its headers, then its body
  // (Content-Length bytes) are read here, under one deadline, so that no worker waits on a
  // slow client; once the whole request is in it is refused, parked or queued. Gives c
  // back while more is to be read.
  ConnPtr advance(ConnPtr c) {
    if (!c->need) {
      const auto e = head_end(*c);
      if (e == std::string::npos) {
        if (c->buf.size() <= kMaxHeaderBytes) return c;
        refuse(std::move(c), 431, "Request Header Fields Too Large",
               "the request's headers are larger than " + std::to_string(kMaxHeaderBytes) + " bytes");
        return nullptr;
      }
      const Head h = parse_head(std::string_view(c->buf).substr(0, e + 4));
      // A refusal from here on: the client may still be sending its body.
      const auto refuse_draining = [&](int status, const char* reason, const std::string& message) -> ConnPtr {
        const std::size_t have = c->buf.size() - (e + 4);
        const std::size_t left = h.chunked || h.bad_length ? SIZE_MAX : h.body > have ? h.body - have : 0;
        if (left == 0) {
          refuse(std::move(c), status, reason, message);
          return nullptr;
        }
        send_refusal(c->fd, status, reason, message);
        c->draining = true;
        c->drain_left = left;
        c->deadline = std::min(c->deadline, Clock::now() + kLinger);
        c->buf.clear();
        c->buf.shrink_to_fit();
        return std::move(c);
      };
      if (h.hosts > 1) {
        return refuse_draining(400, "Bad Request",
               "a request with " + std::to_string(h.hosts) + " Host headers refused: one is allowed");
      }
      if (!h.host || !host_ok(*h.host)) {
        return refuse_draining(421, "Misdirected Request",
               (h.host ? "Host " + mien::quoted(*h.host, 100) : std::string("a request without a Host header")) +
                   " refused: this studio answers only localhost, 127.0.0.1 or [::1] on port " +
                   std::to_string(port_));
      }
      if (h.chunked) {
        return refuse_draining(411, "Length Required",
               "a request body without Content-Length (Transfer-Encoding) refused: send its length");
      }
      if (h.bad_length) {
        return refuse_draining(400, "Bad Request", "a request whose Content-Length is not one whole number refused");
      }
      if (h.body > o_.max_body) {
        return refuse_draining(413, "Payload Too Large",
               "the request body is larger than " + std::to_string(o_.max_body) + " bytes");
      }
      c->need = e + 4 + h.body;
      if (c->buf.size() < c->need && h.expect_continue) {
        static constexpr char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
        [[maybe_unused]] const auto n = ::send(c->fd, kContinue, sizeof kContinue - 1, MSG_DONTWAIT | MSG_NOSIGNAL);
      }
    }
    if (c->buf.size() < c->need) return c;
    route(std::move(c));
    return nullptr;
  }

  // On the triage thread: c's whole request is in; park or queue it.
  void route(ConnPtr c) {
    const Head h = parse_head(std::string_view(c->buf).substr(0, c->need));
    bool authorised = h.token && same(std::string(*h.token), token_);
    if (!authorised && h.path.substr(0, 5) == "/api/")
      if (auto t = query_param(h.query, "token")) authorised = same(*t, token_);
    if (!authorised) return to_pool(public_, std::move(c));
    if (h.method == "GET" && h.path == "/api/state") {
      const auto v = query_param(h.query, "since");
      if (v && !v->empty() && v->size() <= 18 && v->find_first_not_of("0123456789") == std::string::npos) {
        c->since = std::stoull(*v);
        c->deadline = Clock::now() + o_.long_poll;
        {
          std::lock_guard lk(mu_);
          if (c->since >= known_version_ && !stopping_) {
            parked_.push_back(std::move(c));
          }
        }
        if (!c) return cv_.notify_all();
      }
    }
    to_pool(api_, std::move(c));
  }

  void triage_loop() {
    std::vector<ConnPtr> reading;
    std::vector<pollfd> fds;
    std::vector<char> chunk(64 * 1024);
    for (;;) {
      std::vector<ConnPtr> fresh;
      {
        std::lock_guard lk(mu_);
        if (stopping_) break;
        fresh.swap(incoming_);
      }
      for (auto& c : fresh) {  // a kept-alive connection may hold its next request already
        if (auto more = advance(std::move(c))) reading.push_back(std::move(more));
      }
      fds.assign(1, pollfd{wake_fd_, POLLIN, 0});
      auto next = Clock::time_point::max();
      for (const auto& c : reading) {
        fds.push_back(pollfd{c->fd, POLLIN, 0});
        next = std::min(next, c->deadline);
      }
      int ms = -1;
      if (next != Clock::time_point::max()) {
        const auto d = std::chrono::ceil<std::chrono::milliseconds>(next - Clock::now()).count();
        ms = static_cast<int>(std::clamp<long long>(d, 0, 60'000));
      }
      if (::poll(fds.data(), fds.size(), ms) < 0 && errno != EINTR) break;
      if (fds[0].revents) {
        std::uint64_t n;
        [[maybe_unused]] const auto r = ::read(wake_fd_, &n, sizeof n);
      }
      const auto now = Clock::now();
      std::vector<ConnPtr> still;
      for (std::size_t i = 0; i < reading.size(); ++i) {
        ConnPtr c = std::move(reading[i]);
        if (fds[i + 1].revents) {
          const auto n = ::recv(c->fd, chunk.data(), chunk.size(), MSG_DONTWAIT);
          if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
            close_conn(std::move(c));
            continue;
          }
          if (n > 0 && c->draining && c->drain_left != SIZE_MAX) {
            c->drain_left -= std::min(c->drain_left, static_cast<std::size_t>(n));
          } else if (n > 0 && !c->draining) {
            c->buf.append(chunk.data(), static_cast<std::size_t>(n));
            c = advance(std::move(c));
            if (!c) continue;
          }
        }
        if (c->draining) {
          if (c->drain_left == 0 || c->deadline <= now) close_conn(std::move(c));
          else still.push_back(std::move(c));
          continue;
        }
        if (c->deadline <= now) {
          if (c->buf.find_first_not_of("\r\n") == std::string::npos) close_conn(std::move(c));  // idle
          else {
            // the message first: the connection is moved into refuse() (arguments are
            // evaluated in no fixed order)
            std::string why = std::string(c->need ? "the request's body" : "the request's headers") +
                              " did not arrive within " + std::to_string(o_.header_timeout.count()) +
                              " ms (headers and body share that limit)";
            refuse(std::move(c), 408, "Request Timeout", std::move(why));
          }
          continue;
        }
        still.push_back(std::move(c));
      }
      reading.swap(still);
    }
    for (auto& c : reading) close_conn(std::move(c));
  }

  // Answers the parked long polls: those whose version has passed, those whose time is
  // up, and all of them once the studio shuts down. One thread waits on the studio for
  // all of them.
  void watch_loop() {
    std::unique_lock lk(mu_);
    for (;;) {
      cv_.wait(lk, [&] { return stopping_ || !parked_.empty(); });
      if (stopping_) return;
      std::uint64_t base = known_version_;
      auto next = Clock::time_point::max();
      for (const auto& c : parked_) {
        base = std::min(base, c->since);
        next = std::min(next, c->deadline);
      }
      lk.unlock();
      const auto wait = std::max(std::chrono::milliseconds(0),
                                 std::chrono::ceil<std::chrono::milliseconds>(next - Clock::now()));
      std::uint64_t v = 0;
      bool failed = false;
      try {
        v = studio_.wait_state(base, wait).value("version", std::uint64_t{0});
      } catch (const std::exception&) {
        failed = true;  // the workers answer with the error
      }
      lk.lock();
      known_version_ = std::max(known_version_, v);
      const auto now = Clock::now() + std::chrono::milliseconds(5);
      const bool moved = v > base;
      bool due = false;
      for (const auto& c : parked_) due = due || c->deadline <= now;
      // Neither moved nor due: the studio is shutting down, so every poll is answered.
      const bool all = failed || (!moved && !due);
      std::vector<ConnPtr> ready, waiting;
      for (auto& c : parked_) {
        if (all || c->since < v || c->deadline <= now) ready.push_back(std::move(c));
        else waiting.push_back(std::move(c));
      }
      parked_.swap(waiting);
      lk.unlock();
      for (auto& c : ready) to_pool(api_, std::move(c));
      lk.lock();
    }
  }

  // On a worker: runs the request whose headers the triage read, then hands a kept-alive
  // connection back.
  void work(ConnPtr c) {
    ConnStream s(*c, static_cast<int>(o_.io_timeout.count()));
    bool closed = false;
    t_close_after = false;
    const bool last = ++c->requests >= kMaxRequestsPerConnection;
    const bool ok = http_.serve(s, last, closed);
    c->buf.erase(0, c->used);
    c->used = c->scanned = c->need = 0;
    if (!ok || closed || last || t_close_after) return close_conn(std::move(c));
    c->deadline = Clock::now() + o_.header_timeout;
    {
      std::lock_guard lk(mu_);
      if (!stopping_) incoming_.push_back(std::move(c));
    }
    if (c) return close_conn(std::move(c));
    wake();
  }

  HttpCore& http_;
  Studio& studio_;
  const ServerOptions& o_;
  const std::string& token_;
  const int& port_;

  std::mutex mu_;  // guards everything below but the pools and the threads
  std::condition_variable cv_;
  bool running_ = false, stopping_ = false;
  std::vector<ConnPtr> incoming_;       // for the triage: new and kept-alive connections
  std::vector<ConnPtr> parked_;         // long polls waiting for a newer state
  std::map<std::string, int> per_client_;
  std::uint64_t known_version_ = 0;     // the newest state version the watcher has seen
  int wake_fd_ = -1;
  std::thread triage_, watcher_;
  Pool api_, public_;
};

}  // namespace

void close_after_answer() { t_close_after = true; }

namespace {

bool HttpCore::process_and_close_socket(socket_t sock) {
  gate_->admit(sock);
  return true;
}

// cpp-httplib's task queue, run inline on the accept thread: it only hands the socket on.
class InlineQueue final : public httplib::TaskQueue {
 public:
  explicit InlineQueue(Gate& g) : g_(g) { g_.start(); }
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override { g_.stop(); }

 private:
  Gate& g_;
};

void HttpCore::use_gate(Studio& studio, const ServerOptions& options, const std::string& token, const int& port) {
  gate_.reset(new Gate(*this, studio, options, token, port));
  new_task_queue = [this] { return new InlineQueue(*gate_); };
}

}  // namespace

}  // namespace detail

std::filesystem::path default_web_root() { return MIEN_STUDIO_WEB_DIR; }

std::string random_token() {
  std::random_device rd;
  static const char* hex = "0123456789abcdef";
  std::string t;
  for (int i = 0; i < 32; ++i) t.push_back(hex[rd() & 15u]);
  return t;
}

struct Server::Impl {
  Studio& studio;
  ServerOptions options;
  detail::HttpCore http;
  int port = 0;
  std::string url;

  Impl(Studio& s, ServerOptions o) : studio(s), options(std::move(o)) {}

  void setup() {
    // Connections go to the gate (the top of this file), not to a pool of their own.
    http.use_gate(studio, options, options.token, port);
    http.set_payload_max_length(options.max_body);  // (the gate refuses a longer body first)
    // cpp-httplib's default_socket_options set SO_REUSEPORT, which lets a second studio
    // bind the same port and take half its connections. SO_REUSEADDR alone: a restarted
    // studio rebinds a port whose old connections linger in TIME_WAIT, but a port another
    // socket listens on is refused (EADDRINUSE).
    http.set_socket_options([](socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    });
    // What the Keep-Alive header announces; the gate enforces it.
    http.set_keep_alive_timeout(std::max<time_t>(1, options.header_timeout.count() / 1000));
    http.set_keep_alive_max_count(detail::kMaxRequestsPerConnection);
    detail::add_routes(http, studio, options);
  }
};

Server::Server(Studio& studio, ServerOptions options) : impl_(std::make_unique<Impl>(studio, std::move(options))) {
  if (impl_->options.token.empty()) impl_->options.token = random_token();
  impl_->setup();
  errno = 0;
  if (impl_->options.port == 0) {
    impl_->port = impl_->http.bind_to_any_port("127.0.0.1");
  } else {
    impl_->port = impl_->http.bind_to_port("127.0.0.1", impl_->options.port) ? impl_->options.port : -1;
  }
  const int err = errno;  // what bind() or listen() said (cpp-httplib keeps no error of its own)
  if (impl_->port > 0) impl_->http.widen_backlog();
  if (impl_->port <= 0)
    throw std::runtime_error("cannot listen on 127.0.0.1:" + std::to_string(impl_->options.port) + ": " +
                             (err == EADDRINUSE ? std::string("the port is in use (another studio? --port 0 takes any free port)")
                              : err ? std::string(std::strerror(err)) + " (--port 0 takes any free port)"
                                    : std::string("in use? (--port 0 takes any free port)")));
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
