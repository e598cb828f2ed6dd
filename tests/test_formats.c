// test_formats.c - sinew_run's formats through the library: run.h5 holds, bit for bit, the
// doubles the CSV files print (read with the HDF5 C API), a chosen subset writes only those
// columns, a bad --outputs name is a usage error that leaves nothing, and the .sto default;
// the .sto twins written beside run.h5 (from the rows gathered in its blocks) are the CSV
// run's, and a subset's run.h5 holds the subset CSV files' doubles.
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_support.h"
#include "sinew/sinew.h"

static sinew_model* arm(void) {
  sinew_error err;
  sinew_model* m = sinew_load(SINEW_ROOT "/limbs/planar_arm.xml", &err);
  if (!m) fail_msg("%s", err.msg);
  return m;
}

static void run_into(sinew_model* m, const char* dir, int format, const char* outputs, int sto) {
  sinew_run_options o = {.excitation = SINEW_ROOT "/limbs/planar_arm_excitation.csv", .duration = 0.4,
                         .out_dir = dir, .format = format, .outputs = outputs, .sto = sto};
  sinew_error err;
  sinew_run_result res;
  int rc = sinew_run(m, &o, &res, &err);
  if (rc) fail_msg("sinew_run: %d %s", rc, err.msg);
  assert_int_equal(res.rows, 401);
}

static char* join(const char* a, const char* b) {
  static char buf[4][512];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", a, b);
  return buf[k];
}

// every value of DIR_CSV/<group>.csv is the double run.h5's <group>/<column> holds
static void same_as_h5(const char* csv_dir, const char* h5_path, const char* group) {
  char name[64];
  snprintf(name, sizeof name, "%s.csv", group);
  csv_table t;
  diag err;
  if (csv_load(join(csv_dir, name), &t, &err)) fail_msg("%s", err.msg);
  hid_t f = H5Fopen(h5_path, H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(f >= 0);
  hid_t g = H5Gopen2(f, group, H5P_DEFAULT);
  assert_true(g >= 0);
  H5G_info_t info;
  assert_true(H5Gget_info(g, &info) >= 0);
  assert_int_equal((int)info.nlinks, t.ncol);  // no column more, none less
  double* v = malloc(sizeof(double) * (size_t)t.nrow);
  assert_non_null(v);
  for (int c = 0; c < t.ncol; c++) {
    hid_t ds = H5Dopen2(g, t.name[c], H5P_DEFAULT);
    if (ds < 0) fail_msg("%s: no dataset %s", group, t.name[c]);
    hid_t sp = H5Dget_space(ds);
    assert_int_equal((int)H5Sget_simple_extent_npoints(sp), t.nrow);
    assert_true(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0);
    assert_true(H5Aexists(ds, "unit") > 0);
    for (int r = 0; r < t.nrow; r++) {
      double a = csv_at(&t, r, c), b = v[r];
      uint64_t ba, bb;
      memcpy(&ba, &a, 8);
      memcpy(&bb, &b, 8);
      // bit for bit; the CSV prints -0 as 0 (identical states give identical bytes)
      if (ba != bb && !(a == 0 && b == 0)) fail_msg("%s/%s row %d: csv %.17g, h5 %.17g", group, t.name[c], r, a, b);
    }
    H5Sclose(sp);
    H5Dclose(ds);
  }
  free(v);
  H5Gclose(g);
  H5Fclose(f);
  csv_free(&t);
}

static void test_h5_holds_the_csv_doubles(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("formats"), 0);
  sinew_model* m = arm();
  char* csv = strdup(join(scratch_dir, "csv"));
  char* h5 = strdup(join(scratch_dir, "h5"));
  run_into(m, csv, SINEW_FORMAT_CSV, NULL, 0);
  run_into(m, h5, SINEW_FORMAT_H5, NULL, 0);
  const char* groups[] = {"kinematics", "muscles", "afferents"};
  for (int k = 0; k < 3; k++) same_as_h5(csv, join(h5, "run.h5"), groups[k]);
  // the .sto default: with CSV, not with HDF5
  assert_true(file_exists(join(csv, "muscles.sto")) && file_exists(join(csv, "kinematics.sto")));
  assert_false(file_exists(join(h5, "muscles.sto")) || file_exists(join(h5, "muscles.csv")));
  // the run's inputs name it
  hid_t f = H5Fopen(join(h5, "run.h5"), H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(H5Aexists(f, "sinew_version") > 0 && H5Aexists(f, "limb") > 0 && H5Aexists(f, "excitation") > 0);
  hid_t a = H5Aopen(f, "dt", H5P_DEFAULT);
  double dt = 0;
  assert_true(H5Aread(a, H5T_NATIVE_DOUBLE, &dt) >= 0);
  assert_near(dt, 1e-3, 1e-15);
  H5Aclose(a);
  H5Fclose(f);
  free(csv);
  free(h5);
  sinew_model_free(m);
  assert_int_equal(scratch_dir_remove(), 0);
}

// run.h5's rows are gathered in its blocks themselves (a whole table) or copied into them (a
// chosen subset): the .sto twins written beside run.h5 from those blocks are the CSV run's,
// byte for byte, and a subset's run.h5 holds the subset CSV files' doubles
static void test_h5_blocks_feed_sto_and_subsets(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("formats-blocks"), 0);
  sinew_model* m = arm();
  char* csv = strdup(join(scratch_dir, "csv"));
  char* h5 = strdup(join(scratch_dir, "h5"));
  run_into(m, csv, SINEW_FORMAT_CSV, NULL, 1);
  run_into(m, h5, SINEW_FORMAT_H5, NULL, 1);
  const char* sto[] = {"kinematics.sto", "muscles.sto"};
  for (int k = 0; k < 2; k++) {
    size_t na, nb;
    char* a = slurp(join(csv, sto[k]), &na);
    char* b = slurp(join(h5, sto[k]), &nb);
    assert_non_null(a);
    assert_non_null(b);
    assert_int_equal(nb, na);
    assert_memory_equal(b, a, na);
    free(a);
    free(b);
  }
  const char* groups[] = {"kinematics", "muscles", "afferents"};
  for (int k = 0; k < 3; k++) same_as_h5(csv, join(h5, "run.h5"), groups[k]);
  char* csv_sub = strdup(join(scratch_dir, "csv_sub"));
  char* h5_sub = strdup(join(scratch_dir, "h5_sub"));
  run_into(m, csv_sub, SINEW_FORMAT_CSV, "force,BIClong.ia,r_elbow_flex.q", -1);
  run_into(m, h5_sub, SINEW_FORMAT_H5, "force,BIClong.ia,r_elbow_flex.q", -1);
  for (int k = 0; k < 3; k++) same_as_h5(csv_sub, join(h5_sub, "run.h5"), groups[k]);
  free(csv);
  free(h5);
  free(csv_sub);
  free(h5_sub);
  sinew_model_free(m);
  assert_int_equal(scratch_dir_remove(), 0);
}

