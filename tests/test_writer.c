// test_writer.c - result tables written on the writer's thread (csv.h, writer_thread.h): the
// same bytes as on the caller's thread and as the values' shortest text joined by hand, for
// rows that straddle blocks, rows longer than a block, empty rows and a .sto twin (whole rows
// and a row's first values); a failed write (a file size limit: EFBIG) fails the close with
// the reason, on either thread, for the file and its twin; a twin given values of its own is
// refused at its close; run.h5 written on its writer thread is the same file as on the
// caller's, and fails its close the same way when a write fails; run.h5's groups, datasets
// and attributes are made on its writer thread (the caller's set-up calls return at once, the
// close waits for them, the names copied), and a group that cannot be made fails the close,
// naming it.
#include <errno.h>
#include <hdf5.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dtoa.h"
#include "h5_write.h"
#include "stage.h"
#include "test_support.h"

static int setup(void** state) {
  (void)state;
  return scratch_dir_make("writer");
}

static int teardown(void** state) {
  (void)state;
  return scratch_dir_remove();
}

static char* scratch(const char* name) {
  static char buf[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", scratch_dir, name);
  return buf[k];
}

static uint64_t rng = 0x243F6A8885A308D3ull;
static double next_value(long k) {
  rng ^= rng >> 12;
  rng ^= rng << 25;
  rng ^= rng >> 27;
  uint64_t bits = rng * 0x2545F4914F6CDD1Dull;
  switch (k % 7) {
    case 0: return (double)k * 1e-3;                   // a time column
    case 1: return -0.0;                               // written as 0
    case 2: {                                          // any double, NaN and infinities included
      double x;
      memcpy(&x, &bits, sizeof x);
      return x;
    }
    default: return (double)(bits >> 11) * 0x1p-53 * 100.0 - 50.0;  // a simulation's sizes
  }
}

// a table's rows: nrow rows of row_len(r) values each, the .sto twin getting the first
// twin_len(r) of them (all, or a few)
typedef struct {
  long nrow;
  int (*row_len)(long r);
  int (*twin_len)(long r, int n);
} shape;

static int len_three(long r) { return (void)r, 3; }             // 8192 values are not whole rows
static int len_long(long r) { return r % 5 == 2 ? 20000 : 7; }  // rows longer than a block
static int len_empty(long r) { return r % 3 ? 11 : 0; }         // and empty rows
static int twin_all(long r, int n) { return (void)r, n; }
static int twin_some(long r, int n) { return r % 4 == 1 && n > 2 ? 2 : n; }

// the table written through csv_writer (sync: on this thread), with its twin; the values
// are the same for the same shape (the generator restarts)
static void write_table(const shape* s, int sync, const char* csv, const char* sto) {
  rng = 0x243F6A8885A308D3ull;
  diag err;
  out_stage* st = out_stage_new();
  assert_non_null(st);
  csv_writer w, t;
  if (csv_writer_open(&w, st, csv, &err) || csv_writer_open_sto(&t, st, sto, "table", s->nrow, &err))
    fail_msg("%s", err.msg);
  csv_writer_sync(&w, sync);
  csv_writer_sync(&t, sync);
  csv_header(&w, "t");
  csv_header(&w, "x");
  csv_end_row(&w);
  csv_header(&t, "time");
  csv_header(&t, "x");
  csv_end_row(&t);
  long k = 0;
  for (long r = 0; r < s->nrow; r++) {
    int n = s->row_len(r), m = s->twin_len(r, n);
    for (int c = 0; c < n; c++) {
      if (c == m) csv_copy_row(&t, &w);
      csv_value(&w, next_value(k++));
    }
    if (m == n) csv_copy_row(&t, &w);
    csv_end_row(&t);
    csv_end_row(&w);
  }
  if (csv_writer_close(&w, &err) || csv_writer_close(&t, &err) || out_stage_commit(st, &err)) fail_msg("%s", err.msg);
  out_stage_free(st);
}

// the same text, joined here value by value
static char* expected(const shape* s, char sep, int twin, size_t* len) {
  rng = 0x243F6A8885A308D3ull;
  size_t cap = 1 << 20, n = 0;
  char* out = malloc(cap);
  assert_non_null(out);
  const char* head = twin ? "table\nversion=1\nnRows=%ld\nnColumns=2\ninDegrees=no\nendheader\ntime\tx\n" : "t,x\n";
  n = (size_t)snprintf(out, cap, head, s->nrow);
  long k = 0;
  for (long r = 0; r < s->nrow; r++) {
    int nv = s->row_len(r), m = twin ? s->twin_len(r, nv) : nv;
    for (int c = 0; c < nv; c++) {
      double x = next_value(k++);
      if (c >= m) continue;
      if (n + 64 > cap) {
        out = realloc(out, cap *= 2);
        assert_non_null(out);
      }
      if (c) out[n++] = sep;
      n += (size_t)dtoa_shortest(x == 0.0 ? 0.0 : x, out + n);
    }
    if (n + 2 > cap) {
      out = realloc(out, cap *= 2);
      assert_non_null(out);
    }
    out[n++] = '\n';
  }
  *len = n;
  return out;
}

static void same_bytes(const char* path, const char* want, size_t want_len) {
  size_t n;
  char* got = slurp(path, &n);
  assert_non_null(got);
  if (n != want_len) fail_msg("%s: %zu bytes, want %zu", path, n, want_len);
  for (size_t i = 0; i < n; i++)
    if (got[i] != want[i]) fail_msg("%s: byte %zu is '%c', want '%c'", path, i, got[i], want[i]);
  free(got);
}

static void threaded_rows_are_the_same_bytes(void** state) {
  (void)state;
  const shape shapes[] = {{30000, len_three, twin_all}, {23, len_long, twin_some}, {5000, len_empty, twin_some}};
  for (size_t k = 0; k < sizeof shapes / sizeof shapes[0]; k++) {
    size_t nc, ns;
    char* want_csv = expected(&shapes[k], ',', 0, &nc);
    char* want_sto = expected(&shapes[k], '\t', 1, &ns);
    for (int sync = 0; sync < 2; sync++) {
      write_table(&shapes[k], sync, scratch("t.csv"), scratch("t.sto"));
      same_bytes(scratch("t.csv"), want_csv, nc);
      same_bytes(scratch("t.sto"), want_sto, ns);
    }
    free(want_csv);
    free(want_sto);
  }
}

// in a child (the limit is the process's): a file size limit makes every write past it fail
// (EFBIG); the close of the table and of its twin say so. 0, or what was wrong.
static int limited_write(int sync) {
  struct rlimit lim = {64 << 10, 64 << 10};
  signal(SIGXFSZ, SIG_IGN);  // the write fails instead of the process being killed
  if (setrlimit(RLIMIT_FSIZE, &lim)) return 10;
  diag err;
  out_stage* st = out_stage_new();
  csv_writer w, t;
  if (!st || csv_writer_open(&w, st, scratch("big.csv"), &err) ||
      csv_writer_open_sto(&t, st, scratch("big.sto"), "big", 100000, &err))
    return 11;
  csv_writer_sync(&w, sync);
  csv_writer_sync(&t, sync);
  for (long r = 0; r < 100000; r++) {
    for (int c = 0; c < 4; c++) csv_value(&w, 0.1 * (double)(r + c));
    csv_copy_row(&t, &w);
    csv_end_row(&t);
    csv_end_row(&w);
  }
  int rc = 0;
  char want[600];
  if (csv_writer_close(&w, &err) == 0) rc = 12;
  snprintf(want, sizeof want, "write failed: %s", strerror(EFBIG));
  if (!rc && (strcmp(err.file, scratch("big.csv")) || strcmp(err.msg, want))) {
    fprintf(stderr, "csv: %s: %s\n", err.file, err.msg);
    rc = 13;
  }
  if (!rc && csv_writer_close(&t, &err) == 0) rc = 14;
  if (!rc && (strcmp(err.file, scratch("big.sto")) || strcmp(err.msg, want))) {
    fprintf(stderr, "sto: %s: %s\n", err.file, err.msg);
    rc = 15;
  }
  out_stage_free(st);
  return rc;
}

// the same for run.h5: its close fails, naming the file
static int limited_h5(int sync) {
  struct rlimit lim = {256 << 10, 256 << 10};
  signal(SIGXFSZ, SIG_IGN);
  if (setrlimit(RLIMIT_FSIZE, &lim)) return 20;
  diag err;
  out_stage* st = out_stage_new();
  h5_out* h = st ? h5_out_open(st, scratch("big.h5"), 0, 100000, &err) : NULL;
  if (!h) return 21;
  h5_out_sync(h, sync);
  const char* names[] = {"t", "x", "y"};
  const char* units[] = {"s", "1", "1"};
  int g = h5_out_group(h, "g", 3, names, units, &err);
  if (g < 0) return 22;
  for (long r = 0; r < 100000; r++) {
    double row[3] = {0.001 * (double)r, 1.0, 2.0};
    h5_out_row(h, g, row);
  }
  int rc = 0;
  if (h5_out_close(h, &err) == 0) rc = 23;
  if (!rc && (strcmp(err.file, scratch("big.h5")) || strcmp(err.msg, "write failed (HDF5)"))) {
    fprintf(stderr, "h5: %s: %s\n", err.file, err.msg);
    rc = 24;
  }
  out_stage_free(st);
  return rc;
}

static void failed_writes_fail_the_close(void** state) {
  (void)state;
  for (int k = 0; k < 4; k++) {
    int sync = k % 2;
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) _exit(k < 2 ? limited_write(sync) : limited_h5(sync));
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    if (WEXITSTATUS(status)) fail_msg("%s thread: check %d failed", sync ? "caller's" : "writer's", WEXITSTATUS(status));
    assert_false(file_exists(scratch("big.csv")) || file_exists(scratch("big.h5")));  // never committed
  }
}

