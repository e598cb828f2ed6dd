// limb_inputs.h - the input tables of the limb commands, read and checked against a model:
// excitations (sinew run, replay), fusimotor drives, and prescribed joint angles (replay).
// Every loader validates once (columns, names, ranges, increasing t) and returns -1 with
// err naming the file, the line and the column; the tables are then read-only. poll (may be
// NULL) is asked now and then during the read whether to stop: then CSV_STOPPED (csv.h).
#ifndef SINEW_LIMB_INPUTS_H_
#define SINEW_LIMB_INPUTS_H_

#include "csv.h"
#include "diag.h"
#include "limb.h"

// Excitation per muscle in [0, 1]: column t, then one column per muscle (by name); muscles
// without a column get 0.
typedef struct limb_excitation {
  csv_table t;
  int loaded;
  int* muscle_of_col;           // muscle index of each column, -1 for t            (ncol)
  int row;                      // the running segment of limb_excitation_step
} limb_excitation;

int limb_excitation_load(limb_excitation* e, const char* path, const limb_model* m, const csv_poll* poll, diag* err);
void limb_excitation_free(limb_excitation* e);  // also on a failed or never-loaded table
// Every muscle's excitation at time tt (0 without a column, or without a file); rate, if
// not NULL, gets each one's slope [1/s]. Moves the running segment (tt may go back).
void limb_excitation_at(limb_excitation* e, double tt, double* value, double* rate, int nmuscle);
// The last time of the table [s] (0 when not loaded).
double limb_excitation_end(const limb_excitation* e);

// Fusimotor drive per muscle [pps] in [0, 1000]: column t, then <muscle>.gamma_dynamic and
// <muscle>.gamma_static; muscles without a column keep the caller's values.
typedef struct limb_fusimotor {
  csv_table t;
  int loaded;
  int* muscle_of_col;           // muscle of each column, -1 for t                  (ncol)
  int* is_static;               // 1: gamma_static, 0: gamma_dynamic                (ncol)
  int row;
} limb_fusimotor;

int limb_fusimotor_load(limb_fusimotor* f, const char* path, const limb_model* m, const csv_poll* poll, diag* err);
void limb_fusimotor_free(limb_fusimotor* f);
// Overwrite the drives of the muscles with columns by their values at tt.
void limb_fusimotor_at(limb_fusimotor* f, double tt, double* gamma_dynamic, double* gamma_static);

// Prescribed joint angles: column t, then one column per joint [deg] (every joint exactly
// once), t increasing, angles within each joint's range; at least two rows.
typedef struct limb_kinematics {
  csv_table t;
  int loaded;
  int* col_of_joint;            // column of each joint                             (njoint)
  double scale;                 // to radians: pi/180 for <joint> columns, 1 for <joint>.q
  int row;
} limb_kinematics;

int limb_kinematics_load(limb_kinematics* k, const char* path, const limb_model* m, const csv_poll* poll, diag* err);
void limb_kinematics_free(limb_kinematics* k);
// q [rad] at tt, linear between rows, and qd [rad/s], the rate of the segment that starts at
// or before tt (the last segment at the end).
void limb_kinematics_at(limb_kinematics* k, const limb_model* m, double tt, double* q, double* qd);
// The file line of the row that limb_kinematics_at last used, for messages.
int limb_kinematics_line(const limb_kinematics* k);

// External joint torques [N m]: column t, then <joint>.torque; linear between rows, 0 before
// the first row, after the last, and for joints without a column.
typedef struct limb_perturb {
  csv_table t;
  int loaded;
  int* joint_of_col;            // joint of each column, -1 for t                   (ncol)
  int row;
} limb_perturb;

int limb_perturb_load(limb_perturb* p, const char* path, const limb_model* m, const csv_poll* poll, diag* err);
void limb_perturb_free(limb_perturb* p);
void limb_perturb_at(limb_perturb* p, double tt, double* torque, int njoint);

// The drive table of sinew spindle: t, l [L0] in [0.5, 1.8], optional v and a (both or
// neither) [L0/s, L0/s^2], optional gamma_dynamic and gamma_static [pps] in [0, 1000].
typedef struct spindle_drive {
  const csv_table* table;
  int col_t, col_l, col_v, col_a, col_gd, col_gs;   // -1 when absent
} spindle_drive;

int spindle_drive_resolve(const csv_table* t, spindle_drive* d, diag* err);

#endif  // SINEW_LIMB_INPUTS_H_
