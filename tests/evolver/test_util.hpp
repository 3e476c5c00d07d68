// test_util.hpp — helpers shared by the evolver tests: a fresh temporary directory per
// test and the default run settings used across suites.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "mien/evolver/controls.hpp"
#include "mien/evolver/session.hpp"
#include "mien/facs.hpp"

namespace mien::evolver::test {

// Weights per face of the default head (one per control of default_controls()).
inline constexpr int kControlCount = static_cast<int>(mien::facs::kDefaultControlCount);

// A directory under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("mien-evo-") + (info ? info->name() : "x") + "-" + std::to_string(rd());
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& f) const { return path_ / f; }

 private:
  std::filesystem::path path_;
};

// Rates every candidate `rating`, adds key 0 of the first candidate as a positive and
// the last key of the second as a negative, asks for retraining, and is satisfied at
// generation `satisfied_at`.
class ScriptedRater : public Rater {
 public:
  explicit ScriptedRater(int rating = 5, int satisfied_at = 1000) : rating_(rating), at_(satisfied_at) {}
  RateReply rate(const RateRequest& r) override {
    RateReply reply;
    reply.ratings.assign(r.candidates.size(), rating_);
    if (r.candidates.size() >= 2) {
      reply.add_positive.push_back({r.candidates[0].id, 0});
      reply.add_negative.push_back({r.candidates[1].id, static_cast<int>(r.candidates[1].keyframes.size()) - 1});
      reply.retrain = true;
    }
    reply.decision = r.generation >= at_ ? Decision::Satisfied : Decision::Continue;
    ++calls;
    return reply;
  }
  std::string name() const override { return "scripted"; }
  int calls = 0;

 private:
  int rating_, at_;
};

inline RunSettings small_settings(Emotion e, std::uint64_t seed, int population = 40) {
  RunSettings s;
  s.ga.emotion = e;
  s.ga.population = population;
  s.ga.seed = seed;
  s.controls = default_controls();
  return s;
}

}  // namespace mien::evolver::test
