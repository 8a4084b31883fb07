/* cmd_report.c - `isosweep report CUBE.h5 DIR`: a folder with PNG plots and an index.html (no
 * external resources: viewable offline) that shows them with the key tables: what the cube
 * holds, the top cases of both optimisation presets and their Pareto sets. The tables come
 * from optimize's code in this process; the plots from tools/isw_plot.py, run once in batch
 * mode by /usr/bin/python3 (or $ISW_PYTHON); find_tool says where the tool is looked for. */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "cli_cube.h"
#include "cli_iso.h"
#include "isosweep/cube_frag.h"
#include "optimize_impl.h"

#define CMD "report"

extern char **environ;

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

/* Run argv (argv[0] a path) with stdout into out_path (NULL: inherited) and stderr into
 * err_path (NULL: inherited); the exit status, or -1 when it could not start. */
static int run(char *const argv[], const char *out_path, const char *err_path)
{
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    if (out_path)
        posix_spawn_file_actions_addopen(&fa, 1, out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err_path)
        posix_spawn_file_actions_addopen(&fa, 2, err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid;
    int rc = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int exe_dir(char *buf, size_t len)
{
    ssize_t n = readlink("/proc/self/exe", buf, len - 1);
    if (n <= 0) return -1;
    buf[n] = '\0';
    char *slash = strrchr(buf, '/');
    if (!slash) return -1;
    *slash = '\0';
    return 0;
}

/* The plotting tool, in this order: $ISW_PLOT_TOOL (only that, when set); the configured
 * source tree when this binary runs from its own build directory; an install next to the
 * binary (EXE_DIR/../share/isosweep, wherever the prefix was moved); the configured install
 * prefix; EXE_DIR/../tools; the configured source tree (a binary copied elsewhere, or a build
 * directory outside the source tree). On failure, tried holds the candidates, '; '-separated. */
static int find_tool(char *out, size_t len, char *tried, size_t tlen)
{
    tried[0] = '\0';
    size_t tn = 0;
    const char *env = getenv("ISW_PLOT_TOOL");
    if (env && *env) {
        snprintf(out, len, "%s", env);
        snprintf(tried, tlen, "%s (ISW_PLOT_TOOL)", env);
        return access(out, R_OK) == 0 ? 0 : -1;
    }
    char dir[4096] = "";
    int have_dir = exe_dir(dir, sizeof dir) == 0;
    int in_build = have_dir && strcmp(dir, ISW_CONFIG_BINARY_DIR) == 0;
    struct {
        const char *base, *rel;
    } cand[] = {{in_build ? ISW_CONFIG_SOURCE_DIR : NULL, "tools/isw_plot.py"},
                {have_dir ? dir : NULL, "../share/isosweep/isw_plot.py"},
                {ISW_CONFIG_INSTALL_PREFIX, "share/isosweep/isw_plot.py"},
                {have_dir ? dir : NULL, "../tools/isw_plot.py"},
                {ISW_CONFIG_SOURCE_DIR, "tools/isw_plot.py"}};
    for (size_t i = 0; i < sizeof cand / sizeof cand[0]; i++) {
        if (!cand[i].base) continue;
        if ((size_t)snprintf(out, len, "%s/%s", cand[i].base, cand[i].rel) >= len) continue;
        if (access(out, R_OK) == 0) return 0;
        if (tn < tlen) tn += (size_t)snprintf(tried + tn, tlen - tn, "%s%s", tn ? "; " : "", out);
    }
    return -1;
}

static void html_text(FILE *fp, const char *s)
{
    for (; *s; s++) {
        if (*s == '<')
            fputs("&lt;", fp);
        else if (*s == '>')
            fputs("&gt;", fp);
        else if (*s == '&')
            fputs("&amp;", fp);
        else if (*s == '"')
            fputs("&quot;", fp);
        else
            fputc(*s, fp);
    }
}

/* Quote a path for plots.txt (shlex): single quotes, ' as '"'"'. */
static void shq(FILE *fp, const char *s)
{
    fputc('\'', fp);
    for (; *s; s++) {
        if (*s == '\'')
            fputs("'\"'\"'", fp);
        else
            fputc(*s, fp);
    }
    fputc('\'', fp);
}

static long find_case(const isw_cube *cu, double K, double C, double h1, double h0, double mu0,
                      double r)
{
    for (size_t c = 0; c < cu->ncases; c++) {
        const isw_iso *p = &cu->cases[c];
        if (p->law == ISW_LAW_CONST && p->k_kn_m == K && p->c_kns_m == C && p->h1_m == h1 &&
            p->h0_m == h0 && p->mu0 == mu0 && p->r_per_m == r)
            return (long)c;
    }
    return -1;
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
    int rc = run(argv, path, "/dev/null"); /* its stderr note is about the shape only */
    if (rc != 0) {
        isw_cli_error(cmd, "%s: 'isosweep forces' for case %ld failed (%d)", path, c, rc);
        return -1;
    }
    return 0;
}

int isw_cmd_report(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"pga", required_argument, NULL, 'p'},
                                         {"cases", required_argument, NULL, 'c'},
                                         {NULL, 0, NULL, 0}};
    double pga = NAN;
    const char *cases_opt = NULL;
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'p':
            if (isw_cli_double(CMD, "pga", optarg, &pga) != 0) return ISW_EXIT_USAGE;
            if (!(pga > 0)) {
                isw_cli_error(CMD, "--pga %g: must be > 0", pga);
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
    const char *cube_path = argv[optind], *dir = argv[optind + 1];
    long chosen[4];
    int nchosen = 0;
    if (cases_opt) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", cases_opt);
        char *save = NULL;
        for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
            long v;
            if (isw_cli_long(CMD, "cases", t, &v) != 0) return ISW_EXIT_USAGE;
            if (v < 0 || nchosen >= 4) {
                isw_cli_error(CMD, "--cases: up to 4 case indices >= 0");
                return ISW_EXIT_USAGE;
            }
            chosen[nchosen++] = v;
        }
    }

    /* The plotting tool and an interpreter that can run it, before any work. */
    char tool[4096], tried[8192];
    if (find_tool(tool, sizeof tool, tried, sizeof tried) != 0) {
        isw_cli_error(CMD,
                      "cannot find the plotting tool isw_plot.py (looked for %s); set "
                      "ISW_PLOT_TOOL to its path",
                      tried);
        return ISW_EXIT_FAIL;
    }
    const char *py = getenv("ISW_PYTHON");
    if (!py || !*py) py = "/usr/bin/python3";
    {
        char *chk[] = {(char *)py, "-c", "import matplotlib, h5py, numpy", NULL};
        if (access(py, X_OK) != 0 || run(chk, "/dev/null", "/dev/null") != 0) {
            isw_cli_error(CMD,
                          "%s cannot import matplotlib, h5py and numpy: install Debian's "
                          "python3-matplotlib python3-h5py python3-numpy, or point "
                          "ISW_PYTHON to a Python that has them",
                          py);
            return ISW_EXIT_FAIL;
        }
    }

    isw_cube *cu = NULL;
    isw_err err = {0};
    int rc = isw_cli_cube_open(CMD, cube_path, 1, &cu);
    if (rc != ISW_EXIT_OK) return rc;
    rc = ISW_EXIT_FAIL;
    char *tables = NULL;
    size_t tables_len = 0;
    FILE *tf = NULL, *html = NULL;
    isw_frag *fits = NULL;
    for (int i = 0; i < nchosen; i++)
        if ((size_t)chosen[i] >= cu->ncases) {
            isw_cli_error(CMD, "--cases: case %ld out of range (0..%zu)", chosen[i],
                          cu->ncases - 1);
            rc = ISW_EXIT_USAGE;
            goto out;
        }
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        isw_cli_error(CMD, "%s: %s", dir, strerror(errno));
        goto out;
    }
    size_t nl = cu->nlevels;
    if (isnan(pga)) pga = 0.8 <= cu->levels_g[nl - 1] ? 0.8 : cu->levels_g[nl - 1];

    /* The presets' tables (HTML) and CSV files. */
    tf = open_memstream(&tables, &tables_len);
    if (!tf) {
        isw_cli_error(CMD, "out of memory");
        goto out;
    }
    static const char *const presets[2] = {"museum", "displacement"};
    long best[2] = {-1, -1};
    size_t nfeas[2] = {0, 0};
    char csv[2][4096], pcsv[2][4096];
    for (int k = 0; k < 2; k++) {
        isw_optrun o;
        isw_optrun_init(&o);
        o.cube_path = cube_path;
        o.pga_g = pga;
        o.html = 1;
        o.top = 10;
        snprintf(csv[k], sizeof csv[k], "%s/%s.csv", dir, presets[k]);
        snprintf(pcsv[k], sizeof pcsv[k], "%s/%s-pareto.csv", dir, presets[k]);
        o.csv_path = csv[k];
        o.pareto_path = pcsv[k];
        isw_opt_preset(presets[k], &o.spec, NULL);
        fprintf(tf, "<h2>Preset: %s</h2>\n", presets[k]);
        int r = isw_optrun_exec(CMD, &o, cu, tf);
        if (r != ISW_EXIT_OK) {
            rc = r;
            goto out;
        }
        best[k] = o.closest_case; /* the best feasible, else the closest */
        nfeas[k] = o.nfeasible;
    }
    fclose(tf);
    tf = NULL;

    /* Fragility summary. */
    int have_frag = 0;
    size_t tally[ISW_FRAG_NFLAGS] = {0}, regular = 0;
    fits = isw_alloc(cu->ncases * ISW_FRAG_PER_CASE * sizeof *fits);
    if (fits && isw_cube_read_fragility(cube_path, cu->ncases, fits, &have_frag, &err) == ISW_OK &&
        have_frag)
        for (size_t i = 0; i < cu->ncases * ISW_FRAG_PER_CASE; i++) {
            regular += fits[i].flags == 0;
            for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
                tally[b] += (fits[i].flags >> b) & 1u;
        }

    /* Which cases to draw. */
    long ref = find_case(cu, 100, 0, 1.0, 0.8, 0.005, 0.01);
    if (nchosen == 0) {
        long cand[3] = {best[0], best[1], ref};
        for (int i = 0; i < 3; i++) {
            int dup = cand[i] < 0;
            for (int j = 0; j < nchosen; j++)
                dup |= chosen[j] == cand[i];
            if (!dup) chosen[nchosen++] = cand[i];
        }
        if (nchosen == 0) chosen[nchosen++] = 0;
    }
    long barcase = ref >= 0 ? ref : best[0] >= 0 ? best[0] : chosen[0];
    const isw_iso *bp = &cu->cases[barcase];
    if (bp->law == ISW_LAW_VAR) { /* bars are for the constant law: first such case */
        for (size_t i = 0; i < cu->ncases; i++)
            if (cu->cases[i].law == ISW_LAW_CONST) {
                barcase = (long)i;
                break;
            }
        bp = &cu->cases[barcase];
    }
    int have_bars = bp->law == ISW_LAW_CONST;

    /* forces-*.csv for the presets' best cases */
    int nforces = 0;
    for (int k = 0; k < 2; k++)
        if (best[k] >= 0) {
            if (write_forces(CMD, dir, presets[k], cu, best[k]) != 0) goto out;
            nforces++;
        }

    /* plots.txt, run in one Python process */
    char plots[4096];
    snprintf(plots, sizeof plots, "%s/plots.txt", dir);
    FILE *pf = fopen(plots, "w");
    if (!pf) {
        isw_cli_error(CMD, "%s: cannot write", plots);
        goto out;
    }
    fprintf(pf,
            "# written by isosweep report; paths are relative to where it ran; redo with:\n"
            "# %s %s batch %s\n",
            py, tool, plots);
    fprintf(pf, "fragility ");
    shq(pf, cube_path);
    fprintf(pf, " --cases ");
    for (int i = 0; i < nchosen; i++)
        fprintf(pf, "%s%ld", i ? "," : "", chosen[i]);
    fprintf(pf, " --out ");
    char png[4096];
    snprintf(png, sizeof png, "%s/fragility.png", dir);
    shq(pf, png);
    fprintf(pf, "\n");
    if (have_bars) {
        fprintf(pf, "bars ");
        shq(pf, cube_path);
        fprintf(pf, " --pga %.17g --K %.17g --C %.17g --mu0 %.17g --r %.17g --h1 %.17g --out ", pga,
                bp->k_kn_m, bp->c_kns_m, bp->mu0, bp->r_per_m, bp->h1_m);
        snprintf(png, sizeof png, "%s/bars.png", dir);
        shq(pf, png);
        fprintf(pf, "\n");
    }
    static const char *const pxyz[2][3] = {{"P_acc_DS1", "P_disp_DS4", "P_resid_DS2"},
                                           {"P_acc_DS3", "mean_disp", "mean_resid"}};
    for (int k = 0; k < 2; k++) {
        fprintf(pf, "pareto ");
        shq(pf, csv[k]);
        fprintf(pf, " --x %s --y %s --c %s --title 'preset %s at PGA %g g' --out ", pxyz[k][0],
                pxyz[k][1], pxyz[k][2], presets[k], pga);
        snprintf(png, sizeof png, "%s/pareto-%s.png", dir, presets[k]);
        shq(pf, png);
        fprintf(pf, "\n");
    }
    if (nforces) {
        fprintf(pf, "forces");
        for (int k = 0; k < 2; k++)
            if (best[k] >= 0) {
                char spec[4200];
                snprintf(spec, sizeof spec, "%s/forces-%s.csv:%s %s (case %ld)", dir, presets[k],
                         presets[k], nfeas[k] ? "best" : "closest to feasible", best[k]);
                fputc(' ', pf);
                shq(pf, spec);
            }
        fprintf(pf, " --out ");
        snprintf(png, sizeof png, "%s/forces.png", dir);
        shq(pf, png);
        fprintf(pf, "\n");
    }
    if (fclose(pf) != 0) {
        isw_cli_error(CMD, "%s: write failed", plots);
        goto out;
    }
    {
        char *pargv[] = {(char *)py, tool, "batch", plots, NULL};
        int r = run(pargv, NULL, NULL);
        if (r != 0) {
            isw_cli_error(CMD, "the plotting tool failed (exit %d): %s %s batch %s", r, py, tool,
                          plots);
            goto out;
        }
    }

    /* index.html */
    char index[4096];
    snprintf(index, sizeof index, "%s/index.html", dir);
    html = fopen(index, "w");
    if (!html) {
        isw_cli_error(CMD, "%s: cannot write", index);
        goto out;
    }
    fprintf(html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                  "<title>isosweep report: ");
    html_text(html, cube_path);
    fprintf(html, "</title>\n<style>body{font-family:sans-serif;max-width:1400px;margin:1em auto;"
                  "padding:0 1em}table{border-collapse:collapse;margin:.5em 0;font-size:90%%}"
                  "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}"
                  "th{background:#eee}img{max-width:100%%;border:1px solid #ddd}"
                  "</style></head><body>\n<h1>isosweep report: ");
    html_text(html, cube_path);
    fprintf(html, "</h1>\n<h2>The cube</h2>\n<table>\n");
    fprintf(html, "<tr><th>cases</th><td>%zu</td></tr>\n<tr><th>records</th><td>%zu</td></tr>\n",
            cu->ncases, cu->nrecords);
    fprintf(html, "<tr><th>levels</th><td>%zu (%g .. %g g)</td></tr>\n", nl, cu->levels_g[0],
            cu->levels_g[nl - 1]);
    fprintf(html, "<tr><th>analyses</th><td>%zu</td></tr>\n", cu->ncases * cu->nrecords * nl);
    fprintf(html, "<tr><th>damage states</th><td>");
    for (int m = 0; m < ISW_NMEASURES; m++) {
        fprintf(html, "%s%s (", m ? "<br>" : "", isw_measure_name(m));
        html_text(html, isw_measure_unit(m));
        fprintf(html, "):");
        for (int k = 0; k < ISW_NDS; k++)
            fprintf(html, "%s %g", k ? " /" : "", cu->ds[m][k]);
    }
    fprintf(html, "</td></tr>\n<tr><th>isosweep</th><td>");
    html_text(html, cu->version ? cu->version : "");
    fprintf(html, " (");
    html_text(html, cu->git_rev ? cu->git_rev : "");
    fprintf(html, ")</td></tr>\n<tr><th>run</th><td>");
    html_text(html, cu->start_time ? cu->start_time : "");
    fprintf(html, " .. ");
    html_text(html, cu->end_time ? cu->end_time : "");
    fprintf(html, ", %ld ranks x %ld threads, %.1f s, method ", cu->ranks, cu->threads, cu->wall_s);
    html_text(html, cu->method ? cu->method : "");
    fprintf(html, "</td></tr>\n<tr><th>fragility fits</th><td>");
    if (have_frag) {
        fprintf(html, "%zu regular", regular);
        for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
            if (tally[b]) fprintf(html, ", %s %zu", isw_frag_flag_key(1u << b), tally[b]);
    } else {
        fprintf(html, "none (run <code>isosweep fragility</code> for fitted curves)");
    }
    fprintf(html, "</td></tr>\n</table>\n");
    fprintf(html,
            "<p>Tables: empirical exceedance probabilities (records exceeding / records) at "
            "PGA %g g. The presets are explained in docs/optimize.md. CSV files: "
            "<a href=\"museum.csv\">museum.csv</a>, "
            "<a href=\"museum-pareto.csv\">museum-pareto.csv</a>, "
            "<a href=\"displacement.csv\">displacement.csv</a>, "
            "<a href=\"displacement-pareto.csv\">displacement-pareto.csv</a>.</p>\n",
            pga);
    fwrite(tables, 1, tables_len, html);
    fprintf(html, "<h2>Plots</h2>\n<h3>Fragility curves (cases");
    for (int i = 0; i < nchosen; i++)
        fprintf(html, " %ld", chosen[i]);
    fprintf(html, ")</h3>\n<p><img src=\"fragility.png\" alt=\"fragility curves\"></p>\n");
    if (have_bars)
        fprintf(html,
                "<h3>Exceedance versus h0/h1 at %g g (K %g, C %g, h1 %g, mu0 %g, r %g)"
                "</h3>\n<p><img src=\"bars.png\" alt=\"bar chart\"></p>\n",
                pga, bp->k_kn_m, bp->c_kns_m, bp->h1_m, bp->mu0, bp->r_per_m);
    for (int k = 0; k < 2; k++)
        fprintf(html,
                "<h3>Pareto scatter, preset %s</h3>\n<p><img src=\"pareto-%s.png\" "
                "alt=\"Pareto %s\"></p>\n",
                presets[k], presets[k], presets[k]);
    if (nforces) {
        fprintf(html, "<h3>Forces of the presets' cases (Figure 13)</h3>\n<p>");
        for (int k = 0; k < 2; k++)
            if (best[k] >= 0)
                fprintf(html, "%s: case %ld, %s. ", presets[k], best[k],
                        nfeas[k] ? "the best feasible case"
                                 : "no feasible case: the case closest to feasible");
        fprintf(html, "</p>\n<p><img src=\"forces.png\" alt=\"forces\"></p>\n");
    }
    fprintf(html, "</body></html>\n");
    if (fclose(html) != 0) {
        html = NULL;
        isw_cli_error(CMD, "%s: write failed", index);
        goto out;
    }
    html = NULL;
    printf("%s: report in %s/index.html\n", cube_path, dir);
    rc = ISW_EXIT_OK;
out:
    if (tf) fclose(tf);
    if (html) fclose(html);
    free(tables);
    isw_free(fits);
    isw_cube_free(cu);
    return rc;
}
