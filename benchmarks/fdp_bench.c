/*
 * fdp_bench.c -- times one force-distribution contender on the instances written by fdp_bench.py.
 *
 *   fdp_bench INSTANCES.bin REPEATS [given-jacobians] [warm-prev | warm-same]
 *
 * The contender is compiled in: the generated hx_fdp_solve (-DBENCH_HEXGEN, double or float; with a
 * third argument the leg Jacobians are passed in instead of computed from q, as the QP given to the
 * other solvers already contains them), DAQP's C API daqp_quadprog (-DBENCH_DAQP) or CasADi's qrqp
 * code generation (-DBENCH_QRQP), the last two on the QP assembled in Python. Each instance
 * is solved REPEATS times, interleaved (all instances, then again), each call timed on its own with
 * CLOCK_MONOTONIC. Prints one JSON object per problem kind: median/p99/max ns, max error against the
 * reference solution (quadprog, in Python) and failures.
 *
 * Warm start (hexgen: hx_fdp_solve_warm; DAQP: its `sense` flags marking the remembered constraints
 * ACTIVE): before timing, each instance gets the memory of one solve of a source problem -- warm-prev: the
 * previous instance of the same kind in the set (the gait 7.5 ms earlier; in the stress set a problem
 * with independent load noise, the pessimistic case), warm-same: the instance itself (a period whose
 * problem did not change, the best case). The timed call starts from a copy of that memory; "warm_hits"
 * counts the calls whose remembered active set was the optimum's (first repeat).
 */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_timing.h"

#define RECORD 1810
#define MAX_N 18
#define MAX_MI 66

typedef struct {
  int mask, n, mi, kind;
  double foot[18], q[18], W[6], mu, J[54];
  double H[MAX_N * MAX_N], E[6 * MAX_N], e[6], C[MAX_MI * MAX_N], d[MAX_MI], xref[18];
} instance;


static instance *load(const char *path, int *count) {
  FILE *fh = fopen(path, "rb");
  double head, *rec;
  instance *out;
  int i, k;
  if (!fh || fread(&head, sizeof head, 1, fh) != 1) { fprintf(stderr, "cannot read %s\n", path); exit(2); }
  *count = (int)head;
  out = calloc((size_t)*count, sizeof *out);
  rec = malloc(RECORD * sizeof *rec);
  for (i = 0; i < *count; ++i) {
    double *p = rec;
    if (fread(rec, sizeof *rec, RECORD, fh) != RECORD) { fprintf(stderr, "short file\n"); exit(2); }
    out[i].mask = (int)*p++;
    out[i].n = (int)*p++;
    out[i].mi = (int)*p++;
    out[i].kind = out[i].n == 18 ? 6 : 3;
    memcpy(out[i].foot, p, sizeof out[i].foot); p += 18;
    memcpy(out[i].q, p, sizeof out[i].q); p += 18;
    memcpy(out[i].W, p, sizeof out[i].W); p += 6;
    out[i].mu = *p++;
    memcpy(out[i].H, p, sizeof out[i].H); p += MAX_N * MAX_N;
    memcpy(out[i].E, p, sizeof out[i].E); p += 6 * MAX_N;
    memcpy(out[i].e, p, sizeof out[i].e); p += 6;
    memcpy(out[i].C, p, sizeof out[i].C); p += MAX_MI * MAX_N;
    memcpy(out[i].d, p, sizeof out[i].d); p += MAX_MI;
    memcpy(out[i].xref, p, sizeof out[i].xref); p += 18;
    memcpy(out[i].J, p, sizeof out[i].J);
    (void)k;
  }
  free(rec);
  fclose(fh);
  return out;
}

static int warm_mode;      /* 0 cold, 1 warm-prev, 2 warm-same */
static int last_hit;       /* the last solve's remembered active set was the optimum's */

/* The source problem of instance i's warm memory, or -1 (none). */
static int warm_source(const instance *inst, int i) {
  int k;
  if (warm_mode == 2) return i;
  for (k = i - 1; k >= 0; --k) {
    if (inst[k].kind == inst[i].kind) return k;
  }
  return -1;
}

