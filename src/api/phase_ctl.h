// phase_ctl.h - a locomotor controller: phases, each with its own excitation pattern and its
// own reflex loops, and transition rules that read the limb's own state (sinew_load_controller).
//
// The file (XML, README "The stepping cat"):
//   <controller initial="P">
//     <phase name="P">
//       <drive muscles="M ..." level="U"/>                 constant excitation
//       <drive muscles="M ..." t="T0 T1 ..." u="U0 U1 ..."/> piecewise linear in the time since
//                                                         the phase began [s], held past its ends
//       <reflex from afferent to gain delay threshold/>   the --reflex semantics, on in P alone
//       <transition to="Q" when="all|any">                 tried in file order; the first whose
//         <joint name="J" above|below="X"/>                conditions hold (all, or any) moves
//         <afferent muscles="M ..." type="ia|ii|ib" delay="S" above|below="R"/>  to Q
//         <force muscles="M ..." above|below="F"/>
//         <contact names="C ..." touching="1|0"/>
//         <time above|below="S"/>
//       </transition>                                    (a phase's rules move to other phases)
//     </phase>
//   </controller>
// Units are the limb file's: a hinge's angle in degrees (a slide's in m), rates in pps,
// forces in N (summed over the muscles listed), times in s. An afferent condition reads the
// sum of its muscles' rates d = max(1, round(delay/dt)) steps ago, exactly as a reflex does.
// A contact condition with touching="1" holds when any contact listed touches the ground,
// with touching="0" when none does. A muscle that some phase drives gets its base excitation
// from the controller (0 in the phases that do not drive it); others keep theirs. A list
// attribute holds at most PC_LIST_MAX names or breakpoints.
#ifndef SINEW_PHASE_CTL_H_
#define SINEW_PHASE_CTL_H_

#include <stdint.h>

#include "diag.h"
#include "limb.h"
#include "reflex.h"

#define PC_LIST_MAX 64

typedef enum { PC_JOINT = 0, PC_AFFERENT, PC_FORCE, PC_CONTACT, PC_TIME } pc_kind;

typedef struct pc_cond {
  int kind;                     // pc_kind
  int above;                    // 1: the value above threshold; 0: below (contact: touching)
  double threshold;             // SI: rad or m, pps, N, s
  int first, n;                 // its items in item[]: a joint, muscles, contacts, or (for an
                                // afferent) the rule loops of rx that delay its muscles' rates
} pc_cond;

typedef struct pc_rule {
  int to;                       // the phase it moves to
  int all;                      // 1: every condition must hold; 0: any
  int first, n;                 // its conditions in cond[]
} pc_rule;

typedef struct pc_drive {
  int muscle;
  int first, n;                 // its breakpoints in t[], u[] (one: a constant level)
} pc_drive;

typedef struct phase_ctl {
  int nphase, initial;
  uint64_t hash;                // what the file compiled to (api.c's controller_hash): a state
                                // names its controller by it
  char (*name)[LIMB_NAME_MAX];  //                                               (nphase)
  int *drive_first, *drive_n;   // each phase's drives in drive[]                 (nphase)
  int *rule_first, *rule_n;     // each phase's rules in rule[]                   (nphase)
  int ndrive, npoint, nrule, ncond, nitem;
  pc_drive* drive;
  double *t, *u;                //                                               (npoint)
  pc_rule* rule;
  pc_cond* cond;
  int* item;
  unsigned char* driven;        // per muscle: 1 if some phase drives it          (nmuscle)
  // the phases' reflex loops, then one gain-0 loop per muscle of each afferent condition (its
  // delay line); loop_phase[k] the phase in which loop k excites, -1 for a rule's delay line
  reflex_set rx;
  int* loop_phase;              //                                               (rx.n)
} phase_ctl;

// Read a controller file for model m at step dt. 0, or -1 with err naming file, line and field.
int phase_ctl_load(phase_ctl* c, const char* path, const limb_model* m, double dt, diag* err);
void phase_ctl_free(phase_ctl* c);

// What the rules read at an instant: joint values, tendon forces, contacts' on flags, the
// rule loops' delay lines (hist, the controller's rings) and the step count.
typedef struct pc_view {
  const double *q, *force, *contact_on, *hist;
  long steps;
  double dt;
} pc_view;
// The phase that the step from this instant runs in, given the phase p that began at step
// onset: p itself, or the target of the first of p's rules that holds (at most one move).
int phase_ctl_next(const phase_ctl* c, int p, long onset, const pc_view* v);
// The base excitation and its rate of every driven muscle in phase p at tau [s] since the
// phase began (undriven muscles untouched).
void phase_ctl_drive(const phase_ctl* c, int p, double tau, double* e, double* rate);

#endif  // SINEW_PHASE_CTL_H_
