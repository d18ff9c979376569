/* mlpv demo [-o DIR]: the seed paper's Section 4 platoon, soft and hard suspension, with
 * a check of the paper's three claims on our numbers (informative: exit 0 either way). */
#include "cli_analyze.h"
#include "cli_certify.h"
#include "cli_demo.h"
#include "cli_tune.h"
#include "cli.h"
#include "gpbuf.h"

#include "mlpv/plot.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#define NCASE 2
static const char *const CASE_NAME[NCASE] = {"soft", "hard"};

static void usage(FILE *f)
{
    fputs("usage: mlpv demo [-o DIR] [--set PATH=VALUE]... [-q] [--print-scenario soft|hard]\n"
          "\n"
          "The seed paper's Section 4 example: five 30 t sprung-mass vehicles, 15 m apart at\n"
          "30 m/s, cross a 20 m simply supported bridge (2 Hz, 5% damping, 10 modes), once with a\n"
          "soft (1.5 Hz) and once with a hard (15 Hz) suspension. Writes DIR/soft/ and DIR/hard/\n"
          "(simulate.csv, simulate.json, plots, and the scenario.json that was run) and\n"
          "DIR/compare.png, prints a table and checks the paper's three claims:\n"
          "  (a) quasi-resonance: passing frequency speed/spacing = first bridge frequency (5%)\n"
          "  (b) the hard suspension's peak dynamic forces are > 2x the soft one's\n"
          "  (c) hard suspension: the fifth vehicle's peak dynamic force > 1.5x the leader's\n"
          "A claim that fails on the numbers is reported as FAIL; the exit status is still 0.\n"
          "The scenarios are embedded copies of examples/paper_soft.json and paper_hard.json.\n"
          "\n"
          "flags:\n"
          "  -o, --output DIR         output folder (default out/demo)\n"
          "  --set PATH=VALUE         override a key in both scenarios (repeatable)\n"
          "  -q, --quiet              print nothing but errors\n"
          "  --print-scenario NAME    print the embedded scenario (soft or hard) and exit\n"
          "  -h, --help               this help\n",
          f);
}

typedef struct {
    mlpv_scenario *sc;
    mlpv_sim_summary sum;
    int ok;
    double veh_peak[64]; /* peak dynamic force per vehicle (max over its contacts), N */
    int nveh;
} demo_case;

static void vehicle_peaks(demo_case *c)
{
    const mlpv_plant *p = c->sc->plant;
    c->nveh = p->nveh < 64 ? p->nveh : 64;
    for (int v = 0; v < c->nveh; v++)
        c->veh_peak[v] = 0;
    for (int j = 0; j < c->sum.ncontacts; j++) { /* the road contacts */
        int v = p->contact_veh[j];
        if (v < c->nveh) c->veh_peak[v] = fmax(c->veh_peak[v], c->sum.max_dynamic_force[j]);
    }
}

static double max_peak(const demo_case *c)
{
    double m = 0;
    for (int v = 0; v < c->nveh; v++)
        m = fmax(m, c->veh_peak[v]);
    return m;
}

