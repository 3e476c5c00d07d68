// studio_rater.hpp — the Rater an IGA run in the studio waits on: each request is put
// on show and answered by the person at the page (RunController::wait_reply).
#pragma once

#include "mien/evolver/rater.hpp"
#include "run_controller.hpp"

namespace mien::studio {

class StudioRater final : public evolver::Rater {
 public:
  explicit StudioRater(RunController& run) : run_(run) {}
  evolver::RateReply rate(const evolver::RateRequest& request) override { return run_.wait_reply(request); }
  std::string name() const override { return "studio"; }

 private:
  RunController& run_;
};

}  // namespace mien::studio
