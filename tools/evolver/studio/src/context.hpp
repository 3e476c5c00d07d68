// context.hpp — what the studio's parts share: the options, the one mutex (mu) and
// condition variable guarding everything below, the state version long polls wait on,
// the project's writer lock, the handlers' store connection, and the rigs (rig_choice.cpp loads and picks them).
// bank_mu serialises read-modify-writes of the bank file; lock order: mu before bank_mu.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mien/evolver/project_lock.hpp"
#include "mien/evolver/store.hpp"
#include "mien/studio/frames.hpp"
#include "mien/studio/studio.hpp"

namespace mien::studio {

struct Rig {
  RigChoice choice;
  std::vector<std::string> targets;
  nlohmann::json eyes;  // eyeballs the page adds (mien::rig::find_eyes, once at set-up)
  std::vector<std::uint8_t> glb;  // the rig file with brows painted in (rig::glb_with_brows); empty: the file as it is
};

struct Context {
  explicit Context(StudioOptions o) : options(std::move(o)), lock(options.project), store(options.project) {}

  StudioOptions options;
  evolver::ProjectLock lock;  // one writer per project, taken before the store is opened
  std::mutex mu;
  std::condition_variable cv;
  std::mutex bank_mu;
  // --- guarded by mu
  std::uint64_t version = 1;
  bool stopping = false;
  evolver::Store store;  // the handlers' connection
  std::vector<Rig> rigs;
  std::size_t rig = 0;  // the rig on show
  std::vector<std::uint8_t> default_glb;  // the default head as a .glb, made at the first request (rig_glb_locked)
  std::map<std::int64_t, std::vector<std::uint8_t>> study_faces;  // each study's face.glb, baked once

  void changed_locked() {  // version++ and wake waiters
    ++version;
    cv.notify_all();
  }
  const Rig& rig_locked() const { return rigs[rig]; }
  RigFrames rig_frames_locked(const std::vector<std::string>& controls) const {
    return RigFrames(controls, rigs[rig].targets);
  }
};

}  // namespace mien::studio
