// test_dtoa.c - the shortest round-trip text of doubles (src/out/dtoa.c): every double tried
// reads back bit for bit through strtod; its digits are the fewest %.{p}g needs to read back
// (never more), and where the counts agree the text is printf's own %.{max(15, p)}g, byte for
// byte. Edge cases (zeros, subnormals, powers of 2 and 10, the extremes), then random bit
// patterns and values of a simulation's size (10^7 in all; 10^5 under the sanitizers),
// integers through every digit group, and the generated tables against a regeneration.
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dtoa.h"
#include "test_support.h"

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint64_t next_bits(void) {  // xorshift64*: fixed seed, the same doubles every run
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return rng_state * 0x2545F4914F6CDD1Dull;
}

// the fewest significant digits p for which printf's %.{p}g reads back to x (monotone in p),
// tried first at the guess and one below it (the usual answer: two conversions)
static int printf_shortest(double x, int guess) {
  char b[400];  // %g of any double, with room to spare
  if (guess >= 2 && guess <= 17) {
    snprintf(b, sizeof b, "%.*g", guess, x);
    if (strtod(b, NULL) == x) {
      snprintf(b, sizeof b, "%.*g", guess - 1, x);
      if (strtod(b, NULL) != x) return guess;
    }
  }
  int lo = 1, hi = 17;
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    snprintf(b, sizeof b, "%.*g", mid, x);
    if (strtod(b, NULL) == x) hi = mid;
    else lo = mid + 1;
  }
  return lo;
}

static int significant_digits(const char* s) {
  int n = 0, started = 0, trailing = 0;
  for (; *s && *s != 'e'; s++) {
    if (*s < '0' || *s > '9') continue;
    if (*s != '0') started = 1;
    if (!started) continue;
    n++;
    trailing = *s == '0' ? trailing + 1 : 0;
  }
  return n - trailing;  // "1000" has one significant digit
}

typedef struct {
  long tried, same_text, shorter;
} tally;

static void check(double x, tally* t) {
  char mine[DTOA_MAX], ref[400];
  int len = dtoa_shortest(x, mine);
  assert_int_equal((int)strlen(mine), len);
  char wide[DTOA_ROOM];  // the writer's variant: the same text
  if (dtoa_shortest_room(x, wide) != len || strcmp(wide, mine)) fail_msg("%.17g: '%s' and '%s'", x, mine, wide);
  assert_true(len < DTOA_MAX);
  double back = strtod(mine, NULL);
  if (memcmp(&back, &x, sizeof x)) fail_msg("%.17g wrote '%s', which reads back as %.17g", x, mine, back);
  int n = significant_digits(mine), p = printf_shortest(x, n);
  if (x == 0) n = p = 1;
  if (n > p) fail_msg("%.17g: '%s' has %d digits where %%.%dg reads back", x, mine, n, p);
  if (n == p) {
    // a normal double's n-digit form padded to 15 digits is its %.15g too (half an ulp is
    // under a unit of the 16th digit); a subnormal's ulp is wider: compare with %.{n}g
    int normal = fabs(x) >= DBL_MIN;
    snprintf(ref, sizeof ref, "%.*g", normal ? (n > 15 ? n : 15) : n, x);
    if (strcmp(mine, ref)) fail_msg("%.17g: '%s' where printf writes '%s'", x, mine, ref);
    t->same_text++;
  } else {
    t->shorter++;  // a shortest form %g's correct rounding misses (a power of 2's narrow lower gap)
  }
  t->tried++;
}

