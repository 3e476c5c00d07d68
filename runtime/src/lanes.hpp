// lanes.hpp (internal) — the few float operations the living face's per-frame filters
// use, for one agent (float) and for one SIMD lane per agent: 4 lanes with SSE2 (x86-64's
// baseline), 8 with AVX2 when the build enables it (__AVX2__; chosen at compile time, no
// runtime dispatch). The filters are written once as a template over the lane type
// (liveliness_engine.cpp), so the batched crowd path and the per-agent path run the same
// IEEE operations in the same order and agree to the last bit. The scalar definitions
// here copy the SIMD instructions' semantics exactly (minps/maxps return their second
// operand when the comparison is false), and the runtime is compiled with
// -ffp-contract=off so that no a * b + c is fused on one path and not the other.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define MIEN_LANES_SSE2 1
#endif
#if defined(__AVX2__)
#include <immintrin.h>
#define MIEN_LANES_AVX2 1
#endif

namespace mien::lanes {

// --- one agent ------------------------------------------------------------------------
inline float splat(float x, float) noexcept { return x; }
inline float vmin(float a, float b) noexcept { return a < b ? a : b; }  // minps
inline float vmax(float a, float b) noexcept { return a > b ? a : b; }  // maxps
inline float vabs(float a) noexcept {
  std::uint32_t u;
  std::memcpy(&u, &a, sizeof u);
  u &= 0x7FFFFFFFu;
  std::memcpy(&a, &u, sizeof u);
  return a;
}
inline float vneg(float a) noexcept { return -a; }  // flips the sign bit, as xorps does
inline bool lt(float a, float b) noexcept { return a < b; }
inline bool le(float a, float b) noexcept { return a <= b; }
inline bool ge(float a, float b) noexcept { return a >= b; }
inline bool gt(float a, float b) noexcept { return a > b; }
inline float sel(bool m, float a, float b) noexcept { return m ? a : b; }
inline bool mand(bool a, bool b) noexcept { return a && b; }
inline bool mor(bool a, bool b) noexcept { return a || b; }
inline bool mnot(bool a) noexcept { return !a; }
inline float ones_where(bool m) noexcept { return m ? 1.0f : 0.0f; }
// x - trunc(x) for 0 <= x < 1e6 (the caller selects it only there; 0 elsewhere, where
// the SIMD version gives garbage that the caller discards).
inline float frac_pos(float x) noexcept {
  return x >= 0.0f && x < 1e6f ? x - static_cast<float>(static_cast<int>(x)) : 0.0f;
}
inline float load(const float* p, float) noexcept { return *p; }
inline void store(float* p, float a) noexcept { *p = a; }

#if MIEN_LANES_SSE2
// --- 4 agents (SSE2) ------------------------------------------------------------------
struct V4 {
  __m128 v;
};
struct M4 {
  __m128 m;
};
inline V4 splat(float x, V4) noexcept { return {_mm_set1_ps(x)}; }
inline V4 operator+(V4 a, V4 b) noexcept { return {_mm_add_ps(a.v, b.v)}; }
inline V4 operator-(V4 a, V4 b) noexcept { return {_mm_sub_ps(a.v, b.v)}; }
inline V4 operator*(V4 a, V4 b) noexcept { return {_mm_mul_ps(a.v, b.v)}; }
inline V4 operator/(V4 a, V4 b) noexcept { return {_mm_div_ps(a.v, b.v)}; }  // correctly rounded, as float /
inline V4 operator+(V4 a, float b) noexcept { return {_mm_add_ps(a.v, _mm_set1_ps(b))}; }
inline V4 operator-(V4 a, float b) noexcept { return {_mm_sub_ps(a.v, _mm_set1_ps(b))}; }
inline V4 operator*(float a, V4 b) noexcept { return {_mm_mul_ps(_mm_set1_ps(a), b.v)}; }
inline V4 operator*(V4 a, float b) noexcept { return {_mm_mul_ps(a.v, _mm_set1_ps(b))}; }
inline V4 vmin(V4 a, V4 b) noexcept { return {_mm_min_ps(a.v, b.v)}; }
inline V4 vmax(V4 a, V4 b) noexcept { return {_mm_max_ps(a.v, b.v)}; }
inline V4 vabs(V4 a) noexcept { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }
inline V4 vneg(V4 a) noexcept { return {_mm_xor_ps(_mm_set1_ps(-0.0f), a.v)}; }
inline M4 lt(V4 a, V4 b) noexcept { return {_mm_cmplt_ps(a.v, b.v)}; }
inline M4 le(V4 a, V4 b) noexcept { return {_mm_cmple_ps(a.v, b.v)}; }
inline M4 ge(V4 a, V4 b) noexcept { return {_mm_cmpge_ps(a.v, b.v)}; }
inline M4 gt(V4 a, V4 b) noexcept { return {_mm_cmpgt_ps(a.v, b.v)}; }
inline V4 sel(M4 m, V4 a, V4 b) noexcept { return {_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v))}; }
inline M4 mand(M4 a, M4 b) noexcept { return {_mm_and_ps(a.m, b.m)}; }
inline M4 mor(M4 a, M4 b) noexcept { return {_mm_or_ps(a.m, b.m)}; }
inline M4 mnot(M4 a) noexcept { return {_mm_xor_ps(a.m, _mm_castsi128_ps(_mm_set1_epi32(-1)))}; }
inline V4 ones_where(M4 m) noexcept { return {_mm_and_ps(m.m, _mm_set1_ps(1.0f))}; }
inline V4 frac_pos(V4 x) noexcept { return {_mm_sub_ps(x.v, _mm_cvtepi32_ps(_mm_cvttps_epi32(x.v)))}; }
inline V4 load(const float* p, V4) noexcept { return {_mm_loadu_ps(p)}; }
inline void store(float* p, V4 a) noexcept { _mm_storeu_ps(p, a.v); }
#endif