/* compare.gp: midspan deflection and the dynamic force of the first and last vehicle. */
static mlpv_status write_compare(const char *dir, const demo_case *cs, int run, mlpv_error *err)
{
    const mlpv_plant *p = cs[0].sc->plant;
    int np = cs[0].sc->npoints, m = mlpv_plant_road_contacts(p), cmid = -1;
    for (int i = 0; i < np; i++)
        if (fabs(cs[0].sc->points[i] - 0.5 * p->cont->length) <= 1e-12 * p->cont->length)
            cmid = 2 + i;
    int cstat = 2 + 3 * np + 2 * m; /* w_static@L/2, the last column */
    int jl = m - 1;
    char text[6000];
    mlpv_gpbuf pre = {0};
    mlpv__gp_preamble(&pre, "compare.png", 1000, 800);
    if (pre.bad) return MLPV_FAIL(err, MLPV_ENOMEM, "compare.gp");
    int n =
        snprintf(text, sizeof text,
                 "# Drawn by mlpv demo: soft against hard suspension. Reads soft/simulate.csv and\n"
                 "# hard/simulate.csv; restyle and rerun with: gnuplot compare.gp\n%s"
                 "set multiplot layout 2,1 title \"Seed paper Section 4: soft (1.5 Hz) vs hard (15 "
                 "Hz) suspension\"\n"
                 "set grid\nset key outside right top\nset lmargin 12\nset rmargin 24\nset xrange "
                 "[0:%.10g]\n"
                 "set ylabel \"midspan deflection (mm, down +)\"\nset format x \"\"\n"
                 "plot \"soft/simulate.csv\" using 1:(1000*column(%d)) with lines lw 1.5 title "
                 "\"soft\", \\\n"
                 "     \"hard/simulate.csv\" using 1:(1000*column(%d)) with lines lw 1.5 title "
                 "\"hard\", \\\n"
                 "     \"soft/simulate.csv\" using 1:(1000*column(%d)) with lines dt 2 lc rgb "
                 "\"gray40\" title \"static\"\n"
                 "set format x \"%%g\"\nset xlabel \"t (s)\"\nset ylabel \"dynamic contact force W "
                 "- mg (kN)\"\n"
                 "plot \"soft/simulate.csv\" using 1:((column(2+%d)-%.10g)/1000) with lines lw 1.2 "
                 "title \"soft, vehicle 1\", \\\n"
                 "     \"soft/simulate.csv\" using 1:((column(2+%d)-%.10g)/1000) with lines lw 1.2 "
                 "title \"soft, vehicle %d\", \\\n"
                 "     \"hard/simulate.csv\" using 1:((column(2+%d)-%.10g)/1000) with lines lw 1.2 "
                 "title \"hard, vehicle 1\", \\\n"
                 "     \"hard/simulate.csv\" using 1:((column(2+%d)-%.10g)/1000) with lines lw 1.2 "
                 "title \"hard, vehicle %d\"\n"
                 "unset multiplot\n",
                 pre.s, cs[0].sum.t_end, cmid > 0 ? cmid : cstat, cmid > 0 ? cmid : cstat, cstat, np,
                 p->d[0], np + jl, p->d[jl], p->nveh, np, p->d[0], np + jl, p->d[jl], p->nveh);
    free(pre.s);
    if (n < 0 || (size_t)n >= sizeof text)
        return MLPV_FAIL(err, MLPV_EINVAL, "compare.gp too long");
    return mlpv_plot_script(dir, "compare.gp", text, "compare.png", run, err);
}

static void print_table(const demo_case *cs)
{
    printf("\n%-36s %12s %12s\n", "", "soft", "hard");
    printf("%-36s %12.4f %12.4f\n", "peak midspan deflection (mm)", 1e3 * cs[0].sum.max_w_mid,
           1e3 * cs[1].sum.max_w_mid);
    printf("%-36s %12.4f %12.4f\n", "static midspan deflection, max (mm)",
           1e3 * cs[0].sum.max_w_static_mid, 1e3 * cs[1].sum.max_w_static_mid);
    printf("%-36s %12.4f %12.4f\n", "DAF", cs[0].sum.DAF, cs[1].sum.DAF);
    printf("peak dynamic contact force (kN)\n");
    int nv = cs[0].nveh > cs[1].nveh ? cs[0].nveh : cs[1].nveh;
    for (int v = 0; v < nv; v++) {
        char lab[48];
        snprintf(lab, sizeof lab, "  vehicle %d%s", v + 1, v == 0 ? " (leading)" : "");
        printf("%-36s %12.3f %12.3f\n", lab, v < cs[0].nveh ? 1e-3 * cs[0].veh_peak[v] : NAN,
               v < cs[1].nveh ? 1e-3 * cs[1].veh_peak[v] : NAN);
    }
}

