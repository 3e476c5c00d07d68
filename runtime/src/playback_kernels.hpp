// playback_kernels.hpp (internal) — the per-control loops of Expresser::update():
// blend from a pose to a key, blend key to key, scale a key, fade a pose. Controls
// go in blocks of 8; the last block overlaps the one before it instead of a scalar
// tail (safe: every output depends only on inputs). SSE2 on x86-64 (its baseline),
// plain C++ elsewhere; both give the same results to the last bit.
#pragma once

#include "lanes.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#define MIEN_SSE2 1
#endif

namespace mien::kernels {

inline constexpr std::size_t kBlock = 8;

// 0.5 - 0.5 cos(pi f), f clamped to [0,1] (mien::cosine_ease): lanes::ease_inside, a
// Taylor series of multiplications and additions (no division, no libm call on the
// per-frame path); lanes::ease is the same over one SIMD lane per agent.
inline float ease(float f) noexcept {
  if (!(f > 0.0f)) return 0.0f;  // exact at both ends (and 0 for NaN)
  if (f >= 1.0f) return 1.0f;
  return lanes::ease_inside(f);
}

template <class Block, class One>
inline void for_controls(std::size_t n, Block&& block, One&& one) noexcept {
  if (n < kBlock) {
    for (std::size_t c = 0; c < n; ++c) one(c);
    return;
  }
  std::size_t c = 0;
  for (; c + kBlock <= n; c += kBlock) block(c);
  if (c < n) block(n - kBlock);
}

// A block of kBlock controls done one by one (the kernels' block where SSE2 is off).
template <class One>
inline auto scalar_block(One& one) noexcept {
  return [&one](std::size_t c) {
    for (std::size_t i = 0; i < kBlock; ++i) one(c + i);
  };
}

#if MIEN_SSE2
struct Half {
  __m128 lo, hi;
};
inline Half load_u16x8(const std::uint16_t* p) noexcept {
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  const __m128i z = _mm_setzero_si128();
  return {_mm_cvtepi32_ps(_mm_unpacklo_epi16(v, z)), _mm_cvtepi32_ps(_mm_unpackhi_epi16(v, z))};
}
#endif

// out = from + (min(1, key*scale) - from) * e
inline void blend_from(float* __restrict out, const float* __restrict from, const std::uint16_t* __restrict key,
                       std::size_t n, float scale, float e) noexcept {
  auto one = [&](std::size_t c) {
    const float b = std::min(1.0f, static_cast<float>(key[c]) * scale);
    out[c] = from[c] + (b - from[c]) * e;
  };
#if MIEN_SSE2
  const __m128 vs = _mm_set1_ps(scale), ve = _mm_set1_ps(e), one4 = _mm_set1_ps(1.0f);
  auto block = [&](std::size_t c) {
    const Half k = load_u16x8(key + c);
    const __m128 f0 = _mm_loadu_ps(from + c), f1 = _mm_loadu_ps(from + c + 4);
    const __m128 b0 = _mm_min_ps(_mm_mul_ps(k.lo, vs), one4), b1 = _mm_min_ps(_mm_mul_ps(k.hi, vs), one4);
    _mm_storeu_ps(out + c, _mm_add_ps(f0, _mm_mul_ps(_mm_sub_ps(b0, f0), ve)));
    _mm_storeu_ps(out + c + 4, _mm_add_ps(f1, _mm_mul_ps(_mm_sub_ps(b1, f1), ve)));
  };
#else
  auto block = scalar_block(one);
#endif
  for_controls(n, block, one);
}

// out = min(1, k0*s0 + k1*s1) with s0 = (1-e)*scale, s1 = e*scale
inline void blend_keys(float* __restrict out, const std::uint16_t* __restrict k0, const std::uint16_t* __restrict k1,
                       std::size_t n, float scale, float e) noexcept {
  const float s0 = (1.0f - e) * scale;
  const float s1 = e * scale;
  auto one = [&](std::size_t c) {
    out[c] = std::min(1.0f, static_cast<float>(k0[c]) * s0 + static_cast<float>(k1[c]) * s1);
  };
#if MIEN_SSE2
  const __m128 v0 = _mm_set1_ps(s0), v1 = _mm_set1_ps(s1), one4 = _mm_set1_ps(1.0f);
  auto block = [&](std::size_t c) {
    const Half a = load_u16x8(k0 + c), b = load_u16x8(k1 + c);
    _mm_storeu_ps(out + c, _mm_min_ps(_mm_add_ps(_mm_mul_ps(a.lo, v0), _mm_mul_ps(b.lo, v1)), one4));
    _mm_storeu_ps(out + c + 4, _mm_min_ps(_mm_add_ps(_mm_mul_ps(a.hi, v0), _mm_mul_ps(b.hi, v1)), one4));
  };
#else
  auto block = scalar_block(one);
#endif
  for_controls(n, block, one);
}

// out = min(1, key*scale)
inline void scale_key(float* __restrict out, const std::uint16_t* __restrict key, std::size_t n,
                      float scale) noexcept {
  auto one = [&](std::size_t c) { out[c] = std::min(1.0f, static_cast<float>(key[c]) * scale); };
#if MIEN_SSE2
  const __m128 vs = _mm_set1_ps(scale), one4 = _mm_set1_ps(1.0f);
  auto block = [&](std::size_t c) {
    const Half k = load_u16x8(key + c);
    _mm_storeu_ps(out + c, _mm_min_ps(_mm_mul_ps(k.lo, vs), one4));
    _mm_storeu_ps(out + c + 4, _mm_min_ps(_mm_mul_ps(k.hi, vs), one4));
  };
#else
  auto block = scalar_block(one);
#endif
  for_controls(n, block, one);
}

// out = from * keep
inline void fade(float* __restrict out, const float* __restrict from, std::size_t n, float keep) noexcept {
  auto one = [&](std::size_t c) { out[c] = from[c] * keep; };
#if MIEN_SSE2
  const __m128 vk = _mm_set1_ps(keep);
  auto block = [&](std::size_t c) {
    _mm_storeu_ps(out + c, _mm_mul_ps(_mm_loadu_ps(from + c), vk));
    _mm_storeu_ps(out + c + 4, _mm_mul_ps(_mm_loadu_ps(from + c + 4), vk));
  };
#else
  auto block = scalar_block(one);
#endif
  for_controls(n, block, one);
}

// The layers' final pass (Expresser::compose_layers): out = max(pose * mult, over), the
// max taken as std::max(pose * mult, over) does (maxps with `over` first gives the same
// result for equal values, signed zeros and NaN).
inline void max_scaled(float* __restrict out, const float* __restrict pose, const float* __restrict mult,
                       const float* __restrict over, std::size_t n) noexcept {
  auto one = [&](std::size_t c) { out[c] = std::max(pose[c] * mult[c], over[c]); };
#if MIEN_SSE2
  auto block = [&](std::size_t c) {
    const __m128 p0 = _mm_mul_ps(_mm_loadu_ps(pose + c), _mm_loadu_ps(mult + c));
    const __m128 p1 = _mm_mul_ps(_mm_loadu_ps(pose + c + 4), _mm_loadu_ps(mult + c + 4));
    _mm_storeu_ps(out + c, _mm_max_ps(_mm_loadu_ps(over + c), p0));
    _mm_storeu_ps(out + c + 4, _mm_max_ps(_mm_loadu_ps(over + c + 4), p1));
  };
#else
  auto block = scalar_block(one);
#endif
  for_controls(n, block, one);
}

// out = max(pose, over), as std::max(pose, over).
inline void max_of(float* __restrict out, const float* __restrict pose, const float* __restrict over,
                   std::size_t n) noexcept {
  auto one = [&](std::size_t c) { out[c] = std::max(pose[c], over[c]); };
#if MIEN_SSE2
  auto block = [&](std::size_t c) {
    _mm_storeu_ps(out + c, _mm_max_ps(_mm_loadu_ps(over + c), _mm_loadu_ps(pose + c)));
    _mm_storeu_ps(out + c + 4, _mm_max_ps(_mm_loadu_ps(over + c + 4), _mm_loadu_ps(pose + c + 4)));
  };
#else
  auto block = scalar_block(one);
#endif
  for_controls(n, block, one);
}

// out = pose * mult
inline void scaled(float* __restrict out, const float* __restrict pose, const float* __restrict mult,
                   std::size_t n) noexcept {
  auto one = [&](std::size_t c) { out[c] = pose[c] * mult[c]; };
#if MIEN_SSE2
  auto block = [&](std::size_t c) {
    _mm_storeu_ps(out + c, _mm_mul_ps(_mm_loadu_ps(pose + c), _mm_loadu_ps(mult + c)));
    _mm_storeu_ps(out + c + 4, _mm_mul_ps(_mm_loadu_ps(pose + c + 4), _mm_loadu_ps(mult + c + 4)));
  };
#else
  auto block = scalar_block(one);
#endif
  for_controls(n, block, one);
}

}  // namespace mien::kernels
