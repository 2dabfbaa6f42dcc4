/*
 * hx_runtime.h -- the small hand-written runtime the generated code links against.
 * No heap, no global mutable state. hx_real comes from the generated hexgen.h.
 */
#ifndef HX_RUNTIME_H
#define HX_RUNTIME_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "hexgen.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The helpers below run on every call of every generated function: static inline, so that they
 * compile into the wrappers (no call, and the compiler sees the small fixed sizes). GCC and Clang
 * otherwise keep hx_rt_sincos out of line as one shared clone, and the call, its frame and the
 * round trip of the angles through memory cost ~8 ns of the ~25 ns of a mass-matrix call (measured,
 * docs/benchmarks.md); when optimising for size (-Os, firmware) the compiler decides. */
#if defined(__GNUC__) && !defined(__OPTIMIZE_SIZE__)
#define HX_RT_HOT_INLINE __attribute__((always_inline)) inline
#else
#define HX_RT_HOT_INLINE inline
#endif

/* Finiteness and magnitude tests on the bit pattern: integer tests have no dependency chain through
 * the floating-point adder and reduce in parallel. Without its sign bit, a value's pattern grows with
 * its magnitude; infinities and NaNs have all exponent bits set, above every finite pattern. */
#if HX_REAL_IS_FLOAT
typedef uint32_t hx_rt_bits;
#define HX_RT_EXPONENT ((hx_rt_bits)0x7F800000u)       /* the pattern of +infinity */
#define HX_RT_POW2_BITS(e) ((hx_rt_bits)((e) + 127) << 23)
#else
typedef uint64_t hx_rt_bits;
#define HX_RT_EXPONENT ((hx_rt_bits)0x7FF0000000000000u)
#define HX_RT_POW2_BITS(e) ((hx_rt_bits)((e) + 1023) << 52)
#endif
/* HX_RT_POW2_BITS(e): the pattern of 2^e for a normal power of two (-bias < e <= bias), so that
 * |v| < 2^e exactly when v's pattern without the sign bit is below it. */

/* 1 if all n values have magnitude below the value whose pattern is `limit` (HX_RT_POW2_BITS, or
 * HX_RT_EXPONENT for "finite"), else 0. NaNs are never below. n <= 0 gives 1. */
static inline int hx_rt_all_below(const hx_real *v, int n, hx_rt_bits limit) {
  hx_rt_bits bad = 0;   /* as wide as the patterns, so that the loop vectorises (one lane per value) */
  int i;
  for (i = 0; i < n; ++i) {
    hx_rt_bits b;
    memcpy(&b, &v[i], sizeof b);
    bad |= (hx_rt_bits)((b & ~((hx_rt_bits)1 << (8 * sizeof b - 1))) >= limit);
  }
  return bad == 0;
}

/* 1 if all n values are finite (no NaN, no +-Inf), else 0. n <= 0 gives 1. */
static inline int hx_rt_all_finite(const hx_real *v, int n) {
  return hx_rt_all_below(v, n, HX_RT_EXPONENT);
}

/* 1 if all n values are +0 or -0 (the only patterns below 1 without the sign bit), else 0. */
static inline int hx_rt_all_zero(const hx_real *v, int n) {
  return hx_rt_all_below(v, n, 1);
}

/* Set n values to zero; NULL is allowed and ignored. */
static inline void hx_rt_zero(hx_real *v, int n) {
  int i;
  if (v == NULL) return;
  for (i = 0; i < n; ++i) v[i] = 0;
}

/* Cholesky factor L (lower, row-major 3x3, upper part zeroed) of A + shift I for a symmetric 3x3 A.
 * Returns -1 (L incomplete) as soon as a pivot is not above min_pivot: not positive definite enough. */
static inline int hx_rt_chol3(const hx_real *A, hx_real shift, hx_real min_pivot, hx_real *L) {
  int i, j, k;
  for (k = 0; k < 9; ++k) L[k] = 0;
  for (j = 0; j < 3; ++j) {
    hx_real s = A[4 * j] + shift;
    for (k = 0; k < j; ++k) s -= L[3 * j + k] * L[3 * j + k];
    if (!(s > min_pivot)) return -1;
    L[4 * j] = hx_sqrt(s);
    for (i = j + 1; i < 3; ++i) {
      hx_real t = A[3 * i + j];
      for (k = 0; k < j; ++k) t -= L[3 * i + k] * L[3 * j + k];
      L[3 * i + j] = t / L[4 * j];
    }
  }
  return 0;
}

