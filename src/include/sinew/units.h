// sinew/units.h - the one definition of pi and of the degree, for every layer and for programs
// (sinew's interfaces are SI: radians; limb files and the command line take degrees).
#ifndef SINEW_UNITS_H_
#define SINEW_UNITS_H_

#define SINEW_PI 3.14159265358979323846
#define SINEW_DEG (SINEW_PI / 180.0)  // one degree [rad]

#endif  // SINEW_UNITS_H_
