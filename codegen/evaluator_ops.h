/* The operations of compiled evaluators, in C: the scalar operations that
   have no single C operator, and sound interval arithmetic on doubles, one
   function per IR operation.

   This one file serves three ways: compiled into the library (C++), compiled
   to LLVM bitcode and inlined into every JIT module, and copied verbatim into
   the C source that `isocloud compile --emit c` writes. So it is plain C99
   that is also valid C++, with no dependencies beyond <math.h>.

   Every function returns an interval that contains op(u, v) for every u and
   v in its arguments where op is defined (the range over the domain: sqrt of
   [-1, 4] is [0, 2]). Results are computed in round-to-nearest and then
   widened outward by at least one ulp (more for library functions and
   chains of operations), which bounds the rounding error without changing
   the rounding mode.

   The empty interval, for an operation undefined at every point of its
   arguments (sqrt of [-2, -1]), has NaN bounds; every function returns the
   empty interval for an empty argument. Infinite bounds are allowed; a
   computed bound that overflows stays finite (a lower bound is at most
   DBL_MAX, an upper one at least -DBL_MAX). Division by zero is a pole, not
   a value (isocloud_iv_div); docs/algorithm.md, "Undefined and infinite
   values", says how the engine reads NaN and infinities. */
#ifndef ISOCLOUD_EVALUATOR_OPS_H
#define ISOCLOUD_EVALUATOR_OPS_H

#include <math.h>

#ifndef ISOCLOUD_IV_API
#if defined(__GNUC__)
/* Unused is no warning: a file of kernels calls only the operations its formula has. */
#define ISOCLOUD_IV_API static inline __attribute__((unused))
#else
#define ISOCLOUD_IV_API static inline
#endif
#endif

#ifndef ISOCLOUD_INTERVAL_DEFINED
#define ISOCLOUD_INTERVAL_DEFINED
typedef struct {
  double lo, hi;
} isocloud_interval;
#endif

#define ISOCLOUD_IV_PI 3.141592653589793             /* the double nearest pi */
#define ISOCLOUD_IV_PI_UP 3.1415926535897936         /* the double just above pi */
#define ISOCLOUD_IV_HALF_PI_UP 1.5707963267948968    /* the double just above pi/2 */

static inline isocloud_interval isocloud_iv_make(double lo, double hi) {
  isocloud_interval r;
  r.lo = lo;
  r.hi = hi;
  return r;
}

static inline isocloud_interval isocloud_iv_empty(void) { return isocloud_iv_make(NAN, NAN); }
static inline isocloud_interval isocloud_iv_entire(void) { return isocloud_iv_make(-INFINITY, INFINITY); }
/* Either bound NaN, in one comparison (a.lo != a.lo || a.hi != a.hi takes two). */
static inline int isocloud_iv_is_empty(isocloud_interval a) { return isunordered(a.lo, a.hi); }

/* Scalar operations with the interpreter's meaning (ir/scalar.cpp). */
ISOCLOUD_IV_API double isocloud_sign(double a) { return a != a ? a : (a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0)); }
ISOCLOUD_IV_API double isocloud_min(double a, double b) { return a != a || b != b ? a + b : fmin(a, b); }
ISOCLOUD_IV_API double isocloud_max(double a, double b) { return a != a || b != b ? a + b : fmax(a, b); }

#define ISOCLOUD_IV_MAX 1.7976931348623157e308 /* DBL_MAX, the largest finite double */

/* r moved outward by `ulps` units in the last place (at least): the relative
   term covers normal numbers, the absolute one zero and subnormals. A
   computed upper bound of -inf (or a lower one of +inf) is an overflow of a
   finite value beyond -DBL_MAX (or DBL_MAX), so the bound moves to that
   finite double: still outside the exact value, and an enclosure, where the
   infinity would exclude everything. An infinite r moving inward (-inf up,
   +inf down) makes the sum NaN, and the clamps below, one minpd or maxpd
   that takes a NaN to the finite end, move it there too. The _number forms
   are for an r that is not NaN (the hottest operations); the others keep a
   NaN r NaN. finite_lower and finite_upper, for bounds computed otherwise,
   compare the other way round and keep a NaN. */
