// preview.cpp — the preview timeline (see mien/tools/preview.hpp) on float keyframes.
#include "mien/tools/preview.hpp"

#include <algorithm>
#include <cmath>

#include "mien/expresser.hpp"

namespace mien {

float preview_play_seconds(std::size_t key_count, const Timing& timing) noexcept {
  return static_cast<float>(key_count) * timing.key_seconds() + timing.hold_seconds();
}

float preview_cycle_seconds(std::size_t key_count, const Timing& timing) noexcept {
  return preview_play_seconds(key_count, timing) + timing.key_seconds();
}

void sample_preview(std::span<const float> keys, std::size_t key_count, std::size_t control_count,
                    const Timing& timing, float t, bool loop, std::span<float> out) noexcept {
  if (key_count == 0 || keys.size() < key_count * control_count || out.size() < control_count) return;
  const std::size_t C = control_count;
  const float key_s = timing.key_seconds();
  const float moving = static_cast<float>(key_count) * key_s;
  const float play = moving + timing.hold_seconds();
  if (!(t > 0.0f)) t = 0.0f;
  if (loop) t = std::fmod(t, play + key_s);
  const float* last = keys.data() + (key_count - 1) * C;
  if (t < moving) {  // neutral -> key 0 -> key 1 ... with cosine easing
    std::size_t seg = static_cast<std::size_t>(t / key_s);
    if (seg >= key_count) seg = key_count - 1;
    const float e = cosine_ease(t / key_s - static_cast<float>(seg));
    const float* b = keys.data() + seg * C;
    for (std::size_t c = 0; c < C; ++c) {
      const float a = seg == 0 ? 0.0f : keys[(seg - 1) * C + c];
      out[c] = a + (b[c] - a) * e;
    }
  } else if (!loop || t < play) {  // the hold
    std::copy_n(last, C, out.begin());
  } else {  // back to neutral before the next loop
    const float keep = 1.0f - cosine_ease((t - play) / key_s);
    for (std::size_t c = 0; c < C; ++c) out[c] = last[c] * keep;
  }
}

}  // namespace mien
