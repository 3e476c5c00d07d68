// experiment_test.cpp — the Table 29 study machinery: the rows are the dissertation's,
// a small study is deterministic and its figures are consistent with its runs.
#include <gtest/gtest.h>

#include <cmath>

#include "mien/evolver/experiment.hpp"

using namespace mien;
using namespace mien::evolver;

TEST(Experiment, RowsAreTable29PlusSurrogateOff) {
  const auto rows = table29_rows();
  ASSERT_EQ(rows.size(), 19u + 6u);
  EXPECT_EQ(rows[2].population, 100);
  EXPECT_EQ(rows[2].random_controls, 7);
  EXPECT_EQ(rows[2].paper_convergence, 0.0);
  EXPECT_EQ(rows[17].emotion, Emotion::Fear);
  EXPECT_EQ(rows[17].paper_satisfaction, 8.5);
  for (std::size_t i = 19; i < rows.size(); ++i) EXPECT_FALSE(rows[i].use_surrogate);
}

TEST(Experiment, SmallStudyIsDeterministicAndConsistent) {
  StudyOptions opt;
  opt.runs = 3;
  opt.train.max_epochs = 40;
  auto rows = table29_rows();
  std::vector<StudyRow> some = {rows[13], rows[19]};  // happiness final, happiness surrogate off
  const auto a = run_study(opt, some);
  opt.jobs = 1;
  const auto b = run_study(opt, some);
  EXPECT_EQ(a.to_json(), b.to_json()) << "threads must not change results";
  ASSERT_EQ(a.rows.size(), 2u);
  for (const auto& r : a.rows) {
    EXPECT_EQ(r.runs, 3);
    EXPECT_DOUBLE_EQ(r.convergence_rate, r.converged / 3.0);
    EXPECT_GE(r.mean_generations, 1.0);
    EXPECT_LE(r.mean_generations, 20.0);
    EXPECT_GE(r.mean_satisfaction, 1.0);
    EXPECT_LE(r.mean_satisfaction, 10.0);
    if (r.converged) {
      EXPECT_EQ(std::lround(r.mean_ratings_to_convergence * r.converged) % 8, 0) << "8 ratings a generation";
      EXPECT_GE(r.mean_ratings_to_convergence, 8.0);
    }
  }
  EXPECT_EQ(a.rows[1].mean_best_surrogate, 0.0) << "surrogate off";
  EXPECT_GT(a.rows[0].mean_best_surrogate, 0.0);
  const auto csv = a.to_csv();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(a.to_table().find("T29.14"), std::string::npos);
}