static inline double isocloud_iv_finite_lower(double d) { return ISOCLOUD_IV_MAX < d ? ISOCLOUD_IV_MAX : d; }
static inline double isocloud_iv_finite_upper(double u) { return -ISOCLOUD_IV_MAX > u ? -ISOCLOUD_IV_MAX : u; }
#ifndef ISOCLOUD_IV_UNSOUND_FOR_BENCHMARKS
static inline double isocloud_iv_up_number_by(double r, double ulps) {
  const double u = r + (fabs(r) * (ulps * 0x1p-52) + ulps * 0x1p-1074);
  return u > -ISOCLOUD_IV_MAX ? u : -ISOCLOUD_IV_MAX;
}
static inline double isocloud_iv_down_number_by(double r, double ulps) {
  const double d = r - (fabs(r) * (ulps * 0x1p-52) + ulps * 0x1p-1074);
  return d < ISOCLOUD_IV_MAX ? d : ISOCLOUD_IV_MAX;
}
#else
/* No widening, so rounding may lose the range: only isocloud-bench builds
   this, to measure what soundness costs. */
static inline double isocloud_iv_up_number_by(double r, double ulps) { return r + 0 * ulps; }
static inline double isocloud_iv_down_number_by(double r, double ulps) { return r - 0 * ulps; }
#endif
static inline double isocloud_iv_up_by(double r, double ulps) { return r != r ? r : isocloud_iv_up_number_by(r, ulps); }
static inline double isocloud_iv_down_by(double r, double ulps) { return r != r ? r : isocloud_iv_down_number_by(r, ulps); }
static inline double isocloud_iv_up(double r) { return isocloud_iv_up_by(r, 1.0); }
static inline double isocloud_iv_down(double r) { return isocloud_iv_down_by(r, 1.0); }
static inline double isocloud_iv_up_number(double r) { return isocloud_iv_up_number_by(r, 1.0); }
static inline double isocloud_iv_down_number(double r) { return isocloud_iv_down_number_by(r, 1.0); }

/* Library functions (exp, sin, ...) are accurate to about one ulp in glibc;
   their results are widened by this many. */
#define ISOCLOUD_IV_LIBM_ULPS 4.0

static inline isocloud_interval isocloud_iv_libm(double lo, double hi) {
  return isocloud_iv_make(isocloud_iv_down_by(lo, ISOCLOUD_IV_LIBM_ULPS), isocloud_iv_up_by(hi, ISOCLOUD_IV_LIBM_ULPS));
}

static inline double isocloud_iv_min4(double a, double b, double c, double d) { return fmin(fmin(a, b), fmin(c, d)); }
static inline double isocloud_iv_max4(double a, double b, double c, double d) { return fmax(fmax(a, b), fmax(c, d)); }

/* The lesser and greater of a and b where neither is NaN (or where a NaN
   result is overridden): one minpd or maxpd each, where fmin and fmax, which
   must pass over a NaN, take three instructions in a vectorised loop. */
static inline double isocloud_iv_lesser(double a, double b) { return a < b ? a : b; }
static inline double isocloud_iv_greater(double a, double b) { return a > b ? a : b; }

ISOCLOUD_IV_API isocloud_interval isocloud_iv_const(double c) { return isocloud_iv_make(c, c); }

/* A sum of bounds where inf - inf (from degenerate infinite intervals such
   as [inf, inf]) counts as the widest bound. */
static inline double isocloud_iv_lower_sum(double a, double b) {
  const double s = a + b;
  return s != s ? -INFINITY : isocloud_iv_down_number(s);
}
static inline double isocloud_iv_upper_sum(double a, double b) {
  const double s = a + b;
  return s != s ? INFINITY : isocloud_iv_up_number(s);
}

/* The arithmetic below is written without early returns: one return of
   bounds chosen by conditional expressions, which compilers turn into
   selects, so that batch loops over boxes can be vectorised. */
static inline int isocloud_iv_either_empty(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_is_empty(a) | isocloud_iv_is_empty(b);
}

/* The interval [lo, hi], or the empty one where `empty`. */
static inline isocloud_interval isocloud_iv_unless_empty(int empty, double lo, double hi) {
  return isocloud_iv_make(empty ? NAN : lo, empty ? NAN : hi);
}
static inline isocloud_interval isocloud_iv_or_empty(int empty, isocloud_interval r) {
  return isocloud_iv_unless_empty(empty, r.lo, r.hi);
}