static void check_claims(const demo_case *cs)
{
    const mlpv_plant *p = cs[1].sc->plant;
    const mlpv_continuum *c = p->cont;
    double f1 = sqrt(fabs(c->a11[0] * c->a22[0] - c->a12[0] * c->a21[0])) / (2 * M_PI);
    printf("\nthe paper's claims, checked on these numbers:\n");
    if (p->nveh >= 2) {
        double spacing = p->veh[0].position - p->veh[1].position, v = p->veh[0].speed;
        double fp = fabs(v / spacing), rel = fabs(fp / f1 - 1);
        printf("  (a) quasi-resonance: passing frequency %g m/s / %g m = %.4f Hz, first bridge "
               "frequency %.4f Hz, differ by %.1f%% (<= 5%%): %s\n",
               v, spacing, fp, f1, 100 * rel, rel <= 0.05 ? "PASS" : "FAIL");
    } else {
        printf("  (a) quasi-resonance: needs at least two vehicles: FAIL\n");
    }
    double ps = max_peak(&cs[0]), ph = max_peak(&cs[1]), r = ps > 0 ? ph / ps : INFINITY;
    printf("  (b) hard vs soft peak dynamic force: %.2f kN vs %.2f kN, ratio %.2f (> 2): %s\n",
           1e-3 * ph, 1e-3 * ps, r, r > 2 ? "PASS" : "FAIL");
    int last = cs[1].nveh - 1;
    double f5 = cs[1].veh_peak[last], fl = cs[1].veh_peak[0], r5 = fl > 0 ? f5 / fl : INFINITY;
    printf("  (c) hard suspension, vehicle %d vs leading vehicle: %.2f kN vs %.2f kN, ratio %.2f "
           "(> 1.5): %s\n",
           last + 1, 1e-3 * f5, 1e-3 * fl, r5, (last > 0 && r5 > 1.5) ? "PASS" : "FAIL");
}

