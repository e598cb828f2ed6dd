// test_load_errors.c - bad muscle files and drive tables name the file, line and field.
#include <string.h>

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
  bad_muscle(TESTS_DATA "/bad_malformed.xml", 6, "malformed XML");
  bad_muscle(TESTS_DATA "/bad_attr.xml", 4, "unknown attribute 'colour'");
  bad_muscle(TESTS_DATA "/bad_fraction.xml", 5, "'fraction'");
  bad_muscle(TESTS_DATA "/bad_number.xml", 3, "'mass' must be a finite number, got '0.15kg'");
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
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
