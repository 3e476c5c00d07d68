// project_lock_test.cpp — one project, one writer (mien/evolver/project_lock.hpp): a
// second writer is refused with one line naming the holder (pid, command, since when),
// two spellings of one project meet, the lock goes with its holder (also a holder killed
// with SIGKILL: no stale lock), and the CLI's writing commands are refused while another
// process holds the project while its read-only ones keep working.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "../bank/run_command.hpp"
#include "mien/evolver/project_lock.hpp"
#include "mien/evolver/store.hpp"
#include "test_util.hpp"

namespace {

using mien::evolver::ProjectBusy;
using mien::evolver::ProjectLock;
using mien::evolver::test::TempDir;

// The message of the ProjectBusy that taking the lock of `project` throws ("" if none).
std::string refusal(const std::filesystem::path& project) {
  try {
    ProjectLock again(project);
  } catch (const ProjectBusy& e) {
    return e.what();
  }
  return "";
}

// A child process holding the lock of `project` until it is killed.
class Holder {
 public:
  explicit Holder(const std::filesystem::path& project) {
    int ready[2];
    if (::pipe(ready) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::close(ready[0]);
      char ok = 'n';
      try {
        ProjectLock lock(project);
        ok = 'y';
        (void)!::write(ready[1], &ok, 1);
        for (;;) ::pause();
      } catch (...) {
        (void)!::write(ready[1], &ok, 1);
      }
      ::_exit(1);
    }
    ::close(ready[1]);
    char ok = 0;
    held_ = ::read(ready[0], &ok, 1) == 1 && ok == 'y';
    ::close(ready[0]);
  }
  ~Holder() { kill(); }
  bool held() const { return held_; }
  pid_t pid() const { return pid_; }
  // SIGKILL, then reap: the child gets no chance to release anything itself.
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    killed_by_sigkill_ = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    pid_ = -1;
  }
  bool killed_by_sigkill() const { return killed_by_sigkill_; }

 private:
  pid_t pid_ = -1;
  bool held_ = false;
  bool killed_by_sigkill_ = false;
};

TEST(ProjectLock, ASecondWriterIsRefusedInOneLineNamingTheHolder) {
  TempDir dir;
  const auto db = dir / "p.db";
  {
    ProjectLock first(db);
    EXPECT_EQ(first.file(), std::filesystem::canonical(dir.path()) / "p.db.lock");
    const std::string why = refusal(db);
    ASSERT_FALSE(why.empty()) << "a second lock in the same process is refused too";
    EXPECT_NE(why.find("pid " + std::to_string(::getpid()) + " ("), std::string::npos) << why;
    EXPECT_NE(why.find("mien_test_evolver"), std::string::npos) << "names the command (this test program): " << why;
    EXPECT_NE(why.find(" since 20"), std::string::npos) << "says since when: " << why;
    EXPECT_NE(why.find(" UTC"), std::string::npos) << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
    // Another spelling of the same project (relative, through a symlink) meets the same lock.
    std::filesystem::create_directory_symlink(dir.path(), dir / "alias");
    EXPECT_FALSE(refusal(dir / "alias" / "." / "p.db").empty());
    // Another project is another lock.
    EXPECT_TRUE(refusal(dir / "q.db").empty());
  }
  EXPECT_TRUE(refusal(db).empty()) << "released with its holder";
}

TEST(ProjectLock, AHolderKilledWithSigkillLeavesNoStaleLock) {
  TempDir dir;
  const auto db = dir / "p.db";
  Holder child(db);
  ASSERT_TRUE(child.held());
  const std::string why = refusal(db);
  EXPECT_NE(why.find("pid " + std::to_string(child.pid()) + " ("), std::string::npos) << why;
  child.kill();
  ASSERT_TRUE(child.killed_by_sigkill());
  EXPECT_TRUE(std::filesystem::exists(dir / "p.db.lock")) << "the file stays; the lock does not";
  EXPECT_TRUE(refusal(db).empty()) << "the kernel released the dead holder's lock";
  // The next holder says who it is, not the dead one.
  ProjectLock next(db);
  const auto h = ProjectLock::recorded_holder(db);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->pid, ::getpid());
}

TEST(ProjectLock, WritingCommandsAreRefusedWhileAnotherProcessHoldsTheProjectAndReadingOnesWork) {
  TempDir dir;
  const auto db = (dir / "p.db").string();
  { mien::evolver::Store create(db); }
  Holder child(db);
  ASSERT_TRUE(child.held());
  const auto run = [](const std::string& args) {
    return mien::test::run_command(std::string(MIEN_EVOLVER_EXE) + " " + args);
  };
  const std::string holder = "pid " + std::to_string(child.pid()) + " (";
  for (const std::string& cmd :
       {"run --project " + db + " --emotion anger --rater sim --population 20 --generations 1",
        "run --project " + db + " --resume r1 --rater sim", "train --project " + db + " --emotion anger --epochs 1",
        "study import --project " + db + " " + db, "studio --project " + db + " --port 0"}) {
    const auto r = run(cmd);
    EXPECT_EQ(r.exit_code, 1) << cmd << ": " << r.out << r.err;
    EXPECT_NE(r.err.find(holder), std::string::npos) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("the project is open for writing by"), std::string::npos) << cmd << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << cmd << ": one line: " << r.err;
    EXPECT_TRUE(r.out.empty()) << cmd << ": " << r.out;
  }
  const auto list = run("study list --project " + db);
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("no study yet"), std::string::npos) << list.out;
  EXPECT_TRUE(mien::evolver::Store(db).runs().empty()) << "no refused command wrote the project";
  child.kill();
  const auto after = run("run --project " + db + " --emotion anger --rater sim --population 20 --generations 1 "
                         "--strategy seed --no-surrogate");
  EXPECT_EQ(after.exit_code, 0) << after.out << after.err;
}

}  // namespace
