/*
 * hx_qp_impl.h -- what hx_qp.c (the cold solve) and hx_qp_warm.c (the warm start) share: tolerances and
 * the row arithmetic both use on a point. Private to the runtime (not installed for users' code); the
 * functions are static inline so that each file keeps them inlined in its hot loops.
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

/* Slack C_i x - d_i of inequality i (0-based among the inequalities). */
static inline hx_real ineq_slack(const hx_qp_problem *p, int i, const hx_real *x) {
  if (p->C3 != NULL) {
    const hx_real *c = p->C3 + 3 * i, *xc = x + p->Ccol[i];
    return c[0] * xc[0] + c[1] * xc[1] + c[2] * xc[2] - p->d[i];
  }
  return dot(p->C + i * p->n, x, p->n) - p->d[i];
}

/* The most violated inequality not yet active at x (index me..), or -1 when every one holds within tol. */
static inline int most_violated(const hx_qp_problem *p, const hx_qp_work *w, const hx_real *x) {
  hx_real worst = -p->tol;
  int k, pick = -1;
  for (k = 0; k < p->mi; ++k) {
    hx_real sk;
    if (w->added[p->me + k]) continue;
    sk = ineq_slack(p, k, x);
    if (sk < worst) {
      worst = sk;
      pick = p->me + k;
    }
  }
  return pick;
}

#endif /* HX_QP_IMPL_H */
