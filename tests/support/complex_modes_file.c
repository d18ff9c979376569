/* Writing any continuum as a complex_modes file (complex_modes_file.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "complex_modes_file.h"

int write_complex_modes(const mlpv_continuum *c, int n, const double *x, const char *path,
                        const char *comment, int digits)
{
    int N = c->nmodes, rc = -1;
    double complex *lam = malloc(sizeof *lam * (size_t)N), *r1 = malloc(sizeof *r1 * (size_t)N);
    double complex *l0 = malloc(sizeof *l0 * (size_t)N), *l1 = malloc(sizeof *l1 * (size_t)N);
    double *bw = malloc(sizeof *bw * 2 * (size_t)N), *cw = malloc(sizeof *cw * 2 * (size_t)N);
    FILE *f = fopen(path, "w");
    if (!lam || !r1 || !l0 || !l1 || !bw || !cw || !f) {
        print_error("write_complex_modes: cannot allocate or open %s\n", path);
        goto done;
    }
    for (int m = 0; m < N; m++) {
        double a11 = c->a11[m], a12 = c->a12[m], a21 = c->a21[m], a22 = c->a22[m];
        double tr = a11 + a22, disc = 0.25 * tr * tr - (a11 * a22 - a12 * a21);
        if (!(disc < 0)) {
            print_error("write_complex_modes: mode %d has real eigenvalues\n", m + 1);
            goto done;
        }
        lam[m] = 0.5 * tr + I * sqrt(-disc);
        r1[m] = (lam[m] - a11) / a12;
        double complex nrm = (lam[m] - a22) + a12 * r1[m];
        l0[m] = (lam[m] - a22) / nrm, l1[m] = a12 / nrm;
    }
    if (comment) {
        fputs("# ", f);
        for (const char *p = comment; *p; p++)
            if (*p == '\n')
                fputs("\n# ", f);
            else
                fputc(*p, f);
        fputs("\n", f);
    }
    fprintf(f, "mode,lambda_re,lambda_im\n");
    for (int m = 0; m < N; m++)
        fprintf(f, "%d,%.*g,%.*g\n", m + 1, digits, creal(lam[m]) + 0.0, digits, cimag(lam[m]));
    fprintf(f, "x");
    for (int k = 0; k < 2; k++)
        for (int m = 0; m < N; m++)
            fprintf(f, ",%s%d_re,%s%d_im", k ? "psi" : "phi", m + 1, k ? "psi" : "phi", m + 1);
    fprintf(f, "\n");
    for (int i = 0; i < n; i++) {
        c->eval(c, x[i], bw, cw, NULL, NULL);
        fprintf(f, "%.*g", digits, x[i]);
        for (int m = 0; m < N; m++) {
            double complex phi = cw[m] + r1[m] * cw[N + m];
            fprintf(f, ",%.*g,%.*g", digits, creal(phi) + 0.0, digits, cimag(phi) + 0.0);
        }
        for (int m = 0; m < N; m++) {
            double complex psi = conj(2 * lam[m] * (l0[m] * bw[m] + l1[m] * bw[N + m]));
            fprintf(f, ",%.*g,%.*g", digits, creal(psi) + 0.0, digits, cimag(psi) + 0.0);
        }
        fprintf(f, "\n");
    }
    rc = 0;
done:
    if (f && fclose(f) != 0) rc = -1;
    free(lam), free(r1), free(l0), free(l1), free(bw), free(cw);
    return rc;
}
