/* cmd_report.c - `isosweep report CUBE.h5 DIR`: a folder with PNG plots and an index.html (no
 * external resources: viewable offline) that shows them with the key tables: what the cube
 * holds, the top cases of both optimisation presets and their Pareto sets. The tables come
 * from optimize's code in this process; the plots from tools/isw_plot.py, run once in batch
 * mode by /usr/bin/python3 (or $ISW_PYTHON); isw_report_find_tool (report.h) says where the tool
 * is looked for, isw_report_cases which cases are drawn. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "cli_cube.h"
#include "cli_iso.h"
#include "isosweep/cube_frag.h"
#include "isosweep/fragility.h"
#include "isosweep/report.h"
#include "optimize_impl.h"

#define CMD "report"

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep report CUBE.h5 DIR [--pga G] [--cases I,J,...]\n\n"
            "Writes DIR (created if missing; our files in it are replaced) with:\n"
            "  index.html              the page: cube summary, top cases and Pareto sets of the\n"
            "                          museum and displacement presets, the plots below\n"
            "  fragility.png           fragility points and fitted curves of chosen cases\n"
            "  bars.png                P(exceed) at the PGA versus h0/h1 (Figures 4-12 style)\n"
            "  pareto-museum.png, pareto-displacement.png   the presets' Pareto scatters\n"
            "  forces.png              F_sh and F_f versus x of the two presets' best cases (or,\n"
            "                          with no feasible case, the closest to feasible)\n"
            "  museum.csv, museum-pareto.csv, displacement.csv, displacement-pareto.csv,\n"
            "  forces-*.csv, plots.txt (the plotting commands)\n\n"
            "  --pga G        the PGA of the tables and bars (default 0.8 g or the highest level)\n"
            "  --cases LIST   cases of fragility.png (default: the presets' best cases and the\n"
            "                 paper's reference case when the cube has it; at most 4)\n\n"
            "Fitted probabilities are not used for the tables (empirical counts are); the\n"
            "fitted curves (bands: their bounds) are drawn when the cube has /fragility.\n"
            "Plots need /usr/bin/python3 with matplotlib, h5py and numpy (Debian packages\n"
            "python3-matplotlib python3-h5py python3-numpy), or ISW_PYTHON. The plotting tool\n"
            "isw_plot.py is $ISW_PLOT_TOOL when set, else found in the source tree this\n"
            "binary was built from (when run from its build directory), EXE_DIR/../share/\n"
            "isosweep, the configured install prefix's share/isosweep, EXE_DIR/../tools, or\n"
            "that source tree's tools/ (the error lists where it looked).\n");
}

/* forces-NAME.csv: `isosweep forces` of case c, its isolator options from isw_cli_iso_argv
 * (the one translation of a case into options, shared with forces' own parser). */
static int write_forces(const char *cmd, const char *dir, const char *name, const isw_cube *cu,
                        long c)
{
    char self[4096], path[4096], vals[ISW_CLI_ISO_MAXARGV / 2][32];
    ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) return -1;
    self[n] = '\0';
    snprintf(path, sizeof path, "%s/forces-%s.csv", dir, name);
    isw_iso p = cu->cases[c];
    p.g_mps2 = cu->g_mps2;
    char *argv[ISW_CLI_ISO_MAXARGV + 5] = {self, "forces"};
    int k = 2 + isw_cli_iso_argv(&p, vals, argv + 2);
    argv[k++] = "--xmax";
    argv[k++] = "1.0";
    argv[k] = NULL;
    int rc =
        isw_report_spawn(argv, path, "/dev/null"); /* its stderr note is about the shape only */
    if (rc != 0) {
        isw_cli_error(cmd, "%s: 'isosweep forces' for case %ld failed (%d)", path, c, rc);
        return -1;
    }
    return 0;
}

/* The options into *r; -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, isw_report *r)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"pga", required_argument, NULL, 'p'},
                                         {"cases", required_argument, NULL, 'c'},
                                         {NULL, 0, NULL, 0}};
    const char *cases_opt = NULL;
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'p':
            if (isw_cli_double(CMD, "pga", optarg, &r->pga) != 0) return ISW_EXIT_USAGE;
            if (!(r->pga > 0)) {
                isw_cli_error(CMD, "--pga %g: must be > 0", r->pga);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'c':
            cases_opt = optarg;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind + 2 != argc) {
        isw_cli_error(CMD, "need CUBE.h5 and DIR (see --help)");
        return ISW_EXIT_USAGE;
    }
    r->cube_path = argv[optind];
    r->dir = argv[optind + 1];
    if (!cases_opt) return -1;
    char buf[256], *save = NULL;
    snprintf(buf, sizeof buf, "%s", cases_opt);
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        long v;
        if (isw_cli_long(CMD, "cases", t, &v) != 0) return ISW_EXIT_USAGE;
        if (v < 0 || r->nchosen >= ISW_REPORT_MAX_CASES) {
            isw_cli_error(CMD, "--cases: up to 4 case indices >= 0");
            return ISW_EXIT_USAGE;
        }
        r->chosen[r->nchosen++] = v;
    }
    return -1;
}

/* The plotting tool and an interpreter that can run it, before any work; the exit code. */
static int find_tools(isw_report *r)
{
    char tried[8192];
    if (isw_report_find_tool(ISW_CONFIG_SOURCE_DIR, ISW_CONFIG_BINARY_DIR,
                             ISW_CONFIG_INSTALL_PREFIX, r->tool, sizeof r->tool, tried,
                             sizeof tried) != 0) {
        isw_cli_error(CMD,
                      "cannot find the plotting tool isw_plot.py (looked for %s); set "
                      "ISW_PLOT_TOOL to its path",
                      tried);
        return ISW_EXIT_FAIL;
    }
    r->py = getenv("ISW_PYTHON");
    if (!r->py || !*r->py) r->py = "/usr/bin/python3";
    if (!isw_report_python_ok(r->py)) {
        isw_cli_error(CMD,
                      "%s cannot import matplotlib, h5py and numpy: install Debian's "
                      "python3-matplotlib python3-h5py python3-numpy, or point "
                      "ISW_PYTHON to a Python that has them",
                      r->py);
        return ISW_EXIT_FAIL;
    }
    return ISW_EXIT_OK;
}

