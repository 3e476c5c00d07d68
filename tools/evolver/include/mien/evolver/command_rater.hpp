// mien/evolver/command_rater.hpp — a rater that is an external program, spoken to in
// JSON lines over its stdin/stdout (protocol: docs/evolver.md, "Command rater").
// Each generation one {"type":"rate",...} line goes out and one reply line comes
// back; at the end a {"type":"done",...} line is written and the pipe is closed.
// A malformed reply, a wrong count, a rating outside 1..10, an unknown candidate or
// key, a timeout (writing the request or reading the reply), or the program dying raise
// RaterError naming the problem and the generation. A reply line is at most
// kMaxReplyBytes (with or without a timeout); a stop requested while the evolver waits
// for the rater ends the wait with a RaterError saying so.
#pragma once

#include <chrono>
#include <cstddef>
#include <stop_token>
#include <string>
#include <sys/types.h>

#include "mien/evolver/rater.hpp"

namespace mien::evolver {

class CommandRater final : public Rater {
 public:
  // Starts `command` with /bin/sh -c. timeout_seconds <= 0: wait for ever; else each
  // generation's exchange (writing the request, reading the reply) must end within it.
  // `stop` (e.g. Ctrl-C's) ends a wait for the rater within kStopPollMs.
  explicit CommandRater(std::string command, double timeout_seconds = 0, std::stop_token stop = {});
  ~CommandRater() override;
  CommandRater(const CommandRater&) = delete;
  CommandRater& operator=(const CommandRater&) = delete;

  RateReply rate(const RateRequest& request) override;
  void done(const nlohmann::json& result) override;
  std::string name() const override { return "cmd:" + command_; }

  // The request line the evolver writes (no newline); public for tests and docs.
  static std::string request_line(const RateRequest& request);
  // Parses one reply line against its request; throws RaterError (and nothing else:
  // every fault, including a number JSON cannot hold, goes through reply_error).
  static RateReply parse_reply(const std::string& line, const RateRequest& request);
  // The one form of a refused reply: "rater reply for generation G: <problem>".
  static RaterError reply_error(int generation, const std::string& problem);
  // The longest reply line read (a reply for the studio's largest generation is a few KB).
  static constexpr std::size_t kMaxReplyBytes = 4u << 20;
  static constexpr int kStopPollMs = 100;

 private:
  using Clock = std::chrono::steady_clock;
  using Deadline = Clock::time_point;
  // False when the deadline passed before the whole line was written.
  bool write_line(const std::string& line, Deadline deadline);
  std::string read_line(int generation, Deadline deadline);
  Deadline deadline_from_now() const;     // one generation's exchange starts
  int wait_ms(Deadline deadline) const;  // for poll(): -1 without a timeout
  bool past(Deadline deadline) const;
  int poll_ms(Deadline deadline) const;  // wait_ms, but never longer than kStopPollMs when a stop can come
  void check_stop(int generation) const;
  std::string timeout_text(int generation) const;
  std::string exit_description();
  // Whether the rater's shell (its process group's leader) has ended, waiting up to
  // `ms` for it, without reaping it: an unreaped leader keeps its pid, and so the
  // group's id, from being reused, so the group can still be signalled safely.
  bool leader_ended(int ms);
  // Ends the rater and everything it started (its process group): a moment to finish
  // after its input closes, then SIGTERM to the group, then after kTermGraceMs SIGKILL
  // to whatever of the group is left (a rater that ignores SIGTERM, a background child);
  // reaps the rater (its children are reaped by whoever adopted them).
  void close_and_reap();
  static constexpr int kTermGraceMs = 2000;
  static constexpr int kStopGraceMs = 200;  // the same after a stop (Ctrl-C)

  std::string command_;
  double timeout_;
  std::stop_token stop_;
  pid_t pid_ = -1;
  int to_child_ = -1;
  int from_child_ = -1;
  std::string buffer_;
};

}  // namespace mien::evolver
