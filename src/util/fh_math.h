/* Mathematical constants shared by the whole program and its tests, so that each is
 * written once. C11 has no pi (M_PI is POSIX/XSI, not given under _POSIX_C_SOURCE). */
#ifndef FH_MATH_H
#define FH_MATH_H

/* pi to 21 significant digits, more than a double holds: it rounds to the double nearest
 * pi, the value of acos(-1.0) (tests/test_pi_defined_once.sh checks both). */
#define FH_PI 3.14159265358979323846

#endif
