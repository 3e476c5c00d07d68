// mien_c.cpp — the C API (mien/mien.h) over the C++ runtime: handles are the C++
// objects themselves behind opaque pointers, allocated with nothrow new at set-up
// only; every other call forwards to the C++ call of the same name. No exceptions
// (-fno-exceptions), no I/O, no global state.
#include "mien/mien.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <new>
#include <string_view>

#include "mien/mien.hpp"

// The C enums mirror the C++ ones value for value.
static_assert(MIEN_ERR_EMPTY == static_cast<int>(mien::Errc::Empty));
static_assert(MIEN_ERR_INVALID_ARGUMENT == static_cast<int>(mien::Errc::InvalidArgument));
static_assert(MIEN_ERR_CHECKSUM_MISMATCH == static_cast<int>(mien::Errc::ChecksumMismatch));
static_assert(MIEN_ERR_CAPACITY_EXCEEDED == static_cast<int>(mien::Errc::CapacityExceeded));
static_assert(MIEN_DISGUST == static_cast<int>(mien::Emotion::Disgust));
static_assert(MIEN_ANGER == static_cast<int>(mien::Emotion::Anger));
static_assert(MIEN_REGION_TURNS == static_cast<int>(mien::Region::Turns));
static_assert(MIEN_REGION_MOUTH == static_cast<int>(mien::Region::Mouth));
static_assert(MIEN_AFTER_PLAY_RELAX == static_cast<int>(mien::AfterPlay::Relax));
static_assert(MIEN_EXPRESS_NO_FREE_SLOT == static_cast<int>(mien::ExpressStatus::NoFreeSlot));
static_assert(MIEN_EXPRESS_NO_LAYERS == static_cast<int>(mien::ExpressStatus::NoLayers));
static_assert(MIEN_PHASE_RELAX == static_cast<int>(mien::Phase::Relax));
static_assert(MIEN_ERROR_MESSAGE_SIZE == sizeof(mien::Error::message));

// A crowd: the agents in one array, as update_all wants them, and the layer storage of
// the first `layered` of them in another (mien_crowd_create: every agent).
struct mien_crowd {
  mien::Expresser* agents = nullptr;
  mien::Layers* layers = nullptr;
  std::size_t count = 0;
  std::size_t layered = 0;
};

