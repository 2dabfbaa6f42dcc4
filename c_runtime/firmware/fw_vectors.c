/*
 * fw_vectors.c -- runs the verification vectors of hx_vectors.h through every public entry point on
 * the target and reports, per function, the largest error against the independent reference (scaled
 * as hexgen.check.vectors documents) and the largest difference from the host build's outputs.
 * On bare metal it also reports the stack each entry point used (painting) and instructions per call
 * (fw_io.h). Prints only with hx_real arithmetic, so a float image contains no double code at all.
 *
 * Output, one line each (parsed by hexgen.build.firmware):
 *   VEC <function> <vectors> <max error> <tolerance> <max |out - host| / scale> PASS|FAIL
 *   STACK <function> <bytes>        INSN <function> <instructions per call>     CAL <ticks> <instructions>
 *   RESULT PASS|FAIL
 */
#include <stddef.h>

#include "fw_io.h"
#include "hexgen.h"
#include "hx_control.h"
#include "hx_fdp.h"
#include "hx_vectors.h"
#include "fw_dispatch.h"

#define MAX_OUT FW_MAX_OUT
#define REPEATS 20


static void put_uint(unsigned long v) {
  char buf[24];
  int i = 22;
  buf[23] = 0;
  do {
    buf[i--] = (char)('0' + (int)(v % 10u));
    v /= 10u;
  } while (v && i >= 0);
  fw_write(buf + i + 1);
}

/* x in the form d.ddde[+-]XX, with hx_real arithmetic only. */
static void put_real(hx_real x) {
  char buf[16];
  int e = 0, k = 0, d;
  if (x != x) {
    fw_write("nan");
    return;
  }
  if (x < 0) {
    buf[k++] = '-';
    x = -x;
  }
  if (x > (hx_real)1e30) {
    fw_write(k ? "-inf" : "inf");
    return;
  }
  if (x > 0) {
    while (x >= 10) { x /= 10; ++e; }
    while (x < 1) { x *= 10; --e; }
  }
  x += (hx_real)0.0005;   /* round to 3 decimals */
  if (x >= 10) { x /= 10; ++e; }
  d = (int)x;
  buf[k++] = (char)('0' + d);
  buf[k++] = '.';
  for (d = 0; d < 3; ++d) {
    int digit;
    x = (x - (hx_real)(int)x) * 10;
    digit = (int)x;
    buf[k++] = (char)('0' + (digit > 9 ? 9 : digit));
  }
  buf[k++] = 'e';
  buf[k++] = e < 0 ? '-' : '+';
  if (e < 0) e = -e;
  buf[k++] = (char)('0' + e / 10);
  buf[k++] = (char)('0' + e % 10);
  buf[k] = 0;
  fw_write(buf);
}

/* Ticks for a loop of 2 000 000 instructions (1 000 000 x subs + bne), to calibrate TICKS lines. */
static void calibrate(void) {
#if defined(__arm__) && defined(__thumb2__)
  unsigned long t0, t1;
  if (fw_ticks_per_kilo_instruction() == 0) return;
  t0 = fw_ticks();
  __asm__ volatile(
      "mov r0, %0\n"
      "1: subs r0, r0, #1\n"
      "bne 1b\n" ::"r"(1000000)
      : "r0", "cc");
  t1 = fw_ticks();
  fw_write("CAL ");
  put_uint(t1 - t0);
  fw_write(" 2000000\n");
#endif
}

int main(void) {
  hx_real out[MAX_OUT];
  hx_real worst[HX_NUM_FUNCTIONS], host_diff[HX_NUM_FUNCTIONS], tol[HX_NUM_FUNCTIONS];
  int count[HX_NUM_FUNCTIONS], first[HX_NUM_FUNCTIONS], bad[HX_NUM_FUNCTIONS], failed = 0, i, k, f;
  for (f = 0; f < HX_NUM_FUNCTIONS; ++f) {
    worst[f] = host_diff[f] = tol[f] = 0;
    count[f] = bad[f] = 0;
    first[f] = -1;
  }
  for (i = 0; i < HX_NUM_VECTORS; ++i) {
    const hx_vector *v = &hx_vectors[i];
    hx_real err = 0, diff = 0;
    int status;
    for (k = 0; k < v->n_ref; ++k) out[k] = 0;
    status = fw_run(v, out);
    for (k = 0; k < v->n_ref; ++k) {
      hx_real e = out[k] - hx_vec_ref[v->ref + k], d = out[k] - hx_vec_host[v->ref + k];
      if (e < 0) e = -e;
      if (d < 0) d = -d;
      if (!(e <= err)) err = e;   /* NaN propagates */
      if (!(d <= diff)) diff = d;
    }
    err /= v->scale;
    diff /= v->scale;
    f = v->function;
    if (first[f] < 0) first[f] = i;
    ++count[f];
    tol[f] = v->tolerance;
    if (!(err <= worst[f])) worst[f] = err;
    if (!(diff <= host_diff[f])) host_diff[f] = diff;
    if (status != HX_OK || !(err <= v->tolerance)) ++bad[f];
  }
  for (f = 0; f < HX_NUM_FUNCTIONS; ++f) {
    if (!count[f]) continue;
    fw_write("VEC ");
    fw_write(hx_function_names[f]);
    fw_write(" ");
    put_uint((unsigned long)count[f]);
    fw_write(" ");
    put_real(worst[f]);
    fw_write(" ");
    put_real(tol[f]);
    fw_write(" ");
    put_real(host_diff[f]);
    fw_write(bad[f] ? " FAIL\n" : " PASS\n");
    failed |= bad[f] != 0;
  }
  calibrate();
  for (f = 0; f < HX_NUM_FUNCTIONS; ++f) {
    const hx_vector *v;
    if (first[f] < 0) continue;
    v = &hx_vectors[first[f]];
    fw_stack_paint();
    (void)fw_run(v, out);
    if (fw_stack_used()) {
      fw_write("STACK ");
      fw_write(hx_function_names[f]);
      fw_write(" ");
      put_uint(fw_stack_used());
      fw_write("\n");
    }
    if (fw_ticks_per_kilo_instruction()) {
      unsigned long t0 = fw_ticks(), t1;
      for (k = 0; k < REPEATS; ++k) (void)fw_run(v, out);
      t1 = fw_ticks();
      fw_write("TICKS ");
      fw_write(hx_function_names[f]);
      fw_write(" ");
      put_uint(t1 - t0);
      fw_write(" ");
      put_uint(REPEATS);
      fw_write("\n");
    }
  }
  fw_write(failed ? "RESULT FAIL\n" : "RESULT PASS\n");
  return failed;
}
