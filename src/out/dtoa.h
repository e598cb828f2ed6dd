// dtoa.h - doubles as the shortest decimal text that reads back to the same double.
//
// The digits are Ryu's (Adams 2018, "Ryu: fast float-to-string conversion", PLDI 2018): the
// fewest significant digits whose value lies in the double's rounding interval, and of those
// the one closest to the double's exact value (ties to even). The text is printf's %g layout
// with a precision P = max(15, digits): plain notation when -4 <= exponent < P, else
// d.ddde+XX; no trailing zeros. sinew's CSV and .sto files wrote the first %.15g/%.16g/%.17g
// that read back, so a value that needs 15 digits or fewer gives the same bytes; where that
// search kept 17 digits and 16 suffice, this writes 16.
#ifndef SINEW_DTOA_H_
#define SINEW_DTOA_H_

#include <stddef.h>

// The longest text written: "-d.dddddddddddddddde-308" and its NUL.
#define DTOA_MAX 25

// Write x into buf (at least DTOA_MAX bytes) with its NUL; returns the length. NaN and
// infinities as printf writes them ("nan", "-nan", "inf", "-inf"); -0 as "-0".
int dtoa_shortest(double x, char* buf);
// The same into buf with at least DTOA_ROOM bytes, of which those past the text's NUL may be
// overwritten: no copy of the text (the CSV writer's blocks).
#define DTOA_ROOM 64
int dtoa_shortest_room(double x, char* buf);

#endif  // SINEW_DTOA_H_
