/*
 * control_bench.c -- times hx_control_step, the whole per-period controller of all legs (fused leg
 * models, Eq. 35-36, platform servo, full-robot Newton-Euler, force distribution, torque limits), on
 * states recorded from a closed-loop MuJoCo walk by control_bench.py.
 *
 *   control_bench STATES.bin REPEATS
 *
 * Every state is run REPEATS times, interleaved (all states, then again), each call timed on its own
 * with CLOCK_MONOTONIC, by hx_control_step (cold) and by hx_control_step_warm (the force distribution
 * warm-started from the previous period's active set: one hx_fdp_warm carried through the states in
 * their recorded order, zeroed at the start of each pass), the two passes alternating. Prints one JSON
 * object per variant: median/p99/max ns over all calls and phases, the largest torque difference against
 * the torques recorded in the run (computed there by the double build through ctypes), the statuses met
 * and, warm, the calls whose remembered active set held.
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
  double head, rec[RECORD], *times[2], worst[2] = {0, 0}, zero3[3] = {0, 0, 0};
  hx_real domega[3];
  state *s;
  int count, repeats, i, r, k, v, status_seen[2][16] = {{0}};
  long hits = 0;
  hx_control_workspace ws;
  hx_control_output out;
  if (argc < 3) { fprintf(stderr, "usage: control_bench STATES.bin REPEATS\n"); return 2; }
  fh = fopen(argv[1], "rb");
  if (!fh || fread(&head, sizeof head, 1, fh) != 1) { fprintf(stderr, "cannot read %s\n", argv[1]); return 2; }
  count = (int)head;
  repeats = atoi(argv[2]);
  s = calloc((size_t)count, sizeof *s);
  times[0] = malloc((size_t)count * (size_t)repeats * sizeof *times[0]);
  times[1] = malloc((size_t)count * (size_t)repeats * sizeof *times[1]);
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
    for (v = 0; v < 2; ++v) {
      hx_fdp_warm warm = {0};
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
        status = v ? hx_control_step_warm(&in, &out, &ws, &warm) : hx_control_step(&in, &out, &ws);
        t1 = now_ns();
        times[v][(size_t)r * (size_t)count + (size_t)i] = t1 - t0;
        if (status >= 0 && status < 16) status_seen[v][status] = 1;
        if (r == 0)
          for (k = 0; k < 18; ++k) {
            double d = fabs((double)out.tau[k] - s[i].tau_ref[k]);
            if (d > worst[v]) worst[v] = d;
          }
      }
      if (v && r == 0) hits = warm.hits;
    }
  }
  for (v = 0; v < 2; ++v) {
    size_t n = (size_t)count * (size_t)repeats;
    qsort(times[v], n, sizeof *times[v], cmp);
    printf("{\"variant\": \"%s\", \"calls\": %lu, \"median_ns\": %.1f, \"p99_ns\": %.1f, \"max_ns\": %.1f, "
           "\"max_abs_err\": %.3e, \"warm_hits\": %ld, \"statuses\": [", v ? "warm" : "cold",
           (unsigned long)n, times[v][n / 2], times[v][(size_t)(0.99 * (double)(n - 1))], times[v][n - 1], worst[v],
           v ? hits : -1L);
    for (k = 0, i = 0; k < 16; ++k)
      if (status_seen[v][k]) printf("%s%d", i++ ? ", " : "", k);
    printf("]}\n");
    free(times[v]);
  }
  free(s);
  return 0;
}