/*
 * Joint sines and cosines. Two paths:
 *  - |q| <= HX_TRIG_DIRECT (just past pi: every revolute joint within its range): one polynomial each,
 *    sin q = q + q^3 P(q^2), cos q = 1 + q^2 Q(q^2), with no argument reduction and no quadrant
 *    fix-up, so the joint angle reaches the kernel through ~6 dependent multiply-adds. P and Q are
 *    near-minimax on [-pi, pi] (fitted by c_runtime/tools/fit_sincos.py; truncation 3e-18 / 3.5e-17 in
 *    double, 1.5e-9 / 1.2e-10 in float), evaluated by Estrin's scheme;
 *  - otherwise Cody-Waite reduction to |r| <= pi/4 (pi/2 in two parts) and Taylor polynomials, libm
 *    past HX_TRIG_LIMIT (1e5 rad in double, 1e3 in float).
 * tests/test_runtime_trig.py measures both against libm.
 */
#define HX_TRIG_DIRECT ((hx_real)3.1416)
#if HX_REAL_IS_FLOAT
#define HX_TRIG_LIMIT 1e3f
#define HX_TRIG_MAGIC 12582912.0f          /* 1.5 * 2^23: adding and subtracting it rounds to an integer */
#define HX_TWO_OVER_PI 0.63661977f
#define HX_PIO2_HI 1.5703125f              /* pi/2 = HI + LO, HI with 11 bits so that k * HI is exact */
#define HX_PIO2_LO 4.8382679e-04f
#define HX_LIBM_SIN sinf
#define HX_LIBM_COS cosf
/* direct path, |q| <= HX_TRIG_DIRECT (zero-padded to the 8 terms of hx_rt_poly8) */
static const hx_real hx_rt_direct_sin_c[8] = {-1.66666657e-1f, 8.33331781e-3f, -1.98403813e-4f, 2.75329241e-6f,
                                              -2.47031305e-8f, 1.35285016e-10f, 0, 0};
static const hx_real hx_rt_direct_cos_c[8] = {-4.99999999e-1f, 4.1666664e-2f, -1.38888657e-3f, 2.48006211e-5f,
                                              -2.75357083e-7f, 2.06097683e-9f, -9.73931452e-12f, 0};
#define hx_rt_direct_poly hx_rt_poly8
/* reduced path: (-1)^n / (2n+1)! and (-1)^n / (2n)!, n = 1..5: truncation below 2e-9 on |r| <= pi/4 */
static const hx_real hx_rt_sin_c[8] = {-1.6666667e-01f, 8.3333333e-03f, -1.9841270e-04f, 2.7557319e-06f, -2.5052108e-08f, 0, 0, 0};
static const hx_real hx_rt_cos_c[8] = {-5.0e-01f, 4.1666667e-02f, -1.3888889e-03f, 2.4801587e-05f, -2.7557319e-07f, 0, 0, 0};
#else
#define HX_TRIG_LIMIT 1e5
#define HX_TRIG_MAGIC 6755399441055744.0   /* 1.5 * 2^52 */
#define HX_TWO_OVER_PI 0.6366197723675814
#define HX_PIO2_HI 1.5707963267341256      /* pi/2 = HI + LO, HI with 33 bits */
#define HX_PIO2_LO 6.077100506506192e-11
#define HX_LIBM_SIN sin
#define HX_LIBM_COS cos
/* direct path, |q| <= HX_TRIG_DIRECT: 10 terms each (the same count for both, so that the compiler
 * evaluates the two polynomials as one two-wide vector; 11 for Q would be 1.8e-19 instead of 3.5e-17) */
static const hx_real hx_rt_direct_sin_c[10] = {
    -1.666666666666666e-1, 8.3333333333330888e-3, -1.9841269841234741e-4, 2.7557319221376074e-6,
    -2.5052108270682196e-8, 1.605904065249222e-10, -7.6471063971825627e-13, 2.810787919880594e-15,
    -8.1716456866748144e-18, 1.7518402429646381e-20};
static const hx_real hx_rt_direct_cos_c[10] = {
    -4.9999999999999946e-1, 4.1666666666663978e-2, -1.3888888888842952e-3, 2.4801587297700381e-5,
    -2.7557319034972946e-7, 2.0876751300562766e-9, -1.1470636112383975e-11, 4.7781250743983476e-14,
    -1.5515329669005728e-16, 3.6558251881883016e-19};
#define hx_rt_direct_poly hx_rt_poly10
/* reduced path: (-1)^n / (2n+1)! and (-1)^n / (2n)!, n = 1..8: truncation below 1e-18 on |r| <= pi/4 */
static const hx_real hx_rt_sin_c[8] = {-1.6666666666666666e-01, 8.333333333333333e-03, -1.984126984126984e-04,
                                       2.7557319223985893e-06, -2.505210838544172e-08, 1.6059043836821613e-10,
                                       -7.647163731819816e-13, 2.8114572543455206e-15};