namespace {

using mien::Emotion;
using mien::Region;

mien::Bank* cpp(mien_bank* b) { return reinterpret_cast<mien::Bank*>(b); }
const mien::Bank* cpp(const mien_bank* b) { return reinterpret_cast<const mien::Bank*>(b); }
mien::Expresser* cpp(mien_expresser* e) { return reinterpret_cast<mien::Expresser*>(e); }
const mien::Expresser* cpp(const mien_expresser* e) { return reinterpret_cast<const mien::Expresser*>(e); }
mien::RigMap* cpp(mien_rig_map* m) { return reinterpret_cast<mien::RigMap*>(m); }
const mien::RigMap* cpp(const mien_rig_map* m) { return reinterpret_cast<const mien::RigMap*>(m); }

mien_status fail(mien_error* error, const mien::Error& e) {
  const auto code = static_cast<mien_status>(e.code);
  if (error) {
    error->code = code;
    static_assert(sizeof(error->message) == sizeof(e.message));
    std::memcpy(error->message, e.message, sizeof(e.message));
  }
  return code;
}

mien_status fail(mien_error* error, mien_status code, const char* message) {
  if (error) {
    error->code = code;
    std::snprintf(error->message, sizeof(error->message), "%s", message);
  }
  return code;
}

mien_status ok(mien_error* error) {
  if (error) {
    error->code = MIEN_OK;
    error->message[0] = '\0';
  }
  return MIEN_OK;
}

// A C emotion or region value outside its enum is refused by every call (mien.h).
bool valid_emotion(int32_t e) { return e >= 0 && static_cast<std::size_t>(e) < mien::kEmotionCount; }
bool valid_region(int32_t r) { return r >= 0 && static_cast<std::size_t>(r) < mien::kRegionCount; }
Emotion emotion_of(int32_t e) { return static_cast<Emotion>(e); }
Region region_of(int32_t r) { return static_cast<Region>(r); }

mien_express_result to_c(const mien::ExpressResult& r) {
  return {static_cast<mien_express_status>(r.status), static_cast<mien_emotion>(r.emotion),
          static_cast<int32_t>(r.variant)};
}

mien_liveliness_options to_c(const mien::LivelinessOptions& o) {
  mien_liveliness_options c{};
  c.enabled = o.enabled ? 1 : 0;
  c.blink = o.blink;
  c.gaze = o.gaze;
  c.breathing = o.breathing;
  c.head_motion = o.head_motion;
  c.stillness = o.stillness;
  c.breaths_per_minute = o.breaths_per_minute;
  c.eye_yaw_degrees = o.gaze_options.eye_yaw_degrees;
  c.eye_pitch_degrees = o.gaze_options.eye_pitch_degrees;
  c.head_yaw_degrees = o.gaze_options.head_yaw_degrees;
  c.head_pitch_degrees = o.gaze_options.head_pitch_degrees;
  return c;
}

// The C dials over the C++ defaults (the statistics the C API does not expose).
mien::LivelinessOptions to_cpp(const mien_liveliness_options& c) {
  mien::LivelinessOptions o;
  o.enabled = c.enabled != 0;
  o.blink = c.blink;
  o.gaze = c.gaze;
  o.breathing = c.breathing;
  o.head_motion = c.head_motion;
  o.stillness = c.stillness;
  o.breaths_per_minute = c.breaths_per_minute;
  o.gaze_options.eye_yaw_degrees = c.eye_yaw_degrees;
  o.gaze_options.eye_pitch_degrees = c.eye_pitch_degrees;
  o.gaze_options.head_yaw_degrees = c.head_yaw_degrees;
  o.gaze_options.head_pitch_degrees = c.head_pitch_degrees;
  return o;
}

mien::ExpresserOptions to_cpp(const mien_expresser_options* c) {
  mien::ExpresserOptions o;
  if (!c) return o;
  o.seed = c->seed;
  o.transition_seconds = c->transition_seconds;
  o.after_play = static_cast<mien::AfterPlay>(c->after_play);
  o.relax_seconds = c->relax_seconds;
  o.max_gain = c->max_gain;
  o.rating_preference = c->rating_preference;
  o.intensity_width = c->intensity_width;
  o.liveliness = to_cpp(c->liveliness);
  return o;
}

// What a refused express/blend answers: the face goes on showing what it showed.
mien_express_result refused(const mien_expresser* e) {
  if (!e) return {MIEN_EXPRESS_INVALID_ARGUMENT, MIEN_NEUTRAL, -1};
  return {MIEN_EXPRESS_INVALID_ARGUMENT, static_cast<mien_emotion>(cpp(e)->emotion()),
          static_cast<int32_t>(cpp(e)->variant())};
}

bool valid_after_play(const mien_expresser_options* c) {
  return !c || (c->after_play >= MIEN_AFTER_PLAY_HOLD && c->after_play <= MIEN_AFTER_PLAY_RELAX);
}

}  // namespace

extern "C" {

uint32_t mien_abi_version(void) { return MIEN_ABI_VERSION; }
const char* mien_version(void) { return MIEN_VERSION_STRING; }
uint32_t mien_bank_format_version(void) { return mien::kBankFormatVersion; }

const char* mien_status_name(int32_t status) {
  if (status == MIEN_OK) return "ok";
  if (status == MIEN_ERR_OUT_OF_MEMORY) return "out of memory";
  if (status < MIEN_ERR_EMPTY || status > MIEN_ERR_INVALID_ARGUMENT) return "unknown";
  return mien::errc_name(static_cast<mien::Errc>(status)).data();  // static NUL-terminated literals
}

// --- banks ------------------------------------------------------------------------------

mien_status mien_bank_open(const void* data, size_t size, mien_bank** out, mien_error* error) {
  if (!out) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!data && size) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "data is NULL");
  auto opened = mien::Bank::open(data, size);
  if (!opened) return fail(error, opened.error());
  auto* bank = new (std::nothrow) mien::Bank(opened.value());
  if (!bank) return fail(error, MIEN_ERR_OUT_OF_MEMORY, "out of memory for the bank handle");
  *out = reinterpret_cast<mien_bank*>(bank);
  return ok(error);
}

