/* DIR/road.csv: the road profile the contacts ran over, so that what was used can be
 * checked (an ISO 8608 class from its PSD, a bump's height) (mlpv/report.h). */
#include "mlpv/report.h"
#include "afile.h"

#include "mlpv/road.h"

#include <math.h>
#include <stdio.h>

int mlpv_report_has_road(const mlpv_plant *p)
{
    return p && p->road && mlpv_road_breakpoints(p->road, NULL, 0) > 0;
}

mlpv_status mlpv_report_road_csv(const char *dir, const mlpv_plant *p, const mlpv_sim_result *res,
                                 mlpv_error *err)
{
    if (!dir || !p || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int m = mlpv_plant_road_contacts(p), nm = res->ncontacts;
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < res->nt; k++) /* where the road contacts were during the run */
        for (int j = 0; j < m; j++) {
            double z = res->zeta[(size_t)k * nm + j];
            lo = fmin(lo, z), hi = fmax(hi, z);
        }
    if (!(hi >= lo)) return MLPV_OK; /* no contact: nothing was ridden over */
    double dx = MLPV_ROAD_CSV_STEP;
    long n = (long)floor((hi - lo) / dx) + 1;
    if (n > MLPV_ROAD_CSV_MAX_ROWS) n = MLPV_ROAD_CSV_MAX_ROWS, dx = (hi - lo) / (double)(n - 1);
    mlpv__afile a;
    mlpv_status s = mlpv__afile_open(&a, dir, "road.csv", err);
    if (s) return s;
    fputs("x,h\n", a.f);
    for (long i = 0; i < n; i++) {
        double x = lo + (double)i * dx, h, dh;
        mlpv_road_eval(p->road, x, &h, &dh);
        fprintf(a.f, "%.10g,%.10g\n", x, h);
    }
    return mlpv__afile_commit(&a, err);
}
