/*
 * hx_qp_impl.h -- what hx_qp.c (the cold solve) and hx_qp_warm.c (the warm start) share: tolerances and
 * the row arithmetic both use on a point. Private to the runtime (not installed for users' code); dot is
 * static inline so that each file keeps it inlined in its hot loops.
 */
#ifndef HX_QP_IMPL_H
#define HX_QP_IMPL_H

#include <math.h>
#include <stddef.h>

#include "hx_qp.h"

#define HX_QP_INF ((hx_real)1e30f)
/* ||d2||^2 <= HX_QP_DEPENDENT ||d||^2: the constraint is linearly dependent on the active ones. A ratio,
 * so independent of how long the row is in the scaled variables; in float 64 eps (|d2| / |d| below ~1e-3),
 * since 1e4 eps there called rows with 3 % of their norm outside the active span dependent. */
#if HX_REAL_IS_FLOAT
#define HX_QP_DEPENDENT ((hx_real)64 * HX_REAL_EPSILON)
#else
#define HX_QP_DEPENDENT ((hx_real)1e4 * HX_REAL_EPSILON)
#endif
/* violations below HX_QP_DEGENERATE (relative) of a dependent constraint are round-off (sqrt(eps)-ish) */
#define HX_QP_DEGENERATE ((hx_real)1e4 * HX_REAL_EPSILON + (hx_real)1e-8)

static inline hx_real dot(const hx_real *a, const hx_real *b, int n) {
  hx_real s = 0;
  int i;
  for (i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

/* The most violated inequality not yet active at x (index me..), or -1 when every one holds within tol
 * (hx_qp.c; one copy for both files: the flash budget of the firmware targets counts every byte). */
int hx_qp_most_violated(const hx_qp_problem *p, const hx_qp_space *w, const hx_real *x);

/* The space of a fixed-size workspace (the force distribution's sizes). */
static inline hx_qp_space hx_qp_space_of(hx_qp_work *w) {
  const hx_qp_space s = HX_QP_SPACE_OF(w, HX_QP_MAX_N, HX_QP_MAX_M);
  return s;
}

#endif /* HX_QP_IMPL_H */