void mien_bank_close(mien_bank* bank) { delete cpp(bank); }

size_t mien_bank_control_count(const mien_bank* bank) { return bank ? cpp(bank)->control_count() : 0; }

size_t mien_bank_control_name(const mien_bank* bank, size_t index, char* buffer, size_t capacity) {
  if (!bank || index >= cpp(bank)->control_count()) {
    if (buffer && capacity) buffer[0] = '\0';
    return 0;
  }
  const std::string_view name = cpp(bank)->control(index);
  if (buffer && capacity) {
    const std::size_t n = std::min(name.size(), capacity - 1);
    std::memcpy(buffer, name.data(), n);
    buffer[n] = '\0';
  }
  return name.size();
}

int32_t mien_bank_find_control(const mien_bank* bank, const char* name) {
  if (!bank || !name) return -1;
  return cpp(bank)->find_control(name);
}

mien_status mien_bank_variant_count(const mien_bank* bank, int32_t emotion, size_t* count) {
  if (count) *count = 0;
  if (!bank || !count || !valid_emotion(emotion)) return MIEN_ERR_INVALID_ARGUMENT;
  *count = cpp(bank)->variant_count(emotion_of(emotion));
  return MIEN_OK;
}

mien_timing mien_bank_timing(const mien_bank* bank) {
  const mien::Timing t = bank ? cpp(bank)->timing() : mien::Timing{};
  return {t.fps, t.frames_per_key, t.hold_frames};
}

// --- one agent ----------------------------------------------------------------------------

void mien_expresser_options_init(mien_expresser_options* options) {
  if (!options) return;
  const mien::ExpresserOptions o;
  *options = {};
  options->seed = o.seed;
  options->transition_seconds = o.transition_seconds;
  options->after_play = static_cast<int32_t>(o.after_play);
  options->relax_seconds = o.relax_seconds;
  options->max_gain = o.max_gain;
  options->rating_preference = o.rating_preference;
  options->intensity_width = o.intensity_width;
  options->liveliness = to_c(o.liveliness);
}

mien_status mien_expresser_create(const mien_bank* bank, const mien_expresser_options* options,
                                  mien_expresser** out, mien_error* error) {
  if (!out) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!bank) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "bank is NULL");
  if (!valid_after_play(options)) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "after_play is not a mien_after_play");
  // A C expresser owns its layer storage, allocated here: every call works on it.
  auto made = mien::LayeredExpresser::create(*cpp(bank), to_cpp(options));
  if (!made) return fail(error, made.error());
  auto* e = new (std::nothrow) mien::LayeredExpresser(made.value());
  if (!e) return fail(error, MIEN_ERR_OUT_OF_MEMORY, "out of memory for the expresser");
  *out = reinterpret_cast<mien_expresser*>(static_cast<mien::Expresser*>(e));
  return ok(error);
}

void mien_expresser_destroy(mien_expresser* e) { delete static_cast<mien::LayeredExpresser*>(cpp(e)); }

size_t mien_expresser_size(void) { return sizeof(mien::Expresser); }
size_t mien_layers_size(void) { return sizeof(mien::Layers); }
int32_t mien_expresser_has_layers(const mien_expresser* e) { return e && cpp(e)->has_layers() ? 1 : 0; }

mien_express_result mien_express(mien_expresser* e, int32_t emotion, float intensity) {
  if (!e || !valid_emotion(emotion)) return refused(e);
  return to_c(cpp(e)->express(emotion_of(emotion), intensity));
}

mien_express_result mien_blend(mien_expresser* e, int32_t emotion, float intensity, float fade_seconds) {
  if (!e || !valid_emotion(emotion)) return refused(e);
  return to_c(cpp(e)->blend(emotion_of(emotion), intensity, fade_seconds));
}

mien_status mien_blend_amount(const mien_expresser* e, int32_t emotion, float* amount) {
  if (amount) *amount = 0.0f;
  if (!e || !amount || !valid_emotion(emotion)) return MIEN_ERR_INVALID_ARGUMENT;
  *amount = cpp(e)->blend_amount(emotion_of(emotion));
  return MIEN_OK;
}