static void twin_takes_no_values_of_its_own(void** state) {
  (void)state;
  diag err;
  out_stage* st = out_stage_new();
  csv_writer w, t;
  assert_int_equal(csv_writer_open(&w, st, scratch("m.csv"), &err), 0);
  assert_int_equal(csv_writer_open_sto(&t, st, scratch("m.sto"), "m", 2, &err), 0);
  csv_value(&w, 1.0);
  csv_copy_row(&t, &w);
  csv_end_row(&t);
  csv_end_row(&w);
  csv_value(&w, 2.0);
  csv_copy_row(&t, &w);
  csv_value(&t, 3.0);  // its own
  csv_end_row(&t);
  csv_end_row(&w);
  assert_int_equal(csv_writer_close(&w, &err), 0);
  assert_int_equal(csv_writer_close(&t, &err), -1);
  assert_string_equal(err.file, scratch("m.sto"));
  assert_string_equal(err.msg, "write failed: a twin's row took a value of its own");
  out_stage_free(st);
  assert_false(file_exists(scratch("m.csv")));
}

// run.h5 through h5_out: three groups of 10^4 rows (three chunks each, the blocks of the
// groups interleaved on the writer thread), an attribute set in the middle of the rows
static void write_h5(const char* path, int sync) {
  rng = 0x243F6A8885A308D3ull;
  diag err;
  out_stage* st = out_stage_new();
  assert_non_null(st);
  h5_out* h = h5_out_open(st, path, 0, 10000, &err);
  if (!h) fail_msg("%s", err.msg);
  h5_out_sync(h, sync);
  const int ncol[3] = {3, 50, 1};
  const char* names[50];
  const char* units[50];
  char name[50][8];
  for (int c = 0; c < 50; c++) {
    snprintf(name[c], sizeof name[c], c ? "x%d" : "t", c);
    names[c] = name[c];
    units[c] = c ? "1" : "s";
  }
  int g[3];
  const char* groups[3] = {"a", "b", "c"};
  for (int k = 0; k < 3; k++) {
    g[k] = h5_out_group(h, groups[k], ncol[k], names, units, &err);
    if (g[k] < 0) fail_msg("%s", err.msg);
  }
  h5_out_attr(h, "limb", "test");
  double row[50];
  for (long r = 0; r < 10000; r++) {
    for (int k = 0; k < 3; k++) {
      for (int c = 0; c < ncol[k]; c++) row[c] = next_value(r * 50 + c);
      h5_out_row(h, g[k], row);
    }
    if (r == 5000) h5_out_attr_num(h, "midway", 0.5);
  }
  if (h5_out_close(h, &err) || out_stage_commit(st, &err)) fail_msg("%s", err.msg);
  out_stage_free(st);
}

