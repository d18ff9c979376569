/* Independent references for the validation tests. */
#ifndef MLPV_TEST_FRYBA_H
#define MLPV_TEST_FRYBA_H

/* Frýba's closed-form series (Vibration of Solids and Structures under Moving Loads, 1972,
 * Sec. 1.3) for a constant force P moving at speed v over an undamped simply supported
 * beam (length L, mass per length mu, first circular frequency w1), starting at x = 0 at
 * t = 0: deflection at x, time t, summed over `terms` modes. After the force has left
 * (t > L/v) each mode vibrates freely from its state at L/v. */
double fryba_deflection(double L, double mu, double w1, double P, double v, double x, double t,
                        int terms);

/* Static midspan deflection of a simply supported beam under P at position a. */
double static_midspan(double L, double EI, double P, double a);

#endif