/* The presets' tables (HTML, into r->tables) and CSV files; the exit code. */
static int run_presets(const isw_cube *cu, isw_report *r)
{
    FILE *tf = open_memstream(&r->tables, &r->tables_len);
    if (!tf) {
        isw_cli_error(CMD, "out of memory");
        return ISW_EXIT_FAIL;
    }
    int rc = ISW_EXIT_OK;
    for (int k = 0; k < ISW_REPORT_NPRESETS && rc == ISW_EXIT_OK; k++) {
        isw_optrun o;
        isw_optrun_init(&o);
        o.cube_path = r->cube_path;
        o.pga_g = r->pga;
        o.html = 1;
        o.top = 10;
        snprintf(r->csv[k], sizeof r->csv[k], "%s/%s.csv", r->dir, isw_report_presets[k]);
        snprintf(r->pcsv[k], sizeof r->pcsv[k], "%s/%s-pareto.csv", r->dir, isw_report_presets[k]);
        o.csv_path = r->csv[k];
        o.pareto_path = r->pcsv[k];
        isw_opt_preset(isw_report_presets[k], &o.spec, NULL);
        fprintf(tf, "<h2>Preset: %s</h2>\n", isw_report_presets[k]);
        rc = isw_optrun_exec(CMD, &o, cu, tf);
        r->best[k] = o.closest_case; /* the best feasible, else the closest */
        r->nfeas[k] = o.nfeasible;
    }
    fclose(tf);
    return rc;
}

/* The fragility summary, the cases drawn, the forces CSVs, the plots and the page, after the
 * presets' tables; the exit code. */
static int build(const isw_cube *cu, isw_report *r)
{
    isw_err err = {0};
    isw_frag *fits = isw_alloc(cu->ncases * ISW_FRAG_PER_CASE * sizeof *fits);
    if (fits &&
        isw_cube_read_fragility(r->cube_path, cu->ncases, fits, &r->have_frag, &err) == ISW_OK &&
        r->have_frag)
        isw_fragility_tally_of(fits, cu->ncases * ISW_FRAG_PER_CASE, &r->frag);
    isw_free(fits);
    r->have_bars =
        isw_report_cases(cu, r->best, ISW_REPORT_NPRESETS, r->chosen, &r->nchosen, &r->barcase);
    for (int k = 0; k < ISW_REPORT_NPRESETS; k++) /* forces-*.csv for the presets' best cases */
        if (r->best[k] >= 0) {
            if (write_forces(CMD, r->dir, isw_report_presets[k], cu, r->best[k]) != 0)
                return ISW_EXIT_FAIL;
            r->nforces++;
        }
    isw_status st = isw_report_plots(cu, r, &err);
    if (st == ISW_OK) st = isw_report_page(cu, r, &err);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return ISW_EXIT_FAIL;
    }
    printf("%s: report in %s/index.html\n", r->cube_path, r->dir);
    return ISW_EXIT_OK;
}

int isw_cmd_report(int argc, char **argv)
{
    isw_report r = {.pga = NAN};
    int rc = parse_args(argc, argv, &r);
    if (rc >= 0) return rc;
    if ((rc = find_tools(&r)) != ISW_EXIT_OK) return rc;
    isw_cube *cu = NULL;
    if ((rc = isw_cli_cube_open(CMD, r.cube_path, 1, &cu)) != ISW_EXIT_OK) return rc;
    for (int i = 0; i < r.nchosen && rc == ISW_EXIT_OK; i++)
        if ((size_t)r.chosen[i] >= cu->ncases) {
            isw_cli_error(CMD, "--cases: case %ld out of range (0..%zu)", r.chosen[i],
                          cu->ncases - 1);
            rc = ISW_EXIT_USAGE;
        }
    if (rc == ISW_EXIT_OK && mkdir(r.dir, 0777) != 0 && errno != EEXIST) {
        isw_cli_error(CMD, "%s: %s", r.dir, strerror(errno));
        rc = ISW_EXIT_FAIL;
    }
    if (rc == ISW_EXIT_OK) {
        size_t nl = cu->nlevels;
        if (isnan(r.pga)) r.pga = 0.8 <= cu->levels_g[nl - 1] ? 0.8 : cu->levels_g[nl - 1];
        rc = run_presets(cu, &r);
    }
    if (rc == ISW_EXIT_OK) rc = build(cu, &r);
    free(r.tables);
    isw_cube_free(cu);
    return rc;
}
