/* gnuplot scripts for the simulation plots, run through a pipe. */
#include "mlpv/plot.h"

#include "mlpv/report.h"

#include "afile.h"
#include "gpbuf.h"

#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* gnuplot's absolute path from the absolute entries of PATH: the command runs inside the
 * output folder, where a relative entry (".") could pick a `gnuplot` shipped with the
 * files. 1 if found. */
static int find_gnuplot(char *buf, size_t size)
{
    const char *path = getenv("PATH");
    if (!path) path = "/usr/local/bin:/usr/bin:/bin";
    for (const char *p = path; *p;) {
        size_t n = strcspn(p, ":");
        if (n > 0 && p[0] == '/') {
            int k = snprintf(buf, size, "%.*s/gnuplot", (int)n, p);
            struct stat st;
            if (k > 0 && (size_t)k < size && stat(buf, &st) == 0 && S_ISREG(st.st_mode) &&
                access(buf, X_OK) == 0)
                return 1;
        }
        p += n;
        if (*p == ':') p++;
    }
    return 0;
}

int mlpv_plot_gnuplot_available(void)
{
    char buf[1024];
    return find_gnuplot(buf, sizeof buf);
}

/* A PNG that gnuplot finished: the signature and, last, an IEND chunk. gnuplot exits 0
 * when its write fails (a full disk), so a truncated file must not become a result. */
static int png_complete(const char *path)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    unsigned char head[8], tail[12];
    int ok = 0;
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    if (fread(head, 1, 8, f) == 8 && !memcmp(head, sig, 8) && fseek(f, -12, SEEK_END) == 0 &&
        fread(tail, 1, 12, f) == 12 && !memcmp(tail, iend, 12))
        ok = 1;
    fclose(f);
    return ok;
}

/* Run gnuplot -e "outfile='BASE'" SCRIPT inside dir, no shell in between (dir and the
 * names never meet a command line), by its absolute path, its messages captured into out. Returns the wait
 * status, or -1 with errno when it could not be started. */
static int spawn_gnuplot(const char *dir, const char *outfile_arg, const char *script, char *out,
                         size_t outsize)
{
    char exe[1024];
    if (!find_gnuplot(exe, sizeof exe)) {
        errno = ENOENT;
        return -1;
    }
    int fds[2];
    if (pipe(fds) != 0) return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        int e = errno;
        close(fds[0]), close(fds[1]);
        errno = e;
        return -1;
    }
    if (pid == 0) { /* the child: only async-signal-safe calls until exec */
        int nul = open("/dev/null", O_RDONLY);
        if (nul >= 0) dup2(nul, 0);
        dup2(fds[1], 1), dup2(fds[1], 2);
        close(fds[0]);
        if (chdir(dir) != 0) _exit(126);
        char *argv[] = {"gnuplot", "-e", (char *)outfile_arg, (char *)script, NULL};
        execv(exe, argv);
        _exit(127);
    }
    close(fds[1]);
    size_t used = 0;
    char buf[256];
    ssize_t k;
    while ((k = read(fds[0], buf, sizeof buf)) != 0) { /* keep the first messages */
        if (k < 0) {
            if (errno == EINTR) continue;
            break;
        }
        size_t take = used + (size_t)k < outsize ? (size_t)k : outsize - 1 - used;
        memcpy(out + used, buf, take), used += take;
    }
    out[used] = '\0';
    close(fds[0]);
    int rc;
    while (waitpid(pid, &rc, 0) < 0)
        if (errno != EINTR) return -1;
    return rc;
}