mien_status mien_drive(mien_expresser* e, size_t control, float amount, float seconds, mien_error* error) {
  if (!e) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "expresser is NULL");
  if (mien::Status s = cpp(e)->drive(control, amount, seconds); !s) return fail(error, s.error());
  return ok(error);
}

mien_status mien_set_region_gain(mien_expresser* e, int32_t region, float gain, float seconds) {
  if (!e || !valid_region(region)) return MIEN_ERR_INVALID_ARGUMENT;
  return cpp(e)->set_region_gain(region_of(region), gain, seconds) ? MIEN_OK : MIEN_ERR_INVALID_ARGUMENT;
}

mien_status mien_region_gain(const mien_expresser* e, int32_t region, float* gain) {
  if (gain) *gain = 0.0f;
  if (!e || !gain || !valid_region(region)) return MIEN_ERR_INVALID_ARGUMENT;
  *gain = cpp(e)->region_gain(region_of(region));
  return MIEN_OK;
}

mien_status mien_give_region(mien_expresser* e, int32_t region) {
  if (!e || !valid_region(region)) return MIEN_ERR_INVALID_ARGUMENT;
  cpp(e)->give_region(region_of(region));
  return MIEN_OK;
}

mien_status mien_claim_region(mien_expresser* e, int32_t region) {
  if (!e || !valid_region(region)) return MIEN_ERR_INVALID_ARGUMENT;
  cpp(e)->claim_region(region_of(region));
  return MIEN_OK;
}

mien_status mien_owns_region(const mien_expresser* e, int32_t region, int32_t* owned) {
  if (owned) *owned = 0;
  if (!e || !owned || !valid_region(region)) return MIEN_ERR_INVALID_ARGUMENT;
  *owned = cpp(e)->owns(region_of(region)) ? 1 : 0;
  return MIEN_OK;
}

void mien_look_at(mien_expresser* e, float yaw_degrees, float pitch_degrees) {
  if (e) cpp(e)->look_at(yaw_degrees, pitch_degrees);
}

void mien_look_ahead(mien_expresser* e) {
  if (e) cpp(e)->look_ahead();
}

void mien_set_speaking(mien_expresser* e, int32_t speaking) {
  if (e) cpp(e)->set_speaking(speaking != 0);
}

mien_status mien_set_liveliness(mien_expresser* e, const mien_liveliness_options* options, mien_error* error) {
  if (!e) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "expresser is NULL");
  if (!options) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "options is NULL");
  if (mien::Status s = cpp(e)->set_liveliness(to_cpp(*options)); !s) return fail(error, s.error());
  return ok(error);
}

mien_liveliness_status mien_liveliness(const mien_expresser* e) {
  mien_liveliness_status c{};
  if (!e) return c;
  const mien::LivelinessStatus s = cpp(e)->liveliness();
  c.blinks = s.blinks;
  c.blinking = s.blinking ? 1 : 0;
  c.eye_contact = s.eye_contact ? 1 : 0;
  c.eye_yaw = s.eye_yaw;
  c.eye_pitch = s.eye_pitch;
  c.head_yaw = s.head_yaw;
  c.head_pitch = s.head_pitch;
  return c;
}

void mien_update(mien_expresser* e, float dt) {
  if (e) cpp(e)->update(dt);
}

size_t mien_weights(const mien_expresser* e, float* out, size_t capacity) {
  if (!e) return 0;
  const auto w = cpp(e)->weights();
  if (out && capacity >= w.size()) std::copy(w.begin(), w.end(), out);
  return w.size();
}

size_t mien_update_weights(mien_expresser* e, float dt, float* out, size_t capacity) {
  mien_update(e, dt);
  return mien_weights(e, out, capacity);
}

size_t mien_write_to(const mien_expresser* e, float* controls, size_t capacity) {
  if (!e) return 0;
  if (controls) cpp(e)->write_to({controls, capacity});
  return cpp(e)->weights().size();
}

