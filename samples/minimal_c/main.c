/* samples/minimal_c/main.c — the C API (mien/mien.h) from plain C99: open a bank
 * file, make one agent, express anger three times and print the weights after each
 * second of playing. mien_ctypes.py does the same from Python and prints the same
 * text; tests/capi checks both against the C++ API.
 *
 *   minimal_c BANK.mienbank [SEED]
 */
#include <stdio.h>
#include <stdlib.h>

#include "mien/mien.h"

/* The whole file in one malloc'd buffer (malloc's alignment suits a bank). */
static void* read_file(const char* path, size_t* size) {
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

int main(int argc, char** argv) {
  enum { kFrames = 60, kMaxControls = 64 };
  const float dt = 1.0f / 60.0f;
  size_t size = 0, count, c, variants = 0;
  void* data;
  mien_error error;
  mien_bank* bank = NULL;
  mien_expresser* face = NULL;
  mien_expresser_options options;
  float weights[kMaxControls];
  char name[64];
  int take, frame;

  if (argc < 2 || argc > 3) {
    fprintf(stderr, "usage: minimal_c BANK.mienbank [SEED]\n");
    return 2;
  }
  if (mien_abi_version() != MIEN_ABI_VERSION) {
    fprintf(stderr, "minimal_c: built for mien ABI %d, the library is ABI %u\n", MIEN_ABI_VERSION,
            (unsigned)mien_abi_version());
    return 1;
  }
  data = read_file(argv[1], &size);
  if (!data) {
    fprintf(stderr, "minimal_c: cannot read %s\n", argv[1]);
    return 1;
  }
  if (mien_bank_open(data, size, &bank, &error) != MIEN_OK) {
    fprintf(stderr, "minimal_c: %s: %s (%s)\n", argv[1], error.message, mien_status_name(error.code));
    free(data);
    return 1;
  }
  mien_expresser_options_init(&options);
  options.seed = argc > 2 ? strtoull(argv[2], NULL, 10) : 7u;
  if (mien_expresser_create(bank, &options, &face, &error) != MIEN_OK) {
    fprintf(stderr, "minimal_c: %s\n", error.message);
    mien_bank_close(bank);
    free(data);
    return 1;
  }
  count = mien_bank_control_count(bank);
  mien_bank_variant_count(bank, MIEN_ANGER, &variants); /* MIEN_ANGER is in range: cannot fail */
  printf("mien %s (ABI %u): %zu controls, %zu anger variants, seed %llu\n", mien_version(),
         (unsigned)mien_abi_version(), count, variants, (unsigned long long)options.seed);
  for (take = 1; take <= 3; ++take) {
    const mien_express_result r = mien_express(face, MIEN_ANGER, 0.8f);
    for (frame = 0; frame < kFrames; ++frame) mien_update(face, dt);
    if (mien_weights(face, weights, kMaxControls) != count) {
      fprintf(stderr, "minimal_c: the bank has more controls than this sample's buffer\n");
      return 1;
    }
    printf("anger #%d: variant %d\n", take, (int)r.variant);
    for (c = 0; c < count; ++c) {
      mien_bank_control_name(bank, c, name, sizeof name);
      printf("  %s %.9g\n", name, (double)weights[c]);
    }
  }
  mien_expresser_destroy(face);
  mien_bank_close(bank);
  free(data);
  return 0;
}
