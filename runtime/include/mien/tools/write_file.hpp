// mien/tools/write_file.hpp — the one way mien's tools write an output file (banks, glTF,
// Live Link CSV, PNG, GIF, study files): a temporary file in the target's own folder,
// written, fsync'ed, then renamed over the target, so a failed or interrupted write leaves
// an existing file exactly as it was and never a truncated one. The target must be absent
// or a regular file: a symlink, FIFO, device, socket or directory at the output path is
// refused (nothing is written through it or renamed over it). Every failure throws
// mien::FileWriteError with one line naming the file: a full disk says "disk full".
// Tools-facing (not in mien/mien.hpp), POSIX, header-only so tools/rig, tools/bank,
// tools/evolver and the samples share it without a new library.
#pragma once

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mien/tools/quoted.hpp"

namespace mien {

class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline std::string path_in_message(const std::filesystem::path& p) { return quoted(p.string(), 1024); }

// "disk full" for ENOSPC (and a quota), the system's words otherwise.
inline std::string write_errno_text(int err) {
  if (err == ENOSPC) return "disk full (no space left on device)";
#ifdef EDQUOT
  if (err == EDQUOT) return "disk full (quota exceeded)";
#endif
  return std::strerror(err);
}

}  // namespace detail

// Refuses an output path that exists and is not a regular file (not following a symlink
// there). Throws FileWriteError naming what is there.
inline void check_output_target(const std::filesystem::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw FileWriteError(detail::path_in_message(path) + ": cannot write: " + std::strerror(errno));
  }
  const char* what = S_ISREG(st.st_mode)    ? nullptr
                     : S_ISLNK(st.st_mode)  ? "a symbolic link"
                     : S_ISFIFO(st.st_mode) ? "a FIFO"
                     : S_ISCHR(st.st_mode)  ? "a character device"
                     : S_ISBLK(st.st_mode)  ? "a block device"
                     : S_ISSOCK(st.st_mode) ? "a socket"
                     : S_ISDIR(st.st_mode)  ? "a directory"
                                            : "not a regular file";
  if (what)
    throw FileWriteError(detail::path_in_message(path) + ": refusing to write: it is " + what +
                         ", not a regular file");
}

// A file being written: bytes go to a temporary file next to the target; commit() makes
// them the target. Destroyed without commit(), it removes the temporary file and the
// target is untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
    check_output_target(target_);
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
    std::string name = "." + target_.filename().string() + ".XXXXXX";
    temp_ = (dir / name).string();
    fd_ = ::mkostemp(temp_.data(), O_CLOEXEC);
    if (fd_ < 0) {
      const int err = errno;
      temp_.clear();
      throw FileWriteError(detail::path_in_message(target_) +
                           ": cannot open for writing (no file can be made in its folder: " +
                           detail::write_errno_text(err) + ")");
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() { discard(); }

  // The temporary file's descriptor, for writers that take one (giflib). Bytes written
  // through it (or a dup of it) count as written.
  int fd() const noexcept { return fd_; }
  const std::filesystem::path& target() const noexcept { return target_; }

  void write(const void* data, std::size_t n) {
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
      const ssize_t k = ::write(fd_, p, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) fail(k < 0 ? errno : ENOSPC);
      p += k;
      n -= static_cast<std::size_t>(k);
    }
  }
  void write(std::string_view bytes) { write(bytes.data(), bytes.size()); }

  // fsync, close, rename over the target (checked again: nothing non-regular has
  // appeared there meanwhile), then fsync the folder so the rename is durable.
  void commit() {
    if (::fsync(fd_) != 0) fail(errno);
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) fail(errno);
    ::chmod(temp_.c_str(), 0644);
    check_output_target(target_);
    if (std::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
    temp_.clear();
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
    if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  }

  // Throws the one-line error for errno `err`, after removing the temporary file.
  [[noreturn]] void fail(int err) {
    discard();
    throw FileWriteError(detail::path_in_message(target_) + ": write failed: " + detail::write_errno_text(err) +
                         "; the file was not changed");
  }

 private:
  void discard() noexcept {
    if (fd_ >= 0) ::close(std::exchange(fd_, -1));
    if (!temp_.empty()) ::unlink(temp_.c_str());
    temp_.clear();
  }

  std::filesystem::path target_;
  std::string temp_;
  int fd_ = -1;
};

// The whole file at once.
inline void write_file_atomic(const std::filesystem::path& path, std::string_view bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

inline void write_file_atomic(const std::filesystem::path& path, const void* data, std::size_t size) {
  write_file_atomic(path, std::string_view(static_cast<const char*>(data), size));
}

}  // namespace mien
