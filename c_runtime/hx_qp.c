/*
 * hx_qp.c -- Goldfarb-Idnani dual active-set method (Math. Programming 27, 1983), written for small
 * dense problems: the force-distribution QP of hexgen has at most 3 * HX_NUM_LEGS unknowns.
 *
 * Notation: H = L L^T, J = L^-T. With the active normals N (columns), J^T N = [R; 0] with R upper
 * triangular. A step towards a violated constraint n_p uses d = J^T n_p: the primal direction is
 * z = J2 d2 (the columns of J past the active count q) and the dual direction r = R^-1 d1.
 * J is stored by columns (w->J + k n is J's column k): the Givens rotations of two columns and the sums
 * z = sum_k d_k J_k then run over contiguous memory, which the compiler vectorises (the horizon QP of the
 * MPC spends most of its time there).
 */
#include "hx_qp_impl.h"

/* sum |a_i b_i|: the scale of the rounding error of a . b (unlike |a| |b|, it does not grow with a long
 * row along directions where the point has no component -- a leg's null direction in the scaled space) */
static hx_real dot_abs(const hx_real *a, const hx_real *b, int n) {
  hx_real s = 0;
  int i;
  for (i = 0; i < n; ++i) s += hx_fabs(a[i] * b[i]);
  return s;
}

/* Slack C_i x - d_i of inequality i (0-based among the inequalities). */
static hx_real ineq_slack(const hx_qp_problem *p, int i, const hx_real *x) {
  if (p->C3 != NULL) {
    const hx_real *c = p->C3 + 3 * i, *xc = x + p->Ccol[i];
    return c[0] * xc[0] + c[1] * xc[1] + c[2] * xc[2] - p->d[i];
  }
  return dot(p->C + i * p->n, x, p->n) - p->d[i];
}

