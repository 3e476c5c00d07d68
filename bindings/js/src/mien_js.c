/* bindings/js/src/mien_js.c — the little the JavaScript wrapper (mien.mjs) needs beside
 * mien/mien.h, compiled into mien.wasm with it: the offsets of the C structs' fields as
 * this compiler lays them out (so mien.mjs reads and writes them without hard-coded
 * numbers), and the calls that return a struct by value, passed an out-pointer instead
 * (wasm's C ABI returns structs through a hidden pointer a JS caller should not guess). */
#include <stddef.h>

#include "mien/mien.h"

#define MIEN_JS_API __attribute__((visibility("default"), used))

/* Indices for mienjs_layout; mien.mjs lists the same names in the same order. */
enum {
  L_SIZEOF_ERROR, L_ERROR_CODE, L_ERROR_MESSAGE,
  L_SIZEOF_OPTIONS, L_SEED, L_TRANSITION, L_AFTER_PLAY, L_RELAX, L_MAX_GAIN, L_RATING_PREFERENCE,
  L_INTENSITY_WIDTH, L_LIVELINESS,
  L_SIZEOF_LIVELINESS, L_LV_ENABLED, L_LV_BLINK, L_LV_GAZE, L_LV_BREATHING, L_LV_HEAD_MOTION,
  L_LV_STILLNESS, L_LV_BREATHS_PER_MINUTE, L_LV_EYE_YAW_DEGREES, L_LV_EYE_PITCH_DEGREES,
  L_LV_HEAD_YAW_DEGREES, L_LV_HEAD_PITCH_DEGREES,
  L_SIZEOF_RESULT, L_RESULT_STATUS, L_RESULT_EMOTION, L_RESULT_VARIANT,
  L_SIZEOF_STATUS, L_ST_BLINKS, L_ST_BLINKING, L_ST_EYE_CONTACT, L_ST_EYE_YAW, L_ST_EYE_PITCH,
  L_ST_HEAD_YAW, L_ST_HEAD_PITCH,
  L_SIZEOF_TIMING, L_TM_FPS, L_TM_FRAMES_PER_KEY, L_TM_HOLD_FRAMES,
  L_COUNT
};

MIEN_JS_API int32_t mienjs_layout(int32_t which) {
  static const int32_t table[L_COUNT] = {
      sizeof(mien_error), offsetof(mien_error, code), offsetof(mien_error, message),
      sizeof(mien_expresser_options), offsetof(mien_expresser_options, seed),
      offsetof(mien_expresser_options, transition_seconds), offsetof(mien_expresser_options, after_play),
      offsetof(mien_expresser_options, relax_seconds), offsetof(mien_expresser_options, max_gain),
      offsetof(mien_expresser_options, rating_preference), offsetof(mien_expresser_options, intensity_width),
      offsetof(mien_expresser_options, liveliness),
      sizeof(mien_liveliness_options), offsetof(mien_liveliness_options, enabled),
      offsetof(mien_liveliness_options, blink), offsetof(mien_liveliness_options, gaze),
      offsetof(mien_liveliness_options, breathing), offsetof(mien_liveliness_options, head_motion),
      offsetof(mien_liveliness_options, stillness), offsetof(mien_liveliness_options, breaths_per_minute),
      offsetof(mien_liveliness_options, eye_yaw_degrees), offsetof(mien_liveliness_options, eye_pitch_degrees),
      offsetof(mien_liveliness_options, head_yaw_degrees), offsetof(mien_liveliness_options, head_pitch_degrees),
      sizeof(mien_express_result), offsetof(mien_express_result, status),
      offsetof(mien_express_result, emotion), offsetof(mien_express_result, variant),
      sizeof(mien_liveliness_status), offsetof(mien_liveliness_status, blinks),
      offsetof(mien_liveliness_status, blinking), offsetof(mien_liveliness_status, eye_contact),
      offsetof(mien_liveliness_status, eye_yaw), offsetof(mien_liveliness_status, eye_pitch),
      offsetof(mien_liveliness_status, head_yaw), offsetof(mien_liveliness_status, head_pitch),
      sizeof(mien_timing), offsetof(mien_timing, fps), offsetof(mien_timing, frames_per_key),
      offsetof(mien_timing, hold_frames),
  };
  return which >= 0 && which < L_COUNT ? table[which] : -1;
}

MIEN_JS_API void mienjs_express(mien_expresser* e, int32_t emotion, float intensity, mien_express_result* out) {
  *out = mien_express(e, emotion, intensity);
}

MIEN_JS_API void mienjs_blend(mien_expresser* e, int32_t emotion, float intensity, float fade_seconds,
                              mien_express_result* out) {
  *out = mien_blend(e, emotion, intensity, fade_seconds);
}

MIEN_JS_API void mienjs_liveliness(const mien_expresser* e, mien_liveliness_status* out) {
  *out = mien_liveliness(e);
}

MIEN_JS_API void mienjs_timing(const mien_bank* bank, mien_timing* out) { *out = mien_bank_timing(bank); }

/* One call per frame for a crowd: mien_crowd_update over every agent, then agent i's
 * weights into out[i * stride ...] (mien_crowd_weights; stride >= the control count). */
MIEN_JS_API void mienjs_crowd_update(mien_crowd* crowd, float dt, float* out, size_t stride) {
  const size_t n = mien_crowd_size(crowd);
  mien_crowd_update(crowd, 0, n, dt);
  mien_crowd_weights(crowd, 0, n, out, stride);
}
