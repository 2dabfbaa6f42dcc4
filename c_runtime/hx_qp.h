/*
 * hx_qp.h -- dense strictly convex QP solver (Goldfarb-Idnani dual active set), allocation-free.
 *
 *   minimise   1/2 x^T H x + c^T x
 *   subject to E x  = e      (me rows, kept active from the start)
 *              C x >= d      (mi rows)
 *
 * H must be symmetric positive definite; H = NULL means the identity (a least-distance problem),
 * for which the equalities enter as one Householder block and, when that point already satisfies
 * every inequality, the solver returns without forming the null-space basis. Inequality rows are
 * either dense (C, mi x n) or compact (C3, mi x 3, with Ccol[i] the first of the three consecutive
 * columns row i touches), which is how every row of the force distribution looks. Row-major. The caller provides the
 * workspace (sizes are compile-time constants, see HX_QP_MAX_N / HX_QP_MAX_M in hexgen.h), so the
 * solver is reentrant and never touches the heap. Each iteration adds or drops one constraint; the
 * count is bounded by `max_iter`. Equalities are added first, so the remaining iterations work in
 * the null space of E (the reduced problem of n - me unknowns). Once every constraint holds, the point
 * and its multipliers are recomputed from the factorisation the iterations hold (not summed over the
 * steps), and a row whose recomputed multiplier is negative beyond round-off leaves the active set.
 */
#ifndef HX_QP_H
#define HX_QP_H

#include "hexgen.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HX_QP_OK 0
#define HX_QP_INFEASIBLE 1   /* no point satisfies the constraints */
#define HX_QP_NOT_CONVEX 2   /* H is not positive definite */
#define HX_QP_MAX_ITER 3     /* iteration bound reached */
#define HX_QP_BAD_SIZE 4     /* n, me or mi outside the workspace sizes (me <= 6 with H = NULL) */
#define HX_QP_NONFINITE 5    /* a NaN appeared in the iteration (overflow from extreme inputs) */

typedef struct {
  int n, me, mi;
  const hx_real *H; /* n x n */
  const hx_real *c; /* n, or NULL for zero */
  const hx_real *E; /* me x n */
  const hx_real *e; /* me */
  const hx_real *C;  /* mi x n, used when C3 is NULL */
  const hx_real *C3; /* mi x 3 compact rows, or NULL */
  const int *Ccol;   /* mi first columns of the compact rows */
  const hx_real *d;  /* mi */
  int max_iter;     /* bound on add/drop steps */
  hx_real tol;      /* feasibility tolerance on each constraint, in its own units */
} hx_qp_problem;

typedef struct {
  hx_real J[HX_QP_MAX_N * HX_QP_MAX_N]; /* L^-T, rotated as constraints enter and leave */
  hx_real R[HX_QP_MAX_N * HX_QP_MAX_N]; /* upper-triangular factor of the active normals */
  hx_real u[HX_QP_MAX_N];               /* multipliers of the active constraints */
  hx_real dv[HX_QP_MAX_N], z[HX_QP_MAX_N], r[HX_QP_MAX_N], np[HX_QP_MAX_N];
  hx_real V[HX_QP_MAX_N * 6], beta[6];  /* Householder vectors of the equality block (at most 6 rows) */
  int active[HX_QP_MAX_N];              /* constraint index: 0..me-1 equalities, me.. inequalities */
  int sign[HX_QP_MAX_N];                /* +1, or -1 for an equality entered as -E x >= -e */
  unsigned char added[HX_QP_MAX_M];
} hx_qp_work;

/*
 * The same arrays as pointers, for problems larger than the force distribution's: each at least as long
 * as hx_qp_work's with n_max and m_max in place of HX_QP_MAX_N and HX_QP_MAX_M (J and R n_max * n_max;
 * u, dv, z, r, np, active, sign n_max; V 6 * n_max; beta 6; added m_max). The MPC's horizon QP
 * (hx_mpc.h) solves in its own workspace through hx_qp_solve_in.
 */
typedef struct {
  hx_real *J, *R, *u, *dv, *z, *r, *np, *V, *beta;
  int *active, *sign;
  unsigned char *added;
  int n_max, m_max;
} hx_qp_space;

/* The space of any workspace w holding arrays named as hx_qp_work's (J, R, u, dv, z, r, np, V, beta, active,
 * sign, added) sized for n_max unknowns and m_max constraints: an initialiser, e.g.
 *   const hx_qp_space s = HX_QP_SPACE_OF(ws, HX_MPC_MAX_N, HX_MPC_MAX_M); */
#define HX_QP_SPACE_OF(w, n_max, m_max)                                                                          \
  { (w)->J, (w)->R, (w)->u, (w)->dv, (w)->z, (w)->r, (w)->np, (w)->V, (w)->beta, (w)->active, (w)->sign, (w)->added, \
    (n_max), (m_max) }

/*
 * Solve. On HX_QP_OK, x[n] is the minimiser and y[me + mi] the multipliers (E x = e rows first;
 * y >= 0 for the inequalities, zero for the inactive ones). *iterations counts add/drop steps.
 * On any other status x holds the last iterate (finite) and y the last multipliers.
 */
/* sizeof(hx_qp_work), for callers that cannot see the struct (e.g. the ctypes harness). */
unsigned long hx_qp_work_bytes(void);

int hx_qp_solve(const hx_qp_problem *p, hx_qp_work *w, hx_real *x, hx_real *y, int *iterations);

/* hx_qp_solve in a caller's arrays (sizes s->n_max, s->m_max; HX_QP_BAD_SIZE beyond them). */
int hx_qp_solve_in(const hx_qp_problem *p, const hx_qp_space *s, hx_real *x, hx_real *y, int *iterations);

/* The dense algebra the solver is built on, for callers that solve beside it (hx_mpc's warm start):
 * a . b over n entries with four partial sums (a fixed order: the same bits on every target), and
 * H = L L^T for a symmetric positive definite n x n H (row-major; L's lower triangle written, its upper one
 * untouched; inv[j] = 1 / L_jj). hx_qp_cholesky returns 0, or -1 when H is not positive definite. */
hx_real hx_qp_dot(const hx_real *a, const hx_real *b, int n);
int hx_qp_cholesky(const hx_real *H, int n, hx_real *L, hx_real *inv);

/*
 * Warm start for a sequence of similar problems (a controller's force distribution, period after
 * period): guess[0..n_guess-1] are the inequalities (0-based among the inequalities) expected active,
 * e.g. those with y > 0 last time. With H = NULL and me > 0, the least-distance point of the equalities
 * and the guessed rows is computed from their Gram matrix and accepted only if it satisfies the
 * optimality conditions (guessed multipliers >= 0, every other inequality within tol): then it is the
 * problem's one minimiser, *warm = 1 and *iterations = me + n_guess. Otherwise (or with no guess, a
 * general H, or me = 0) it returns hx_qp_solve's result for the same problem, the cold solve being the
 * fallback: a wrong guess costs time (one small factorisation) and never accuracy. *warm = 1 when the
 * guess was the optimum's active set (with no guess: when the optimum has no active inequality, which
 * hx_qp_solve's first step finds as directly), else 0.
 */
int hx_qp_solve_warm(const hx_qp_problem *p, hx_qp_work *w, const int *guess, int n_guess, hx_real *x, hx_real *y,
                     int *iterations, int *warm);

#ifdef __cplusplus
}
#endif

#endif /* HX_QP_H */