static void test_outputs_subset_and_no_sto(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("formats-sub"), 0);
  sinew_model* m = arm();
  char* full = strdup(join(scratch_dir, "full"));
  char* sub = strdup(join(scratch_dir, "sub"));
  run_into(m, full, SINEW_FORMAT_CSV, NULL, -1);
  run_into(m, sub, SINEW_FORMAT_CSV, "force,BIClong.ia", -1);
  assert_false(file_exists(join(full, "muscles.sto")) || file_exists(join(full, "kinematics.sto")));
  assert_false(file_exists(join(sub, "kinematics.csv")));  // no column of it chosen
  csv_table a, b;
  diag err;
  assert_int_equal(csv_load(join(full, "muscles.csv"), &a, &err), 0);
  assert_int_equal(csv_load(join(sub, "muscles.csv"), &b, &err), 0);
  assert_int_equal(b.ncol, 1 + sinew_model_count(m, SINEW_MUSCLE));
  for (int c = 1; c < b.ncol; c++) {
    assert_non_null(strstr(b.name[c], ".force"));
    int ca = csv_col(&a, b.name[c]);
    assert_true(ca > 0);
    for (int r = 0; r < b.nrow; r++) assert_true(memcmp(&a.value[(size_t)r * a.ncol + ca], &b.value[(size_t)r * b.ncol + c], 8) == 0);
  }
  csv_free(&a);
  csv_free(&b);
  assert_int_equal(csv_load(join(sub, "afferents.csv"), &b, &err), 0);
  assert_int_equal(b.ncol, 2);
  assert_string_equal(b.name[1], "BIClong.ia");
  csv_free(&b);
  free(full);
  free(sub);
  sinew_model_free(m);
  assert_int_equal(scratch_dir_remove(), 0);
}