/* Run script in dir with outfile a temporary file, renamed onto png once complete. */
static mlpv_status run_gnuplot(const char *dir, const char *script, const char *png,
                               mlpv_error *err)
{
    mlpv_status s = MLPV_OK;
    char tmp[1200], final[1200], arg[300], out[400] = "";
    int n1 = snprintf(tmp, sizeof tmp, "%s/.%s.tmp.XXXXXX", dir, png);
    int n2 = snprintf(final, sizeof final, "%s/%s", dir, png);
    if (n1 < 0 || n2 < 0 || (size_t)n1 >= sizeof tmp || (size_t)n2 >= sizeof final)
        return MLPV_FAIL(err, MLPV_EINVAL, "output path is too long");
    int fd = mkstemp(tmp);
    if (fd < 0) return MLPV_FAIL(err, MLPV_EIO, "cannot create %s: %s", final, strerror(errno));
    int slot = mlpv__tmp_register(tmp);
    (void)fchmod(fd, 0644);
    close(fd);
    const char *base = strrchr(tmp, '/') + 1; /* ".NAME.png.tmp.XXXXXX": no quote inside */
    snprintf(arg, sizeof arg, "outfile='%s'", base);
    int rc = spawn_gnuplot(dir, arg, script, out, sizeof out);
    if (rc == -1) {
        s = MLPV_FAIL(err, MLPV_EIO, "cannot run gnuplot: %s", strerror(errno));
        goto done;
    }
    if (rc != 0) {
        size_t used = strlen(out);
        while (used > 0 && (out[used - 1] == '\n' || out[used - 1] == ' '))
            out[--used] = '\0';
        for (char *c = out; *c; c++)
            if ((unsigned char)*c < 0x20 || *c == 0x7f) *c = ' ';
        s = MLPV_FAIL(err, MLPV_EIO, "gnuplot %s failed (status %d)%s%s", script,
                      WIFEXITED(rc) ? WEXITSTATUS(rc) : rc, out[0] ? ": " : "", out);
        goto done;
    }
    if (!png_complete(tmp)) {
        s = MLPV_FAIL(err, MLPV_EIO, "gnuplot %s wrote an incomplete %s (disk full?)", script, png);
        goto done;
    }
    mlpv__tmp_stage_note(final); /* before the rename: a signal in between finds it */
    if (rename(tmp, final) != 0) {
        s = MLPV_FAIL(err, MLPV_EIO, "cannot rename onto %s: %s", final, strerror(errno));
        goto done;
    }
    tmp[0] = '\0';
done:
    if (tmp[0]) unlink(tmp);
    mlpv__tmp_release(slot);
    return s;
}

mlpv_status mlpv_plot_script(const char *dir, const char *script_name, const char *text,
                             const char *png_name, int run, mlpv_error *err)
{
    if (!dir || !script_name || !text || !png_name)
        return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    mlpv_status s = mlpv_report_write_text(dir, script_name, text, err);
    if (s || !run) return s;
    return run_gnuplot(dir, script_name, png_name, err);
}

/* Column numbers (1-based) of simulate.csv, as written by mlpv_report_simulate_csv. */
static int col_w(int i)
{
    return 2 + i;
}
static int col_W(int np, int j)
{
    return 2 + np + j;
}
static int col_a(int np, int m, int i)
{
    return 2 + np + m + np + i;
}
static int col_pos(int np, int m, int j)
{
    return 2 + np + m + 2 * np + j;
}

/* "W3: vehicle 2, rear axle": which vehicle and axle a contact is, for the legends (the
 * CSV columns keep SPEC's W1..Wm). Structural actuators are not contacts: not drawn. */
static void contact_legend(const mlpv_plant *p, int j, char *buf, size_t size)
{
    int v = p->contact_veh[j], k = p->contact_local[j], nc = p->veh[v].nc;
    const mlpv_vehicle *veh = &p->veh[v];
    if (nc == 1)
        snprintf(buf, size, "W%d: vehicle %d", j + 1, v + 1);
    else if (!strcmp(veh->model, "train")) /* a train's contacts are its axles */
        snprintf(buf, size, "W%d: vehicle %d, axle %d", j + 1, v + 1, k + 1);
    else if (nc == 2)
        snprintf(buf, size, "W%d: vehicle %d, %s axle", j + 1, v + 1, k == 0 ? "front" : "rear");
    else
        snprintf(buf, size, "W%d: vehicle %d, contact %d", j + 1, v + 1, k + 1);
}

/* One line per contact j, column first + j of simulate.csv through `expr` (a format with
 * one %d for the column), titled by contact_legend; "plot 0" when there is no contact. */
