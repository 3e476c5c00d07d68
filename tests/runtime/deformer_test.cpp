// tests/runtime/deformer_test.cpp — mien::deform (target mien::deformer, runtime/deformer/):
// results equal a dense reference, zero weights cost nothing and change nothing, bad spans
// are refused, and the per-frame call never touches the heap (global operator new is
// counted: tests/support/counting_new.cpp).
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "counting_new.hpp"
#include "mien/deformer.hpp"

namespace {

struct Fixture {
  std::size_t nv = 500;
  std::vector<glm::vec3> base, nbase;
  std::vector<std::vector<std::uint32_t>> idx;
  std::vector<std::vector<glm::vec3>> dp, dn;
  std::vector<mien::MorphTargetView> views;

  explicit Fixture(std::size_t targets, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (std::size_t i = 0; i < nv; ++i) {
      base.emplace_back(u(rng), u(rng), u(rng));
      nbase.push_back(glm::normalize(glm::vec3(u(rng), u(rng), 1.5f)));
    }
    idx.resize(targets);
    dp.resize(targets);
    dn.resize(targets);
    for (std::size_t k = 0; k < targets; ++k) {
      for (std::uint32_t i = 0; i < nv; ++i)
        if (rng() % 4 == 0) {
          idx[k].push_back(i);
          dp[k].emplace_back(u(rng), u(rng), u(rng));
          dn[k].emplace_back(u(rng) * 0.1f, u(rng) * 0.1f, u(rng) * 0.1f);
        }
      views.push_back({idx[k], dp[k], dn[k]});
    }
  }

  // Dense reference: out = base + sum_k w_k * D_k.
  void reference(const std::vector<float>& w, std::vector<glm::vec3>& p, std::vector<glm::vec3>& n) const {
    p = base;
    n = nbase;
    for (std::size_t k = 0; k < views.size(); ++k)
      for (std::size_t j = 0; j < idx[k].size(); ++j) {
        p[idx[k][j]] += w[k] * dp[k][j];
        n[idx[k][j]] += w[k] * dn[k][j];
      }
  }
};

TEST(Deformer, MatchesDenseReference) {
  Fixture f(12);
  std::vector<float> w = {0.5f, 0, 1, 0.25f, 0, 0, 0.75f, 0.1f, 0, 0.9f, 0.3f, 0};
  std::vector<glm::vec3> p(f.nv), n(f.nv), rp, rn;
  ASSERT_TRUE(mien::validate_morph_targets(f.views, f.nv).ok());
  const mien::Status s = mien::deform({f.base, f.nbase, f.views, w, p, n});
  ASSERT_TRUE(s.ok()) << s.error().what();
  f.reference(w, rp, rn);
  for (std::size_t i = 0; i < f.nv; ++i) {
    EXPECT_NEAR(glm::length(p[i] - rp[i]), 0.0f, 1e-5f) << i;
    EXPECT_NEAR(glm::length(n[i] - rn[i]), 0.0f, 1e-5f) << i;
  }
}

TEST(Deformer, AllZeroWeightsGiveTheBaseMeshExactly) {
  Fixture f(5);
  std::vector<float> w(5, 0.0f);
  std::vector<glm::vec3> p(f.nv, glm::vec3(9)), n(f.nv, glm::vec3(9));
  ASSERT_TRUE(mien::deform({f.base, f.nbase, f.views, w, p, n}).ok());
  EXPECT_EQ(p, f.base);
  EXPECT_EQ(n, f.nbase);
}

TEST(Deformer, ZeroWeightTargetIsNotRead) {
  // A zero-weighted target is skipped entirely: even indices that would be out of range
  // for this mesh are never touched (validation is the set-up step's job).
  Fixture f(2);
  std::vector<std::uint32_t> bad_idx = {static_cast<std::uint32_t>(f.nv + 1000)};
  std::vector<glm::vec3> bad_d = {glm::vec3(1)};
  f.views[1] = {bad_idx, bad_d, {}};
  EXPECT_FALSE(mien::validate_morph_targets(f.views, f.nv).ok());
  std::vector<float> w = {1.0f, 0.0f};
  std::vector<glm::vec3> p(f.nv), n(f.nv);
  EXPECT_TRUE(mien::deform({f.base, f.nbase, f.views, w, p, n}).ok());
}

TEST(Deformer, PositionsOnlyWhenNormalsAreLeftOut) {
  Fixture f(3);
  std::vector<float> w = {1, 1, 1};
  std::vector<glm::vec3> p(f.nv), rp, rn;
  ASSERT_TRUE(mien::deform({f.base, {}, f.views, w, p, {}}).ok());
  f.reference(w, rp, rn);
  for (std::size_t i = 0; i < f.nv; ++i) EXPECT_NEAR(glm::length(p[i] - rp[i]), 0.0f, 1e-5f);
}

TEST(Deformer, RefusesMismatchedSpansAndLeavesOutputUntouched) {
  Fixture f(3);
  std::vector<float> w = {1, 1};  // one short
  std::vector<glm::vec3> p(f.nv, glm::vec3(7)), n(f.nv, glm::vec3(7));
  const mien::Status s = mien::deform({f.base, f.nbase, f.views, w, p, n});
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, mien::Errc::InvalidArgument);
  EXPECT_FALSE(s.error().what().empty());
  EXPECT_EQ(p[0], glm::vec3(7));
  std::vector<float> w3 = {1, 1, 1};
  std::vector<glm::vec3> short_out(f.nv - 1);
  const mien::Status short_positions = mien::deform({f.base, f.nbase, f.views, w3, short_out, n});
  EXPECT_FALSE(short_positions.ok());
  EXPECT_EQ(short_positions.error().code, mien::Errc::InvalidArgument);
  const mien::Status no_out_normals = mien::deform({f.base, f.nbase, f.views, w3, p, {}});
  EXPECT_FALSE(no_out_normals.ok()) << "base normals given but no output normals";
  EXPECT_EQ(no_out_normals.error().code, mien::Errc::InvalidArgument);
}

TEST(Deformer, ValidateReportsDeltaCountMismatch) {
  Fixture f(1);
  std::vector<glm::vec3> fewer(f.dp[0].begin(), f.dp[0].end() - 1);
  f.views[0].position_deltas = fewer;
  const mien::Status s = mien::validate_morph_targets(f.views, f.nv);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, mien::Errc::InvalidArgument);
  EXPECT_NE(s.error().what().find("position deltas"), std::string_view::npos) << s.error().what();
}

TEST(Deformer, PerFrameCallDoesNotAllocate) {
  Fixture f(39);
  std::vector<float> w(39, 0.0f);
  std::vector<glm::vec3> p(f.nv), n(f.nv);
  const mien::DeformJob job{f.base, f.nbase, f.views, w, p, n};
  const long before = mien::test::allocations();
  for (int frame = 0; frame < 200; ++frame) {
    for (std::size_t k = 0; k < w.size(); ++k) w[k] = (k % 4 == 0) ? float((frame + k) % 10) / 10.0f : 0.0f;
    const mien::Status s = mien::deform(job);
    if (!s) FAIL() << s.error().what();
  }
  EXPECT_EQ(mien::test::allocations() - before, 0) << "deform() allocated on the heap";
  // The counter does see allocations (so the zero above means something).
  const long probe = mien::test::allocations();
  void* q = ::operator new(64);  // a direct call: never elided
  ::operator delete(q);
  EXPECT_GE(mien::test::allocations() - probe, 1);
}

}  // namespace
