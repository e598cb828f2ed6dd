// test_load_errors.c - bad muscle files and drive tables name the file, line and field.
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "muscle_run.h"
#include "test_support.h"

#define assert_contains(s, sub)                                                   \
  do {                                                                            \
    if (!strstr((s), (sub))) fail_msg("'%s' does not contain '%s'", (s), (sub));  \
  } while (0)

// load a bad muscle file: it must fail at `line` with a message containing `field`
static void bad_muscle(const char* file, int line, const char* field) {
  fibre_table table;
  vm_muscle_spec spec;
  char name[MUSCLE_NAME_MAX];
  diag err = {0};
  assert_int_equal(muscle_file_load(file, &table, &spec, name, &err), -1);
  assert_string_equal(err.file, file);
  if (err.line != line) fail_msg("%s: line %d, want %d (%s)", file, err.line, line, err.msg);
  assert_contains(err.msg, field);
}

// libxml2 numbers an element by the line where its start tag closes
static void muscle_files(void** state) {
  (void)state;
  bad_muscle(TESTS_DATA "/bad_mass.xml", 3, "'mass'");
  bad_muscle(TESTS_DATA "/bad_mass.xml", 3, "got -0.15");
  bad_muscle(TESTS_DATA "/bad_type.xml", 5, "unknown fibre type 'medium'");
  // the first error, where the file goes wrong (not libxml2's last, a consequence of it)
  bad_muscle(TESTS_DATA "/bad_malformed.xml", 5, "malformed XML: Opening and ending tag mismatch: fibers line 4");
  bad_muscle(TESTS_DATA "/bad_attr.xml", 4, "unknown attribute 'colour'");
  bad_muscle(TESTS_DATA "/bad_fraction.xml", 5, "'fraction'");
  bad_muscle(TESTS_DATA "/bad_number.xml", 3, "'mass' must be a finite number, got '0.15kg'");
  // units="0" is not "the default": a count in a file is a count (issue 9.8)
  bad_muscle(TESTS_DATA "/bad_units0.xml", 5, "<fibers> field 'units' must be in [1, 200], got 0");
  // names are identifiers: '=' and a newline would break the CSV header (issue 9.6)
  bad_muscle(TESTS_DATA "/bad_muscle_name.xml", 4, "attribute 'name' must be a name of 1 to 63 letters");
  // not UTF-8: one line naming the line (issue 9.17)
  bad_muscle(TESTS_DATA "/bad_utf8.xml", 3, "malformed XML: Input is not proper UTF-8");
  {
    fibre_table table;
    vm_muscle_spec spec;
    char name[MUSCLE_NAME_MAX];
    diag err = {0};
    assert_int_equal(muscle_file_load(TESTS_DATA "/bad_utf8.xml", &table, &spec, name, &err), -1);
    assert_null(strchr(err.msg, '\n'));
  }
}

// a missing file and a folder say so, with the path (issue 9.17)
static void missing_files(void** state) {
  (void)state;
  bad_muscle(TESTS_DATA "/no_such_muscle.xml", 0, "cannot open: No such file or directory");
  bad_muscle(TESTS_DATA, 0, "cannot open: it is a directory");
  csv_table t;
  diag err = {0};
  assert_int_equal(csv_load(TESTS_DATA "/no_such_drive.csv", &t, &err), -1);
  assert_string_equal(err.file, TESTS_DATA "/no_such_drive.csv");
  assert_contains(err.msg, "cannot open: No such file or directory");
  assert_int_equal(csv_load(TESTS_DATA, &t, &err), -1);
  assert_string_equal(err.file, TESTS_DATA);
  assert_contains(err.msg, "cannot open: it is a directory");
}

// a huge comment: libxml2's first error (the comment), not its last (issue 9.17)
static void huge_comment(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("load-errors"), 0);
  char path[128];
  snprintf(path, sizeof path, "%s/big.xml", scratch_dir);
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  fputs("<?xml version=\"1.0\"?>\n<muscle name=\"x\">\n<!--", fp);
  static char chunk[1 << 16];
  memset(chunk, 'x', sizeof chunk);
  for (int k = 0; k < 170; k++) fwrite(chunk, 1, sizeof chunk, fp);  // 11 MB, past libxml2's limit
  fputs("-->\n</muscle>\n", fp);
  fclose(fp);
  bad_muscle(path, 3, "malformed XML: Comment too big");
  assert_int_equal(scratch_dir_remove(), 0);
}

// a bad fibre-type table must fail at `line` with a message containing `field`
static void bad_fibres(const char* file, int line, const char* field) {
  fibre_table table;
  diag err = {0};
  assert_int_equal(fibre_table_load(file, &table, &err), -1);
  assert_string_equal(err.file, file);
  if (err.line != line) fail_msg("%s: line %d, want %d (%s)", file, err.line, line, err.msg);
  assert_contains(err.msg, field);
}