static void plot_contacts(mlpv_gpbuf *b, const mlpv_plant *p, const char *expr, int first,
                          const char *style)
{
    int m = mlpv_plant_road_contacts(p);
    if (m == 0) {
        mlpv__gp(b, "plot 0 notitle\n");
        return;
    }
    mlpv__gp(b, "plot ");
    for (int j = 0; j < m; j++) {
        char using[64], leg[80];
        snprintf(using, sizeof using, expr, first + j);
        contact_legend(p, j, leg, sizeof leg);
        mlpv__gp(b, "%s\"simulate.csv\" using 1:%s with lines %s title ", j ? ", \\\n     " : "",
                 using, style);
        mlpv__gp_string(b, leg);
    }
    mlpv__gp(b, "\n");
}

/* Shaded bands over the times when some road contact is in the air (res->contact 0),
 * at most MLPV_PLOT_MAX_LIFTOFFS of them; returns how many. */
static int liftoff_bands(mlpv_gpbuf *b, const mlpv_plant *p, const mlpv_sim_result *res)
{
    int m = mlpv_plant_road_contacts(p), nm = res->ncontacts, n = 0;
    double t0 = NAN;
    for (int k = 0; k <= res->nt && n < MLPV_PLOT_MAX_LIFTOFFS; k++) {
        int air = 0;
        for (int j = 0; k < res->nt && j < m && !air; j++) air = !res->contact[(size_t)k * nm + j];
        if (air && isnan(t0)) t0 = res->t[k > 0 ? k - 1 : 0];
        if (!air && !isnan(t0)) {
            mlpv__gp(b, "set object %d rectangle from first %.10g, graph 0 to first %.10g, graph 1 "
                        "fillcolor rgb \"#f4cccc\" fillstyle solid 1.0 noborder behind\n",
                     100 + n, t0, res->t[k < res->nt ? k : res->nt - 1]);
            n++, t0 = NAN;
        }
    }
    return n;
}

/* Inner supports (piers) of the bridge: the interior points where every mode shape
 * vanishes, found from the modes themselves (any bridge model): local minima of
 * sum phi_n(x)^2 on a grid of PIER_GRID points, below 1e-3 of its largest value, refined by
 * golden-section search and kept when below 1e-12 of it. A simply supported span has
 * none; inside a span the first mode of that span does not vanish. Returns how many. */
#define PIER_GRID 4000
static double shape2(const mlpv_continuum *c, double x, double *cw) /* cw: 2N, [phi; 0] */
{
    c->eval(c, x, NULL, cw, NULL, NULL);
    double f = 0;
    for (int n = 0; n < c->nmodes; n++) f += cw[n] * cw[n];
    return f;
}

static int find_piers(const mlpv_continuum *c, double *pier, int max)
{
    int N = c->nmodes, np = 0;
    double L = c->length, *cw = malloc((size_t)(2 * N + 1) * sizeof *cw); /* a state row: 2N */
    double *f = malloc((PIER_GRID + 1) * sizeof *f), fmx = 0;
    if (!cw || !f || N < 2) return free(cw), free(f), 0;
    for (int i = 0; i <= PIER_GRID; i++) fmx = fmax(fmx, f[i] = shape2(c, L * i / PIER_GRID, cw));
    for (int i = 1; i < PIER_GRID && np < max; i++) {
        if (!(f[i] <= f[i - 1] && f[i] <= f[i + 1] && f[i] < 1e-3 * fmx)) continue;
        double a = L * (i - 1) / PIER_GRID, b = L * (i + 1) / PIER_GRID, g = 0.6180339887498949;
        for (int it = 0; it < 60; it++) { /* golden section on [a, b] */
            double x1 = b - g * (b - a), x2 = a + g * (b - a);
            if (shape2(c, x1, cw) < shape2(c, x2, cw)) b = x2; else a = x1;
        }
        double x = 0.5 * (a + b);
        if (shape2(c, x, cw) < 1e-12 * fmx && (np == 0 || x - pier[np - 1] > L / PIER_GRID)) pier[np++] = x;
    }
    free(cw), free(f);
    return np;
}

