// vm_fastmath.h - inline exp and log for the muscle step, relative error below 1e-14.
//
// Why: a muscle step needs some 30 exponentials and logarithms, and the calls into libm
// were half of its time. These are table-driven (64 entries, vm_fastmath.c): range
// reduction to |r| < ln2/128 (exp) or |r| < 1/128 (log), then short polynomials evaluated
// in Estrin's scheme so that their latency stays low, inlined so that independent calls
// overlap. They assume round-to-nearest and finite arguments; the step checks its state.
#ifndef SINEW_VM_FASTMATH_H_
#define SINEW_VM_FASTMATH_H_

#include <stdint.h>
#include <string.h>

#define VM_FM_N 64
extern const double vm_exp2_table[VM_FM_N];  // 2^(j/64)
extern const double vm_log_invc[VM_FM_N];    // 1/c_j, c_j the centre of [1 + j/64, 1 + (j+1)/64)
extern const double vm_log_logc[VM_FM_N];    // ln c_j (= -ln vm_log_invc[j])

static inline double vm_bits_to_double(uint64_t u) {
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

static inline uint64_t vm_double_to_bits(double d) {
  uint64_t u;
  memcpy(&u, &d, sizeof u);
  return u;
}

// e^x = 2^(k/64) e^r, |r| <= ln2/128; e^r by its Taylor series to r^5 (error < 4e-17)
static inline double vm_exp(double x) {
  if (x < -708.0) return 0.0;
  if (x > 709.0) x = 709.0;
  const double shift = 0x1.8p52;  // adding it rounds to the nearest integer
  double kd = x * (64.0 / 0.6931471805599453) + shift;
  int64_t k = (int64_t)(vm_double_to_bits(kd) & 0xfffffffffffffULL) - (int64_t)0x8000000000000LL;
  kd -= shift;
  // ln2/64 split so that kd * hi is exact (fdlibm's ln2 hi/lo, divided by 64)
  double r = (x - kd * (6.93147180369123816490e-01 / 64.0)) - kd * (1.90821492927058770002e-10 / 64.0);
  double r2 = r * r;
  double p = (1.0 + r) + r2 * ((0.5 + r * (1.0 / 6.0)) + r2 * (1.0 / 24.0 + r * (1.0 / 120.0)));
  int64_t j = k & (VM_FM_N - 1), e = (k - j) / VM_FM_N;
  uint64_t t = vm_double_to_bits(vm_exp2_table[j]) + ((uint64_t)e << 52);
  return vm_bits_to_double(t) * p;
}

// ln(1 + r) for |r| < 1/128, to r^7 (error < 3e-18)
static inline double vm_log1p_small(double r) {
  double r2 = r * r, r4 = r2 * r2;
  return r + r2 * (-0.5 + r * (1.0 / 3.0)) + r4 * ((-0.25 + r * 0.2) + r2 * (-1.0 / 6.0 + r * (1.0 / 7.0)));
}

// ln x for finite x > 0 (normal): x = 2^e m, m in [1, 2), ln m = ln c_j + ln(1 + (m/c_j - 1))
static inline double vm_log(double x) {
  uint64_t u = vm_double_to_bits(x);
  int64_t e = (int64_t)(u >> 52) - 1023;
  uint64_t mant = u & 0xfffffffffffffULL;
  int j = (int)(mant >> (52 - 6));
  double m = vm_bits_to_double(mant | 0x3ff0000000000000ULL);
  double r = m * vm_log_invc[j] - 1.0;
  return (double)e * 6.93147180369123816490e-01 + (vm_log_logc[j] + (double)e * 1.90821492927058770002e-10 +
                                                   vm_log1p_small(r));
}

// ln(1 + x) for x > -1, keeping the digits of small x
static inline double vm_log1p(double x) {
  if (x < 0.0078125 && x > -0.0078125) return vm_log1p_small(x);
  return vm_log(1.0 + x);
}

#endif  // SINEW_VM_FASTMATH_H_
