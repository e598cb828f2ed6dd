// dtoa.c - the shortest round-trip decimal form of a double (dtoa.h), after Adams 2018.
// Section and step references are to that paper; the binary64 parameters are its Table 2.
#include "dtoa.h"

#include <stdint.h>
#include <string.h>

#include "ryu_tables.h"

#define MANTISSA_BITS 52
#define EXPONENT_BITS 11
#define BIAS 1023

// ceil(log2(5^e)) for e > 0 (1 for e = 0), floor(log10(2^e)), floor(log10(5^e)): exact for
// the exponents a double has (Adams 2018, section 3.4's integer approximations)
static inline int32_t pow5bits(int32_t e) { return (int32_t)(((uint32_t)e * 1217359u) >> 19) + 1; }
static inline uint32_t log10_pow2(int32_t e) { return ((uint32_t)e * 78913u) >> 18; }
static inline uint32_t log10_pow5(int32_t e) { return ((uint32_t)e * 732923u) >> 20; }

static inline int multiple_of_pow5(uint64_t v, uint32_t p) {
  uint32_t n = 0;
  while (v % 5 == 0 && v) {
    v /= 5;
    n++;
  }
  return n >= p;
}
static inline int multiple_of_pow2(uint64_t v, uint32_t p) { return (v & ((1ull << p) - 1)) == 0; }

// GCC's and Clang's 128-bit integers (__extension__: not ISO C, which -pedantic reports)
__extension__ typedef unsigned __int128 u128;

// (m * mul) >> j for a 128-bit mul and j >= 64: m has at most 55 bits
static inline uint64_t mul_shift(uint64_t m, const uint64_t* mul, int32_t j) {
  u128 b0 = (u128)m * mul[0];
  u128 b2 = (u128)m * mul[1];
  return (uint64_t)(((b0 >> 64) + b2) >> (j - 64));
}

// The decimal digits and exponent of the shortest form: x = output * 10^exp10
static void shortest(uint64_t ieee_m, uint32_t ieee_e, uint64_t* out, int32_t* exp10) {
  int32_t e2;
  uint64_t m2;
  if (ieee_e == 0) {
    e2 = 1 - BIAS - MANTISSA_BITS - 2;
    m2 = ieee_m;
  } else {
    e2 = (int32_t)ieee_e - BIAS - MANTISSA_BITS - 2;
    m2 = (1ull << MANTISSA_BITS) | ieee_m;
  }
  const int even = (m2 & 1) == 0, accept_bounds = even;
  // step 2: the interval's bounds and the value, times 4 (u = mv - 1 - mm_shift, w = mv + 2)
  const uint64_t mv = 4 * m2;
  const uint32_t mm_shift = ieee_m != 0 || ieee_e <= 1;  // the lower gap halves at a power of 2
  uint64_t vr, vp, vm;
  int32_t e10;
  int vm_trailing_zeros = 0, vr_trailing_zeros = 0;
  // step 3: to decimal, by a fixed-point power of 5
  if (e2 >= 0) {
    const uint32_t q = log10_pow2(e2) - (e2 > 3);
    e10 = (int32_t)q;
    const int32_t k = RYU_POW5_INV_BITCOUNT + pow5bits((int32_t)q) - 1;
    const int32_t i = -e2 + (int32_t)q + k;
    vr = mul_shift(4 * m2, RYU_POW5_INV[q], i);
    vp = mul_shift(4 * m2 + 2, RYU_POW5_INV[q], i);
    vm = mul_shift(4 * m2 - 1 - mm_shift, RYU_POW5_INV[q], i);
    if (q <= 21) {
      // only one of mp, mv, mm can be a multiple of 5, if any
      if (mv % 5 == 0) vr_trailing_zeros = multiple_of_pow5(mv, q);
      else if (accept_bounds) vm_trailing_zeros = multiple_of_pow5(mv - 1 - mm_shift, q);
      else vp -= (uint64_t)multiple_of_pow5(mv + 2, q);
    }
  } else {
    const uint32_t q = log10_pow5(-e2) - (-e2 > 1);
    e10 = (int32_t)q + e2;
    const int32_t i = -e2 - (int32_t)q;
    const int32_t k = pow5bits(i) - RYU_POW5_BITCOUNT;
    const int32_t j = (int32_t)q - k;
    vr = mul_shift(4 * m2, RYU_POW5[i], j);
    vp = mul_shift(4 * m2 + 2, RYU_POW5[i], j);
    vm = mul_shift(4 * m2 - 1 - mm_shift, RYU_POW5[i], j);
    if (q <= 1) {
      // mv = 4 m2 has at least two trailing zero bits, so vr does
      vr_trailing_zeros = 1;
      if (accept_bounds) vm_trailing_zeros = mm_shift == 1;
      else --vp;
    } else if (q < 63) {
      // the full product has q trailing zeros if mv has q trailing zero bits (-e2 >= q)
      vr_trailing_zeros = multiple_of_pow2(mv, q);
    }
  }
  // step 4: the shortest digits in the interval, the closest to the value
  int32_t removed = 0;
  uint64_t output;
  if (vm_trailing_zeros || vr_trailing_zeros) {
    uint32_t last = 0;
    while (vp / 10 > vm / 10) {
      vm_trailing_zeros &= vm % 10 == 0;
      vr_trailing_zeros &= last == 0;
      last = (uint32_t)(vr % 10);
      vr /= 10;
      vp /= 10;
      vm /= 10;
      removed++;
    }
    if (vm_trailing_zeros)
      while (vm % 10 == 0) {
        vr_trailing_zeros &= last == 0;
        last = (uint32_t)(vr % 10);
        vr /= 10;
        vp /= 10;
        vm /= 10;
        removed++;
      }
    if (vr_trailing_zeros && last == 5 && vr % 2 == 0) last = 4;  // exactly ...50...0: to even
    output = vr + ((vr == vm && (!accept_bounds || !vm_trailing_zeros)) || last >= 5);
  } else {
    int round_up = 0;
    if (vp / 100 > vm / 100) {  // two digits at a time, the common case
      round_up = vr % 100 >= 50;
      vr /= 100;
      vp /= 100;
      vm /= 100;
      removed += 2;
    }
    while (vp / 10 > vm / 10) {
      round_up = vr % 10 >= 5;
      vr /= 10;
      vp /= 10;
      vm /= 10;
      removed++;
    }
    output = vr + (vr == vm || round_up);
  }
  *out = output;
  *exp10 = e10 + removed;
}

