// cli/cmd_studio.cpp — `mien-evolver studio`: serves the designer's web UI on
// 127.0.0.1 (docs/studio.md) until Ctrl-C, which stops it cleanly: the active run is
// already stored and resumes the next time the studio opens the project.
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <csignal>
#include <cstdio>
#include <thread>

#include "args.hpp"
#include "commands.hpp"
#include "mien/studio/server.hpp"
#include "mien/studio/studio.hpp"

namespace mien::cli {

namespace {

constexpr const char* kStudioHelp = R"(usage: mien-evolver studio [--project P] [--bank B] [--rig R] [--port N] [--web DIR]

Serves the studio, the designer's web UI, on http://127.0.0.1:N/ and prints its URL
with the session token (every API call must carry it). Open the URL in a browser:
start a run, rate eight animations per generation (keyboard 1-8 select, q..p rate
1..10, Enter next), retrain the surrogate, keep the best in the bank, edit animations
by hand, and see each run's statistics. Everything is stored in the project as it
happens; Ctrl-C stops the server and the run resumes when the studio starts again.
One writer per project: while this studio runs, a second studio, `run` or other command
that writes P is refused with one line naming this one (pid, command, since when); a
taken port is refused too (never shared).

  --project P   project database (default mien-studio.db, created if missing)
  --bank B      bank file satisfied runs and exports go to (default: P with .mienbank)
  --rig R       a .glb/.gltf rig with morph targets to show (default: the bundled
                head; with --rig both are offered and R is shown first)
  --port N      port on 127.0.0.1 (default 8480; 0 = any free port)
  --web DIR     serve the page from DIR instead of the build's web root (development)
)";

}  // namespace

int cmd_studio(std::vector<std::string> words) {
  Args a(std::move(words), {"help"});
  if (a.has("help")) {
    std::fputs(kStudioHelp, stdout);
    return 0;
  }
  a.allow_only({"help", "project", "bank", "rig", "port", "web"});
  if (!a.positional().empty()) throw UsageError("unexpected argument '" + a.positional()[0] + "'");
  studio::StudioOptions so;
  so.project = a.get_or("project", "mien-studio.db");
  so.bank = a.get("bank") ? std::filesystem::path(*a.get("bank"))
                          : std::filesystem::path(so.project).replace_extension(".mienbank");
  if (auto r = a.get("rig")) {
    if (!std::filesystem::exists(*r)) throw UsageError("--rig: no file " + *r);
    so.rigs.push_back({std::filesystem::path(*r).filename().string(), *r});
  }
  so.rigs.push_back({"default head", {}});
  studio::ServerOptions sv;
  if (auto p = a.integer("port")) {
    if (*p < 0 || *p > 65535) throw UsageError("--port must be from 0 to 65535");
    sv.port = static_cast<int>(*p);
  }
  if (auto w = a.get("web")) sv.web_root = *w;

  // Ctrl-C and SIGTERM are taken by sigwait() below, never by a worker thread.
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGINT);
  sigaddset(&sigs, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  studio::Studio st(so);
  studio::Server server(st, sv);
  std::atomic<bool> served{false};
  std::thread http([&] {
    server.run();
    served = true;
  });
  // cpp-httplib 0.11's stop() is a no-op until listening has begun: print the URL (and
  // so accept Ctrl-C) only once it has.
  while (!server.running() && !served) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (served) {
    http.join();
    throw Failure("the studio's server stopped before it began listening");
  }
  std::printf("project %s, bank %s\n", so.project.string().c_str(), so.bank.string().c_str());
  if (auto s = st.state(); !s["run"].is_null())
    std::printf("resuming run %s (%s); the page shows it when its generation is ready\n",
                s["run"]["id"].get<std::string>().c_str(), s["run"]["emotion"].get<std::string>().c_str());
  std::printf("mien studio: %s\n", server.url().c_str());
  std::printf("(Ctrl-C stops it; the run is stored and resumes next time)\n");
  std::fflush(stdout);

  if (auto e = st.state()["error"]; e.is_string()) std::printf("note: %s\n", e.get<std::string>().c_str());
  std::fflush(stdout);
  int sig = 0;
  sigwait(&sigs, &sig);
  // A second Ctrl-C ends the process at once.
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  pthread_sigmask(SIG_UNBLOCK, &sigs, nullptr);
  std::printf("\nstopping the studio...\n");
  std::fflush(stdout);
  // The run's generation stops where it is within a fraction of a second; a write to the
  // project that cannot be cut short is not waited for (SQLite's commit is atomic, so
  // every acknowledged rating is kept).
  std::mutex mu;
  std::condition_variable cv;
  bool down = false;
  std::thread stopper([&] {
    st.shutdown();
    std::lock_guard lk(mu);
    down = true;
    cv.notify_all();
  });
  {
    std::unique_lock lk(mu);
    if (!cv.wait_for(lk, std::chrono::milliseconds(500), [&] { return down; })) {
      std::printf("stopped while writing the project; everything acknowledged is stored in %s\n",
                  so.project.string().c_str());
      std::fflush(stdout);
      std::_Exit(0);
    }
  }
  stopper.join();
  server.stop();
  http.join();
  std::printf("stopped; everything is stored in %s\n", so.project.string().c_str());
  return 0;
}

}  // namespace mien::cli
