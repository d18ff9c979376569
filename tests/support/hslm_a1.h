/* HSLM-A1 axle by axle (m behind the front axle), as docs/rail.md draws it from the dimension
 * chain of EN 1991-2 Figure 6.12: power car 0 3 14 17 | end coach bogie 20.525 22.525 | 19
 * articulations at 36.7625 + 18 j (+- 1) | end coach bogie 375 377 | power car 380.525 ..
 * 397.525. Written out, not computed, so tests compare the library with the drawing. */
#ifndef MLPV_TEST_HSLM_A1_H
#define MLPV_TEST_HSLM_A1_H

extern const double TEST_HSLM_A1[50];

#endif