static int decimal_length(uint64_t v) {
  static const uint64_t pow10[17] = {1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull,
                                     100000000ull, 1000000000ull, 10000000000ull, 100000000000ull,
                                     1000000000000ull, 10000000000000ull, 100000000000000ull,
                                     1000000000000000ull, 10000000000000000ull};
  // from the top: most values of a simulation carry 16 or 17 digits
  int n = 17;
  while (n > 1 && v < pow10[n - 1]) n--;
  return n;
}

static const char pairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// y < 10^8 as exactly 8 digits, two at a time without a division: t is y / 10^6 in fixed
// point with 32 fraction bits, whose integer part is the first pair, and each * 100 of the
// fraction brings the next pair up. The digits are right when t lies in [y, y + 1) 2^32 / 10^6,
// 4295 units wide: the floor of y 2^32 / 10^6 (by ceil(2^48 / 10^6), too large by under 442
// units for y < 10^8) plus one does (every y < 10^8 was checked)
static inline void put8(uint32_t y, char* out) {
  uint64_t t = (((uint64_t)y * 281474977u) >> 16) + 1;
  memcpy(out, pairs + 2 * (t >> 32), 2);
  t = (uint64_t)(uint32_t)t * 100u;
  memcpy(out + 2, pairs + 2 * (t >> 32), 2);
  t = (uint64_t)(uint32_t)t * 100u;
  memcpy(out + 4, pairs + 2 * (t >> 32), 2);
  t = (uint64_t)(uint32_t)t * 100u;
  memcpy(out + 6, pairs + 2 * (t >> 32), 2);
}

// the n digits of v (n <= 17) ending at d + 24: 8 at a time, from the right
static void write_digits(uint64_t v, int n, char* d) {
  const uint64_t hi = v / 100000000u;
  put8((uint32_t)(v - hi * 100000000u), d + 16);
  if (n > 8) {
    put8((uint32_t)hi % 100000000u, d + 8);
    if (n > 16) d[7] = (char)('0' + (uint32_t)hi / 100000000u);
  }
}

// the text at buf, which has DTOA_ROOM bytes: the layout is made with copies of fixed sizes
// (no calls), which may write past the text's end
static inline int shortest_text(double x, char* buf) {
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  const int sign = (int)(bits >> 63);
  const uint64_t ieee_m = bits & ((1ull << MANTISSA_BITS) - 1);
  const uint32_t ieee_e = (uint32_t)((bits >> MANTISSA_BITS) & ((1u << EXPONENT_BITS) - 1));
  char* p = buf;
  if (sign) *p++ = '-';
  if (ieee_e == (1u << EXPONENT_BITS) - 1) {
    memcpy(p, ieee_m ? "nan" : "inf", 4);
    return (int)(p - buf) + 3;
  }
  if (ieee_e == 0 && ieee_m == 0) {
    memcpy(p, "0", 2);
    return (int)(p - buf) + 1;
  }
  uint64_t digits;
  int32_t e10;
  shortest(ieee_m, ieee_e, &digits, &e10);
  char d[48];
  memset(d + 24, 0, 24);
  const int n = decimal_length(digits);
  write_digits(digits, n, d);
  const char* ds = d + 24 - n;  // the digits, with 24 bytes after them to copy from
  char* q = p;
  // %g's choice with precision P: the exponent X of the first digit
  const int X = e10 + n - 1, P = n > 15 ? n : 15;
  if (X >= -4 && X < P) {
    if (X < 0) {  // 0.000ddd
      memcpy(q, "0.000000", 8);
      memcpy(q + 1 - X, ds, 24);
      q += 1 - X + n;
    } else if (X + 1 >= n) {  // ddd000
      memcpy(q, ds, 24);
      memset(q + n, '0', 16);
      q += X + 1;
    } else {  // ddd.ddd
      memcpy(q, ds, 24);
      memmove(q + X + 2, q + X + 1, 16);
      q[X + 1] = '.';
      q += n + 1;
    }
  } else {  // d.ddde+XX
    q[0] = ds[0];
    if (n > 1) {
      q[1] = '.';
      memcpy(q + 2, ds + 1, 16);
      q += n + 1;
    } else {
      q += 1;
    }
    *q++ = 'e';
    int e = X;
    *q++ = e < 0 ? '-' : '+';
    if (e < 0) e = -e;
    if (e >= 100) *q++ = (char)('0' + e / 100);
    memcpy(q, pairs + 2 * (e % 100), 2);
    q += 2;
  }
  *q = '\0';
  return (int)(q - buf);
}

int dtoa_shortest_room(double x, char* buf) { return shortest_text(x, buf); }

int dtoa_shortest(double x, char* buf) {
  char o[DTOA_ROOM];
  int n = shortest_text(x, o);
  memcpy(buf, o, DTOA_MAX);
  return n;
}
