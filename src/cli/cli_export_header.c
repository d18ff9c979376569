/* mlpv export CONTROLLER --header [FILE] [--prefix NAME]: the controller's C header written
 * from controller.json without running the synthesis again: the file's numbers (17 digits:
 * exact), names and source through the same writer as mlpv synthesize, so the two headers
 * are the same bytes for the same prefix. */
#include "cli.h"
#include "cli_export_header.h"
#include "cli_synthesize.h"

#include "mlpv/lpv_file.h"
#include "mlpv/lpvctrl.h"

#include <stdlib.h>
#include <string.h>

void cli_export_header_usage(FILE *f)
{
    fputs("       mlpv export CONTROLLER --header [FILE] [--prefix NAME] [-q]\n"
          "\n"
          "Writes the C header of a synthesised controller (CONTROLLER: the controller.json\n"
          "of mlpv synthesize) without running the synthesis again: FILE (ending in .h,\n"
          "default controller.h beside CONTROLLER) is what mlpv synthesize wrote as\n"
          "controller.h with the same --prefix (default lpvctrl: NAME_eval, NAME_A ..,\n"
          "macros NAME_NK .. upper-cased).\n",
          f);
}

/* FILE as its folder and plain name ("." when it has none). */
static int split_path(const char *file, char *dir, size_t dsize, char *name, size_t nsize)
{
    const char *sl = strrchr(file, '/');
    int w = sl ? snprintf(dir, dsize, "%.*s", (int)(sl - file), file) : snprintf(dir, dsize, ".");
    if (sl && sl == file) snprintf(dir, dsize, "/");
    int v = snprintf(name, nsize, "%s", sl ? sl + 1 : file);
    return w >= 0 && (size_t)w < dsize && v > 0 && (size_t)v < nsize;
}

static int ends_in_h(const char *file)
{
    size_t n = strlen(file);
    return n > 2 && !strcmp(file + n - 2, ".h") && file[n - 3] != '/';
}

int cli_export_header(const char *controller, const char *file, const char *prefix, int quiet)
{
    char dir[1024], name[256], beside[1300];
    int rc;
    if ((rc = cli_check_prefix("export", prefix))) return rc;
    if (!file) { /* controller.h in the controller's folder */
        const char *sl = strrchr(controller, '/');
        snprintf(beside, sizeof beside, "%.*scontroller.h", sl ? (int)(sl - controller + 1) : 0, controller);
        file = beside;
    }
    if (!ends_in_h(file) || !split_path(file, dir, sizeof dir, name, sizeof name)) {
        cli_error("export: --header %s: expected a file name ending in .h", file);
        return CLI_USAGE;
    }
    mlpv_error err;
    mlpv_error_clear(&err);
    mlpv_lpvctrl c;
    char *source = NULL;
    mlpv_status st = mlpv_lpvctrl_read(controller, &c, &source, &err);
    if (st) {
        cli_report_error(NULL, &err);
        return cli_load_status(st);
    }
    st = mlpv_lpvctrl_write_header_as(dir, name, source, &c, prefix ? prefix : MLPV_LPVCTRL_PREFIX, &err);
    if (st) {
        cli_report_error(NULL, &err);
        rc = CLI_FAILED;
    } else if (!quiet) {
        printf("%s: wrote %s (%d states, %d inputs, %d outputs on %d grid point%s)\n", controller, file, c.nk, c.ny,
               c.nu, c.npoints, c.npoints == 1 ? "" : "s");
    }
    mlpv_lpvctrl_clear(&c);
    free(source);
    return rc;
}
