/*
 * fw_count.c -- calls the entry point of the first verification vector of one function REPEATS times:
 *
 *   fw_count FUNCTION_ID REPEATS
 *
 * Run twice under `qemu-aarch64 -singlestep -d exec,nochain` (one translation block, hence one logged
 * "Trace" line, per guest instruction), with REPEATS = 0 and N: the difference of the line counts over N
 * is the instructions per call, callees and libm included (hexgen.build.firmware).
 */
#include <stdlib.h>

#include "hx_vectors.h"
#include "fw_dispatch.h"

int main(int argc, char **argv) {
  hx_real out[FW_MAX_OUT];
  int function, repeats, i;
  if (argc < 3) return 2;
  function = atoi(argv[1]);
  repeats = atoi(argv[2]);
  for (i = 0; i < HX_NUM_VECTORS; ++i) {
    if (hx_vectors[i].function == function) {
      int k;
      for (k = 0; k < repeats; ++k) (void)fw_run(&hx_vectors[i], out);
      return 0;
    }
  }
  return 1;
}
