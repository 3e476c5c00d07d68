// studio_rater.hpp — the Rater an IGA run in the studio waits on: each request is put
// on show and answered by the person at the page (Studio::wait_reply).
#pragma once

#include "mien/evolver/rater.hpp"
#include "mien/studio/studio.hpp"

namespace mien::studio {

class StudioRater final : public evolver::Rater {
 public:
  explicit StudioRater(Studio& studio) : studio_(studio) {}
  evolver::RateReply rate(const evolver::RateRequest& request) override { return studio_.wait_reply(request); }
  std::string name() const override { return "studio"; }

 private:
  Studio& studio_;
};

}  // namespace mien::studio