mien_emotion mien_expresser_emotion(const mien_expresser* e) {
  return e ? static_cast<mien_emotion>(cpp(e)->emotion()) : MIEN_NEUTRAL;
}

int32_t mien_expresser_variant(const mien_expresser* e) { return e ? cpp(e)->variant() : -1; }

mien_phase mien_expresser_phase(const mien_expresser* e) {
  return e ? static_cast<mien_phase>(cpp(e)->phase()) : MIEN_PHASE_REST;
}

// --- crowds ---------------------------------------------------------------------------------

mien_status mien_crowd_create_layered(const mien_bank* bank, size_t count, size_t layered_count,
                                      const mien_expresser_options* options, mien_crowd** out, mien_error* error) {
  if (!out) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!bank) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "bank is NULL");
  if (!valid_after_play(options)) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "after_play is not a mien_after_play");
  if (layered_count > count) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "layered_count is more than count");
  mien::ExpresserOptions o = to_cpp(options);
  if (o.liveliness.enabled && layered_count < count)
    return fail(error, MIEN_ERR_INVALID_ARGUMENT,
                "liveliness.enabled needs layer storage for every agent (layered_count = count)");
  mien::Layers probe;
  auto first = mien::Expresser::create(*cpp(bank), o, probe);  // checks the options once
  if (!first) return fail(error, first.error());
  auto* crowd = new (std::nothrow) mien_crowd;
  if (!crowd) return fail(error, MIEN_ERR_OUT_OF_MEMORY, "out of memory for the crowd");
  crowd->agents = count ? new (std::nothrow) mien::Expresser[count] : nullptr;
  crowd->layers = layered_count ? new (std::nothrow) mien::Layers[layered_count] : nullptr;
  if ((count && !crowd->agents) || (layered_count && !crowd->layers)) {
    delete[] crowd->agents;
    delete[] crowd->layers;
    delete crowd;
    return fail(error, MIEN_ERR_OUT_OF_MEMORY, "out of memory for the crowd's agents");
  }
  crowd->count = count;
  crowd->layered = layered_count;
  const std::uint64_t seed = o.seed;
  for (std::size_t i = 0; i < count; ++i) {  // same options: cannot fail
    o.seed = seed + i;
    crowd->agents[i] = i < layered_count ? mien::Expresser::create(*cpp(bank), o, crowd->layers[i]).value()
                                         : mien::Expresser::create(*cpp(bank), o).value();
  }
  *out = crowd;
  return ok(error);
}

mien_status mien_crowd_create(const mien_bank* bank, size_t count, const mien_expresser_options* options,
                              mien_crowd** out, mien_error* error) {
  return mien_crowd_create_layered(bank, count, count, options, out, error);
}

void mien_crowd_destroy(mien_crowd* crowd) {
  if (!crowd) return;
  delete[] crowd->agents;
  delete[] crowd->layers;
  delete crowd;
}

size_t mien_crowd_size(const mien_crowd* crowd) { return crowd ? crowd->count : 0; }

mien_expresser* mien_crowd_agent(mien_crowd* crowd, size_t index) {
  if (!crowd || index >= crowd->count) return nullptr;
  return reinterpret_cast<mien_expresser*>(&crowd->agents[index]);
}

void mien_crowd_update(mien_crowd* crowd, size_t first, size_t count, float dt) {
  if (!crowd || first >= crowd->count) return;
  const std::size_t n = std::min(count, crowd->count - first);
  mien::update_all({crowd->agents + first, n}, dt);
}

size_t mien_crowd_weights(const mien_crowd* crowd, size_t first, size_t count, float* out, size_t stride) {
  if (!crowd || !out || first >= crowd->count) return 0;
  const std::size_t n = std::min(count, crowd->count - first);
  if (n && stride < crowd->agents[first].weights().size()) return 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto w = crowd->agents[first + i].weights();
    std::copy(w.begin(), w.end(), out + i * stride);
  }
  return n;
}

// --- rig maps -------------------------------------------------------------------------------

void mien_rig_map_options_init(mien_rig_map_options* options) {
  if (!options) return;
  const mien::RigMapOptions o;
  *options = {};
  options->arkit = o.arkit ? 1 : 0;
  options->expand_composites = o.expand_composites ? 1 : 0;
}

