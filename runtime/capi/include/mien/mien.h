/* mien/mien.h — the runtime's C API (C99): what an engine reaches through a C ABI
 * (C# P/Invoke, Godot GDExtension, Python ctypes, Rust, Lua). It wraps the C++ runtime
 * (mien/mien.hpp) one to one and keeps its promises: after set-up (mien_bank_open,
 * mien_expresser_create, mien_crowd_create, mien_rig_map_build) no call allocates,
 * throws, does I/O or touches global state; every buffer is the caller's.
 *
 * Handles are opaque pointers. Lifetimes: the bank's bytes outlive the mien_bank; the
 * mien_bank outlives every expresser, crowd and rig map made from it. A handle may be
 * used from one thread at a time; a mien_bank (immutable) from any number at once.
 *
 * Errors: a call that can fail returns mien_status (MIEN_OK = 0) and, when `error` is
 * not NULL, fills it with the code and a one-line message in a fixed buffer. Bad
 * handles (NULL) are MIEN_ERR_INVALID_ARGUMENT for those calls and no-ops elsewhere.
 * Emotions and regions go in as int32_t holding an enum value below, so any value a
 * caller passes is defined behaviour, with one answer in every call: a value outside
 * its enum is refused (MIEN_ERR_INVALID_ARGUMENT, or MIEN_EXPRESS_INVALID_ARGUMENT from
 * mien_express and mien_blend) and changes nothing; it never falls back to another
 * emotion or region. Every call that takes an emotion or a region returns a status.
 *
 * ABI: MIEN_ABI_VERSION changes whenever a struct layout, an enum value or a
 * signature here changes meaning; compare it with mien_abi_version() at start-up when
 * loading the shared library (libmien.so.<MIEN_ABI_VERSION>). docs/runtime.md, "The C API". */
#ifndef MIEN_MIEN_H
#define MIEN_MIEN_H

#include <stddef.h>
#include <stdint.h>

#define MIEN_ABI_VERSION 2

#if defined(_WIN32)
#if defined(MIEN_C_BUILDING_SHARED)
#define MIEN_API __declspec(dllexport)
#elif defined(MIEN_C_SHARED)
#define MIEN_API __declspec(dllimport)
#else
#define MIEN_API
#endif
#elif defined(__GNUC__)
#define MIEN_API __attribute__((visibility("default")))
#else
#define MIEN_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- values ----------------------------------------------------------------------- */

/* MIEN_OK, or what went wrong. Codes 1..9 are the C++ runtime's mien::Errc, same
 * values (docs/runtime.md lists when each comes). */
typedef enum mien_status {
  MIEN_OK = 0,
  MIEN_ERR_EMPTY = 1,               /* the blob has no bytes */
  MIEN_ERR_TRUNCATED = 2,           /* shorter than its header says */
  MIEN_ERR_FOREIGN = 3,             /* not a mien bank */
  MIEN_ERR_CORRUPT = 4,             /* FlatBuffers verification failed */
  MIEN_ERR_CHECKSUM_MISMATCH = 5,   /* the bytes changed since the bank was written */
  MIEN_ERR_UNSUPPORTED_VERSION = 6, /* a format version this runtime does not read */
  MIEN_ERR_INVALID = 7,             /* well-formed but breaks a bank rule */
  MIEN_ERR_CAPACITY_EXCEEDED = 8,   /* beyond a fixed capacity (limits.hpp) */
  MIEN_ERR_INVALID_ARGUMENT = 9,    /* an unusable argument (NULL, bad index, short buffer) */
  MIEN_ERR_OUT_OF_MEMORY = 64       /* set-up could not allocate its handle (C API only) */
} mien_status;

enum { MIEN_ERROR_MESSAGE_SIZE = 192 };

typedef struct mien_error {
  mien_status code;
  char message[MIEN_ERROR_MESSAGE_SIZE]; /* NUL-terminated, one line */
} mien_error;

/* Values are the bank format's (schemas/bank.fbs); they never change. */
typedef enum mien_emotion {
  MIEN_NEUTRAL = 0,
  MIEN_HAPPINESS = 1,
  MIEN_SADNESS = 2,
  MIEN_ANGER = 3,
  MIEN_FEAR = 4,
  MIEN_SURPRISE = 5,
  MIEN_DISGUST = 6
} mien_emotion;

