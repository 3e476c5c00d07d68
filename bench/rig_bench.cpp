// rig_bench.cpp — mien::deform (sparse, zero weights skipped) against naive dense loops
// over every target and every vertex, in the same run, with 10 active controls, on the
// default head and on the ICT-FaceKit head (26,719 vertices, from ../shared/assets).
// The naive "dense" loop is what a straightforward implementation does; "dense, skip
// zeros" is a fairer baseline that already skips unused targets. Report ratios.
#include <filesystem>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "mien/deformer.hpp"
#include "mien/rig/gltf.hpp"
#include "mien/rig/head.hpp"

namespace {

struct Case {
  const mien::rig::Rig* rig = nullptr;
  std::vector<mien::MorphTargetView> views;
  std::vector<std::vector<glm::vec3>> dense_p, dense_n;  // [target][vertex]
  std::vector<float> weights;
  std::vector<glm::vec3> out_p, out_n;

  explicit Case(const mien::rig::Rig& r) : rig(&r), views(r.views()) {
    const std::size_t n = r.vertex_count(), k = r.targets.size();
    dense_p.assign(k, std::vector<glm::vec3>(n, glm::vec3(0)));
    dense_n.assign(k, std::vector<glm::vec3>(n, glm::vec3(0)));
    for (std::size_t t = 0; t < k; ++t)
      for (std::size_t i = 0; i < r.targets[t].indices.size(); ++i) {
        dense_p[t][r.targets[t].indices[i]] = r.targets[t].position_deltas[i];
        if (!r.targets[t].normal_deltas.empty()) dense_n[t][r.targets[t].indices[i]] = r.targets[t].normal_deltas[i];
      }
    // about 10 active controls, spread over the target list
    weights.assign(k, 0.0f);
    const std::size_t step = k / 10 > 0 ? k / 10 : 1;
    for (std::size_t t = 0, c = 0; t < k && c < 10; t += step, ++c) weights[t] = 0.3f + 0.05f * float(c);
    out_p.resize(n);
    out_n.resize(n);
  }
};

const mien::rig::Rig* ict() {
  static std::unique_ptr<mien::rig::Rig> rig = [] {
    const auto p = std::filesystem::path(MIEN_SHARED_DIR) / "assets/ict-facekit/ict_facekit_expressions.glb";
    return std::filesystem::exists(p) ? std::make_unique<mien::rig::Rig>(mien::rig::load_gltf(p)) : nullptr;
  }();
  return rig.get();
}

Case& get(int which) {
  static Case head(mien::rig::default_rig());
  static std::unique_ptr<Case> ict_case = ict() ? std::make_unique<Case>(*ict()) : nullptr;
  return which == 0 ? head : *ict_case;
}

bool available(benchmark::State& state, int which) {
  if (which == 1 && !ict()) {
    state.SkipWithError("ICT head not found in ../shared/assets");
    return false;
  }
  return true;
}

void BM_Deformer(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  if (!available(state, which)) return;
  Case& c = get(which);
  const mien::DeformJob job{c.rig->positions, c.rig->normals, c.views, c.weights, c.out_p, c.out_n};
  for (auto _ : state) {
    const mien::Status s = mien::deform(job);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c.out_p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(c.rig->vertex_count()));
}

void naive(Case& c, bool skip_zeros) {
  const std::size_t n = c.rig->vertex_count();
  for (std::size_t i = 0; i < n; ++i) {
    c.out_p[i] = c.rig->positions[i];
    c.out_n[i] = c.rig->normals[i];
  }
  for (std::size_t t = 0; t < c.dense_p.size(); ++t) {
    const float w = c.weights[t];
    if (skip_zeros && w == 0.0f) continue;
    const glm::vec3* dp = c.dense_p[t].data();
    const glm::vec3* dn = c.dense_n[t].data();
    for (std::size_t i = 0; i < n; ++i) {
      c.out_p[i] += w * dp[i];
      c.out_n[i] += w * dn[i];
    }
  }
}

void BM_NaiveDense(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  if (!available(state, which)) return;
  Case& c = get(which);
  for (auto _ : state) {
    naive(c, false);
    benchmark::DoNotOptimize(c.out_p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(c.rig->vertex_count()));
}

void BM_NaiveDenseSkipZeros(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  if (!available(state, which)) return;
  Case& c = get(which);
  for (auto _ : state) {
    naive(c, true);
    benchmark::DoNotOptimize(c.out_p.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(c.rig->vertex_count()));
}

// range(0): 0 = default head, 1 = ICT-FaceKit head
BENCHMARK(BM_Deformer)->Arg(0)->Arg(1)->ArgName("rig")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NaiveDense)->Arg(0)->Arg(1)->ArgName("rig")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_NaiveDenseSkipZeros)->Arg(0)->Arg(1)->ArgName("rig")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