/* The _nonempty forms of the operations that are defined everywhere take
   arguments known not to be empty: they are the operations without the test
   for an empty argument, the same bounds where no argument is empty. A JIT
   kernel uses them where the operands cannot be empty unless an input is,
   and tests the inputs once, at the end (codegen/kernels.h,
   NonemptyOperations). The tests and the NaN they select cost a fifth of
   an enclosure's instructions. */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_add_nonempty(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_make(isocloud_iv_lower_sum(a.lo, b.lo), isocloud_iv_upper_sum(a.hi, b.hi));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_add(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_or_empty(isocloud_iv_either_empty(a, b), isocloud_iv_add_nonempty(a, b));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_sub_nonempty(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_make(isocloud_iv_lower_sum(a.lo, -b.hi), isocloud_iv_upper_sum(a.hi, -b.lo));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_sub(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_or_empty(isocloud_iv_either_empty(a, b), isocloud_iv_sub_nonempty(a, b));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_neg(isocloud_interval a) { return isocloud_iv_make(-a.hi, -a.lo); }

/* A product of bounds in which 0 * inf counts as 0, as interval arithmetic
   needs: never NaN. */
static inline double isocloud_iv_bound_product(double a, double b) {
  const double p = a * b;
  return p != p ? 0.0 : p;
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_mul_nonempty(isocloud_interval a, isocloud_interval b) {
  const double p1 = isocloud_iv_bound_product(a.lo, b.lo), p2 = isocloud_iv_bound_product(a.lo, b.hi);
  const double p3 = isocloud_iv_bound_product(a.hi, b.lo), p4 = isocloud_iv_bound_product(a.hi, b.hi);
  const double lo = isocloud_iv_lesser(isocloud_iv_lesser(p1, p2), isocloud_iv_lesser(p3, p4));
  const double hi = isocloud_iv_greater(isocloud_iv_greater(p1, p2), isocloud_iv_greater(p3, p4));
  return isocloud_iv_make(isocloud_iv_down_number(lo), isocloud_iv_up_number(hi));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_mul(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_or_empty(isocloud_iv_either_empty(a, b), isocloud_iv_mul_nonempty(a, b));
}

/* a / b. Division by zero is a pole, not a value, so the quotients are
   those at the b != 0 of the argument: none where b is [0, 0] (the empty
   interval), 0 where a is [0, 0], a half-line where b has 0 at one end and a
   keeps one sign (1 / [0, 2] is [0.5, inf]), all of R where 0 lies inside b
   or a changes sign. */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_div(isocloud_interval a, isocloud_interval b) {
  const double q1 = a.lo / b.lo, q2 = a.lo / b.hi, q3 = a.hi / b.lo, q4 = a.hi / b.hi;
  const int zero_a = (a.lo == 0) & (a.hi == 0), zero_b = (b.lo == 0) & (b.hi == 0);
  const int from_zero = (b.lo == 0) & (b.hi > 0), to_zero = (b.hi == 0) & (b.lo < 0);
  const int unbounded_above = (from_zero & (a.lo >= 0)) | (to_zero & (a.hi <= 0));
  const int unbounded_below = (from_zero & (a.hi <= 0)) | (to_zero & (a.lo >= 0));
  /* 0 inside b, or at an end of it with a of both signs; or inf / inf */
  const int zero_end = from_zero | to_zero, half_line = unbounded_above | unbounded_below;
  const int entire = ((b.lo < 0) & (b.hi > 0)) | (zero_end & (half_line == 0)) |
                     ((zero_end == 0) & ((q1 != q1) | (q2 != q2) | (q3 != q3) | (q4 != q4)));
  const double below = entire | unbounded_below ? -INFINITY
                       : unbounded_above        ? isocloud_iv_down(from_zero ? q2 : q3)
                                                : isocloud_iv_down(isocloud_iv_min4(q1, q2, q3, q4));
  const double above = entire | unbounded_above ? INFINITY
                       : unbounded_below        ? isocloud_iv_up(from_zero ? q4 : q1)
                                                : isocloud_iv_up(isocloud_iv_max4(q1, q2, q3, q4));
  /* a half-line's end from inf / inf is not known: the whole line */
  const double lo = zero_a ? 0.0 : (below != below ? -INFINITY : below);
  const double hi = zero_a ? 0.0 : (above != above ? INFINITY : above);
  return isocloud_iv_unless_empty(isocloud_iv_either_empty(a, b) | zero_b, lo, hi);
}

/* a^n for n >= 0 by binary exponentiation, the same sequence of products as
   the interpreter; *products counts them, for the error bound. */
static inline double isocloud_iv_pow_chain(double a, int n, int* products) {
  double result = 1.0, square = a;
  unsigned e = n;
  while (e != 0) {
    if (e & 1U) {
      result *= square;
      ++*products;
    }
    e >>= 1U;
    if (e != 0) {
      square *= square;
      ++*products;
    }
  }
  return result;
}

/* a^n for n >= 0; n is a constant in generated code, so its tests fold away. */
static inline isocloud_interval isocloud_iv_pow_nonnegative_bounds(isocloud_interval a, int n) {
  const int even = n % 2 == 0;
  /* even powers are even functions: work on |a|, and never below 0 (a NaN
     of an empty a is overridden) */
  const double lo = even ? ((a.lo <= 0 && a.hi >= 0) ? 0.0 : isocloud_iv_lesser(fabs(a.lo), fabs(a.hi))) : a.lo;
  const double hi = even ? isocloud_iv_greater(-a.lo, a.hi) : a.hi;
  int products = 0;
  const double plo = isocloud_iv_pow_chain(lo, n, &products);
  const double phi = isocloud_iv_pow_chain(hi, n, &products);
  const double ulps = products + 1.0;
  const double low = isocloud_iv_down_number_by(plo, ulps);
  return isocloud_iv_make(even ? isocloud_iv_greater(low, 0.0) : low, isocloud_iv_up_number_by(phi, ulps));
}

static inline isocloud_interval isocloud_iv_pow_nonnegative(isocloud_interval a, int n) {
  return isocloud_iv_or_empty(isocloud_iv_is_empty(a), isocloud_iv_pow_nonnegative_bounds(a, n));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_pow_int(isocloud_interval a, int n) {
  if (n < 0) return isocloud_iv_div(isocloud_iv_const(1.0), isocloud_iv_pow_nonnegative(a, -n));
  return isocloud_iv_pow_nonnegative(a, n);
}

/* For n >= 0 only (a negative power divides, and 1 / [0, 0] is empty). */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_pow_int_nonempty(isocloud_interval a, int n) {
  return isocloud_iv_pow_nonnegative_bounds(a, n);
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_sqrt(isocloud_interval a) {
  const double lo = fmax(a.lo, 0.0), hi = fmax(a.hi, 0.0);
  return isocloud_iv_unless_empty(isocloud_iv_is_empty(a) | (a.hi < 0), fmax(isocloud_iv_down(sqrt(lo)), 0.0),
                                  isocloud_iv_up(sqrt(hi)));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_abs(isocloud_interval a) {
  const double lo = a.lo >= 0 ? a.lo : (a.hi <= 0 ? -a.hi : 0.0);
  const double hi = a.lo >= 0 ? a.hi : (a.hi <= 0 ? -a.lo : fmax(-a.lo, a.hi));
  return isocloud_iv_unless_empty(isocloud_iv_is_empty(a), lo, hi);
}

static inline double isocloud_iv_sign_of(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

ISOCLOUD_IV_API isocloud_interval isocloud_iv_sign(isocloud_interval a) {
  return isocloud_iv_unless_empty(isocloud_iv_is_empty(a), isocloud_iv_sign_of(a.lo), isocloud_iv_sign_of(a.hi));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_exp(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  const isocloud_interval r = isocloud_iv_libm(exp(a.lo), exp(a.hi));
  return isocloud_iv_make(fmax(r.lo, 0.0), r.hi);
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_log(isocloud_interval a) {
  if (isocloud_iv_is_empty(a) || a.hi < 0) return isocloud_iv_empty();
  const isocloud_interval r = isocloud_iv_libm(a.lo > 0 ? log(a.lo) : -INFINITY, log(a.hi));
  return r;
}

/* Whether [lo, hi] may contain a point (k + offset) pi for an integer k,
   with the first and last such k. The slack makes the test err on the side
   of "yes", so that rounding in the divisions cannot hide a point. */
static inline int isocloud_iv_multiples_of_pi(double lo, double hi, double offset, double* first, double* last) {
  const double a = lo / ISOCLOUD_IV_PI - offset, b = hi / ISOCLOUD_IV_PI - offset;
  *first = ceil(a - 1e-9 * fmax(1.0, fabs(a)));
  *last = floor(b + 1e-9 * fmax(1.0, fabs(b)));
  return *first <= *last;
}

static inline int isocloud_iv_trig_is_wide(isocloud_interval a) {
  return !(a.hi - a.lo < 6.0) || !(fabs(a.lo) < 1e15) || !(fabs(a.hi) < 1e15);
}

/* sin or cos over a, from their values at its ends: the extrema lie at
   (k + offset) pi, +1 for even k and -1 for odd k (offset 0 for cos, 1/2 for sin). */
static inline isocloud_interval isocloud_iv_periodic(isocloud_interval a, double at_lo, double at_hi, double offset) {
  isocloud_interval r = isocloud_iv_libm(fmin(at_lo, at_hi), fmax(at_lo, at_hi));
  double first, last;
  if (isocloud_iv_multiples_of_pi(a.lo, a.hi, offset, &first, &last)) {
    if (last > first || fmod(fabs(first), 2.0) == 0.0) r.hi = 1.0;
    if (last > first || fmod(fabs(first), 2.0) == 1.0) r.lo = -1.0;
  }
  return isocloud_iv_make(fmax(r.lo, -1.0), fmin(r.hi, 1.0));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_cos(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  if (isocloud_iv_trig_is_wide(a)) return isocloud_iv_make(-1.0, 1.0);
  return isocloud_iv_periodic(a, cos(a.lo), cos(a.hi), 0.0);
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_sin(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  if (isocloud_iv_trig_is_wide(a)) return isocloud_iv_make(-1.0, 1.0);
  return isocloud_iv_periodic(a, sin(a.lo), sin(a.hi), 0.5);
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_tan(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  double first, last;
  /* poles at (k + 1/2) pi */
  if (isocloud_iv_trig_is_wide(a) || isocloud_iv_multiples_of_pi(a.lo, a.hi, 0.5, &first, &last))
    return isocloud_iv_entire();
  return isocloud_iv_libm(tan(a.lo), tan(a.hi));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_asin(isocloud_interval a) {
  if (isocloud_iv_is_empty(a) || a.hi < -1 || a.lo > 1) return isocloud_iv_empty();
  const isocloud_interval r = isocloud_iv_libm(asin(fmax(a.lo, -1.0)), asin(fmin(a.hi, 1.0)));
  return isocloud_iv_make(fmax(r.lo, -ISOCLOUD_IV_HALF_PI_UP), fmin(r.hi, ISOCLOUD_IV_HALF_PI_UP));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_acos(isocloud_interval a) {
  if (isocloud_iv_is_empty(a) || a.hi < -1 || a.lo > 1) return isocloud_iv_empty();
  const isocloud_interval r = isocloud_iv_libm(acos(fmin(a.hi, 1.0)), acos(fmax(a.lo, -1.0)));
  return isocloud_iv_make(fmax(r.lo, 0.0), fmin(r.hi, ISOCLOUD_IV_PI_UP));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_atan(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  const isocloud_interval r = isocloud_iv_libm(atan(a.lo), atan(a.hi));
  return isocloud_iv_make(fmax(r.lo, -ISOCLOUD_IV_HALF_PI_UP), fmin(r.hi, ISOCLOUD_IV_HALF_PI_UP));
}

/* atan2(y, x): the angle of (x, y); atan(y / x) where x > 0, else all angles. */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_atan2(isocloud_interval y, isocloud_interval x) {
  if (isocloud_iv_is_empty(y) || isocloud_iv_is_empty(x)) return isocloud_iv_empty();
  if (x.lo > 0) return isocloud_iv_atan(isocloud_iv_div(y, x));
  return isocloud_iv_make(-ISOCLOUD_IV_PI_UP, ISOCLOUD_IV_PI_UP);
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_sinh(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  return isocloud_iv_libm(sinh(a.lo), sinh(a.hi));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_cosh(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  const isocloud_interval m = isocloud_iv_abs(a);
  const isocloud_interval r = isocloud_iv_libm(cosh(m.lo), cosh(m.hi));
  return isocloud_iv_make(fmax(r.lo, 1.0), r.hi);
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_tanh(isocloud_interval a) {
  if (isocloud_iv_is_empty(a)) return a;
  const isocloud_interval r = isocloud_iv_libm(tanh(a.lo), tanh(a.hi));
  return isocloud_iv_make(fmax(r.lo, -1.0), fmin(r.hi, 1.0));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_min(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_unless_empty(isocloud_iv_either_empty(a, b), fmin(a.lo, b.lo), fmin(a.hi, b.hi));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_max(isocloud_interval a, isocloud_interval b) {
  return isocloud_iv_unless_empty(isocloud_iv_either_empty(a, b), fmax(a.lo, b.lo), fmax(a.hi, b.hi));
}

/* a^b for a real exponent: defined for a >= 0 (and for negative a only at
   integer b, where the enclosure falls back to everything). */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_pow(isocloud_interval a, isocloud_interval b) {
  if (isocloud_iv_is_empty(a) || isocloud_iv_is_empty(b)) return isocloud_iv_empty();
  if (a.lo == -INFINITY) return isocloud_iv_entire(); /* pow(-inf, y) is defined for every y */
  if (a.hi < 0 && b.lo == b.hi && b.lo != floor(b.lo)) return isocloud_iv_empty();
  if (b.lo == b.hi && b.lo != floor(b.lo)) {
    /* a constant non-integer exponent: only a >= 0 counts, and x^c is monotone there */
    const double lo = fmax(a.lo, 0.0), c = b.lo;
    const double p = pow(lo, c), q = pow(a.hi, c);
    const isocloud_interval r = isocloud_iv_libm(fmin(p, q), fmax(p, q));
    return isocloud_iv_make(fmax(r.lo, 0.0), r.hi);
  }
  if (a.lo > 0) return isocloud_iv_exp(isocloud_iv_mul(b, isocloud_iv_log(a)));
  return isocloud_iv_entire();
}

/* T_n(x) by the recurrence, as the interpreter computes it. */
static inline double isocloud_iv_chebyshev_at(int n, double x) {
  double previous = 1.0, current = x;
  int k;
  if (n == 0) return 1.0;
  for (k = 1; k < n; ++k) {
    const double next = 2.0 * x * current - previous;
    previous = current;
    current = next;
  }
  return current;
}

/* acos(x) on [-1, 1] to within 2e-12 and without a library call, which
   would keep the vectorised interval kernels from being vectorised: asin's
   Taylor series to s^31 on |s| <= 1/2 (its tail is below 5e-13 there,
   doubled by the outer branch), with
   acos(x) = pi/2 - asin(x) for |x| <= 1/2, else 2 asin(sqrt((1 - |x|) / 2))
   from the nearer end. */
static inline double isocloud_acos_near(double x) {
  const int outer = fabs(x) > 0.5;
  const double s = outer ? sqrt(0.5 * (1.0 - fabs(x))) : x, t = s * s;
  /* written out, not a loop over a table: a loop inside the box loop would stop its vectorisation */
  const double p =
      1.0 + t * (1.0 / 6 + t * (3.0 / 40 + t * (5.0 / 112 + t * (35.0 / 1152 + t * (63.0 / 2816 + t * (231.0 / 13312 +
      t * (143.0 / 10240 + t * (6435.0 / 557056 + t * (12155.0 / 1245184 + t * (46189.0 / 5505024 +
      t * (88179.0 / 12058624 + t * (676039.0 / 104857600 + t * (1300075.0 / 226492416 +
      t * (5014575.0 / 973078528 + t * (9694845.0 / 2080374784)))))))))))))));
  const double as = s * p;
  return !outer ? 0.5 * ISOCLOUD_IV_PI - as : (x > 0 ? 2.0 * as : ISOCLOUD_IV_PI - 2.0 * as);
}

/* The range of T_n over a: the endpoint values and, inside [-1, 1], the
   extrema +-1 at cos(k pi / n). The recurrence's rounding error grows like
   n^2 ulps of max(1, |T_n|), and the endpoint values are widened by that. */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_chebyshev_nonempty(int n, isocloud_interval a) {
  /* Without early returns, as the arithmetic above, so that box loops vectorise. */
  const double tl = isocloud_iv_chebyshev_at(n, a.lo), th = isocloud_iv_chebyshev_at(n, a.hi);
  const double error = (2.0 * n * n + 8.0) * 0x1p-52;
  const double end_lo = fmin(tl, th), end_hi = fmax(tl, th);
  const double lo = isocloud_iv_finite_lower(end_lo - error * fmax(1.0, fabs(end_lo)));
  const double hi = isocloud_iv_finite_upper(end_hi + error * fmax(1.0, fabs(end_hi)));
  /* inf - inf at huge arguments, in the recurrence (which fmin and fmax would pass over) or the widening */
  const int huge = tl != tl || th != th || lo != lo || hi != hi;
  /* x = cos(theta), T_n = cos(n theta); extrema where n theta = k pi */
  const double inner_lo = fmax(a.lo, -1.0), inner_hi = fmin(a.hi, 1.0);
  const double slack = 1e-9 * n;
  const double first = ceil(n * isocloud_acos_near(inner_hi) / ISOCLOUD_IV_PI - slack);
  const double last = floor(n * isocloud_acos_near(inner_lo) / ISOCLOUD_IV_PI + slack);
  const int first_even = first == 2.0 * floor(0.5 * first);
  const int extrema = inner_lo <= inner_hi && first <= last;
  const int maximum = extrema && (last > first || first_even), minimum = extrema && (last > first || !first_even);
  const int within = a.lo >= -1.0 && a.hi <= 1.0;
  const double range_lo = within ? fmax(minimum ? -1.0 : lo, -1.0) : (minimum ? fmin(lo, -1.0) : lo);
  const double range_hi = within ? fmin(maximum ? 1.0 : hi, 1.0) : (maximum ? fmax(hi, 1.0) : hi);
  if (n == 0) return isocloud_iv_make(1.0, 1.0);
  return isocloud_iv_make(huge ? -INFINITY : range_lo, huge ? INFINITY : range_hi);
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_chebyshev(int n, isocloud_interval a) {
  return isocloud_iv_or_empty(isocloud_iv_is_empty(a), isocloud_iv_chebyshev_nonempty(n, a));
}

/* Both enclosures hold the range, so their intersection does too. */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_intersect(isocloud_interval a, isocloud_interval b) {
  const double lo = fmax(a.lo, b.lo), hi = fmin(a.hi, b.hi);
  return isocloud_iv_unless_empty(isocloud_iv_either_empty(a, b) | !(lo <= hi), lo, hi);
}

/* The midpoint of an interval, inside it when it is finite (halving each
   bound first where the width overflows, as for [-DBL_MAX, DBL_MAX]). */
ISOCLOUD_IV_API double isocloud_iv_mid(isocloud_interval a) {
  const double width = a.hi - a.lo;
  return width != INFINITY ? a.lo + 0.5 * width : 0.5 * a.lo + 0.5 * a.hi;
}

/* The mean-value form over a box X with centre c (the midpoints):
   F(c) + sum_i G_i (X_i - c_i), intersected with the natural enclosure F(X).
   It is built from F(c) (the value tape evaluated on [c, c]) by one
   mean_value_term per coordinate, with G_i enclosing df/dx_i over the box;
   mean_value_finish intersects. Where the form is empty (f undefined at the
   centre), the natural enclosure stands. (Each function takes at most three
   intervals, so the calling convention passes them in registers.) */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_mean_value_term(isocloud_interval form, isocloud_interval g,
                                                              isocloud_interval x) {
  return isocloud_iv_add(form, isocloud_iv_mul(g, isocloud_iv_sub(x, isocloud_iv_const(isocloud_iv_mid(x)))));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_mean_value_finish(isocloud_interval form, isocloud_interval natural) {
  const isocloud_interval both = isocloud_iv_intersect(form, natural);
  const int use_natural = isocloud_iv_is_empty(form);
  return isocloud_iv_make(use_natural ? natural.lo : both.lo, use_natural ? natural.hi : both.hi);
}

/* The ray kernel (P_ray_batch, kernels.h) on the ray o + s d: ray_side is one
   coordinate of the points for s in t, o + t d, a side of the segment's box;
   directional_term adds one term g d of the slope sum_k G_k d_k, which
   encloses d/ds f(o + s d) = grad f . d. The value is then
   mean_value_finish(mean_value_term(F(o + m d), slope, t), F(box)): the
   mean-value form in s alone. */
ISOCLOUD_IV_API isocloud_interval isocloud_iv_ray_side(double o, double d, isocloud_interval t) {
  return isocloud_iv_add(isocloud_iv_const(o), isocloud_iv_mul(t, isocloud_iv_const(d)));
}

ISOCLOUD_IV_API isocloud_interval isocloud_iv_directional_term(isocloud_interval slope, isocloud_interval g, double d) {
  return isocloud_iv_add(slope, isocloud_iv_mul(g, isocloud_iv_const(d)));
}

#endif