// every <passive> coefficient is range-checked, in the fibre-type file, against its own
// field (issue 9.8: eta = 1e300 froze the fascicle; k1, kt <= 0 were blamed on lmt_max)
static void fibre_tables(void** state) {
  (void)state;
  bad_fibres(TESTS_DATA "/bad_passive_eta.xml", 6, "<passive>: field 'eta' must be in [0, 1], got 1e+300");
  bad_fibres(TESTS_DATA "/bad_passive_k1.xml", 6, "<passive>: field 'k1' must be in [0.001, 1], got 0");
  bad_fibres(TESTS_DATA "/bad_passive_kt.xml", 6, "<passive>: field 'kt' must be in [0.0001, 0.1], got -0.0047");
  bad_fibres(TESTS_DATA "/bad_fibre_omega.xml", 15, "fibre type 'slow': field 'omega': omega must be in [0.001, 10]");
  bad_fibres(TESTS_DATA "/bad_fibre_name.xml", 24, "attribute 'name' must be a name of 1 to 31 letters");
  fibre_table table;
  diag err = {0};
  assert_int_equal(fibre_table_load(SINEW_ROOT "/muscles/fiber_types.xml", &table, &err), 0);
}

static void good_muscle_files(void** state) {
  (void)state;
  fibre_table table;
  vm_muscle_spec spec;
  char name[MUSCLE_NAME_MAX];
  diag err = {0};
  assert_int_equal(muscle_file_load(TESTS_DATA "/good_discrete.xml", &table, &spec, name, &err), 0);
  assert_int_equal(spec.recruitment, VM_RECRUIT_DISCRETE);
  assert_int_equal(spec.group[1].units, 10);
  assert_int_equal(muscle_file_load(SINEW_ROOT "/muscles/vm4_example.xml", &table, &spec, name, &err), 0);
  assert_string_equal(name, "vm4_example");
  assert_near(spec.group[1].threshold, 0.4, 0.0);
  assert_near(spec.ur, 0.8, 0.0);
}

// a bad drive table must fail at `line` with a message containing `what`
static void bad_drive(const char* file, int line, const char* what) {
  fibre_table table;
  vm_muscle_spec spec;
  load_example(&table, &spec);
  vm_model* m = compile(&table, &spec);
  csv_table t;
  muscle_drive dr;
  diag err = {0};
  int rc = csv_load(file, &t, &err);
  if (rc == 0) {
    rc = muscle_drive_resolve(&t, m, 0, &dr, &err);
    csv_free(&t);
  }
  assert_int_equal(rc, -1);
  assert_string_equal(err.file, file);
  if (err.line != line) fail_msg("%s: line %d, want %d (%s)", file, err.line, line, err.msg);
  assert_contains(err.msg, what);
  vm_model_free(m);
}

static void drive_tables(void** state) {
  (void)state;
  bad_drive(TESTS_DATA "/bad_dup.csv", 1, "duplicate column 'u'");
  bad_drive(TESTS_DATA "/bad_missing.csv", 1, "missing length column");
  bad_drive(TESTS_DATA "/bad_t.csv", 5, "column 't'");
  bad_drive(TESTS_DATA "/bad_u.csv", 3, "column 'u': 1.5 is outside [0, 1]");
  bad_drive(TESTS_DATA "/bad_field.csv", 3, "column 'u': 'abc' is not a finite number");
  bad_drive(TESTS_DATA "/bad_column.csv", 1, "unknown column 'gamma'");
  // enough digits to see why a value is out of range (issue 9.17: "1 is outside [0, 1]")
  bad_drive(TESTS_DATA "/bad_u_digits.csv", 3, "column 'u': 1.0000001 is outside [0, 1]");
  // rows an ulp apart (or 5e-324 s) are refused at load, not by a failing run (issue 18)
  bad_drive(TESTS_DATA "/bad_t_spacing.csv", 4, "column 't': 0.5000000000000001 is only 1.1102230246251565e-16 after");
  bad_drive(TESTS_DATA "/bad_t_spacing.csv", 4, "rows must be at least 1e-09 s apart");
  bad_drive(TESTS_DATA "/bad_t_denormal.csv", 3, "is only 4.94066e-324 after the previous row's 0");
}

// only regular files are read: a FIFO (whose open would wait for a writer) and a device
// (/dev/zero never ends) are refused before anything is read, naming the file (issue 18)
static void csv_not_regular(void** state) {
  (void)state;
  char fifo[64];
  snprintf(fifo, sizeof fifo, "/tmp/sinew-load-errors-%d.fifo", (int)getpid());
  unlink(fifo);
  assert_int_equal(mkfifo(fifo, 0600), 0);
  const char* paths[] = {"/dev/zero", fifo};
  for (int k = 0; k < 2; k++) {
    csv_table t;
    diag err = {0};
    assert_int_equal(csv_load(paths[k], &t, &err), -1);
    assert_string_equal(err.file, paths[k]);
    assert_contains(err.msg, "cannot open: not a regular file");
  }
  unlink(fifo);
}

// past the line limit the read stops there: a 16 MB line is refused with at most the limit
// buffered, and a poll that asks to stop ends the read with CSV_STOPPED
static int stop_now(void* user) { return ++*(int*)user >= 3; }