static void test_outputs_bad_name_writes_nothing(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("formats-bad"), 0);
  sinew_model* m = arm();
  const char* bad[][2] = {{"q,nosuch", "'nosuch'"}, {"BIClong.*,zz*", "'zz*'"}, {"BIClong.q", "'BIClong.q'"}};
  for (int f = 0; f < 2; f++)
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
      char* out = join(scratch_dir, "out/deeper");
      sinew_run_options o = {.duration = 0.05, .out_dir = out, .format = f, .outputs = bad[k][0]};
      sinew_error err;
      assert_int_equal(sinew_run(m, &o, NULL, &err), 2);
      if (!strstr(err.msg, bad[k][1])) fail_msg("'%s' not named in: %s", bad[k][1], err.msg);
      assert_false(file_exists(join(scratch_dir, "out")));
    }
  sinew_run_options o = {.duration = 0.05, .out_dir = scratch_dir, .format = 7};
  sinew_error err;
  assert_int_equal(sinew_run(m, &o, NULL, &err), 2);
  assert_non_null(strstr(err.msg, "format"));
  sinew_model_free(m);
  assert_int_equal(scratch_dir_remove(), 0);
}

// the recorder: run.h5 staged like the CSV files, nothing left without a commit
static void test_recorder_h5_all_or_nothing(void** state) {
  (void)state;
  assert_int_equal(scratch_dir_make("formats-rec"), 0);
  sinew_model* m = arm();
  sinew_error err;
  sinew_data* d = sinew_data_new(m, NULL, NULL, &err);
  assert_non_null(d);
  double* want = malloc(sizeof(double) * 5000);
  assert_non_null(want);
  for (int commit = 0; commit < 2; commit++) {
    sinew_recorder* r = sinew_recorder_open_outputs(d, scratch_dir, SINEW_RECORD_MUSCLES | SINEW_RECORD_H5 |
                                                                      SINEW_RECORD_COMPRESS, 0, "lce", &err);
    assert_non_null(r);
    assert_int_equal(sinew_recorder_attr(r, "note", "a test", &err), 0);
    for (int k = 0; k < 5000; k++) {  // more than a chunk of rows
      sinew_recorder_row(r, d);
      want[k] = sinew_outputs(d, SINEW_LCE)[0];
      assert_int_equal(sinew_step(d, 1, &err), 0);
    }
    if (commit) assert_int_equal(sinew_recorder_commit(r, &err), 0);
    sinew_recorder_free(r);
    assert_int_equal(file_exists(join(scratch_dir, "run.h5")), commit);
  }
  hid_t f = H5Fopen(join(scratch_dir, "run.h5"), H5F_ACC_RDONLY, H5P_DEFAULT);
  char col[128];
  snprintf(col, sizeof col, "muscles/%s.lce", sinew_model_name(m, SINEW_MUSCLE, 0));
  hid_t ds = H5Dopen2(f, col, H5P_DEFAULT);
  assert_true(ds >= 0);
  hid_t sp = H5Dget_space(ds);
  assert_int_equal((int)H5Sget_simple_extent_npoints(sp), 5000);
  double* v = malloc(sizeof(double) * 5000);
  assert_true(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0);
  for (int k = 0; k < 5000; k++)  // the doubles of every row, across the chunk's end
    if (memcmp(&v[k], &want[k], 8)) fail_msg("row %d: %.17g, want %.17g", k, v[k], want[k]);
  free(v);
  free(want);
  assert_true(H5Lexists(f, "kinematics", H5P_DEFAULT) == 0);
  assert_true(H5Aexists(f, "note") > 0);
  H5Sclose(sp);
  H5Dclose(ds);
  H5Fclose(f);
  sinew_data_free(d);
  sinew_model_free(m);
  assert_int_equal(scratch_dir_remove(), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_h5_holds_the_csv_doubles),
      cmocka_unit_test(test_h5_blocks_feed_sto_and_subsets),
      cmocka_unit_test(test_outputs_subset_and_no_sto),
      cmocka_unit_test(test_outputs_bad_name_writes_nothing),
      cmocka_unit_test(test_recorder_h5_all_or_nothing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