/* hx_qp_impl.h: the most violated inequality not yet active at x, or -1 (one copy, used by both files). */
int hx_qp_most_violated(const hx_qp_problem *p, const hx_qp_space *w, const hx_real *x) {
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

/* Normal (into w->np), right-hand side and slack of constraint k entered with `sign`; returns the
 * first column of a compact row (its normal has three non-zeros there), or -1 for a dense one. */
static int normal_of(const hx_qp_problem *p, const hx_qp_space *w, int k, int sign, const hx_real *x, hx_real *b, hx_real *s) {
  const hx_real sg = sign > 0 ? (hx_real)1 : (hx_real)-1;
  int i, col = -1;
  if (k < p->me || p->C3 == NULL) {
    const hx_real *row = k < p->me ? p->E + k * p->n : p->C + (k - p->me) * p->n;
    for (i = 0; i < p->n; ++i) w->np[i] = sg * row[i];
  } else {
    const hx_real *c = p->C3 + 3 * (k - p->me);
    col = p->Ccol[k - p->me];
    for (i = 0; i < p->n; ++i) w->np[i] = 0;
    for (i = 0; i < 3; ++i) w->np[col + i] = sg * c[i];
  }
  *b = sg * (k < p->me ? p->e[k] : p->d[k - p->me]);
  *s = dot(w->np, x, p->n) - *b;
  return col;
}

/* Rotate columns a and b of J (n entries each, stored contiguously) by the Givens pair (c, s). */
static void rotate_columns(hx_real *J, int n, int a, int b, hx_real c, hx_real s) {
  hx_real *restrict ja = J + a * n, *restrict jb = J + b * n;
  int i;
  for (i = 0; i < n; ++i) {
    const hx_real x = ja[i], y = jb[i];
    ja[i] = c * x + s * y;
    jb[i] = -s * x + c * y;
  }
}

/* out = sum_{k = from}^{n-1} a_k J_k (J's columns): the product J[:, from:] a[from:], as axpys. */
static void columns_times(const hx_real *J, int n, int from, const hx_real *a, hx_real *restrict out) {
  int i, k;
  for (i = 0; i < n; ++i) out[i] = 0;
  for (k = from; k < n; ++k) {
    const hx_real ak = a[k], *restrict col = J + k * n;
    if (ak == 0) continue;
    for (i = 0; i < n; ++i) out[i] += ak * col[i];
  }
}

/* a . b with four partial sums: the Cholesky's dot products are its whole cost, and one running sum is a
 * chain of dependent additions the compiler may not reorder (no -ffast-math) */
hx_real hx_qp_dot(const hx_real *a, const hx_real *b, int n) {
  hx_real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  for (; k < n; ++k) s0 += a[k] * b[k];
  return (s0 + s1) + (s2 + s3);
}

int hx_qp_cholesky(const hx_real *H, int n, hx_real *L, hx_real *inv) {
  int i, j;
  for (j = 0; j < n; ++j) {
    const hx_real s = H[j * n + j] - hx_qp_dot(L + j * n, L + j * n, j);
    if (!(s > 0)) return -1;
    L[j * n + j] = hx_sqrt(s);
    inv[j] = 1 / L[j * n + j];   /* one division per column, not one per entry */
    for (i = j + 1; i < n; ++i) L[i * n + j] = (H[i * n + j] - hx_qp_dot(L + i * n, L + j * n, j)) * inv[j];
  }
  return 0;
}

/* Factor H = L L^T and set J = L^-T (J = I when H is NULL). Returns 0, or -1 if H is not positive definite. */
static int init_factor(const hx_qp_problem *p, const hx_qp_space *w) {
  int n = p->n, i, j, k;
  hx_real *L = w->R, *inv = w->r; /* R and r are free until the first constraint enters */
  if (p->H == NULL) {
    for (i = 0; i < n * n; ++i) w->J[i] = 0;
    for (i = 0; i < n; ++i) w->J[i * n + i] = 1;
    return 0;
  }
  if (hx_qp_cholesky(p->H, n, L, inv) != 0) return -1;
  /* J = L^-T: solve L^T J = I column by column; J is upper triangular, so column j has entries 0..j.
   * Backward substitution by L's rows: once entry k is known, k's share leaves the entries above it (an
   * axpy over the contiguous row k of L, not a dot product down its column). */
  for (j = 0; j < n; ++j) {
    hx_real *restrict col = w->J + j * n;
    for (i = 0; i < n; ++i) col[i] = 0;
    col[j] = 1;
    for (k = j; k >= 0; --k) {
      const hx_real *restrict row = L + k * n;
      const hx_real xk = col[k] * inv[k];
      col[k] = xk;
      for (i = 0; i < k; ++i) col[i] -= xk * row[i];
    }
  }
  return 0;
}

/* d = J^T np (using only rows col..col+2 for a compact normal), z = J[:, q:] d[q:], r = R[:q,:q]^-1 d[:q]. */
static void directions(const hx_qp_problem *p, const hx_qp_space *w, int q, int col) {
  int n = p->n, i, k;
  if (col >= 0) {
    hx_real a0 = w->np[col], a1 = w->np[col + 1], a2 = w->np[col + 2];
    for (k = 0; k < n; ++k) {
      const hx_real *jk = w->J + k * n + col;
      w->dv[k] = jk[0] * a0 + jk[1] * a1 + jk[2] * a2;
    }
  } else {
    for (k = 0; k < n; ++k) w->dv[k] = dot(w->J + k * n, w->np, n);
  }
  columns_times(w->J, n, q, w->dv, w->z);
  for (i = q - 1; i >= 0; --i) {
    hx_real s = w->dv[i];
    for (k = i + 1; k < q; ++k) s -= w->R[i * n + k] * w->r[k];
    w->r[i] = s / w->R[i * n + i];
  }
}

/* Append the constraint whose d = J^T n is in w->dv as active number q. */
static void add_active(const hx_qp_problem *p, const hx_qp_space *w, int q) {
  int n = p->n, j, i;
  for (j = n - 1; j > q; --j) {
    hx_real a = w->dv[j - 1], b = w->dv[j], h;
    if (b == 0) continue;
    h = hx_sqrt(a * a + b * b);
    rotate_columns(w->J, n, j - 1, j, a / h, b / h);
    w->dv[j - 1] = h;
    w->dv[j] = 0;
  }
  for (i = 0; i <= q; ++i) w->R[i * n + q] = w->dv[i];
}

/* Remove active number l of q; restores R to upper-triangular form with Givens rotations. */
static void drop_active(const hx_qp_problem *p, const hx_qp_space *w, int l, int q) {
  int n = p->n, i, j, k;
  for (j = l; j < q - 1; ++j) {
    for (i = 0; i <= j + 1; ++i) w->R[i * n + j] = w->R[i * n + j + 1];
    w->active[j] = w->active[j + 1];
    w->sign[j] = w->sign[j + 1];
    w->u[j] = w->u[j + 1];
  }
  for (j = l; j < q - 1; ++j) {
    hx_real a = w->R[j * n + j], b = w->R[(j + 1) * n + j], h, c, s;
    if (b == 0) continue;
    h = hx_sqrt(a * a + b * b);
    c = a / h;
    s = b / h;
    for (k = j; k < q - 1; ++k) {
      hx_real ra = w->R[j * n + k], rb = w->R[(j + 1) * n + k];
      w->R[j * n + k] = c * ra + s * rb;
      w->R[(j + 1) * n + k] = -s * ra + c * rb;
    }
    rotate_columns(w->J, n, j, j + 1, c, s);
  }
}

/* v[k:] = H_k v[k:] for the k-th Householder reflection I - beta v v^T of the equality block. */
static void reflect(const hx_qp_space *w, int n, int k, hx_real *v, int stride) {
  hx_real s = 0;
  int i;
  for (i = k; i < n; ++i) s += w->V[i * 6 + k] * v[i * stride];
  s *= w->beta[k];
  for (i = k; i < n; ++i) v[i * stride] -= s * w->V[i * 6 + k];
}

/*
 * Identity Hessian: enter every equality at once. QR of E^T by Householder reflections gives the
 * same state as me Goldfarb-Idnani additions (J = Q, J^T E^T = [R; 0]): x = x0 + Q1 R^-T (e - E x0)
 * with x0 = -c, multipliers u = R^-1 R^-T (e - E x0). J itself is formed only if needed (form_q).
 * Returns 0, or -1 when the equalities are linearly dependent (the caller takes the general path).
 */
static int equality_block(const hx_qp_problem *p, const hx_qp_space *w, hx_real *x) {
  int n = p->n, me = p->me, i, j, k;
  hx_real *A = w->V, wv[6];
  for (i = 0; i < n; ++i) {
    x[i] = p->c ? -p->c[i] : 0;
    for (k = 0; k < me; ++k) A[i * 6 + k] = p->E[k * n + i];
  }
  for (k = 0; k < me; ++k) {
    hx_real norm2 = 0, alpha, vtv;
    for (i = k; i < n; ++i) norm2 += A[i * 6 + k] * A[i * 6 + k];
    alpha = A[k * 6 + k] > 0 ? -hx_sqrt(norm2) : hx_sqrt(norm2);
    if (!(hx_fabs(alpha) > HX_QP_DEPENDENT * (1 + hx_sqrt(norm2)))) return -1;
    A[k * 6 + k] -= alpha;
    vtv = norm2 - (A[k * 6 + k] + alpha) * (A[k * 6 + k] + alpha) + A[k * 6 + k] * A[k * 6 + k];
    w->beta[k] = 2 / vtv;
    for (j = k + 1; j < me; ++j) {
      hx_real s = 0;
      for (i = k; i < n; ++i) s += A[i * 6 + k] * A[i * 6 + j];
      s *= w->beta[k];
      for (i = k; i < n; ++i) A[i * 6 + j] -= s * A[i * 6 + k];
    }
    /* R row k: alpha on the diagonal, the reflected entries to its right */
    w->R[k * n + k] = alpha;
    for (j = k + 1; j < me; ++j) w->R[k * n + j] = A[k * 6 + j];
  }
  /* wv = R^-T (e - E x0) by forward substitution (R^T is lower triangular) */
  for (k = 0; k < me; ++k) {
    hx_real s = p->e[k] - dot(p->E + k * n, x, n);
    for (j = 0; j < k; ++j) s -= w->R[j * n + k] * wv[j];
    wv[k] = s / w->R[k * n + k];
  }
  /* x += Q [wv; 0] */
  for (i = 0; i < n; ++i) w->dv[i] = i < me ? wv[i] : 0;
  for (k = me - 1; k >= 0; --k) reflect(w, n, k, w->dv, 1);
  for (i = 0; i < n; ++i) x[i] += w->dv[i];
  /* u = R^-1 wv */
  for (k = me - 1; k >= 0; --k) {
    hx_real s = wv[k];
    for (j = k + 1; j < me; ++j) s -= w->R[k * n + j] * w->u[j];
    w->u[k] = s / w->R[k * n + k];
  }
  for (k = 0; k < me; ++k) {
    w->active[k] = k;
    w->sign[k] = 1;
    w->added[k] = 1;
  }
  return 0;
}

/*
 * Identity Hessian, fast path: the least-distance point of the equalities from the normal equations,
 * x = x0 + E^T (E E^T)^-1 (e - E x0), multipliers u = (E E^T)^-1 (e - E x0). Cheaper than the
 * Householder block when no inequality turns out to be violated (the common case of the force
 * distribution). Returns 0, or -1 if E E^T is not positive definite (dependent equalities).
 */
static int equality_normal_point(const hx_qp_problem *p, const hx_qp_space *w, hx_real *x) {
  int n = p->n, me = p->me, i, j, k;
  hx_real G[36], L[36], rhs[6];
  for (i = 0; i < n; ++i) x[i] = p->c ? -p->c[i] : 0;
  for (i = 0; i < me; ++i) {
    const hx_real *ei = p->E + i * n;
    for (j = 0; j <= i; ++j) G[i * 6 + j] = dot(ei, p->E + j * n, n);
    rhs[i] = p->e[i] - dot(ei, x, n);
  }
  for (j = 0; j < me; ++j) {
    hx_real s = G[j * 6 + j];
    for (k = 0; k < j; ++k) s -= L[j * 6 + k] * L[j * 6 + k];
    if (!(s > HX_QP_DEPENDENT * G[j * 6 + j])) return -1;
    L[j * 6 + j] = hx_sqrt(s);
    for (i = j + 1; i < me; ++i) {
      hx_real t = G[i * 6 + j];
      for (k = 0; k < j; ++k) t -= L[i * 6 + k] * L[j * 6 + k];
      L[i * 6 + j] = t / L[j * 6 + j];
    }
  }
  for (i = 0; i < me; ++i) {
    hx_real s = rhs[i];
    for (k = 0; k < i; ++k) s -= L[i * 6 + k] * w->u[k];
    w->u[i] = s / L[i * 6 + i];
  }
  for (i = me - 1; i >= 0; --i) {
    hx_real s = w->u[i];
    for (k = i + 1; k < me; ++k) s -= L[k * 6 + i] * w->u[k];
    w->u[i] = s / L[i * 6 + i];
  }
  for (k = 0; k < me; ++k) {
    const hx_real *ek = p->E + k * n;
    for (i = 0; i < n; ++i) x[i] += ek[i] * w->u[k];
  }
  return 0;
}

/* J = Q = H_0 H_1 ... H_{me-1} by backward accumulation: Q <- H_k Q for k = me-1 .. 0. Before H_k
 * is applied, Q is still the identity outside rows and columns k+1.., so H_k touches columns k.. only. */
static void form_q(const hx_qp_problem *p, const hx_qp_space *w) {
  int n = p->n, i, j, k;
  for (i = 0; i < n * n; ++i) w->J[i] = 0;
  for (i = 0; i < n; ++i) w->J[i * n + i] = 1;
  for (k = p->me - 1; k >= 0; --k) {
    for (j = k; j < n; ++j) reflect(w, n, k, w->J + j * n, 1);   /* column j of Q */
  }
}

/*
 * Certify the point the iterations reached. x and the multipliers u are sums of every step taken and
 * keep the round-off of the largest of them: a problem whose path goes far out before it comes back
 * (the force distribution's fallback for a robot too heavy for its torques) ended in float on wrong
 * active sets, a multiplier of -5 % of the largest kept positive, the forces off by up to 1.4 % of the
 * force scale. Both are computed afresh from the factorisation the iterations hold (J^T N = [R; 0] for
 * the active normals N, J^T H J = I): with g = J^T c, y1 = R^-T b, x = J1 y1 - J2 g2 and
 * u = R^-1 (y1 + g1). Returns the active inequality (0..q-1) with the most negative multiplier beyond
 * round-off (HX_QP_DEGENERATE of the largest), or -1; x and u are left as they were when the fresh
 * ones are not finite. w->np, w->z and w->dv are free here.
 */
static int settle(const hx_qp_problem *p, const hx_qp_space *w, int q, hx_real *x) {
  int n = p->n, i, k, worst = -1;
  hx_real *y = w->z, *g = w->np, big = 0, most = 0;
  for (k = 0; k < n; ++k) g[k] = p->c != NULL ? dot(w->J + k * n, p->c, n) : 0;
  for (k = 0; k < q; ++k) {
    const int a = w->active[k];
    hx_real b = a < p->me ? p->e[a] : p->d[a - p->me];
    if (w->sign[k] < 0) b = -b;
    for (i = 0; i < k; ++i) b -= w->R[i * n + k] * y[i];
    y[k] = b / w->R[k * n + k];
  }
  for (k = q; k < n; ++k) y[k] = -g[k];
  columns_times(w->J, n, 0, y, w->dv);
  for (i = 0; i < n; ++i) {
    if (!(w->dv[i] - w->dv[i] == 0)) return -1;
  }
  for (k = q - 1; k >= 0; --k) {
    hx_real t = y[k] + g[k];
    for (i = k + 1; i < q; ++i) t -= w->R[k * n + i] * g[i];   /* g[k+1..q-1] now hold u */
    g[k] = t / w->R[k * n + k];
  }
  for (k = 0; k < q; ++k) {
    if (!(g[k] - g[k] == 0)) return -1;
  }
  for (i = 0; i < n; ++i) x[i] = w->dv[i];
  for (k = 0; k < q; ++k) {
    w->u[k] = g[k];
    if (hx_fabs(g[k]) > big) big = hx_fabs(g[k]);
  }
  for (k = 0; k < q; ++k) {
    if (w->active[k] >= p->me && w->u[k] < most) {
      most = w->u[k];
      worst = k;
    }
  }
  return most < -HX_QP_DEGENERATE * big ? worst : -1;
}

unsigned long hx_qp_work_bytes(void) { return (unsigned long)sizeof(hx_qp_work); }

int hx_qp_solve(const hx_qp_problem *p, hx_qp_work *work, hx_real *x, hx_real *y, int *iterations) {
  const hx_qp_space space = hx_qp_space_of(work);
  return hx_qp_solve_in(p, &space, x, y, iterations);
}

int hx_qp_solve_in(const hx_qp_problem *p, const hx_qp_space *w, hx_real *x, hx_real *y, int *iterations) {
  int n = p->n, m = p->me + p->mi, q = 0, iter = 0, settled = 0, i, k;
  *iterations = 0;
  if (n <= 0 || n > w->n_max || p->me < 0 || p->mi < 0 || m > w->m_max || (p->H == NULL && p->me > 6)) {
    return HX_QP_BAD_SIZE;
  }
  for (i = 0; i < m; ++i) {
    y[i] = 0;
    w->added[i] = 0;
  }
  for (i = 0; i < n; ++i) x[i] = 0;
  if (p->H == NULL && p->me > 0 && equality_normal_point(p, w, x) == 0) {
    for (k = 0; k < p->me; ++k) w->added[k] = 1;
    if (hx_qp_most_violated(p, w, x) < 0) {
      /* fast path: the least-distance point of the equalities already satisfies every inequality */
      for (k = 0; k < p->me; ++k) y[k] = w->u[k];
      *iterations = p->me;
      return HX_QP_OK;
    }
  }
  if (p->H == NULL && p->me > 0 && equality_block(p, w, x) == 0) {
    q = p->me;
    iter = p->me;
    form_q(p, w);
  } else {
    for (i = 0; i < m; ++i) w->added[i] = 0;
    if (init_factor(p, w) != 0) return HX_QP_NOT_CONVEX;
    /* unconstrained minimum x = -H^-1 c = -J J^T c */
    if (p->c != NULL) {
      for (k = 0; k < n; ++k) w->dv[k] = dot(w->J + k * n, p->c, n);
      columns_times(w->J, n, 0, w->dv, x);
      for (i = 0; i < n; ++i) x[i] = -x[i];
    } else {
      for (i = 0; i < n; ++i) x[i] = 0;
    }
  }

  for (;;) {
    int pick = -1, sign = 1, col;
    hx_real b, s, up = 0;
    /* choose: the next equality, else the most violated inequality */
    for (k = 0; k < p->me; ++k) {
      if (!w->added[k]) { pick = k; break; }
    }
    if (pick >= 0) {
      col = normal_of(p, w, pick, 1, x, &b, &s);
      if (s > 0) {
        sign = -1;
        col = normal_of(p, w, pick, -1, x, &b, &s);
      }
    } else {
      pick = hx_qp_most_violated(p, w, x);
      if (pick < 0) {
        /* every constraint holds: optimal, once the point and multipliers are certified (settle) */
        int l;
        if (iter == p->me || settled >= n) break;
        ++settled;
        l = settle(p, w, q, x);
        if (l >= 0) {
          /* a multiplier the steps' round-off kept positive: leave that row, then the smaller set's point */
          w->added[w->active[l]] = 0;
          drop_active(p, w, l, q);
          --q;
          for (k = p->me; k < m; ++k) {
            if (w->added[k] == 2) w->added[k] = 0;
          }
          (void)settle(p, w, q, x);
          continue;
        }
        if (hx_qp_most_violated(p, w, x) < 0) break;
        continue;   /* the fresh point breaks an inactive row beyond tol: add it */
      }
      col = normal_of(p, w, pick, 1, x, &b, &s);
    }

    for (;;) {
      hx_real t1 = HX_QP_INF, t2 = HX_QP_INF, t, zn;
      int l = -1;
      if (++iter > p->max_iter) goto out_of_iterations;
      directions(p, w, q, col);
      for (k = 0; k < q; ++k) {
        if (w->active[k] >= p->me && w->r[k] > 0 && w->u[k] / w->r[k] < t1) {
          t1 = w->u[k] / w->r[k];
          l = k;
        }
      }
      zn = dot(w->z, w->np, n);
      if (zn > HX_QP_DEPENDENT * dot(w->dv, w->dv, n)) {
        t2 = -s / zn;
      } else if (pick < p->me && hx_fabs(s) <= p->tol) {
        w->added[pick] = 1; /* a consistent, redundant equality: nothing to enforce */
        break;
      }
      t = t1 < t2 ? t1 : t2;
      if (t != t) {
        /* a NaN from overflow inside the iteration (extreme but finite inputs): no result to give */
        *iterations = iter;
        return HX_QP_NONFINITE;
      }
      if (t >= HX_QP_INF && pick >= p->me && -s <= HX_QP_DEGENERATE * (1 + hx_fabs(b) + dot_abs(w->np, x, n))) {
        /* degenerate: the constraint depends on the active ones and is violated by round-off only;
         * leave it out until the active set changes */
        w->added[pick] = 2;
        break;
      }
      if (t >= HX_QP_INF) {
        /* no primal step and nothing to drop: the constraints cannot all hold */
        for (k = 0; k < q; ++k) y[w->active[k]] = w->sign[k] > 0 ? w->u[k] : -w->u[k];
        *iterations = iter;
        return HX_QP_INFEASIBLE;
      }
      for (k = 0; k < q; ++k) w->u[k] -= t * w->r[k];
      up += t;
      if (t2 < HX_QP_INF) {
        for (i = 0; i < n; ++i) x[i] += t * w->z[i];
      }
      if (t2 <= t1) {
        add_active(p, w, q);
        w->active[q] = pick;
        w->sign[q] = sign;
        w->u[q] = up;
        w->added[pick] = 1;
        ++q;
        for (k = p->me; k < m; ++k) {
          if (w->added[k] == 2) w->added[k] = 0; /* the active set changed: reconsider the left-out ones */
        }
        break;
      }
      w->added[w->active[l]] = 0;
      drop_active(p, w, l, q);
      --q;
      s = dot(w->np, x, n) - b;
    }
  }
  for (k = 0; k < q; ++k) y[w->active[k]] = w->sign[k] > 0 ? w->u[k] : -w->u[k];
  *iterations = iter;
  return HX_QP_OK;

out_of_iterations:
  for (k = 0; k < q; ++k) y[w->active[k]] = w->sign[k] > 0 ? w->u[k] : -w->u[k];
  *iterations = iter - 1;
  return HX_QP_MAX_ITER;
}