static void csv_bounded(void** state) {
  (void)state;
  char path[64];
  snprintf(path, sizeof path, "/tmp/sinew-load-errors-%d.csv", (int)getpid());
  FILE* fp = fopen(path, "w");
  assert_non_null(fp);
  static char block[1 << 20];
  memset(block, '1', sizeof block);
  fputs("t,", fp);
  for (int k = 0; k < 16; k++) fwrite(block, 1, sizeof block, fp);
  fputs("\n", fp);
  assert_int_equal(fclose(fp), 0);
  csv_table t;
  diag err = {0};
  assert_int_equal(csv_load(path, &t, &err), -1);
  assert_int_equal(err.line, 1);
  assert_contains(err.msg, "line longer than 4194304 characters");
  // rows: the poll is asked between 64 kB blocks, and the third time says stop
  fp = fopen(path, "w");
  assert_non_null(fp);
  fputs("t,u\n", fp);
  for (int k = 0; k < 100000; k++) fprintf(fp, "%d,0.5\n", k);
  assert_int_equal(fclose(fp), 0);
  int calls = 0;
  csv_poll poll = {stop_now, &calls};
  assert_int_equal(csv_load_poll(path, &t, &poll, &err), CSV_STOPPED);
  assert_int_equal(calls, 3);
  assert_contains(err.msg, "stopped while reading");
  assert_null(t.value);
  calls = -1000000;
  assert_int_equal(csv_load_poll(path, &t, &poll, &err), 0);
  assert_int_equal(t.nrow, 100000);
  csv_free(&t);
  unlink(path);
}

// a UTF-8 byte-order mark (spreadsheet exports) is skipped, not part of the first name
static void csv_bom(void** state) {
  (void)state;
  csv_table t;
  diag err = {0};
  if (csv_load(TESTS_DATA "/good_bom.csv", &t, &err)) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
  assert_int_equal(csv_col(&t, "t"), 0);
  assert_int_equal(t.nrow, 2);
  csv_free(&t);
}

// wide headers: linear-ish (was quadratic: 80 000 columns took 12.5 s), duplicates found
// anywhere, and a clear limit (issue 9.18)
static void csv_wide(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("csv-wide"), 0);
  char path[128];
  snprintf(path, sizeof path, "%s/wide.csv", scratch_dir);
  const int ncase = 3, ncols[3] = {10000, 10000, 10001};
  for (int c = 0; c < ncase; c++) {
    FILE* fp = fopen(path, "w");
    assert_non_null(fp);
    for (int k = 0; k < ncols[c]; k++) fprintf(fp, "%s%s%d", k ? "," : "", "column_", c == 1 && k == 9999 ? 17 : k);
    fputc('\n', fp);
    for (int k = 0; k < ncols[c]; k++) fprintf(fp, "%s%d", k ? "," : "", k);
    fputc('\n', fp);
    fclose(fp);
    csv_table t;
    diag err = {0};
    int rc = csv_load(path, &t, &err);
    if (c == 0) {
      if (rc) fail_msg("%s:%d: %s", err.file, err.line, err.msg);
      assert_int_equal(t.ncol, 10000);
      assert_int_equal(csv_col(&t, "column_9999"), 9999);
      csv_free(&t);
    } else {
      assert_int_equal(rc, -1);
      assert_string_equal(err.file, path);
      assert_int_equal(err.line, 1);
      assert_contains(err.msg, c == 1 ? "duplicate column 'column_17'" : "the header has 10001 columns; at most 10000");
    }
  }
  assert_int_equal(scratch_dir_remove(), 0);
}

// linear between rows, held outside them, the same answer whichever way the cursor comes
static void drive_interpolation(void** state) {
  (void)state;
  csv_table t;
  table_make(&t, "t,x", 3);
  const double rows[3][2] = {{0.0, 0.0}, {1.0, 10.0}, {3.0, 50.0}};
  for (int r = 0; r < 3; r++) {
    table_set(&t, r, "t", rows[r][0]);
    table_set(&t, r, "x", rows[r][1]);
  }
  const struct { double t, x, slope; } want[] = {
      {0.5, 5.0, 10.0}, {2.0, 30.0, 20.0}, {3.5, 50.0, 0.0}, {0.25, 2.5, 10.0},
      {-1.0, 0.0, 0.0}, {1.0, 10.0, 20.0}, {2.5, 40.0, 20.0}, {0.999, 9.99, 10.0}};
  int cursor = 0;
  for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
    double slope, x = csv_interp(&t, 0, 1, want[k].t, &cursor, &slope);
    assert_near(x, want[k].x, 1e-12);
    assert_near(slope, want[k].slope, 1e-12);
  }
  csv_free(&t);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(muscle_files),
      cmocka_unit_test(good_muscle_files),
      cmocka_unit_test(drive_tables),
      cmocka_unit_test(drive_interpolation),
      cmocka_unit_test(missing_files),
      cmocka_unit_test(huge_comment),
      cmocka_unit_test(fibre_tables),
      cmocka_unit_test(csv_bom),
      cmocka_unit_test(csv_wide),
      cmocka_unit_test(csv_not_regular),
      cmocka_unit_test(csv_bounded),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