mlpv_status mlpv_plot_simulate(const char *dir, const char *title, const mlpv_plant *p,
                               const mlpv_sim_result *res, int run, mlpv_error *err)
{
    if (!dir || !p || !res) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int np = res->npoints, m = mlpv_plant_road_contacts(p);
    double T = res->t[res->nt - 1], L = p->cont->length;
    if (!(T > 0)) T = 1; /* one output row (a tiny duration): a range gnuplot accepts */
    mlpv_gpbuf b = {0};
    mlpv_status s = MLPV_OK;

    mlpv__gp(&b, "# Drawn by mlpv: bridge deflection above, contact forces below.\n"
                "# Reads simulate.csv in this directory; restyle and rerun with: gnuplot "
                "simulate.gp\n");
    mlpv__gp_preamble(&b, "simulate.png", 1000, 800);
    mlpv__gp(&b, "set multiplot layout %d,1 title ", np > 0 ? 3 : 2);
    mlpv__gp_string(&b, title);
    mlpv__gp(&b,
              "\nset grid\nset key outside right top\nset lmargin 12\nset rmargin 30\n"
              "set xrange [0:%.10g]\n",
              T);
    mlpv__gp(&b, "set ylabel \"deflection w (mm, down +)\"\nset format x \"\"\n");
    if (np > 0)
        mlpv__gp(&b,
                  "plot for [i=%d:%d] \"simulate.csv\" using 1:(1000*column(i)) with lines lw 1.5 "
                  "title columnhead(i)\n",
                  col_w(0), col_w(np - 1));
    else
        mlpv__gp(&b, "plot 0 notitle\n");
    if (np > 0) /* the deck acceleration at the same points (the a@X columns) */
        mlpv__gp(&b,
                  "set ylabel \"deck acceleration a (m/s^2, down +)\"\n"
                  "plot for [i=%d:%d] \"simulate.csv\" using 1:(column(i)) with lines lw 1.2 "
                  "title columnhead(i)\n",
                  col_a(np, m, 0), col_a(np, m, np - 1));
    mlpv__gp(&b,
              "set format x \"%%g\"\nset xlabel \"t (s)\"\nset ylabel \"contact force W (kN)\"\n");
    int nlift = liftoff_bands(&b, p, res);
    if (nlift) /* a legend entry for the shading */
        mlpv__gp(&b, "set key title 'shaded: lift-off'\n");
    plot_contacts(&b, p, "(column(%d)/1000)", col_W(np, 0), "lw 1.2");
    mlpv__gp(&b, "unset multiplot\n");
    if (b.bad) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "plot script");
        goto done;
    }
    if ((s = mlpv_plot_script(dir, "simulate.gp", b.s, "simulate.png", run, err))) goto done;

    b.n = 0;
    mlpv__gp(&b, "# Drawn by mlpv: contact positions against time; the span 0..L is shaded,\n"
                "# the output points are dashed. Reads simulate.csv; rerun with: gnuplot "
                "positions.gp\n");
    mlpv__gp_preamble(&b, "positions.png", 900, 600);
    mlpv__gp(&b, "set title ");
    mlpv__gp_string(&b, title);
    mlpv__gp(&b,
              "\nset grid\nset key outside right top\nset xlabel \"t (s)\"\n"
              "set ylabel \"contact position x (m)\"\nset xrange [0:%.10g]\n"
              "set object 1 rectangle from graph 0, first 0 to graph 1, first %.10g "
              "fillcolor rgb \"#dde8f4\" fillstyle solid 1.0 noborder behind\n"
              "set label 1 \"span 0..%g m\" at graph 0.02, first %.10g offset 0,-1\n",
              T, L, L, L);
    for (int i = 0; i < np; i++)
        mlpv__gp(&b,
                  "set arrow from graph 0, first %.10g to graph 1, first %.10g nohead dashtype 2 "
                  "lc rgb \"#808080\"\n",
                  res->points[i], res->points[i]);
    double pier[16];
    int npier = find_piers(p->cont, pier, 16);
    for (int i = 0; i < npier; i++) /* piers: solid lines across the shaded span */
        mlpv__gp(&b,
                  "set arrow from graph 0, first %.10g to graph 1, first %.10g nohead lw 2 "
                  "lc rgb \"#404040\"\nset label \"pier\" at graph 0.02, first %.10g offset 0,0.6\n",
                  pier[i], pier[i], pier[i]);
    plot_contacts(&b, p, "%d", col_pos(np, m, 0), "lw 1.5");
    if (b.bad) {
        s = MLPV_FAIL(err, MLPV_ENOMEM, "plot script");
        goto done;
    }
    s = mlpv_plot_script(dir, "positions.gp", b.s, "positions.png", run, err);
