// reflex.h - spinal reflex loops read from a reflex file and applied at every step's start.
#ifndef SINEW_REFLEX_H_
#define SINEW_REFLEX_H_

#include "diag.h"
#include "limb.h"

typedef enum { REFLEX_IA = 0, REFLEX_II = 1, REFLEX_IB = 2 } reflex_afferent;

typedef struct reflex_set {
  int n;
  int* from;                    // source muscle                                   (n)
  int* to;                      // target muscle                                   (n)
  int* afferent;                // reflex_afferent                                 (n)
  int* delay;                   // in steps, >= 1                                  (n)
  double* gain;                 // excitation per pps                              (n)
  double* threshold;            // [pps]                                           (n)
  int max_delay, min_delay;     // over the loops [steps]
  // the delay lines: one ring per source (muscle, afferent) that a loop reads, as long as
  // that source's longest delay + 1 steps, end to end in one array of hist_size values
  int* src;                     // the loop's source                               (n)
  int nsrc;
  int* src_muscle;              //                                                 (nsrc)
  int* src_afferent;            // reflex_afferent                                 (nsrc)
  int* src_len;                 // ring length [steps]                             (nsrc)
  int* src_off;                 // its first value in the array                    (nsrc)
  long hist_size;               // sum of src_len; 0 without loops
} reflex_set;

// The most values the delay lines may hold (128 MiB of doubles): past it, a file:line error.
#define REFLEX_HISTORY_MAX 16777216L

// <reflexes><reflex from="M" afferent="ia|ii|ib" to="M" gain="G" delay="S" threshold="T"/>
// </reflexes>: gain [excitation per pps] of either sign, delay [s] >= 0 (d = max(1,
// round(delay / dt)) steps), threshold [pps] >= 0 (default 0). Unknown muscles, afferents,
// attributes or elements (a <reflex> takes none) are file:line errors, and so are delay lines
// longer than REFLEX_HISTORY_MAX values in all. No <reflex>: no loops. 0, or -1 with err.
// The model's reflex overrides (limb.h) set the attributes of every loop they match, and a
// key that matches no loop is an error.
int reflex_load(reflex_set* r, const char* path, const limb_model* m, double dt, diag* err);
// One loop as read or given: muscles, afferent (reflex_afferent), gain, delay [s], threshold
// [pps], and its file line (0: an item of a list, named by its index in messages).
typedef struct reflex_spec {
  int from, to, afferent;
  double gain, delay, threshold;
  int line;
} reflex_spec;
// The same checks and overrides for loops given in memory (path names them in messages;
// set_line is the line of errors about the whole set). overrides 0: the model's reflex
// overrides are not applied (a controller's loops: they name the loops of a reflex file).
int reflex_compile(reflex_set* r, const reflex_spec* spec, int n, const limb_model* m, double dt, const char* path,
                   int set_line, int overrides, diag* err);
// "ia", "ii", "ib" -> reflex_afferent, else -1
int reflex_afferent_of(const char* name);
void reflex_free(reflex_set* r);

#endif  // SINEW_REFLEX_H_