/* Face regions (mien/regions.hpp): per-region gains and ownership. */
typedef enum mien_region {
  MIEN_REGION_BROWS = 0,
  MIEN_REGION_LIDS = 1,
  MIEN_REGION_MID_FACE = 2,
  MIEN_REGION_MOUTH = 3,
  MIEN_REGION_TURNS = 4
} mien_region;

/* What happens after a variant has played (mien::AfterPlay). */
typedef enum mien_after_play {
  MIEN_AFTER_PLAY_HOLD = 0,
  MIEN_AFTER_PLAY_LOOP = 1,
  MIEN_AFTER_PLAY_RELAX = 2
} mien_after_play;

typedef enum mien_express_status {
  MIEN_EXPRESS_OK = 0,
  MIEN_EXPRESS_NO_VARIANT = 1,        /* the bank lacks the emotion: the face relaxes */
  MIEN_EXPRESS_INTENSITY_CLAMPED = 2, /* intensity outside [0,1] or NaN was clamped */
  MIEN_EXPRESS_NO_FREE_SLOT = 3,      /* mien_blend: two emotions already mixed in */
  MIEN_EXPRESS_INVALID_ARGUMENT = 4,  /* NULL expresser, or an emotion outside mien_emotion:
                                         nothing changed (C API only) */
  MIEN_EXPRESS_NO_LAYERS = 5          /* mien_blend on a crowd agent created without layer
                                         storage (mien_crowd_create_layered): nothing changed */
} mien_express_status;

typedef enum mien_phase {
  MIEN_PHASE_REST = 0,
  MIEN_PHASE_PLAY = 1,
  MIEN_PHASE_HOLD = 2,
  MIEN_PHASE_RELAX = 3
} mien_phase;

typedef struct mien_express_result {
  mien_express_status status;
  mien_emotion emotion; /* what the face now shows */
  int32_t variant;      /* index within the emotion's variants, -1 if none */
} mien_express_result;

/* The bank's animation timing: a variant's keyframes are frames_per_key frames apart at
 * fps frames per second, and its last keyframe is held hold_frames frames. */
typedef struct mien_timing {
  float fps;               /* frames per second (> 0) */
  uint16_t frames_per_key; /* frames from one keyframe to the next (>= 1) */
  uint16_t hold_frames;    /* frames the last keyframe is held (0: none) */
} mien_timing;

/* The living-face dials (mien::LivelinessOptions). The blink and gaze statistics keep
 * the C++ defaults with their sources (mien/liveliness.hpp); the four calibration
 * angles fit a rig's turn controls. Defaults: mien_expresser_options_init. A value
 * outside its range makes mien_expresser_create / mien_set_liveliness fail with
 * MIEN_ERR_INVALID_ARGUMENT and a message naming it. */
typedef struct mien_liveliness_options {
  int32_t enabled;          /* 0 (default): the face shows the expression only; else blinks,
                               gaze, breathing and head drift are added */
  float blink;              /* [0,1], default 1: 0 no blinks, 1 the blink statistics */
  float gaze;               /* [0,1], default 1: saccades, glances away, microsaccades */
  float breathing;          /* [0,1], default 1: nostril flare of 0.12 x dial per breath */
  float head_motion;        /* [0,1], default 1: slow head yaw drift within +-1.5 degrees x dial */
  float stillness;          /* [0,1], default 0: scales every dial above by (1 - stillness) */
  float breaths_per_minute; /* breaths a minute, > 0, default 15 (adult rest: 12-20) */
  float eye_yaw_degrees;    /* degrees the eyes turn sideways at an eye-turn control's weight 1
                               (> 0, default 26); look_at angles are divided by it */
  float eye_pitch_degrees;  /* degrees up/down at weight 1 (> 0, default 20) */
  float head_yaw_degrees;   /* degrees the head turns at AU51/AU52 weight 1 (> 0, default 22) */
  float head_pitch_degrees; /* degrees at AU53/AU54 weight 1 (> 0, default 20) */
} mien_liveliness_options;

/* How an expresser picks and plays variants (mien::ExpresserOptions). Defaults:
 * mien_expresser_options_init. A value outside its range makes mien_expresser_create /
 * mien_crowd_create fail with MIEN_ERR_INVALID_ARGUMENT and a message naming it. */
