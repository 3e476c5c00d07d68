// project_lock.cpp — one writer per project (see project_lock.hpp).
#include "mien/evolver/project_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

namespace mien::evolver {

namespace {

constexpr std::size_t kMaxCommand = 300;  // bytes of the holder's command line kept

// This process's command line, one line: arguments joined by spaces, control characters
// as '?', at most kMaxCommand bytes.
std::string own_command_line() {
  std::ifstream f("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  while (!raw.empty() && raw.back() == '\0') raw.pop_back();
  std::string out;
  for (char c : raw) {
    if (out.size() >= kMaxCommand) {
      out += "...";
      break;
    }
    const auto u = static_cast<unsigned char>(c);
    out += c == '\0' ? ' ' : (u < 0x20 || u == 0x7f) ? '?' : c;
  }
  return out.empty() ? "(unknown command)" : out;
}

std::string utc_text(std::int64_t unix) {
  const std::time_t t = static_cast<std::time_t>(unix);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::optional<LockHolder> parse_holder(const std::string& text) {
  LockHolder h;
  std::istringstream in(text);
  std::string line;
  bool any = false;
  while (std::getline(in, line)) {
    try {
      if (line.rfind("pid=", 0) == 0) {
        h.pid = std::stol(line.substr(4));
        any = true;
      } else if (line.rfind("since=", 0) == 0) {
        h.since_unix = std::stoll(line.substr(6));
      } else if (line.rfind("command=", 0) == 0) {
        h.command = line.substr(8, kMaxCommand + 3);
      }
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  if (!any) return std::nullopt;
  return h;
}

std::string read_fd(int fd) {
  std::string text;
  char buf[512];
  off_t at = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || text.size() > 4096) break;
    text.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
  return text;
}

}  // namespace

std::filesystem::path ProjectLock::file_for(const std::filesystem::path& project) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::weakly_canonical(project, ec);
  if (ec) p = project;
  p += ".lock";
  return p;
}

std::optional<LockHolder> ProjectLock::recorded_holder(const std::filesystem::path& project) {
  const int fd = ::open(file_for(project).c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return std::nullopt;
  const std::string text = read_fd(fd);
  ::close(fd);
  return parse_holder(text);
}

ProjectLock::ProjectLock(const std::filesystem::path& project) : file_(file_for(project)) {
  fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0)
    throw std::runtime_error(project.string() + ": cannot open its lock file " + file_.string() + ": " +
                             std::strerror(errno));
  int rc;
  do rc = ::flock(fd_, LOCK_EX | LOCK_NB);
  while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    const std::string text = err == EWOULDBLOCK ? read_fd(fd_) : std::string();
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw std::runtime_error(project.string() + ": cannot lock " + file_.string() + ": " + std::strerror(err));
    const auto h = parse_holder(text);
    std::string who = "another process (starting up)";
    if (h) {
      who = "pid " + std::to_string(h->pid) + " (" + (h->command.empty() ? "?" : h->command) + ")";
      if (h->since_unix > 0) who += " since " + utc_text(h->since_unix);
    }
    throw ProjectBusy(project.string() + ": the project is open for writing by " + who +
                      "; one writer per project: stop that one first (read-only commands such as "
                      "study report work meanwhile)");
  }
  const std::int64_t now =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::string text = "pid=" + std::to_string(static_cast<long>(::getpid())) + "\nsince=" + std::to_string(now) +
                           "\ncommand=" + own_command_line() + "\n";
  // Who holds it is information for a refusal, not the lock itself: a failed write is
  // no reason to refuse the holder.
  if (::ftruncate(fd_, 0) == 0) {
    const ssize_t n = ::pwrite(fd_, text.data(), text.size(), 0);
    (void)n;
  }
}

ProjectLock::~ProjectLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace mien::evolver