int cli_demo(int argc, char **argv)
{
    const char *print = NULL;
    cli_extra_flag extra[] = {{"--print-scenario", 1, &print}};
    cli_args a;
    int rc = cli_parse("demo", argc, argv, extra, 1, &a);
    if (rc) return rc;
    if (a.help) {
        usage(stdout);
        return CLI_OK;
    }
    const char *text[NCASE] = {cli_demo_soft, cli_demo_hard};
    if (print) {
        for (int k = 0; k < NCASE; k++)
            if (!strcmp(print, CASE_NAME[k])) return fputs(text[k], stdout), CLI_OK;
        cli_error("demo: --print-scenario: expected soft or hard (got '%s')", print);
        return CLI_USAGE;
    }
    if (a.npos) {
        cli_error("demo: unexpected argument '%s' (see mlpv demo --help)", a.pos[0]);
        return CLI_USAGE;
    }
    const char *base = a.outdir ? a.outdir : "out/demo";
    if ((rc = cli_prepare_outdir(base, 1024))) return rc;
    demo_case cs[NCASE];
    memset(cs, 0, sizeof cs);
    mlpv_error err;
    rc = CLI_OK;
    for (int k = 0; k < NCASE && rc == CLI_OK; k++) {
        char origin[64], dir[1100], label[64];
        snprintf(origin, sizeof origin, "<demo: examples/paper_%s.json>", CASE_NAME[k]);
        mlpv_error_clear(&err);
        mlpv_status s = mlpv_scenario_parse(text[k], origin, a.sets, a.nsets, &cs[k].sc, &err);
        if (s) {
            cli_report_error(origin, &err);
            rc = cli_load_status(s);
            break;
        }
        snprintf(dir, sizeof dir, "%s/%s", base, CASE_NAME[k]);
        snprintf(label, sizeof label, "demo: %s suspension (%d of %d)", CASE_NAME[k], k + 1, NCASE);
        if ((rc = cli_run_simulate(cs[k].sc, dir, 1, 0, label, &cs[k].sum))) break;
        cs[k].ok = 1;
        if (mlpv_report_write_text(dir, "scenario.json", text[k], &err)) {
            cli_report_error(NULL, &err);
            rc = CLI_FAILED;
            break;
        }
        vehicle_peaks(&cs[k]);
    }
    cli_analyze_summary map; /* the hard platoon's frozen stability map (mlpv analyze) */
    cli_cert_summary cert;   /* and its crossing certificate */
    if (rc == CLI_OK) {
        char dir[1100];
        snprintf(dir, sizeof dir, "%s/%s", base, CASE_NAME[1]);
        rc = cli_run_analyze(cs[1].sc, dir, 1, 0, "demo: stability map of the hard platoon", &map);
        if (rc == CLI_OK) { /* is the crossing itself certified? a parameter-dependent Lyapunov
                             * function over 21 positions, 3 modes, 9 knots: ~5 s */
            mlpv_scenario crt = *cs[1].sc; /* read-only copy with its own analyze options */
            crt.analyze.pdlf = 1, crt.analyze.cqlf = crt.analyze.l2gain = 0;
            crt.analyze.modes = 3, crt.analyze.knots = 9, crt.analyze.rate_given = 0;
            double pos[21];
            for (int i = 0; i < 21; i++)
                pos[i] = crt.analyze.from + (crt.analyze.to - crt.analyze.from) * i / 20.0;
            static const char *const CERT_FILES[] = {"certificate.json", NULL};
            mlpv__stage st;
            if (!(rc = cli_stage_open(&st, dir)) &&
                (rc = cli_run_certify(&crt, NULL, pos, 21, &st, 1, &cert)) == CLI_OK)
                rc = cli_stage_commit(&st, CERT_FILES);
            mlpv__stage_abort(&st); /* after a failure */
        }
    }
    if (rc == CLI_OK) {
        int plotted = cli_gnuplot();
        mlpv_error_clear(&err);
        if (write_compare(base, cs, plotted, &err)) {
            cli_report_error(NULL, &err);
            rc = CLI_FAILED;
        } else if (!a.quiet) {
            printf("mlpv demo: the seed paper's Section 4 platoon (5 x 30 t at 30 m/s, 15 m apart, "
                   "20 m bridge at 2 Hz)\n");
            print_table(cs);
            check_claims(cs);
            printf("\nfrozen stability map of the hard platoon (%d positions, %s/hard/analyze.csv):\n"
                   "  worst spectral abscissa %.4g 1/s at %g m, minimum damping ratio %.4g at %g m,\n"
                   "  max H-infinity d -> w@%g %.4g at %.4g rad/s (%g m); stable at %d of %d points\n",
                   map.npoints, base, map.worst_abscissa, map.worst_position, map.min_damping,
                   map.min_damping_position, 0.5 * cs[1].sc->plant->cont->length, map.max_hinf,
                   map.max_hinf_freq, map.max_hinf_position, map.stable, map.npoints);
            printf("  the moving crossing at 30 m/s is %s by a parameter-dependent Lyapunov "
                   "function\n  (pdlf, %d modes, %d positions, 9 knots%s; %s/hard/certificate.json)\n",
                   cert.certified[1] ? "CERTIFIED stable" : "NOT certified", cert.modes, cert.ngrid,
                   cert.certified[1] ? ", checked independently" : "", base);
            printf(
                "\nwrote %s/soft/ and %s/hard/ (simulate.csv, simulate.json%s, scenario.json)%s\n",
                base, base, plotted ? ", simulate.png, positions.png" : "",
                plotted ? " and compare.png" : "");
            if (!plotted)
                printf("note: gnuplot not found, plots not drawn (the .gp scripts are written)\n");
        }
    }
    if (rc == CLI_OK) rc = cli_demo_tune(base, a.sets, a.nsets, a.quiet); /* a tuned platoon */
    for (int k = 0; k < NCASE; k++) {
        if (cs[k].ok) mlpv_sim_summary_clear(&cs[k].sum);
        mlpv_scenario_free(cs[k].sc);
    }
    return rc;
}