typedef struct mien_expresser_options {
  uint64_t seed;               /* any value, default 0: same seed + same calls = same weights */
  float transition_seconds;    /* seconds from the current pose to a variant's first keyframe,
                                  default 0.25; <= 0: one key interval; must be finite */
  int32_t after_play;          /* a mien_after_play, default MIEN_AFTER_PLAY_HOLD */
  float relax_seconds;         /* seconds to ease to neutral (after play with RELAX, express
                                  NEUTRAL, a missing emotion), >= 0, default 0.6; 0: at once */
  float max_gain;              /* >= 1, default 1.5: cap on asked intensity / the variant's
                                  natural intensity (1: never scaled above the variant) */
  float rating_preference;     /* >= 0, default 1: 0 ignores ratings in the pick; 1 makes a
                                  variant rated 10 three times as likely as one rated 1 */
  float intensity_width;       /* > 0, default 0.3: how sharply the pick prefers a variant whose
                                  natural intensity is near the asked one (smaller: sharper) */
  mien_liveliness_options liveliness;
} mien_expresser_options;

typedef struct mien_liveliness_status {
  uint32_t blinks;       /* blinks started since creation */
  int32_t blinking;
  int32_t eye_contact;
  float eye_yaw, eye_pitch;   /* degrees, eyes relative to the head */
  float head_yaw, head_pitch; /* degrees */
} mien_liveliness_status;

/* One user mapping row: control `from` (a bank control, or an AU of one of its
 * composites) drives rig target `to` (exactly, or its _L/_R pair) at `weight` (finite;
 * may be negative). A row naming a control the bank lacks or a target the rig lacks
 * makes mien_rig_map_build fail with MIEN_ERR_INVALID, naming it. */
typedef struct mien_mapping_row {
  const char* from;
  const char* to;
  float weight;
} mien_mapping_row;

typedef struct mien_rig_map_options {
  int32_t arkit;             /* non-zero (default): use the built-in AU -> ARKit-52 table */
  int32_t expand_composites; /* non-zero (default): a composite without its own shape drives its AUs */
  const mien_mapping_row* user_rows; /* rows replace every built-in rule for their controls
                                        (NULL with user_row_count 0: none) */
  size_t user_row_count;     /* at most 1024 (MIEN_ERR_CAPACITY_EXCEEDED beyond) */
} mien_rig_map_options;

typedef struct mien_bank mien_bank;
typedef struct mien_expresser mien_expresser;
typedef struct mien_crowd mien_crowd;
typedef struct mien_rig_map mien_rig_map;

/* ---- versions ----------------------------------------------------------------------- */

MIEN_API uint32_t mien_abi_version(void);         /* MIEN_ABI_VERSION of the library */
MIEN_API const char* mien_version(void);          /* "0.1.0" */
MIEN_API uint32_t mien_bank_format_version(void); /* the bank format this runtime reads */
MIEN_API const char* mien_status_name(int32_t status); /* "corrupt", ...; "ok" for 0 */

/* ---- banks -------------------------------------------------------------------------- */

/* Verifies and opens `size` bytes at `data` (8-byte aligned), which stay the caller's
 * and must outlive the bank. Never crashes on bad input. */
MIEN_API mien_status mien_bank_open(const void* data, size_t size, mien_bank** out, mien_error* error);
MIEN_API void mien_bank_close(mien_bank* bank);
MIEN_API size_t mien_bank_control_count(const mien_bank* bank);
/* Copies control `index`'s name NUL-terminated into `buffer` (truncated to `capacity`)
 * and returns its full length; 0 when out of range. */
MIEN_API size_t mien_bank_control_name(const mien_bank* bank, size_t index, char* buffer, size_t capacity);
MIEN_API int32_t mien_bank_find_control(const mien_bank* bank, const char* name); /* -1 if none */
/* The emotion's variant count into *count. MIEN_ERR_INVALID_ARGUMENT for a NULL bank or
 * count, or an emotion outside mien_emotion (then *count, if given, is 0). */
MIEN_API mien_status mien_bank_variant_count(const mien_bank* bank, int32_t emotion, size_t* count);
MIEN_API mien_timing mien_bank_timing(const mien_bank* bank);

/* ---- one agent ------------------------------------------------------------------------ */

