/* bindings/tests/replay.c — the native reference the bindings are compared with: plays
 * a script of C API calls (sequence.txt) on a bank through mien/mien.h and prints what
 * each call answers, weights as the hex bits of each float, so the JavaScript (WASM) and
 * C# bindings, playing the same script, must print the same text to the last bit.
 *
 *   mien_bindings_replay BANK SCRIPT      play SCRIPT on BANK
 *   mien_bindings_replay --open FILE...   open each file as a bank: "FILE: ok" or
 *                                         "FILE: refused: <status>: <message>"
 *   mien_bindings_replay --bench BANK N   the bindings' benchmark points, natively
 *                                         (docs/BENCHMARKS.md, "Bindings")
 *
 * Script lines (blank lines and # comments skipped; emotions and regions by index):
 *   seed N | liveliness 0|1 | create | express E I | blend E I FADE | look YAW PITCH |
 *   ahead | speaking 0|1 | gain REGION GAIN SECONDS | update DT N |
 *   rig NAME... | apply
 * express/blend print "express STATUS EMOTION VARIANT"; update prints "weights" and the
 * bits after its N-th update; apply prints "targets" and the rig map's output bits. */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mien/mien.h"

enum { kMaxControls = 256, kMaxTargets = 256, kLine = 4096 };

static void* read_all(const char* path, size_t* size) {
  FILE* f = fopen(path, "rb");
  void* data = NULL;
  long n = 0;
  if (!f) return NULL;
  if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
    data = malloc(n > 0 ? (size_t)n : 1);
    if (data && fread(data, 1, (size_t)n, f) != (size_t)n) {
      free(data);
      data = NULL;
    }
  }
  fclose(f);
  *size = (size_t)n;
  return data;
}

static void print_bits(const char* label, const float* v, size_t n) {
  size_t i;
  printf("%s", label);
  for (i = 0; i < n; ++i) {
    uint32_t bits;
    memcpy(&bits, &v[i], sizeof bits);
    printf(" %08x", (unsigned)bits);
  }
  printf("\n");
}

static int open_each(int argc, char** argv) {
  int i;
  for (i = 2; i < argc; ++i) {
    size_t size = 0;
    void* data = read_all(argv[i], &size);
    mien_bank* bank = NULL;
    mien_error error;
    const char* name = strrchr(argv[i], '/') ? strrchr(argv[i], '/') + 1 : argv[i];
    if (!data) {
      fprintf(stderr, "replay: cannot read %s\n", argv[i]);
      return 1;
    }
    if (mien_bank_open(data, size, &bank, &error) == MIEN_OK) {
      printf("%s: ok\n", name);
      mien_bank_close(bank);
    } else {
      printf("%s: refused: %s: %s\n", name, mien_status_name(error.code), error.message);
    }
    free(data);
  }
  return 0;
}

static double now_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