mien_status mien_rig_map_build(const mien_bank* bank, const char* const* target_names, size_t target_count,
                               const mien_rig_map_options* options, mien_rig_map** out, mien_error* error) {
  if (!out) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "out is NULL");
  *out = nullptr;
  if (!bank) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "bank is NULL");
  if (!target_names && target_count) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "target_names is NULL");
  if (target_count > mien::kMaxRigTargets)
    return fail(error, mien::make_error(mien::Errc::CapacityExceeded, "the rig has %zu targets; at most %zu",
                                        target_count, mien::kMaxRigTargets));
  const std::size_t rows = options ? options->user_row_count : 0;
  if (rows && !options->user_rows) return fail(error, MIEN_ERR_INVALID_ARGUMENT, "user_rows is NULL");
  if (rows > mien::kMaxRigMapEntries)
    return fail(error, mien::make_error(mien::Errc::CapacityExceeded, "%zu user rows; at most %zu", rows,
                                        mien::kMaxRigMapEntries));
  // Set-up: the names as views, in scratch the size of the capacities (freed on return).
  struct Scratch {
    std::array<std::string_view, mien::kMaxRigTargets> targets;
    std::array<mien::MappingRow, mien::kMaxRigMapEntries> user;
  };
  auto* scratch = new (std::nothrow) Scratch;
  auto* map = new (std::nothrow) mien::RigMap;
  if (!scratch || !map) {
    delete scratch;
    delete map;
    return fail(error, MIEN_ERR_OUT_OF_MEMORY, "out of memory for the rig map");
  }
  for (std::size_t t = 0; t < target_count; ++t) {
    if (!target_names[t]) {
      delete scratch;
      delete map;
      return fail(error, mien::make_error(mien::Errc::InvalidArgument, "target name %zu is NULL", t));
    }
    scratch->targets[t] = target_names[t];
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const mien_mapping_row& row = options->user_rows[r];
    if (!row.from || !row.to) {
      delete scratch;
      delete map;
      return fail(error, mien::make_error(mien::Errc::InvalidArgument, "user row %zu has a NULL name", r));
    }
    scratch->user[r] = {row.from, row.to, row.weight};
  }
  mien::RigMapOptions o;
  if (options) {
    o.arkit = options->arkit != 0;
    o.expand_composites = options->expand_composites != 0;
    o.user = {scratch->user.data(), rows};
  }
  auto built = mien::RigMap::build(*cpp(bank), {scratch->targets.data(), target_count}, o);
  delete scratch;
  if (!built) {
    delete map;
    return fail(error, built.error());
  }
  *map = built.value();
  *out = reinterpret_cast<mien_rig_map*>(map);
  return ok(error);
}

void mien_rig_map_destroy(mien_rig_map* map) { delete cpp(map); }

size_t mien_rig_map_target_count(const mien_rig_map* map) { return map ? cpp(map)->target_count() : 0; }

size_t mien_rig_map_unmapped_controls(const mien_rig_map* map, uint16_t* out, size_t capacity) {
  if (!map) return 0;
  const auto u = cpp(map)->unmapped_controls();
  if (out) std::copy_n(u.begin(), std::min(capacity, u.size()), out);
  return u.size();
}

size_t mien_rig_map_undriven_targets(const mien_rig_map* map, uint16_t* out, size_t capacity) {
  if (!map) return 0;
  const auto u = cpp(map)->undriven_targets();
  if (out) std::copy_n(u.begin(), std::min(capacity, u.size()), out);
  return u.size();
}

mien_status mien_rig_map_apply(const mien_rig_map* map, const float* control_weights, size_t control_count,
                               float* target_weights, size_t target_count) {
  if (!map || !control_weights || !target_weights) return MIEN_ERR_INVALID_ARGUMENT;
  const mien::RigMap& m = *cpp(map);
  if (control_count < m.control_count() || target_count < m.target_count()) return MIEN_ERR_INVALID_ARGUMENT;
  m.apply({control_weights, control_count}, {target_weights, target_count});
  return MIEN_OK;
}

}  // extern "C"
