/*
 * hx_qp_warm.c -- warm start of the least-distance QP (hx_qp_solve_warm, hx_qp.h): the point where the
 * equalities and a remembered set of inequalities all hold, accepted only when the KKT conditions
 * certify it as the optimum, else the cold solve of hx_qp.c. Kept apart from the cold solver, whose
 * row access it does not share (a stored row is read through hx_qp_row here, without expanding a
 * compact row into n values).
 */
#include "hx_qp_impl.h"

/* A constraint row as it is stored: `col` < 0 for a dense row v[0..n-1], else the three values v[0..2] at
 * columns col..col+2 (a compact inequality row). */
typedef struct {
  const hx_real *v;
  int col;
} hx_qp_row;

static hx_qp_row row_of(const hx_qp_problem *p, int k) {
  hx_qp_row r;
  if (k < p->me) {
    r.v = p->E + k * p->n;
    r.col = -1;
  } else if (p->C3 == NULL) {
    r.v = p->C + (k - p->me) * p->n;
    r.col = -1;
  } else {
    r.v = p->C3 + 3 * (k - p->me);
    r.col = p->Ccol[k - p->me];
  }
  return r;
}

/* a . b of two stored rows, touching only their non-zeros (two compact rows of different feet: 0). */
static hx_real row_dot(const hx_qp_row *a, const hx_qp_row *b, int n) {
  if (a->col < 0 && b->col < 0) return dot(a->v, b->v, n);
  if (a->col < 0 || b->col < 0) {
    const hx_qp_row *d = a->col < 0 ? a : b, *c = a->col < 0 ? b : a;
    return d->v[c->col] * c->v[0] + d->v[c->col + 1] * c->v[1] + d->v[c->col + 2] * c->v[2];
  }
  return a->col == b->col ? a->v[0] * b->v[0] + a->v[1] * b->v[1] + a->v[2] * b->v[2] : 0;
}

/* x += s * row */
static void add_row(hx_real *x, const hx_qp_row *r, hx_real s, int n) {
  int i;
  if (r->col < 0) {
    for (i = 0; i < n; ++i) x[i] += s * r->v[i];
  } else {
    for (i = 0; i < 3; ++i) x[r->col + i] += s * r->v[i];
  }
}

/*
 * Identity Hessian, warm start: the least-distance point of the equalities together with the guessed
 * inequalities held as equalities, x = x0 + N^T (N N^T)^-1 (b - N x0), multipliers u = (N N^T)^-1 (b - N x0).
 * It is THE optimum exactly when the KKT conditions hold: every guessed multiplier >= 0 and every other
 * inequality satisfied (within tol); the strictly convex problem has one minimiser, the one the cold
 * solve finds. Returns 1 with x, y set when they hold; 0 otherwise (dependent rows, a negative
 * multiplier, a violated inequality, a bad guess index), and the caller solves cold. The Gram matrix is
 * formed from the rows' non-zeros only (a compact row has three), in w->R, which a cold solve
 * initialises afresh.
 */
static int warm_point(const hx_qp_problem *p, const hx_qp_space *w, const int *guess, int n_guess, hx_real *x, hx_real *y) {
  const int n = p->n, me = p->me, m = me + n_guess;
  hx_real *L = w->R, *u = w->u;
  hx_qp_row rows[HX_QP_MAX_N];
  int i, j, k;
  if (p->H != NULL || m > n) return 0;
  for (i = 0; i < p->mi; ++i) w->added[me + i] = 0;
  for (k = 0; k < m; ++k) {
    const int row = k < me ? k : me + guess[k - me];
    if (k >= me && (guess[k - me] < 0 || guess[k - me] >= p->mi || w->added[row])) return 0;
    if (k >= me) w->added[row] = 1;
    rows[k] = row_of(p, row);
  }
  for (i = 0; i < n; ++i) x[i] = p->c ? -p->c[i] : 0;
  /* Cholesky of the Gram matrix N N^T (m x m, in L with stride n) and u = (N N^T)^-1 (b - N x0) */
  for (j = 0; j < m; ++j) {
    for (i = j; i < m; ++i) {
      hx_real t = row_dot(&rows[i], &rows[j], n);
      const hx_real gjj = t;
      for (k = 0; k < j; ++k) t -= L[i * n + k] * L[j * n + k];
      if (i == j) {
        if (!(t > HX_QP_DEPENDENT * gjj)) return 0;   /* dependent rows: the cold path handles them */
        L[j * n + j] = hx_sqrt(t);
      } else {
        L[i * n + j] = t / L[j * n + j];
      }
    }
  }
  for (i = 0; i < m; ++i) {
    const int row = i < me ? i : me + guess[i - me];
    hx_real s = row < me ? p->e[row] : p->d[row - me];
    if (p->c != NULL) {
      hx_qp_row xr;
      xr.v = x;
      xr.col = -1;
      s -= row_dot(&rows[i], &xr, n);
    }
    for (k = 0; k < i; ++k) s -= L[i * n + k] * u[k];
    u[i] = s / L[i * n + i];
  }
  for (i = m - 1; i >= 0; --i) {
    hx_real s = u[i];
    for (k = i + 1; k < m; ++k) s -= L[k * n + i] * u[k];
    u[i] = s / L[i * n + i];
  }
  for (k = me; k < m; ++k) {
    if (!(u[k] >= 0)) return 0;     /* a guessed constraint pulls: not the optimum's active set */
  }
  for (k = 0; k < m; ++k) add_row(x, &rows[k], u[k], n);
  for (i = 0; i < n; ++i) {
    if (!(x[i] - x[i] == 0)) return 0;   /* Inf or NaN from overflow */
  }
  if (hx_qp_most_violated(p, w, x) >= 0) return 0;
  for (i = 0; i < me + p->mi; ++i) y[i] = 0;
  for (k = 0; k < m; ++k) y[k < me ? k : me + guess[k - me]] = u[k];
  return 1;
}

int hx_qp_solve_warm(const hx_qp_problem *p, hx_qp_work *w, const int *guess, int n_guess, hx_real *x, hx_real *y,
                     int *iterations, int *warm) {
  int ok = 0, status;
  *warm = 0;
  if (guess != NULL && n_guess > 0 && p->me > 0 && p->n > 0 && p->n <= HX_QP_MAX_N && p->me + p->mi <= HX_QP_MAX_M) {
    const hx_qp_space space = hx_qp_space_of(w);
    ok = warm_point(p, &space, guess, n_guess, x, y);
  }
  if (ok) {
    *warm = 1;
    *iterations = p->me + n_guess;
    return HX_QP_OK;
  }
  status = hx_qp_solve(p, w, x, y, iterations);
  /* no remembered row: the guess held if no inequality entered either (hx_qp_solve then took exactly
   * the me equality steps, and its first step is the same equality point) */
  if (status == HX_QP_OK && n_guess == 0 && *iterations == p->me) *warm = 1;
  return status;
}