static int by_value(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

/* The points bindings/js/bench/bench.mjs and bindings/csharp/tests/Replay.cs --bench
 * time, here through the C API: (1) one agent's update + weights copy 0.1 s into the
 * blend from happiness to anger (dt = 0 keeps the point fixed: bench/runtime_bench.cpp's
 * BM_CApiUpdateCopy), ns per agent-frame, as one call (mien_update_weights) and as two
 * (mien_update, mien_weights); (1b) one empty call (mien_abi_version), ns; (2) a frame of 1,000 agents with the living face
 * (mien_crowd_update at 1/60 s, then mien_crowd_weights), us per frame. Medians of 9. */
static int bench(const char* path, long n) {
  static float w[1000 * kMaxControls];
  static const int emotions[6] = {MIEN_HAPPINESS, MIEN_SADNESS, MIEN_ANGER, MIEN_FEAR, MIEN_SURPRISE, MIEN_DISGUST};
  double runs[9];
  size_t size = 0, count, i;
  void* data = read_all(path, &size);
  mien_bank* bank = NULL;
  mien_expresser* face = NULL;
  mien_crowd* crowd = NULL;
  mien_expresser_options o;
  mien_error error;
  long k;
  int r;
  if (!data || mien_bank_open(data, size, &bank, &error) != MIEN_OK) return 1;
  count = mien_bank_control_count(bank);
  mien_expresser_options_init(&o);
  o.seed = 7;
  if (mien_expresser_create(bank, &o, &face, &error) != MIEN_OK) return 1;
  mien_express(face, MIEN_HAPPINESS, 0.8f);
  for (r = 0; r < 60; ++r) mien_update(face, 1.0f / 60.0f);
  mien_express(face, MIEN_ANGER, 0.8f);
  mien_update(face, 0.1f);
  for (r = 0; r < 9; ++r) {
    const double t0 = now_ns();
    for (k = 0; k < n; ++k) mien_update_weights(face, 0.0f, w, kMaxControls);
    runs[r] = (now_ns() - t0) / (double)n;
  }
  qsort(runs, 9, sizeof runs[0], by_value);
  printf("native update+copy: %.1f ns\n", runs[4]);
  for (r = 0; r < 9; ++r) {
    const double t0 = now_ns();
    for (k = 0; k < n; ++k) {
      mien_update(face, 0.0f);
      mien_weights(face, w, kMaxControls);
    }
    runs[r] = (now_ns() - t0) / (double)n;
  }
  qsort(runs, 9, sizeof runs[0], by_value);
  printf("native update, copy (two calls): %.1f ns\n", runs[4]);
  {
    /* One empty call through the shared library's PLT: mien_abi_version. */
    unsigned sum = 0;
    for (r = 0; r < 9; ++r) {
      const double t0 = now_ns();
      for (k = 0; k < n; ++k) sum += mien_abi_version();
      runs[r] = (now_ns() - t0) / (double)n;
    }
    qsort(runs, 9, sizeof runs[0], by_value);
    printf("native empty call: %.1f ns (%s)\n", runs[4], sum ? "ok" : "?");
  }
  o.seed = 100;
  o.after_play = MIEN_AFTER_PLAY_LOOP;
  o.liveliness.enabled = 1;
  if (mien_crowd_create(bank, 1000, &o, &crowd, &error) != MIEN_OK) return 1;
  for (i = 0; i < 1000; ++i) mien_express(mien_crowd_agent(crowd, i), emotions[i % 6], 0.5f + 0.5f * (float)((i * 7919) % 100) / 100.0f);
  for (r = 0; r < 120; ++r) mien_crowd_update(crowd, 0, 1000, 1.0f / 60.0f);
  for (r = 0; r < 9; ++r) {
    const double t0 = now_ns();
    for (k = 0; k < 100; ++k) {
      mien_crowd_update(crowd, 0, 1000, 1.0f / 60.0f);
      mien_crowd_weights(crowd, 0, 1000, w, count);
    }
    runs[r] = (now_ns() - t0) / 100.0;
  }
  qsort(runs, 9, sizeof runs[0], by_value);
  printf("native crowd frame, 1000 agents: %.1f us\n", runs[4] / 1000.0);
  mien_crowd_destroy(crowd);
  mien_expresser_destroy(face);
  mien_bank_close(bank);
  free(data);
  return 0;
}

int main(int argc, char** argv) {
  static float weights[kMaxControls], targets[kMaxTargets];
  static char line[kLine], names_buf[kLine];
  const char* names[kMaxTargets];
  size_t size = 0, count, target_count = 0;
  void* data;
  FILE* script;
  mien_error error;
  mien_bank* bank = NULL;
  mien_expresser* face = NULL;
  mien_rig_map* rig = NULL;
  mien_expresser_options options;

  if (argc >= 2 && strcmp(argv[1], "--open") == 0) return open_each(argc, argv);
  if (argc == 4 && strcmp(argv[1], "--bench") == 0) return bench(argv[2], strtol(argv[3], NULL, 10));
  if (argc != 3) {
    fprintf(stderr, "usage: mien_bindings_replay BANK SCRIPT | --open FILE...\n");
    return 2;
  }
  data = read_all(argv[1], &size);
  if (!data) {
    fprintf(stderr, "replay: cannot read %s\n", argv[1]);
    return 1;
  }
  if (mien_bank_open(data, size, &bank, &error) != MIEN_OK) {
    fprintf(stderr, "replay: %s: %s\n", argv[1], error.message);
    return 1;
  }
  count = mien_bank_control_count(bank);
  if (count > kMaxControls) return 1;
  script = fopen(argv[2], "r");
  if (!script) {
    fprintf(stderr, "replay: cannot read %s\n", argv[2]);
    return 1;
  }
  mien_expresser_options_init(&options);
  while (fgets(line, sizeof line, script)) {
    char cmd[32];
    int e = 0, n = 0, flag = 0;
    float a = 0, b = 0;
    unsigned long long seed = 0;
    if (sscanf(line, "%31s", cmd) != 1 || cmd[0] == '#') continue;
    if (strcmp(cmd, "seed") == 0 && sscanf(line, "%*s %llu", &seed) == 1) {
      options.seed = seed;
    } else if (strcmp(cmd, "liveliness") == 0 && sscanf(line, "%*s %d", &flag) == 1) {
      options.liveliness.enabled = flag;
    } else if (strcmp(cmd, "create") == 0) {
      if (mien_expresser_create(bank, &options, &face, &error) != MIEN_OK) {
        fprintf(stderr, "replay: %s\n", error.message);
        return 1;
      }
    } else if (strcmp(cmd, "express") == 0 && sscanf(line, "%*s %d %f", &e, &a) == 2) {
      const mien_express_result r = mien_express(face, e, a);
      printf("express %d %d %d\n", (int)r.status, (int)r.emotion, (int)r.variant);
    } else if (strcmp(cmd, "blend") == 0 && sscanf(line, "%*s %d %f %f", &e, &a, &b) == 3) {
      const mien_express_result r = mien_blend(face, e, a, b);
      printf("express %d %d %d\n", (int)r.status, (int)r.emotion, (int)r.variant);
    } else if (strcmp(cmd, "look") == 0 && sscanf(line, "%*s %f %f", &a, &b) == 2) {
      mien_look_at(face, a, b);
    } else if (strcmp(cmd, "ahead") == 0) {
      mien_look_ahead(face);
    } else if (strcmp(cmd, "speaking") == 0 && sscanf(line, "%*s %d", &flag) == 1) {
      mien_set_speaking(face, flag);
    } else if (strcmp(cmd, "gain") == 0 && sscanf(line, "%*s %d %f %f", &e, &a, &b) == 3) {
      if (mien_set_region_gain(face, e, a, b) != MIEN_OK) printf("gain refused\n");
    } else if (strcmp(cmd, "update") == 0 && sscanf(line, "%*s %f %d", &a, &n) == 2) {
      int i;
      for (i = 0; i < n; ++i) mien_update(face, a);
      mien_weights(face, weights, kMaxControls);
      print_bits("weights", weights, count);
    } else if (strcmp(cmd, "rig") == 0) {
      char* p = names_buf;
      char* tok;
      strcpy(names_buf, line + 3);
      target_count = 0;
      for (tok = strtok(p, " \t\r\n"); tok && target_count < kMaxTargets; tok = strtok(NULL, " \t\r\n"))
        names[target_count++] = tok;
      mien_rig_map_destroy(rig);
      if (mien_rig_map_build(bank, names, target_count, NULL, &rig, &error) != MIEN_OK) {
        fprintf(stderr, "replay: %s\n", error.message);
        return 1;
      }
    } else if (strcmp(cmd, "apply") == 0) {
      mien_weights(face, weights, kMaxControls);
      if (mien_rig_map_apply(rig, weights, count, targets, target_count) != MIEN_OK) return 1;
      print_bits("targets", targets, target_count);
    } else {
      fprintf(stderr, "replay: cannot read the script line: %s", line);
      return 1;
    }
  }
  fclose(script);
  mien_rig_map_destroy(rig);
  mien_expresser_destroy(face);
  mien_bank_close(bank);
  free(data);
  return 0;
}
