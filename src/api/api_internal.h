// api_internal.h - what the public API's objects hold (not installed).
#ifndef SINEW_API_INTERNAL_H_
#define SINEW_API_INTERNAL_H_

#include <stdatomic.h>
#include <stdint.h>

#include "sinew/sinew.h"

#include "diag.h"
#include "limb.h"
#include "limb_inputs.h"
#include "phase_ctl.h"
#include "reflex.h"
#include "sim.h"
#include "spindle.h"

struct sinew_model {
  limb_model* limb;             // immutable after load
  uint64_t hash;                // FNV-1a of the parsed parameters (model_hash): a state's
                                // model identity, the same in every process for one file
  int noverride;                // the overrides it was loaded with, as given (run.h5 names them)
  char** override_key;          //                                              (noverride)
  double* override_value;       //                                              (noverride)
};

struct sinew_data {
  const sinew_model* model;
  const limb_model* m;
  sim* s;
  long steps;                   // steps since the reset
  long clamped_steps;           // steps whose base excitation input lay outside [0, 1]
  double table_origin;          // the tables' time at step 0 (sinew_set_table_origin) [s]
  // inputs and outputs that the sim does not hold, in one block (buf)
  double* in_excitation;        // base excitation, per muscle
  double* in_rate;              // its rate across the step
  double* activation;           // sum of weight x Af, this instant
  double* exc_used;             // the excitation the last step used (its start value), per muscle
  double* zeros;                // stands in for absent arrays (a limb without muscles)
  double* scratch;              // per-muscle scratch of a step
  double* buf;
  // schedules and reflexes applied at every step's start
  limb_excitation exc;
  limb_fusimotor fus;
  limb_perturb pert;
  reflex_set rx;
  double* hist;                 // the reflexes' delay lines (rx.src_*: a ring per source read)
  long hist_len;                // values in hist (rx.hist_size); 0 without reflexes
  // the locomotor controller (sinew_load_controller; ctl.nphase 0: none): its loops' and
  // rules' delay lines, the phase the last step ran in (after a reset, the initial one) and
  // the step at which that phase began
  phase_ctl ctl;
  double* ctl_hist;
  long ctl_hist_len;
  int ctl_phase;
  long ctl_onset;
  long ctl_decided;             // the step whose start decided ctl_phase (the step under way:
                                // its rules are not applied twice); -1 between steps
  sinew_controller controller;
  void* controller_user;
  atomic_int busy;              // 1 while a call changes the data (data_enter): a second
                                // call then, from another thread or a controller, fails
  atomic_int free_pending;      // sinew_data_free while busy: freed when the call ends
};

// The excitation and its rate that the step from this instant will use (base input after
// the schedules, plus reflexes, clamped); what the recorders write as <muscle>.excitation.
void data_excitation_for_step(const sinew_data* d, double* e, double* rate);
// The controller's phase that the step from this instant runs in (-1 without one) and the
// time since it began [s] (NaN without one): sinew_controller_phase and _phase_time at once.
int data_controller_now(const sinew_data* d, double* phase_time);

// What a frame draws of a sim's instant (renderer.c): joint angles, each muscle's colour (U_eff for
// continuous recruitment, else the recruited PCSA weighted by firing rate) and its fascicle
// along the path (lce cos(pennation)).
void film_state(const limb_model* m, const sim* s, double* q, double* act, double* fas);
// Its ground contacts (ncontact): each one's force on the limb [N, world] (3 ncontact) and
// whether it touches (1 or 0), for the force arrows; nothing without contacts.
void film_contacts(const limb_model* m, const sim* s, double* force, double* on);

// The overlays of frames (labels, panel, show of sinew_run_options): the panel's columns
// resolved against the model, the afferent shown (-1: none; 0, 1, 2: ia, ii, ib).
#define FILM_PANEL_MAX 8
typedef struct film_overlay {
  int labels, npanel, show;
  int joint[FILM_PANEL_MAX], muscle[FILM_PANEL_MAX], field[FILM_PANEL_MAX];
  char name[FILM_PANEL_MAX][96];
  const char* unit[FILM_PANEL_MAX];
} film_overlay;
// 0, or 2 with err naming the unknown column or rate (bad input)
int film_overlay_parse(const limb_model* m, int labels, const char* panel, const char* show, film_overlay* ov,
                       diag* err);
// the panel's values (npanel) and the shown afferent's rates (nmuscle) of a sim's instant
void film_extras(const limb_model* m, const sim* s, const film_overlay* ov, double* panel, double* aff);
// the renderer draws them (render_set_overlay); 0 or -1 with err
struct render;
int film_overlay_apply(struct render* r, const film_overlay* ov, diag* err);

// sinew_load_excitation, _fusimotor and _perturbation with a poll (csv.h) that may stop a
// long read (sinew_load_table's): 0, -1 with err, or CSV_STOPPED.
int data_load_excitation(sinew_data* d, const char* path, const csv_poll* poll, diag* err);
int data_load_fusimotor(sinew_data* d, const char* path, const csv_poll* poll, diag* err);
int data_load_perturbation(sinew_data* d, const char* path, const csv_poll* poll, diag* err);

#endif  // SINEW_API_INTERNAL_H_