static const hx_real hx_rt_cos_c[8] = {-5.0e-01, 4.1666666666666664e-02, -1.388888888888889e-03, 2.48015873015873e-05,
                                       -2.755731922398589e-07, 2.08767569878681e-09, -1.1470745597729725e-11,
                                       4.779477332387385e-14};
#endif

/* c[0] + c[1] x + ... + c[7] x^7 by Estrin's scheme (depth 3 instead of Horner's 7). */
static inline hx_real hx_rt_poly8(const hx_real *c, hx_real x) {
  const hx_real x2 = x * x, x4 = x2 * x2;
  return ((c[0] + c[1] * x) + x2 * (c[2] + c[3] * x)) + x4 * ((c[4] + c[5] * x) + x2 * (c[6] + c[7] * x));
}

#if !HX_REAL_IS_FLOAT
/* c[0] + ... + c[9] x^9 by Estrin's scheme (depth 4). */
static inline hx_real hx_rt_poly10(const hx_real *c, hx_real x) {
  const hx_real x4 = (x * x) * (x * x);
  return hx_rt_poly8(c, x) + (x4 * x4) * (c[8] + c[9] * x);
}
#endif

/* The reduced path of hx_rt_sincos for all n joints (called only when some |q| > HX_TRIG_DIRECT). */
static inline void hx_rt_sincos_reduced(const hx_real *q, int n, hx_real *cs) {
  /* Blocks of 8 joints, two passes each: the polynomial pass is branch-free so that the compiler can
   * vectorise it across joints; the quadrant fix-up and the rare libm fallback follow. */
  hx_real k[8], s[8], c[8];
  int base, i;
  for (base = 0; base < n; base += 8) {
    const int m = n - base < 8 ? n - base : 8;
    for (i = 0; i < m; ++i) {
      const hx_real x = q[base + i];
      const hx_real ki = (x * HX_TWO_OVER_PI + HX_TRIG_MAGIC) - HX_TRIG_MAGIC;
      const hx_real r = (x - ki * HX_PIO2_HI) - ki * HX_PIO2_LO;
      const hx_real r2 = r * r;
      k[i] = ki;
      s[i] = r + r * r2 * hx_rt_poly8(hx_rt_sin_c, r2);
      c[i] = 1 + r2 * hx_rt_poly8(hx_rt_cos_c, r2);
    }
    for (i = 0; i < m; ++i) {
      const hx_real x = q[base + i];
      if (hx_fabs(x) < HX_TRIG_LIMIT) {
        /* sin(k pi/2 + r) = (s, c, -s, -c)[quadrant], cos(k pi/2 + r) = (c, -s, -c, s)[quadrant] */
        const int quadrant = (int)((long)k[i] & 3);
        const hx_real v = (quadrant & 1) ? c[i] : s[i], w = (quadrant & 1) ? s[i] : c[i];
        cs[n + base + i] = (quadrant & 2) ? -v : v;
        cs[base + i] = ((quadrant + 1) & 2) ? -w : w;
      } else { /* huge, infinite or NaN: libm (the wrappers reject non-finite inputs before this) */
        cs[base + i] = HX_LIBM_COS(x);
        cs[n + base + i] = HX_LIBM_SIN(x);
      }
    }
  }
}

/*
 * cs[i] = cos(q[i]) and cs[n + i] = sin(q[i]) for first <= i < first + count; the other entries are
 * left as they are (a kernel that reads no other joint is given only these). Evaluated once per joint
 * and shared by every kernel a call needs. The direct path is branch-free across joints; one
 * well-predicted branch sends the whole call to the reduced path (all n joints) if any joint of the
 * span is past HX_TRIG_DIRECT (or NaN). A joint fewer saves its ~25 multiply-adds, which in a call as
 * short as the leg mass matrix compete with the dependency chain for the FMA units (leg M 23 -> 19 ns,
 * docs/benchmarks.md).
 */
static HX_RT_HOT_INLINE void hx_rt_sincos_span(const hx_real *q, int n, int first, int count, hx_real *cs) {
  int i, far = 0;
  for (i = first; i < first + count; ++i) {
    const hx_real x = q[i], u = x * x;
    cs[n + i] = x + (x * u) * hx_rt_direct_poly(hx_rt_direct_sin_c, u);
    cs[i] = 1 + u * hx_rt_direct_poly(hx_rt_direct_cos_c, u);
    far |= !(hx_fabs(x) <= HX_TRIG_DIRECT);
  }
  if (far) hx_rt_sincos_reduced(q, n, cs);
}

/* hx_rt_sincos_span over all n joints. */
static HX_RT_HOT_INLINE void hx_rt_sincos(const hx_real *q, int n, hx_real *cs) {
  hx_rt_sincos_span(q, n, 0, n, cs);
}

#ifdef __cplusplus
}
#endif

#endif /* HX_RUNTIME_H */
