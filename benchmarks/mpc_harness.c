/* mpc_harness.c -- the generated convex MPC (hx_mpc.h) timed in C: hx_mpc_setup (the condensed horizon QP
 * from the state, the reference, the schedule and the feet) and hx_mpc_solve (its solve and HX_OK check),
 * each the median of `repeats` calls. Compiled by benchmarks/mpc_qp_bench.py with a robot's generated
 * folder and c_runtime at -O3 -march=native. */
#include <stdlib.h>

#include "bench_timing.h"
#include "hx_mpc.h"

static hx_mpc_workspace work;
static hx_mpc_output out;

/* Returns the status of the last solve; *setup_ns, *solve_ns the medians; f (3 * HX_NUM_LEGS * steps) the
 * horizon's forces of the last call; *iterations its active-set steps; *warm_used 1 when the last solve's
 * answer came from the warm start's guess (out.warm). prev: NULL, or a plan set up and solved (untimed) in
 * the same workspace before each timed call. */
static int timed(const hx_mpc_model *model, const hx_mpc_input *prev, const hx_mpc_input *in, int repeats,
                 double *setup_ns, double *solve_ns, double *f, int *iterations, int *warm_used) {
  double ts[64], tv[64];
  int r, k, status = HX_OK;
  if (repeats > 64) repeats = 64;
  for (r = 0; r < repeats; ++r) {
    double t0, t1, t2;
    if (prev != NULL && hx_mpc_setup(model, prev, &work) == HX_OK) (void)hx_mpc_solve(&work, &out);
    t0 = now_ns();
    status = hx_mpc_setup(model, in, &work);
    t1 = now_ns();
    if (status == HX_OK) status = hx_mpc_solve(&work, &out);
    t2 = now_ns();
    ts[r] = t1 - t0;
    tv[r] = t2 - t1;
  }
  qsort(ts, (size_t)repeats, sizeof ts[0], cmp);
  qsort(tv, (size_t)repeats, sizeof tv[0], cmp);
  *setup_ns = ts[repeats / 2];
  *solve_ns = tv[repeats / 2];
  for (k = 0; k < 3 * HX_NUM_LEGS * in->steps; ++k) f[k] = out.horizon[k];
  *iterations = out.iterations;
  *warm_used = out.warm;
  return status;
}

/* Each timed call on its own (cold unless `in` asks for the warm start, whose guess is then its own). */
int bench_hx_mpc(const hx_mpc_model *model, const hx_mpc_input *in, int repeats, double *setup_ns, double *solve_ns,
                 double *f, int *iterations) {
  int warm_used;
  return timed(model, NULL, in, repeats, setup_ns, solve_ns, f, iterations, &warm_used);
}

/* The warm start as a controller meets it: before each timed call the previous plan (prev) is set up and
 * solved in the same workspace, so the guess is the previous plan's active set, never this plan's own. */
int bench_hx_mpc_warm(const hx_mpc_model *model, const hx_mpc_input *prev, const hx_mpc_input *in, int repeats,
                      double *setup_ns, double *solve_ns, double *f, int *iterations, int *warm_used) {
  return timed(model, prev, in, repeats, setup_ns, solve_ns, f, iterations, warm_used);
}
