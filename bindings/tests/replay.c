/* bindings/tests/replay.c — the native reference the bindings are compared with: plays
 * a script of C API calls (sequence.txt) on a bank through mien/mien.h and prints what
 * each call answers, weights as the hex bits of each float, so the JavaScript (WASM) and
 * C# bindings, playing the same script, must print the same text to the last bit.
 *
 *   mien_bindings_replay BANK SCRIPT      play SCRIPT on BANK
 *   mien_bindings_replay --open FILE...   open each file as a bank: "FILE: ok" or
 *                                         "FILE: refused: <status>: <message>"
 *
 * Script lines (blank lines and # comments skipped; emotions and regions by index):
 *   seed N | liveliness 0|1 | create | express E I | blend E I FADE | look YAW PITCH |
 *   ahead | speaking 0|1 | gain REGION GAIN SECONDS | update DT N |
 *   rig NAME... | apply
 * express/blend print "express STATUS EMOTION VARIANT"; update prints "weights" and the
 * bits after its N-th update; apply prints "targets" and the rig map's output bits. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
