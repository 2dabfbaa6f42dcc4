/*
 * control_bench.c -- times hx_control_step, the whole per-period controller of all legs (fused leg
 * models, Eq. 35-36, platform servo, full-robot Newton-Euler, force distribution, torque limits), on
 * states recorded from a closed-loop MuJoCo walk by control_bench.py.
 *
 *   control_bench STATES.bin REPEATS
 *
 * Every state is run REPEATS times, interleaved (all states, then again), each call timed on its own
 * with CLOCK_MONOTONIC. Prints one JSON object: median/p99/max ns over all calls and phases, the
 * largest torque difference against the torques recorded in the run (computed there by the double
 * build through ctypes), and the statuses met.
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_timing.h"

#include "hx_control.h"

#define RECORD 176


typedef struct {
  hx_real q[18], qd[18], x_d[18], xd_d[18], xdd_d[18], g[3], omega[3], accel[3], kp[18], kv[18], f_prev[18];
  hx_real transfer, f_min;
  unsigned contact, fixed;
  double tau_ref[18];
} state;

static void copy(hx_real *dst, const double *src, int n) {
  int i;
  for (i = 0; i < n; ++i) dst[i] = (hx_real)src[i];
}

int main(int argc, char **argv) {
  FILE *fh;
  double head, rec[RECORD], *times, worst = 0, zero3[3] = {0, 0, 0};
  hx_real domega[3];
  state *s;
  int count, repeats, i, r, k, status_seen[16] = {0};
  hx_control_workspace ws;
  hx_control_output out;
  if (argc < 3) { fprintf(stderr, "usage: control_bench STATES.bin REPEATS\n"); return 2; }
  fh = fopen(argv[1], "rb");
  if (!fh || fread(&head, sizeof head, 1, fh) != 1) { fprintf(stderr, "cannot read %s\n", argv[1]); return 2; }
  count = (int)head;
  repeats = atoi(argv[2]);
  s = calloc((size_t)count, sizeof *s);
  times = malloc((size_t)count * (size_t)repeats * sizeof *times);
  copy(domega, zero3, 3);
  for (i = 0; i < count; ++i) {
    if (fread(rec, sizeof(double), RECORD, fh) != RECORD) { fprintf(stderr, "short file\n"); return 2; }
    copy(s[i].q, rec, 18); copy(s[i].qd, rec + 18, 18); copy(s[i].x_d, rec + 36, 18); copy(s[i].xd_d, rec + 54, 18);
    copy(s[i].xdd_d, rec + 72, 18); copy(s[i].g, rec + 90, 3); copy(s[i].omega, rec + 93, 3); copy(s[i].accel, rec + 96, 3);
    copy(s[i].kp, rec + 99, 18); copy(s[i].kv, rec + 117, 18); copy(s[i].f_prev, rec + 135, 18);
    s[i].contact = (unsigned)rec[153]; s[i].fixed = (unsigned)rec[154];
    s[i].transfer = (hx_real)rec[155]; s[i].f_min = (hx_real)rec[156];
    for (k = 0; k < 18; ++k) s[i].tau_ref[k] = rec[157 + k];
  }
  fclose(fh);
  for (r = 0; r < repeats; ++r) {
    for (i = 0; i < count; ++i) {
      hx_control_input in;
      double t0, t1;
      int status;
      in.q = s[i].q; in.qd = s[i].qd; in.x_d = s[i].x_d; in.xd_d = s[i].xd_d; in.xdd_d = s[i].xdd_d;
      in.gravity = s[i].g; in.omega = s[i].omega; in.domega = domega; in.accel = s[i].accel; in.wrench_ext = NULL;
      in.kp = s[i].kp; in.kv = s[i].kv; in.contact_mask = s[i].contact; in.fixed_mask = s[i].fixed;
      in.transfer = s[i].transfer; in.f_prev = s[i].f_prev; in.mu = (hx_real)rec[175]; in.tau_max = NULL;
      in.sides = 4; in.f_min = s[i].f_min; in.damping = 0; in.platform_servo = 1;
      in.q_posture = NULL; in.posture_kp = in.posture_kv = 0;
      t0 = now_ns();
      status = hx_control_step(&in, &out, &ws);
      t1 = now_ns();
      times[(size_t)r * (size_t)count + (size_t)i] = t1 - t0;
      if (status >= 0 && status < 16) status_seen[status] = 1;
      if (r == 0)
        for (k = 0; k < 18; ++k) {
          double d = fabs((double)out.tau[k] - s[i].tau_ref[k]);
          if (d > worst) worst = d;
        }
    }
  }
  qsort(times, (size_t)count * (size_t)repeats, sizeof *times, cmp);
  {
    size_t n = (size_t)count * (size_t)repeats;
    printf("{\"calls\": %lu, \"median_ns\": %.1f, \"p99_ns\": %.1f, \"max_ns\": %.1f, \"max_abs_err\": %.3e, \"statuses\": [",
           (unsigned long)n, times[n / 2], times[(size_t)(0.99 * (double)(n - 1))], times[n - 1], worst);
    for (k = 0, i = 0; k < 16; ++k)
      if (status_seen[k]) printf("%s%d", i++ ? ", " : "", k);
    printf("]}\n");
  }
  free(s);
  free(times);
  return 0;
}