done:
    free(b.s);
    return s;
}

mlpv_status mlpv_plot_envelope(const char *dir, const char *title, const mlpv_plant *p,
                               const mlpv_sim_result *res, const mlpv_sim_summary *sum,
                               int run, mlpv_error *err)
{
    if (!dir || !p || !res || !sum) return MLPV_FAIL(err, MLPV_EINVAL, "argument is NULL");
    int np = res->npoints;
    if (np < MLPV_PLOT_ENVELOPE_MIN_POINTS || sum->npoints != np) return MLPV_OK;
    double L = p->cont->length;
    mlpv_gpbuf b = {0};
    mlpv__gp(&b, "# Drawn by mlpv: the envelope along the span, max |deck acceleration| above,\n"
                "# max and min deflection below (simulate.json \"envelope\"). The data is in this\n"
                "# script; restyle and rerun with: gnuplot envelope.gp\n");
    mlpv__gp_preamble(&b, "envelope.png", 900, 750);
    mlpv__gp(&b, "$envelope << EOD\n");
    for (int i = 0; i < np; i++)
        mlpv__gp(&b, "%.10g,%.10g,%.10g,%.10g\n", res->points[i], sum->max_abs_a[i],
                 sum->max_w[i], sum->min_w[i]);
    mlpv__gp(&b, "EOD\n");
    mlpv__gp(&b, "set multiplot layout 2,1 title "); /* two panels: no empty third row */
    mlpv__gp_string(&b, title);
    mlpv__gp(&b, "\nset grid\nset key top right\nset lmargin 12\nset xrange [0:%.10g]\n"
                "set format x \"\"\nset ylabel \"max |deck acceleration| (m/s^2)\"\n"
                "set yrange [0:*]\nset offsets 0, 0, graph 0.12, 0\n", L);
    if (sum->i_max_a >= 0)
        mlpv__gp(&b, "set label 1 sprintf(\"%%.4g m/s^2 at x = %%g m\", %.10g, %.10g) at first "
                    "%.10g, first %.10g offset 1,0.6\n",
                 sum->max_a_deck, sum->x_max_a_deck, sum->x_max_a_deck, sum->max_a_deck);
    double pier[16];
    int npier = find_piers(p->cont, pier, 16);
    for (int i = 0; i < npier; i++) /* piers, in both panels */
        mlpv__gp(&b, "set arrow %d from first %.10g, graph 0 to first %.10g, graph 1 nohead lw 2 "
                    "lc rgb \"#404040\"\nset label %d \"pier\" at first %.10g, graph 0.95 offset 0.5,0\n",
                 10 + i, pier[i], pier[i], 10 + i, pier[i]);
    mlpv__gp(&b, "plot $envelope using 1:2 with linespoints lw 1.5 pt 7 ps 0.6 title "
                "\"max |a|\"\n");
    mlpv__gp(&b, "unset label 1\nset offsets 0, 0, graph 0.05, graph 0.05\nset yrange [*:*]\n"
                "set format x \"%%g\"\n"
                "set xlabel \"x along the span (m)\"\n"
                "set ylabel \"deflection w (mm, down +)\"\n"
                "plot $envelope using 1:(1000*$3) with linespoints lw 1.5 pt 7 ps 0.6 title "
                "\"max w\", \\\n     $envelope using 1:(1000*$4) with linespoints lw 1.5 pt 7 "
                "ps 0.6 title \"min w\"\n");
    mlpv__gp(&b, "unset multiplot\n");
    mlpv_status s = b.bad ? MLPV_FAIL(err, MLPV_ENOMEM, "plot script")
                          : mlpv_plot_script(dir, "envelope.gp", b.s, "envelope.png", run, err);
    free(b.s);
    return s;
}
