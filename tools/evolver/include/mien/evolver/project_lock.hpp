// mien/evolver/project_lock.hpp — one project, one writer. Every command that writes a
// project (studio, run, demo, train --project, study create|import|samples) holds this
// lock for its whole life; a second one on the same project is refused with one line
// naming the holder (pid, command line, since when). Commands that only read a project
// (study list|report|answers|export) take no lock and keep working meanwhile.
//
// The lock is flock(LOCK_EX | LOCK_NB) on "<project>.lock" beside the database (the
// project's path with symlinks resolved, so two spellings of one project meet). flock,
// not an SQLite transaction or fcntl: the kernel drops it when the holder's last file
// descriptor closes, which a SIGKILL or a crash does too, so a dead holder never leaves a
// stale lock; it belongs to the open file (not the process, as fcntl's does), so two
// Studios in one process are refused as two processes are and closing some other
// descriptor of the file cannot drop it; and an SQLite write transaction held for the
// writer's life would block the WAL's checkpoints and give up after busy_timeout instead
// of naming anyone. The descriptor is close-on-exec, so a rater the run starts does not
// inherit (and outlive it with) the lock. The file holds the holder's pid, start time and
// command line for the refusal; it is left in place afterwards (removing it would let a
// third process lock a new file while a second still holds the old one).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace mien::evolver {

// A second writer was refused; what() is the one line naming the holder.
struct ProjectBusy : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LockHolder {
  long pid = 0;               // 0: unknown (the holder has not written it yet)
  std::int64_t since_unix = 0;
  std::string command;        // its command line, control characters replaced
};

class ProjectLock {
 public:
  // Takes the lock of `project` or throws ProjectBusy (held by another writer) or
  // std::runtime_error (the lock file cannot be opened, e.g. no such directory).
  explicit ProjectLock(const std::filesystem::path& project);
  ~ProjectLock();
  ProjectLock(const ProjectLock&) = delete;
  ProjectLock& operator=(const ProjectLock&) = delete;

  const std::filesystem::path& file() const { return file_; }

  // The lock file of `project` ("<project>.lock", symlinks resolved).
  static std::filesystem::path file_for(const std::filesystem::path& project);
  // What the lock file of `project` says about its holder (nothing when it cannot be
  // read); it says nothing about whether the lock is held now.
  static std::optional<LockHolder> recorded_holder(const std::filesystem::path& project);

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace mien::evolver