static void edge_cases(void** state) {
  (void)state;
  tally t = {0};
  const double fixed[] = {0.0, 1.0, -1.0, 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0, 1e-5, 1e-4, 123456789012345.0,
                          1234567890123456.0, 12345678901234567.0, 1e15, 1e16, 1e17, 1e21, 1e22, 1e23,
                          5e-324, -5e-324, 2.2250738585072009e-308, DBL_MIN, DBL_MAX, -DBL_MAX, DBL_EPSILON,
                          9007199254740991.0, 9007199254740992.0, 9007199254740993.0, 1.5707963267948966,
                          0.001, 4.35, 2.675, 1.005, 299792458.0, 6.02214076e23, 1.602176634e-19};
  for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
    check(fixed[k], &t);
    check(-fixed[k], &t);
  }
  // every power of 2, and the doubles either side of it (where the lower gap halves)
  for (int e = -1074; e <= 1023; e++) {
    double x = ldexp(1.0, e);
    check(x, &t);
    check(nextafter(x, 0.0), &t);
    check(nextafter(x, INFINITY), &t);
  }
  // powers of 10 and their neighbours
  for (int e = -323; e <= 308; e++) {
    char b[16];
    snprintf(b, sizeof b, "1e%d", e);
    double x = strtod(b, NULL);
    check(x, &t);
    check(nextafter(x, 0.0), &t);
    check(nextafter(x, INFINITY), &t);
  }
  // subnormals: the smallest, and a spread of them
  for (uint64_t m = 1; m < (1ull << 52); m = m * 3 + 1) {
    double x;
    memcpy(&x, &m, sizeof x);
    check(x, &t);
  }
  char b[DTOA_MAX];
  dtoa_shortest(-0.0, b);
  assert_string_equal(b, "-0");
  dtoa_shortest(INFINITY, b);
  assert_string_equal(b, "inf");
  dtoa_shortest(-INFINITY, b);
  assert_string_equal(b, "-inf");
  dtoa_shortest(NAN, b);
  assert_true(!strcmp(b, "nan") || !strcmp(b, "-nan"));
  dtoa_shortest(5e-324, b);
  assert_string_equal(b, "5e-324");  // the smallest subnormal: one digit reads back
  dtoa_shortest(0.1, b);
  assert_string_equal(b, "0.1");
  dtoa_shortest(1e15, b);
  assert_string_equal(b, "1e+15");  // %.15g's layout
  dtoa_shortest(123456789012345678.0, b);
  assert_string_equal(b, "1.2345678901234568e+17");
  print_message("# edge cases: %ld doubles, %ld as printf writes them, %ld shorter than %%g's search\n", t.tried,
                t.same_text, t.shorter);
}

static void random_doubles(void** state) {
  (void)state;
#if defined(__SANITIZE_ADDRESS__)
  const long n = 50000;
#else
  const long n = 5000000;  // two doubles each: 10^7
#endif
  tally t = {0};
  for (long k = 0; k < n; k++) {
    uint64_t bits = next_bits();
    double x;
    memcpy(&x, &bits, sizeof x);
    if (isnan(x) || isinf(x)) continue;
    check(x, &t);
    // and values of a simulation's size: a random mantissa in [1e-6, 1e6)
    double y = ldexp((double)(bits >> 11), -53) * pow(10.0, (double)(int)(bits % 13) - 6);
    check(y, &t);
  }
  print_message("# random: %ld doubles round-trip, %ld as printf writes them, %ld shorter\n", t.tried, t.same_text,
                t.shorter);
  assert_true(t.tried > n);
}

// the digits are written 8 at a time (dtoa.c's put8, by fixed-point multiplications instead
// of divisions): integers whose low group, then whose high group, runs over 8-digit values
// (all of them below 2 x 10^5, then a spread; every 10^8 was checked once by hand), print as
// themselves
static void eight_digit_groups(void** state) {
  (void)state;
  long tried = 0;
  for (uint64_t y = 0; y < 100000000u; y += y < 200000u ? 1 : 9973) {
    const uint64_t xs[2] = {123456700000000u + y, y * 100000000u + 12345679u};
    for (int k = 0; k < 2; k++) {
      if (xs[k] >= 1ull << 53) continue;  // not a double any more
      char want[24], got[DTOA_MAX];
      int n = 0;
      for (uint64_t v = xs[k]; v; v /= 10) want[n++] = (char)('0' + v % 10);
      for (int i = 0; i < n / 2; i++) {
        char c = want[i];
        want[i] = want[n - 1 - i];
        want[n - 1 - i] = c;
      }
      want[n] = '\0';
      dtoa_shortest((double)xs[k], got);
      if (strcmp(got, want)) fail_msg("%s printed as '%s'", want, got);
      tried++;
    }
  }
  print_message("# 8-digit groups: %ld integers print as themselves\n", tried);
}

// the committed tables are what the generator writes
static void tables_match_their_generator(void** state) {
  (void)state;
  if (system("command -v /usr/bin/python3 >/dev/null 2>&1")) skip();
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "/usr/bin/python3 %s/src/out/gen_ryu_tables.py | cmp -s - %s/src/out/ryu_tables.h", SINEW_ROOT,
           SINEW_ROOT);
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(edge_cases), cmocka_unit_test(random_doubles),
                                     cmocka_unit_test(eight_digit_groups), cmocka_unit_test(tables_match_their_generator)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