static void h5_threaded_is_the_same_file(void** state) {
  (void)state;
  write_h5(scratch("sync.h5"), 1);
  // no clock in any object's header (the root group's included), or a run a second later
  // would give another file
  hid_t f = H5Fopen(scratch("sync.h5"), H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  const char* objects[] = {"/", "a", "b/x7", "c/t"};
  for (int k = 0; k < 4; k++) {
    H5O_info_t info;  // HDF5 1.10: H5O_info_t and H5Oget_info_by_name2
    assert_true(H5Oget_info_by_name2(f, objects[k], &info, H5O_INFO_TIME, H5P_DEFAULT) >= 0);
    if (info.atime || info.mtime || info.ctime || info.btime) fail_msg("'%s' holds its times", objects[k]);
  }
  H5Fclose(f);
  size_t n1, n2;
  char* want = slurp(scratch("sync.h5"), &n1);
  assert_non_null(want);
  assert_true(n1 > 10000 * 54 * 8);  // the doubles are all there
  for (int k = 0; k < 3; k++) {  // the thread's timing differs from one to the next
    write_h5(scratch("thread.h5"), 0);
    char* got = slurp(scratch("thread.h5"), &n2);
    assert_non_null(got);
    assert_int_equal(n2, n1);
    assert_memory_equal(got, want, n1);
    free(got);
  }
  free(want);
}

// the datasets are made at the run's expected size (no change of extent at each block): a run
// that writes fewer rows has them cut to the rows written, one that writes more grows them,
// and the values are the rows given, on either thread
static double sized_value(long r) { return 0.37 * (double)r - 5.0 + 1e-9 * (double)(r * r); }

static void h5_rows_other_than_expected(void** state) {
  (void)state;
  const long nrows[] = {37, 250, 100, 0};
  for (int k = 0; k < 8; k++) {
    long n = nrows[k % 4];
    diag err;
    out_stage* st = out_stage_new();
    h5_out* h = st ? h5_out_open(st, scratch("sized.h5"), 0, 100, &err) : NULL;
    assert_non_null(h);
    h5_out_sync(h, k / 4);
    const char* names[] = {"t", "x"};
    const char* units[] = {"s", "m"};
    int g = h5_out_group(h, "g", 2, names, units, &err);
    assert_true(g >= 0);
    for (long r = 0; r < n; r++) {
      double row[2] = {1e-3 * (double)r, sized_value(r)};
      h5_out_row(h, g, row);
    }
    if (h5_out_close(h, &err) || out_stage_commit(st, &err)) fail_msg("%s", err.msg);
    out_stage_free(st);
    hid_t f = H5Fopen(scratch("sized.h5"), H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t ds = H5Dopen2(f, "g/x", H5P_DEFAULT);
    assert_true(ds >= 0);
    hid_t sp = H5Dget_space(ds);
    assert_int_equal((long)H5Sget_simple_extent_npoints(sp), n);
    double got[250];
    if (n) assert_true(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, got) >= 0);
    for (long r = 0; r < n; r++) assert_memory_equal(&got[r], &(double){sized_value(r)}, sizeof(double));
    H5Sclose(sp);
    H5Dclose(ds);
    H5Fclose(f);
  }
}

// a group of 3000 columns (the cat has 600), made on the writer thread: the names, units and
// attribute values the caller passed are its own again as soon as the calls return (they are
// overwritten here before the thread need have made anything), and the file holds what they
// were at the call, in the calls' order
static void h5_set_up_on_the_writer_thread(void** state) {
  (void)state;
  enum { NCOL = 3000 };
  diag err;
  out_stage* st = out_stage_new();
  h5_out* h = st ? h5_out_open(st, scratch("wide.h5"), 0, 10, &err) : NULL;
  assert_non_null(h);
  static char name[NCOL][16], unit[NCOL][8];
  const char* names[NCOL];
  const char* units[NCOL];
  for (int c = 0; c < NCOL; c++) {
    snprintf(name[c], sizeof name[c], c ? "x%d" : "t", c);
    snprintf(unit[c], sizeof unit[c], c ? "u%d" : "s", c % 100);
    names[c] = name[c];
    units[c] = unit[c];
  }
  int g = h5_out_group(h, "wide", NCOL, names, units, &err);
  char note[32];
  snprintf(note, sizeof note, "before");
  h5_out_attr(h, "note", note);
  h5_out_attr_num(h, "n", NCOL);
  assert_int_equal(g, 0);
  memset(name, 'z', sizeof name);  // the caller's again
  memset(unit, 0, sizeof unit);
  snprintf(note, sizeof note, "after");
  double row[NCOL];
  for (int r = 0; r < 10; r++) {
    for (int c = 0; c < NCOL; c++) row[c] = r + 1e-3 * c;
    h5_out_row(h, g, row);
  }
  if (h5_out_close(h, &err)) fail_msg("%s", err.msg);
  assert_int_equal(out_stage_commit(st, &err), 0);
  out_stage_free(st);
  hid_t f = H5Fopen(scratch("wide.h5"), H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  char v[32] = "";
  hid_t a = H5Aopen(f, "note", H5P_DEFAULT);
  hid_t ty = H5Aget_type(a);
  char* text = NULL;
  assert_true(H5Aread(a, ty, &text) >= 0);
  snprintf(v, sizeof v, "%s", text);
  H5free_memory(text);
  H5Tclose(ty);
  H5Aclose(a);
  assert_string_equal(v, "before");
  hid_t gr = H5Gopen2(f, "wide", H5P_DEFAULT);
  H5G_info_t info;
  assert_true(H5Gget_info(gr, &info) >= 0);
  assert_int_equal((int)info.nlinks, NCOL);
  for (int c = 0; c < NCOL; c += 999) {
    char want[16], wunit[8];
    snprintf(want, sizeof want, c ? "x%d" : "t", c);
    snprintf(wunit, sizeof wunit, c ? "u%d" : "s", c % 100);
    hid_t ds = H5Dopen2(gr, want, H5P_DEFAULT);
    assert_true(ds >= 0);
    double got[10];
    assert_true(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, got) >= 0);
    for (int r = 0; r < 10; r++)
      if (got[r] != r + 1e-3 * c) fail_msg("%s row %d: %.17g", want, r, got[r]);
    a = H5Aopen(ds, "unit", H5P_DEFAULT);
    ty = H5Aget_type(a);
    assert_true(H5Aread(a, ty, &text) >= 0);
    assert_string_equal(text, wunit);
    H5free_memory(text);
    H5Tclose(ty);
    H5Aclose(a);
    H5Dclose(ds);
  }
  H5Gclose(gr);
  H5Fclose(f);
}

// a group the file cannot take (a second one of the same name), on either thread: the close
// fails naming it, and the staged file is never committed
static void h5_unmade_group_fails_the_close(void** state) {
  (void)state;
  for (int sync = 0; sync < 2; sync++) {
    diag err;
    out_stage* st = out_stage_new();
    h5_out* h = st ? h5_out_open(st, scratch("twice.h5"), 0, 100, &err) : NULL;
    assert_non_null(h);
    h5_out_sync(h, sync);
    const char* names[] = {"t", "x"};
    const char* units[] = {"s", "1"};
    assert_int_equal(h5_out_group(h, "g", 2, names, units, &err), 0);
    assert_int_equal(h5_out_group(h, "g", 2, names, units, &err), 1);
    for (int r = 0; r < 100; r++) {
      double row[2] = {0.01 * r, 1.0};
      h5_out_row(h, 0, row);
      h5_out_row(h, 1, row);
    }
    assert_int_equal(h5_out_close(h, &err), -1);
    assert_string_equal(err.file, scratch("twice.h5"));
    assert_string_equal(err.msg, "cannot create the group 'g' of the HDF5 file");
    out_stage_abort(st);
    out_stage_free(st);
    assert_false(file_exists(scratch("twice.h5")));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(threaded_rows_are_the_same_bytes),
      cmocka_unit_test(failed_writes_fail_the_close),
      cmocka_unit_test(twin_takes_no_values_of_its_own),
      cmocka_unit_test(h5_threaded_is_the_same_file),
      cmocka_unit_test(h5_rows_other_than_expected),
      cmocka_unit_test(h5_set_up_on_the_writer_thread),
      cmocka_unit_test(h5_unmade_group_fails_the_close),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