#if MIEN_LANES_AVX2
// --- 8 agents (AVX2) ------------------------------------------------------------------
struct V8 {
  __m256 v;
};
struct M8 {
  __m256 m;
};
inline V8 splat(float x, V8) noexcept { return {_mm256_set1_ps(x)}; }
inline V8 operator+(V8 a, V8 b) noexcept { return {_mm256_add_ps(a.v, b.v)}; }
inline V8 operator-(V8 a, V8 b) noexcept { return {_mm256_sub_ps(a.v, b.v)}; }
inline V8 operator*(V8 a, V8 b) noexcept { return {_mm256_mul_ps(a.v, b.v)}; }
inline V8 operator/(V8 a, V8 b) noexcept { return {_mm256_div_ps(a.v, b.v)}; }
inline V8 operator+(V8 a, float b) noexcept { return {_mm256_add_ps(a.v, _mm256_set1_ps(b))}; }
inline V8 operator-(V8 a, float b) noexcept { return {_mm256_sub_ps(a.v, _mm256_set1_ps(b))}; }
inline V8 operator*(float a, V8 b) noexcept { return {_mm256_mul_ps(_mm256_set1_ps(a), b.v)}; }
inline V8 operator*(V8 a, float b) noexcept { return {_mm256_mul_ps(a.v, _mm256_set1_ps(b))}; }
inline V8 vmin(V8 a, V8 b) noexcept { return {_mm256_min_ps(a.v, b.v)}; }
inline V8 vmax(V8 a, V8 b) noexcept { return {_mm256_max_ps(a.v, b.v)}; }
inline V8 vabs(V8 a) noexcept { return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)}; }
inline V8 vneg(V8 a) noexcept { return {_mm256_xor_ps(_mm256_set1_ps(-0.0f), a.v)}; }
inline M8 lt(V8 a, V8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
inline M8 le(V8 a, V8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ)}; }
inline M8 ge(V8 a, V8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
inline M8 gt(V8 a, V8 b) noexcept { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
inline V8 sel(M8 m, V8 a, V8 b) noexcept { return {_mm256_blendv_ps(b.v, a.v, m.m)}; }
inline M8 mand(M8 a, M8 b) noexcept { return {_mm256_and_ps(a.m, b.m)}; }
inline M8 mor(M8 a, M8 b) noexcept { return {_mm256_or_ps(a.m, b.m)}; }
inline M8 mnot(M8 a) noexcept { return {_mm256_xor_ps(a.m, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))}; }
inline V8 ones_where(M8 m) noexcept { return {_mm256_and_ps(m.m, _mm256_set1_ps(1.0f))}; }
inline V8 frac_pos(V8 x) noexcept { return {_mm256_sub_ps(x.v, _mm256_cvtepi32_ps(_mm256_cvttps_epi32(x.v)))}; }
inline V8 load(const float* p, V8) noexcept { return {_mm256_loadu_ps(p)}; }
inline void store(float* p, V8 a) noexcept { _mm256_storeu_ps(p, a.v); }
#endif

// 0.5 - 0.5 cos(pi f) for f in (0, 1): sin(pi (f - 1/2)) by its odd Taylor series to
// y^11 on [-pi/2, pi/2] (error < 6e-8), in Horner form with multiplications only (no
// division, no libm call). One definition for one agent (kernels::ease, which clamps
// with branches) and for lanes of agents (ease below, which clamps with selects), so
// both give the same bits.
inline constexpr float kEaseC3 = -1.0f / 6, kEaseC5 = 1.0f / 120, kEaseC7 = -1.0f / 5040,
                       kEaseC9 = 1.0f / 362880, kEaseC11 = -1.0f / 39916800;
template <class T>
inline T ease_inside(T f) noexcept {
  const T y = (f - 0.5f) * 3.14159265358979f;
  const T y2 = y * y;
  T p = y2 * kEaseC11 + kEaseC9;
  p = y2 * p + kEaseC7;
  p = y2 * p + kEaseC5;
  p = y2 * p + kEaseC3;
  const T s = y * (y2 * p + 1.0f);
  return s * 0.5f + 0.5f;
}
// The clamped ease of one lane per agent: 0 for f <= 0 and NaN, 1 for f >= 1 (as
// kernels::ease).
template <class T>
inline T ease(T f) noexcept {
  const T zero = splat(0.0f, f), one = splat(1.0f, f);
  return sel(gt(f, zero), sel(ge(f, one), one, ease_inside(f)), zero);
}

// The widest lane type this build has, and its width.
#if MIEN_LANES_AVX2
using Wide = V8;
inline constexpr std::size_t kWidth = 8;
#elif MIEN_LANES_SSE2
using Wide = V4;
inline constexpr std::size_t kWidth = 4;
#else
using Wide = float;
inline constexpr std::size_t kWidth = 1;
#endif

}  // namespace mien::lanes