#ifdef BENCH_HEXGEN
#include "hx_fdp.h"
static hx_fdp_workspace ws;
static int given_jacobians;
static hx_fdp_warm *memory;   /* per instance */
static int solve_with(const instance *in, double *f_out, hx_fdp_warm *warm) {
  hx_fdp_input fi;
  hx_fdp_output fo;
  hx_real foot[18], q[18], W[6], J[54];
  int k, st;
  for (k = 0; k < 18; ++k) { foot[k] = (hx_real)in->foot[k]; q[k] = (hx_real)in->q[k]; }
  for (k = 0; k < 54; ++k) J[k] = (hx_real)in->J[k];
  for (k = 0; k < 6; ++k) W[k] = (hx_real)in->W[k];
  memset(&fi, 0, sizeof fi);
  fi.contact_mask = (unsigned)in->mask;
  fi.foot = foot;
  fi.q = q;
  fi.jacobians = given_jacobians ? J : NULL;
  fi.wrench = W;
  fi.mu = (hx_real)in->mu;
  fi.transfer = 1;
  st = warm ? hx_fdp_solve_warm(&fi, &fo, &ws, warm) : hx_fdp_solve(&fi, &fo, &ws);
  for (k = 0; k < 18; ++k) f_out[k] = fo.f[k];
  return st == HX_OK ? 0 : 1;
}
static int solve(const instance *inst, int i, double *f_out) {
  hx_fdp_warm w;
  int bad;
  if (!warm_mode) return solve_with(&inst[i], f_out, NULL);
  /* the remembered memory, copied as far as it is used (a controller would not copy it at all) */
  w.key = memory[i].key;
  w.count = memory[i].count;
  memcpy(w.rows, memory[i].rows, sizeof(int) * (size_t)w.count);
  w.hits = memory[i].hits;
  w.misses = memory[i].misses;
  bad = solve_with(&inst[i], f_out, &w);
  last_hit = w.hits > memory[i].hits;
  return bad;
}
static void prime(const instance *inst, int count) {
  double f[18];
  int i;
  memory = calloc((size_t)count, sizeof *memory);
  for (i = 0; i < count; ++i) {
    const int src = warm_source(inst, i);
    if (src >= 0) (void)solve_with(&inst[src], f, &memory[i]);
  }
}
#define CONTENDER_BASE (given_jacobians ? (sizeof(hx_real) == 4 ? "hexgen_float_J" : "hexgen_double_J") \
                                       : (sizeof(hx_real) == 4 ? "hexgen_float" : "hexgen_double"))
#endif

#ifdef BENCH_DAQP
#include "api.h"
static unsigned char *remembered;   /* per instance: MAX_MI flags, the inequalities active at the source's optimum */
static int solve_with(const instance *in, double *f_out, const unsigned char *guess, unsigned char *active) {
  DAQPProblem qp;
  DAQPSettings settings;
  DAQPResult res;
  double H[MAX_N * MAX_N], f[MAX_N], A[(6 + MAX_MI) * MAX_N], bu[6 + MAX_MI], bl[6 + MAX_MI], x[MAX_N], lam[6 + MAX_MI];
  int sense[6 + MAX_MI], n = in->n, m = 6 + in->mi, i, k, free_i = 0;
  memcpy(H, in->H, sizeof(double) * (size_t)(n * n));
  memset(f, 0, sizeof f);
  for (i = 0; i < 6; ++i) {
    memcpy(A + i * n, in->E + i * n, sizeof(double) * (size_t)n);
    bu[i] = bl[i] = in->e[i];
    sense[i] = 5; /* ACTIVE | IMMUTABLE: an equality */
  }
  for (i = 0; i < in->mi; ++i) {
    memcpy(A + (6 + i) * n, in->C + i * n, sizeof(double) * (size_t)n);
    bl[6 + i] = in->d[i];
    bu[6 + i] = 1e30;
    sense[6 + i] = guess && guess[i] ? 3 : 0; /* ACTIVE | LOWER: start with it in the working set */
  }
  qp.n = n; qp.m = m; qp.ms = 0; qp.H = H; qp.f = f; qp.A = A; qp.bupper = bu; qp.blower = bl; qp.sense = sense;
  daqp_default_settings(&settings);
  settings.primal_tol = 1e-9;
  res.x = x;
  res.lam = lam;
  daqp_quadprog(&res, &qp, &settings);
  if (active) {
    for (i = 0; i < in->mi; ++i) active[i] = lam[6 + i] != 0;
  }
  for (k = 0; k < 18; ++k) f_out[k] = 0;
  for (i = 0; i < 6; ++i) {
    if ((in->mask >> i) & 1) {
      for (k = 0; k < 3; ++k) f_out[3 * i + k] = x[3 * free_i + k];
      ++free_i;
    }
  }
  return res.exitflag == 1 ? 0 : 1;
}
static int solve(const instance *inst, int i, double *f_out) {
  unsigned char now[MAX_MI];
  int bad, k, same = 1;
  if (!warm_mode) return solve_with(&inst[i], f_out, NULL, NULL);
  bad = solve_with(&inst[i], f_out, remembered + (size_t)i * MAX_MI, now);
  for (k = 0; k < inst[i].mi; ++k) same &= now[k] == remembered[(size_t)i * MAX_MI + k];
  last_hit = same;
  return bad;
}
static void prime(const instance *inst, int count) {
  double f[18];
  int i;
  remembered = calloc((size_t)count * MAX_MI, 1);
  for (i = 0; i < count; ++i) {
    const int src = warm_source(inst, i);
    if (src >= 0) (void)solve_with(&inst[src], f, NULL, remembered + (size_t)i * MAX_MI);
  }
}
#define CONTENDER_BASE "daqp"
#endif