/* Fills `options` with the C++ runtime's defaults. */
MIEN_API void mien_expresser_options_init(mien_expresser_options* options);
/* options NULL: the defaults. Fails only on bad options (the message names the field). */
MIEN_API mien_status mien_expresser_create(const mien_bank* bank, const mien_expresser_options* options,
                                           mien_expresser** out, mien_error* error);
MIEN_API void mien_expresser_destroy(mien_expresser* expresser);

/* Memory. An expresser from mien_expresser_create, and every agent of mien_crowd_create,
 * owns layer storage (mixed emotions, driven controls, region gains, look-at, the living
 * face), allocated at creation: mien_expresser_size() + mien_layers_size() bytes. A
 * crowd agent made without it (mien_crowd_create_layered) takes mien_expresser_size()
 * bytes (<= 1 KB) and plays one emotion at a time: mien_blend answers
 * MIEN_EXPRESS_NO_LAYERS, mien_drive, mien_set_region_gain and enabling the living face
 * with mien_set_liveliness answer MIEN_ERR_INVALID_ARGUMENT, mien_look_at does nothing;
 * nothing changes. docs/runtime.md, "Agents and their layers". */
MIEN_API size_t mien_expresser_size(void); /* sizeof(mien::Expresser) */
MIEN_API size_t mien_layers_size(void);    /* sizeof(mien::Layers): one agent's layer storage */
MIEN_API int32_t mien_expresser_has_layers(const mien_expresser* e); /* 1 or 0 (NULL: 0) */

/* Plays a variant of `emotion` at `intensity` in [0,1] (outside or NaN: clamped, and the
 * status says so). MIEN_EXPRESS_INVALID_ARGUMENT for a NULL expresser or an emotion
 * outside mien_emotion: the face goes on as it was (the result names what it shows). */
MIEN_API mien_express_result mien_express(mien_expresser* e, int32_t emotion, float intensity);
/* Mixes `emotion` in at `intensity`, fading over fade_seconds (>= 0); same answers. */
MIEN_API mien_express_result mien_blend(mien_expresser* e, int32_t emotion, float intensity,
                                        float fade_seconds);
/* How much of `emotion` is mixed in now, in [0,1], into *amount. */
MIEN_API mien_status mien_blend_amount(const mien_expresser* e, int32_t emotion, float* amount);
MIEN_API mien_status mien_drive(mien_expresser* e, size_t control, float amount, float seconds,
                                mien_error* error);
/* Region calls: MIEN_ERR_INVALID_ARGUMENT for a NULL expresser or out-pointer, or a region
 * outside mien_region (nothing changes). Gains are in [0,1] (outside: clamped), reached
 * over `seconds` (>= 0). A given region's controls are left to the caller by write_to. */
MIEN_API mien_status mien_set_region_gain(mien_expresser* e, int32_t region, float gain, float seconds);
MIEN_API mien_status mien_region_gain(const mien_expresser* e, int32_t region, float* gain);
MIEN_API mien_status mien_give_region(mien_expresser* e, int32_t region);
MIEN_API mien_status mien_claim_region(mien_expresser* e, int32_t region);
MIEN_API mien_status mien_owns_region(const mien_expresser* e, int32_t region, int32_t* owned);
MIEN_API void mien_look_at(mien_expresser* e, float yaw_degrees, float pitch_degrees);
MIEN_API void mien_look_ahead(mien_expresser* e);
MIEN_API void mien_set_speaking(mien_expresser* e, int32_t speaking);
MIEN_API mien_status mien_set_liveliness(mien_expresser* e, const mien_liveliness_options* options,
                                         mien_error* error);
MIEN_API mien_liveliness_status mien_liveliness(const mien_expresser* e);

/* Advances time by dt seconds and recomputes the weights. */
MIEN_API void mien_update(mien_expresser* e, float dt);
/* Copies the current weights (one per bank control, in [0,1]) into `out` and returns
 * the control count. When `capacity` is smaller than it, nothing is written. */
MIEN_API size_t mien_weights(const mien_expresser* e, float* out, size_t capacity);
/* mien_update(e, dt) then mien_weights(e, out, capacity), in one call: one crossing per
 * agent per frame where a call costs as much as the update (C# P/Invoke, JavaScript into
 * WebAssembly). Time advances even when `capacity` is too small (nothing written then). */
