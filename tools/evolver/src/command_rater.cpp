// command_rater.cpp — the JSON-lines external rater (see command_rater.hpp).
#include "mien/evolver/command_rater.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <thread>

#include "mien/tools/quoted.hpp"

namespace mien::evolver {

CommandRater::CommandRater(std::string command, double timeout_seconds, std::stop_token stop)
    : command_(std::move(command)), timeout_(timeout_seconds), stop_(std::move(stop)) {
  // A rater that dies must give an error, not kill the evolver with SIGPIPE.
  ::signal(SIGPIPE, SIG_IGN);
  int in[2], out[2];
  if (pipe(in) != 0) throw RaterError("cannot create a pipe for the rater: " + std::string(std::strerror(errno)));
  if (pipe(out) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    throw RaterError("cannot create a pipe for the rater: " + std::string(std::strerror(errno)));
  }
  pid_ = fork();
  if (pid_ < 0) throw RaterError("cannot start the rater: " + std::string(std::strerror(errno)));
  if (pid_ == 0) {
    setpgid(0, 0);  // its own process group, so ending it ends what it started too
    dup2(in[0], STDIN_FILENO);
    dup2(out[1], STDOUT_FILENO);
    ::close(in[0]);
    ::close(in[1]);
    ::close(out[0]);
    ::close(out[1]);
    ::signal(SIGPIPE, SIG_DFL);
    sigset_t none;  // the CLI blocks SIGINT/SIGTERM for its signal watcher; the rater takes them as usual
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execl("/bin/sh", "sh", "-c", command_.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid_, pid_);  // (also here: whichever runs first)
  ::close(in[0]);
  ::close(out[1]);
  to_child_ = in[1];
  from_child_ = out[0];
  fcntl(to_child_, F_SETFD, FD_CLOEXEC);
  fcntl(from_child_, F_SETFD, FD_CLOEXEC);
  // Writes wait with poll() under the reply deadline instead of blocking on a full pipe.
  fcntl(to_child_, F_SETFL, fcntl(to_child_, F_GETFL) | O_NONBLOCK);
}

CommandRater::~CommandRater() { close_and_reap(); }

bool CommandRater::leader_ended(int ms) {
  for (int waited = 0;; waited += 20) {
    siginfo_t info{};
    if (waitid(P_PID, pid_, &info, WEXITED | WNOHANG | WNOWAIT) != 0) return true;  // not ours to wait for
    if (info.si_pid == pid_) return true;
    if (waited >= ms) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void CommandRater::close_and_reap() {
  if (to_child_ >= 0) ::close(to_child_);
  to_child_ = -1;
  if (from_child_ >= 0) ::close(from_child_);
  from_child_ = -1;
  if (pid_ <= 0) return;
  // A moment to finish after its stdin closed (none when the run was stopped: Ctrl-C's
  // grace is shorter); then SIGTERM to the whole group (sent while the leader is still
  // unreaped, so the group id is still the rater's), children included.
  if (!stop_.stop_requested()) leader_ended(1000);
  kill(-pid_, SIGTERM);
  // The group's members get kTermGraceMs to end (the leader is reaped once it has; the
  // group's id stays the rater's while any member is left), then SIGKILL for the rest.
  // (A stopped run's grace is short: Ctrl-C's last words come SignalStop::kGrace after it.)
  const int grace = stop_.stop_requested() ? kStopGraceMs : kTermGraceMs;
  int st = 0;
  bool reaped = false;
  for (int waited = 0;; waited += 20) {
    if (!reaped && leader_ended(0)) {
      waitpid(pid_, &st, 0);
      reaped = true;
    }
    if (reaped && kill(-pid_, 0) != 0) break;  // nothing of the group is left
    if (waited >= grace) {
      kill(-pid_, SIGKILL);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!reaped) waitpid(pid_, &st, 0);
  pid_ = -1;
}

std::string CommandRater::exit_description() {
  if (pid_ <= 0) return "the rater is not running";
  if (!leader_ended(500)) return "the rater closed its output";
  siginfo_t info{};  // read without reaping: close_and_reap() still ends its group
  waitid(P_PID, pid_, &info, WEXITED | WNOHANG | WNOWAIT);
  if (info.si_code == CLD_EXITED) return "the rater exited with status " + std::to_string(info.si_status);
  if (info.si_code == CLD_KILLED || info.si_code == CLD_DUMPED)
    return "the rater was killed by signal " + std::to_string(info.si_status);
  return "the rater stopped";
}

std::string CommandRater::request_line(const RateRequest& r) {
  nlohmann::json cands = nlohmann::json::array();
  for (const auto& c : r.candidates) cands.push_back({{"id", c.id}, {"keyframes", c.keyframes}});
  nlohmann::json j{{"type", "rate"},
                   {"emotion", std::string(name_of(r.emotion))},
                   {"generation", r.generation},
                   {"controls", r.controls},
                   {"fps", r.fps},
                   {"frames_per_key", r.frames_per_key},
                   {"hold_frames", r.hold_frames},
                   {"candidates", cands}};
  return j.dump();
}

RaterError CommandRater::reply_error(int generation, const std::string& problem) {
  return RaterError("rater reply for generation " + std::to_string(generation) + ": " + problem);
}

namespace {

std::string too_long_text() {
  return "a reply line longer than " + std::to_string(CommandRater::kMaxReplyBytes) +
         " bytes refused (one JSON line per generation)";
}

// A JSON value of a reply in a refusal, by the one quoting rule: a string quoted, a
// number as written, an array or object only named (it may be any size).
std::string value_text(const nlohmann::json& v) {
  if (v.is_string()) return mien::quoted(v.get_ref<const std::string&>());
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return v.dump();
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

// A JSON integer in lo..hi, else a refusal naming the field, the value and the range
// (get<int>() alone would wrap 4294967296 to 0).
int integer_in(const nlohmann::json& v, const std::string& field, long long lo, long long hi, int generation) {
  const auto refuse = [&] {
    return CommandRater::reply_error(generation, field + " " + value_text(v) + " is not in " + std::to_string(lo) + ".." +
                                                     std::to_string(hi));
  };
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi)) throw refuse();
    return static_cast<int>(v.get<std::uint64_t>());
  }
  const auto n = v.get<std::int64_t>();
  if (n < lo || n > hi) throw refuse();
  return static_cast<int>(n);
}

RateReply parse_reply_json(const std::string& line, const RateRequest& request) {
  const int gen = request.generation;
  const auto refuse = [&](const std::string& problem) { return CommandRater::reply_error(gen, problem); };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::parse_error& e) {
    throw refuse("not JSON: " + mien::quoted(e.what(), 160));
  } catch (const nlohmann::json::out_of_range& e) {
    throw refuse("a number is out of range: " + mien::quoted(e.what(), 160));
  }
  if (!j.is_object()) throw refuse("not a JSON object");
  RateReply reply;
  if (!j.contains("ratings") || !j["ratings"].is_array()) throw refuse("no \"ratings\" array");
  for (const auto& v : j["ratings"]) {
    if (!v.is_number()) throw refuse("rating " + value_text(v) + " is not a number");
    const double d = v.get<double>();
    if (d != std::floor(d)) throw refuse("rating " + value_text(v) + " is not a whole number");
    if (d < 1 || d > 10) throw refuse("rating " + value_text(v) + " is not in 1..10");
    reply.ratings.push_back(static_cast<int>(d));
  }
  if (!j.contains("decision") || !j["decision"].is_string()) throw refuse("no \"decision\" string");
  const auto d = j["decision"].get<std::string>();
  if (d == "continue") reply.decision = Decision::Continue;
  else if (d == "satisfied") reply.decision = Decision::Satisfied;
  else if (d == "abort") reply.decision = Decision::Abort;
  else throw refuse("decision " + mien::quoted(d) + " is not continue, satisfied or abort");
  // A key is range-checked against the most keys a candidate of this request has (which
  // candidate's keys it may name is check_reply's).
  std::size_t max_keys = 0;
  for (const auto& c : request.candidates) max_keys = std::max(max_keys, c.keyframes.size());
  auto refs = [&](const char* key, std::vector<SampleRef>& out) {
    if (!j.contains(key) || j[key].is_null()) return;
    if (!j[key].is_array()) throw refuse(std::string("\"") + key + "\" is not an array");
    for (const auto& r : j[key]) {
      if (!r.is_object() || !r.contains("id") || !r["id"].is_string() || !r.contains("key") ||
          !r["key"].is_number_integer())
        throw refuse(std::string("\"") + key + "\" entries need a string \"id\" and an integer \"key\"");
      const std::string field = std::string("\"") + key + "\" key";
      out.push_back({r["id"].get<std::string>(),
                     integer_in(r["key"], field, 0, static_cast<long long>(max_keys) - 1, gen)});
    }
  };
  refs("add_positive", reply.add_positive);
  refs("add_negative", reply.add_negative);
  if (j.contains("retrain")) {
    if (!j["retrain"].is_boolean()) throw refuse("\"retrain\" is not true/false");
    reply.retrain = j["retrain"].get<bool>();
  }
  try {
    check_reply(request, reply);
  } catch (const RaterError& e) {
    throw refuse(e.what());
  }
  return reply;
}

}  // namespace

RateReply CommandRater::parse_reply(const std::string& line, const RateRequest& request) {
  try {
    return parse_reply_json(line, request);
  } catch (const RaterError&) {
    throw;
  } catch (const std::exception& e) {  // anything else the JSON library raises: still one path
    throw reply_error(request.generation, mien::quoted(e.what(), 160));
  }
}

int CommandRater::wait_ms(Deadline deadline) const {
  if (timeout_ <= 0) return -1;
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(std::min<long long>(left + 1, 1'000'000'000));
}

CommandRater::Deadline CommandRater::deadline_from_now() const {
  // (capped at 10^7 s, ~4 months, so that a huge --rater-timeout cannot overflow the clock)
  const double s = timeout_ > 0 ? std::min(timeout_, 1e7) : 0.0;
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

bool CommandRater::past(Deadline deadline) const { return timeout_ > 0 && Clock::now() >= deadline; }

int CommandRater::poll_ms(Deadline deadline) const {
  const int ms = wait_ms(deadline);
  if (!stop_.stop_possible()) return ms;
  return ms < 0 ? kStopPollMs : std::min(ms, kStopPollMs);
}

void CommandRater::check_stop(int generation) const {
  if (stop_.stop_requested())
    throw RaterError("stopped while waiting for the rater's reply to generation " + std::to_string(generation));
}

std::string CommandRater::timeout_text(int generation) const {
  return "the rater did not reply to generation " + std::to_string(generation) + " within " +
         seconds_text(timeout_) + " s";
}

bool CommandRater::write_line(const std::string& line, Deadline deadline) {
  if (to_child_ < 0) throw RaterError("the rater's input is closed");
  std::string s = line + "\n";
  const char* p = s.data();
  std::size_t left = s.size();
  while (left > 0) {
    const ssize_t n = ::write(to_child_, p, left);
    if (n >= 0) {
      p += n;
      left -= static_cast<std::size_t>(n);
      continue;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK)
      throw RaterError("cannot write to the rater (" + exit_description() + ")");
    // The pipe is full: the rater is not reading. Wait for room, no longer than the deadline.
    if (past(deadline)) return false;
    if (stop_.stop_requested()) throw RaterError("stopped while writing a request to the rater");
    pollfd pfd{to_child_, POLLOUT, 0};
    if (poll(&pfd, 1, poll_ms(deadline)) < 0 && errno != EINTR)
      throw RaterError("cannot wait for the rater: " + std::string(std::strerror(errno)));
  }
  return true;
}

std::string CommandRater::read_line(int generation, Deadline deadline) {
  for (;;) {
    const auto nl = buffer_.find('\n');
    if (nl != std::string::npos) {
      if (nl > kMaxReplyBytes) throw reply_error(generation, too_long_text());
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;  // blank lines are skipped
      return line;
    }
    if (buffer_.size() > kMaxReplyBytes) throw reply_error(generation, too_long_text());
    if (past(deadline)) throw RaterError(timeout_text(generation));
    check_stop(generation);
    pollfd pfd{from_child_, POLLIN, 0};
    const int pr = poll(&pfd, 1, poll_ms(deadline));
    if (pr < 0 && errno == EINTR) continue;
    if (pr == 0) continue;  // the deadline check above reports it
    char buf[65536];
    const ssize_t n = ::read(from_child_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw RaterError("no reply to generation " + std::to_string(generation) + ": " + exit_description());
    buffer_.append(buf, static_cast<std::size_t>(n));
  }
}

RateReply CommandRater::rate(const RateRequest& request) {
  // One deadline for the whole exchange: writing the request (a rater that never reads
  // fills the pipe) and reading the reply.
  const Deadline deadline = deadline_from_now();
  if (!write_line(request_line(request), deadline))
    throw RaterError(timeout_text(request.generation) + " (it stopped reading its input)");
  return parse_reply(read_line(request.generation, deadline), request);
}

void CommandRater::done(const nlohmann::json& result) {
  nlohmann::json j = result;
  j["type"] = "done";
  const Deadline deadline = deadline_from_now();
  try {
    (void)write_line(j.dump(), deadline);  // a rater that stopped reading misses it
  } catch (const RaterError&) {
    // The run is complete and saved; a rater that already left misses only the summary.
  }
  close_and_reap();
}

}  // namespace mien::evolver