#ifdef BENCH_QRQP
#include "qrqp_fdp.h"
static casadi_int iw_buf[4096];
static double w_buf[65536];
static int solve_with(const instance *in, double *f_out) {
  const double *arg[12];
  double *res[4];
  double g[MAX_N], A[(6 + MAX_MI) * MAX_N], lba[6 + MAX_MI], uba[6 + MAX_MI], lbx[MAX_N], ubx[MAX_N], x[MAX_N], cost;
  double lam_a[6 + MAX_MI], lam_x[MAX_N];
  int n = in->n, m = 6 + in->mi, i, k, free_i = 0, st;
  /* CasADi matrices are column-major */
  for (i = 0; i < 6; ++i) {
    for (k = 0; k < n; ++k) A[k * m + i] = in->E[i * n + k];
    lba[i] = uba[i] = in->e[i];
  }
  for (i = 0; i < in->mi; ++i) {
    for (k = 0; k < n; ++k) A[k * m + 6 + i] = in->C[i * n + k];
    lba[6 + i] = in->d[i];
    uba[6 + i] = INFINITY;
  }
  for (k = 0; k < n; ++k) { g[k] = 0; lbx[k] = -INFINITY; ubx[k] = INFINITY; }
  memset(arg, 0, sizeof arg);
  arg[0] = in->H; arg[1] = g; arg[2] = A; arg[3] = lba; arg[4] = uba; arg[5] = lbx; arg[6] = ubx;
  res[0] = x; res[1] = &cost; res[2] = lam_a; res[3] = lam_x;
  st = n == 18 ? qrqp_six(arg, res, iw_buf, w_buf, 0) : qrqp_tripod(arg, res, iw_buf, w_buf, 0);
  for (k = 0; k < 18; ++k) f_out[k] = 0;
  for (i = 0; i < 6; ++i) {
    if ((in->mask >> i) & 1) {
      for (k = 0; k < 3; ++k) f_out[3 * i + k] = x[3 * free_i + k];
      ++free_i;
    }
  }
  return st != 0 || !(fabs(x[0]) < 1e9);
}
static int solve(const instance *inst, int i, double *f_out) { return solve_with(&inst[i], f_out); }
static void prime(const instance *inst, int count) { (void)inst; (void)count; }
#define CONTENDER_BASE "casadi_qrqp"
#endif

int main(int argc, char **argv) {
  int count, reps, r, i, kind;
  instance *inst;
  double *times, *errs, f[18];
  int *fails;
  int *hit;
  char name[64];
  if (argc < 3) { fprintf(stderr, "usage: %s INSTANCES.bin REPEATS [given-jacobians] [warm-prev | warm-same]\n", argv[0]); return 2; }
  for (i = 3; i < argc; ++i) {
#ifdef BENCH_HEXGEN
    if (strcmp(argv[i], "given-jacobians") == 0) given_jacobians = 1;
#endif
    if (strcmp(argv[i], "warm-prev") == 0) warm_mode = 1;
    if (strcmp(argv[i], "warm-same") == 0) warm_mode = 2;
  }
  snprintf(name, sizeof name, "%s%s", CONTENDER_BASE, warm_mode == 1 ? "_warm_prev" : warm_mode == 2 ? "_warm_same" : "");
  inst = load(argv[1], &count);
  prime(inst, count);
  reps = atoi(argv[2]);
  times = malloc(sizeof(double) * (size_t)(count * reps));
  errs = calloc((size_t)count, sizeof(double));
  fails = calloc((size_t)count, sizeof(int));
  hit = calloc((size_t)count, sizeof(int));
  for (r = 0; r < reps; ++r) {
    for (i = 0; i < count; ++i) {
      double t0 = now_ns(), t1;
      int bad, k;
      last_hit = 0;
      bad = solve(inst, i, f);
      t1 = now_ns();
      times[r * count + i] = t1 - t0;
      if (r == 0) {
        fails[i] = bad;
        hit[i] = last_hit;
        for (k = 0; k < 18; ++k) {
          double e = fabs(f[k] - inst[i].xref[k]);
          if (e > errs[i]) errs[i] = e;
        }
      }
    }
  }
  for (kind = 3; kind <= 6; kind += 3) {
    double *sel = malloc(sizeof(double) * (size_t)(count * reps)), max_err = 0;
    int ns = 0, nf = 0;
    long hits = 0;
    for (i = 0; i < count; ++i) {
      if (inst[i].kind != kind) continue;
      for (r = 0; r < reps; ++r) sel[ns++] = times[r * count + i];
      nf += fails[i];
      hits += hit[i];
      if (!fails[i] && errs[i] > max_err) max_err = errs[i];
    }
    qsort(sel, (size_t)ns, sizeof *sel, cmp);
    printf("{\"contender\": \"%s\", \"problem\": \"%s\", \"median_ns\": %.1f, \"p99_ns\": %.1f, \"max_ns\": %.1f, "
           "\"max_abs_err\": %.3e, \"failures\": %d, \"instances\": %d, \"repeats\": %d, \"warm_hits\": %ld}\n",
           name, kind == 3 ? "tripod" : "six_feet", sel[ns / 2], sel[(int)(0.99 * (ns - 1))], sel[ns - 1],
           max_err, nf, ns / reps, reps, warm_mode ? hits : -1L);
    free(sel);
  }
  return 0;
}