MIEN_API size_t mien_update_weights(mien_expresser* e, float dt, float* out, size_t capacity);
/* Like mien_weights for the controls of owned regions only; the others stay untouched. */
MIEN_API size_t mien_write_to(const mien_expresser* e, float* controls, size_t capacity);
MIEN_API mien_emotion mien_expresser_emotion(const mien_expresser* e);
MIEN_API int32_t mien_expresser_variant(const mien_expresser* e);
MIEN_API mien_phase mien_expresser_phase(const mien_expresser* e);

/* ---- crowds: many agents in one array ----------------------------------------------- */

/* `count` agents with `options` (NULL: defaults), agent i seeded options.seed + i. */
MIEN_API mien_status mien_crowd_create(const mien_bank* bank, size_t count, const mien_expresser_options* options,
                                       mien_crowd** out, mien_error* error);
/* The same with layer storage for agents [0, layered_count) only (layered_count <= count,
 * else MIEN_ERR_INVALID_ARGUMENT); the others are single-emotion agents of
 * mien_expresser_size() bytes. Options that enable the living face need
 * layered_count == count (else MIEN_ERR_INVALID_ARGUMENT). mien_crowd_create is this with
 * layered_count = count. Put the agents that need layers first. */
MIEN_API mien_status mien_crowd_create_layered(const mien_bank* bank, size_t count, size_t layered_count,
                                               const mien_expresser_options* options, mien_crowd** out,
                                               mien_error* error);
MIEN_API void mien_crowd_destroy(mien_crowd* crowd);
MIEN_API size_t mien_crowd_size(const mien_crowd* crowd);
/* Agent `index` (owned by the crowd; NULL when out of range): every agent call works on it. */
MIEN_API mien_expresser* mien_crowd_agent(mien_crowd* crowd, size_t index);
/* Updates agents [first, first + count) by dt (clamped to the crowd): mien::update_all,
 * which runs the living face's per-frame filters for 4 agents at once (SSE2; 8 with
 * AVX2 when libmien is built with it) and gives the same weights, to the last bit, as
 * mien_update on each agent. Disjoint ranges may be updated from different threads at
 * once. */
MIEN_API void mien_crowd_update(mien_crowd* crowd, size_t first, size_t count, float dt);
/* Copies the weights of agents [first, first + count) (clamped to the crowd) into `out`,
 * agent first + i at out[i * stride]; `out` holds (agents copied) x stride floats. One
 * call for a range, as mien_crowd_update: what a binding with a costly call (C#, Python)
 * uses per frame. Returns the number of agents copied; 0, writing nothing, for a NULL
 * crowd or out, or a stride below the bank's control count. */
MIEN_API size_t mien_crowd_weights(const mien_crowd* crowd, size_t first, size_t count, float* out, size_t stride);

/* ---- rig maps: bank controls -> a rig's morph targets ------------------------------ */

MIEN_API void mien_rig_map_options_init(mien_rig_map_options* options);
/* `target_names`: the rig's morph-target names in its order. options NULL: defaults. */
MIEN_API mien_status mien_rig_map_build(const mien_bank* bank, const char* const* target_names, size_t target_count,
                                        const mien_rig_map_options* options, mien_rig_map** out,
                                        mien_error* error);
MIEN_API void mien_rig_map_destroy(mien_rig_map* map);
MIEN_API size_t mien_rig_map_target_count(const mien_rig_map* map);
/* Bank controls that drive no target: copies up to `capacity` indices, returns how many there are. */
MIEN_API size_t mien_rig_map_unmapped_controls(const mien_rig_map* map, uint16_t* out, size_t capacity);
/* Rig targets no control drives (e.g. ARKit tongueOut): copies up to `capacity` target
 * indices (into the build's target_names), returns how many there are. */
MIEN_API size_t mien_rig_map_undriven_targets(const mien_rig_map* map, uint16_t* out, size_t capacity);
/* target_weights[t] = clamp(sum of weight x control_weights[c], 0, 1). Buffers shorter
 * than the map's control or target count: MIEN_ERR_INVALID_ARGUMENT, nothing written. */
MIEN_API mien_status mien_rig_map_apply(const mien_rig_map* map, const float* control_weights, size_t control_count,
                                        float* target_weights, size_t target_count);

#ifdef __cplusplus
}
#endif

#endif /* MIEN_MIEN_H */
