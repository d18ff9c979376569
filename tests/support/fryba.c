/* Closed-form references (see fryba.h). */
#include "fryba.h"

#include <math.h>

double fryba_deflection(double L, double mu, double w1, double P, double v, double x, double t,
                        int terms)
{
    double A = sqrt(2.0 / (mu * L)), T = L / v, w = 0;
    for (int n = 1; n <= terms; n++) {
        double wn = w1 * n * n, On = n * M_PI * v / L, f = A * P / (wn * wn - On * On), q;
        if (t <= T) {
            q = f * (sin(On * t) - On / wn * sin(wn * t));
        } else {
            double qT = f * (sin(On * T) - On / wn * sin(wn * T));
            double dT = f * On * (cos(On * T) - cos(wn * T));
            q = qT * cos(wn * (t - T)) + dT / wn * sin(wn * (t - T));
        }
        w += A * sin(n * M_PI * x / L) * q;
    }
    return w;
}

double static_midspan(double L, double EI, double P, double a)
{
    if (a < 0 || a > L) return 0;
    if (a > L / 2) a = L - a;
    return P * a * (3 * L * L - 4 * a * a) / (48 * EI);
}
