/* report.c - see report.h. */
#include "isosweep/report.h"

#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "isosweep/frag.h"
#include "isosweep/schema.h"

extern char **environ;

const char *const isw_report_presets[ISW_REPORT_NPRESETS] = {"museum", "displacement"};

int isw_report_spawn(char *const argv[], const char *out_path, const char *err_path)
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

int isw_report_find_tool(const char *source_dir, const char *binary_dir, const char *install_prefix,
                         char *out, size_t len, char *tried, size_t tlen)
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
    int in_build = have_dir && strcmp(dir, binary_dir) == 0;
    struct {
        const char *base, *rel;
    } cand[] = {{in_build ? source_dir : NULL, "tools/isw_plot.py"},
                {have_dir ? dir : NULL, "../share/isosweep/isw_plot.py"},
                {install_prefix, "share/isosweep/isw_plot.py"},
                {have_dir ? dir : NULL, "../tools/isw_plot.py"},
                {source_dir, "tools/isw_plot.py"}};
    for (size_t i = 0; i < sizeof cand / sizeof cand[0]; i++) {
        if (!cand[i].base) continue;
        if ((size_t)snprintf(out, len, "%s/%s", cand[i].base, cand[i].rel) >= len) continue;
        if (access(out, R_OK) == 0) return 0;
        if (tn < tlen) tn += (size_t)snprintf(tried + tn, tlen - tn, "%s%s", tn ? "; " : "", out);
    }
    return -1;
}

int isw_report_python_ok(const char *py)
{
    char *chk[] = {(char *)py, "-c", "import matplotlib, h5py, numpy", NULL};
    return access(py, X_OK) == 0 && isw_report_spawn(chk, "/dev/null", "/dev/null") == 0;
}

/* 1 when case parameter i enters friction law l or none (mu0 and the laws' own parameters enter
 * the laws that use them only). */
static int law_param(int i, int l)
{
    return (i != ISW_ISO_mu0 && !isw_law_owns(i)) || isw_law_uses(l, i);
}

/* The paper's reference case is the default case (isw_iso_default: Figures 4(d)-6(d)) of any
 * mass: its law, and its value of every other parameter that enters that law or every law (the
 * parameters of the other laws only may be anything). */
static int is_reference(const isw_iso *c, const isw_iso *d)
{
    if (c->law != d->law) return 0;
    for (int i = 0; i < ISW_NISO_PARAMS; i++) {
        if (i != ISW_ISO_mass_t && law_param(i, d->law) &&
            isw_iso_param_get(c, i) != isw_iso_param_get(d, i))
            return 0;
    }
    return 1;
}

static long find_reference(const isw_cube *cu)
{
    isw_iso d = isw_iso_default();
    for (size_t c = 0; c < cu->ncases; c++)
        if (is_reference(&cu->cases[c], &d)) return (long)c;
    return -1;
}

int isw_report_cases(const isw_cube *cu, const long *best, int nbest, long *chosen, int *nchosen,
                     long *bars)
{
    long ref = find_reference(cu);
    if (*nchosen == 0) {
        for (int i = 0; i <= nbest && *nchosen < ISW_REPORT_MAX_CASES; i++) {
            long c = i < nbest ? best[i] : ref;
            int dup = c < 0;
            for (int j = 0; j < *nchosen; j++)
                dup |= chosen[j] == c;
            if (!dup) chosen[(*nchosen)++] = c;
        }
        if (*nchosen == 0) chosen[(*nchosen)++] = 0;
    }
    /* The bar chart: the reference case, else the best, else the first chosen; of another law
     * than the default case's, the first case of that law instead when the cube has one (the
     * paper's bar charts, Figures 4-12, are of it). The plotting tool draws any law's. */
    long b = ref >= 0 ? ref : nbest > 0 && best[0] >= 0 ? best[0] : chosen[0];
    isw_law dlaw = isw_iso_default().law;
    for (size_t i = 0; i < cu->ncases && cu->cases[b].law != dlaw; i++)
        if (cu->cases[i].law == dlaw) b = (long)i;
    *bars = b;
    return 1;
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

/* 1 when the bar chart holds parameter i of a case of law l fixed (and the plotting tool takes
 * it as --KEY): those that enter the law, but h0 (the chart's axis, over h0/h1) and the mass. */
static int bars_param(int i, int l)
{
    return i != ISW_ISO_mass_t && i != ISW_ISO_h0_m && law_param(i, l);
}

/* One plots.txt line's output file: " --out 'DIR/NAME'\n". */
static void plot_out(FILE *pf, const isw_report *r, const char *name)
{
    char png[4096];
    snprintf(png, sizeof png, "%s/%s", r->dir, name);
    fprintf(pf, " --out ");
    shq(pf, png);
    fprintf(pf, "\n");
}

/* plots.txt: the plotting commands, run in one Python process. */
static void plot_lines(FILE *pf, const isw_cube *cu, const isw_report *r, const char *plots)
{
    fprintf(pf,
            "# written by isosweep report; paths are relative to where it ran; redo with:\n"
            "# %s %s batch %s\n",
            r->py, r->tool, plots);
    fprintf(pf, "fragility ");
    shq(pf, r->cube_path);
    fprintf(pf, " --cases ");
    for (int i = 0; i < r->nchosen; i++)
        fprintf(pf, "%s%ld", i ? "," : "", r->chosen[i]);
    plot_out(pf, r, "fragility.png");
    if (r->have_bars) { /* the tool's options: the case's law and its parameters but h0 */
        const isw_iso *bp = &cu->cases[r->barcase];
        fprintf(pf, "bars ");
        shq(pf, r->cube_path);
        fprintf(pf, " --pga %.17g --law %s", r->pga, isw_law_key(bp->law));
        for (int i = 0; i < ISW_NISO_PARAMS; i++)
            if (bars_param(i, bp->law))
                fprintf(pf, " --%s %.17g", isw_iso_param_key(i), isw_iso_param_get(bp, i));
        plot_out(pf, r, "bars.png");
    }
    static const char *const pxyz[ISW_REPORT_NPRESETS][3] = {
        {"P_acc_DS1", "P_disp_DS4", "P_resid_DS2"}, {"P_acc_DS3", "mean_disp", "mean_resid"}};
    for (int k = 0; k < ISW_REPORT_NPRESETS; k++) {
        char png[64];
        fprintf(pf, "pareto ");
        shq(pf, r->csv[k]);
        fprintf(pf, " --x %s --y %s --c %s --title 'preset %s at %s %g g'", pxyz[k][0], pxyz[k][1],
                pxyz[k][2], isw_report_presets[k], isw_cube_level_name(cu), r->pga);
        snprintf(png, sizeof png, "pareto-%s.png", isw_report_presets[k]);
        plot_out(pf, r, png);
    }
    if (!r->nforces) return;
    fprintf(pf, "forces");
    for (int k = 0; k < ISW_REPORT_NPRESETS; k++)
        if (r->best[k] >= 0) {
            char spec[4200];
            snprintf(spec, sizeof spec, "%s/forces-%s.csv:%s %s (case %ld)", r->dir,
                     isw_report_presets[k], isw_report_presets[k],
                     r->nfeas[k] ? "best" : "closest to feasible", r->best[k]);
            fputc(' ', pf);
            shq(pf, spec);
        }
    plot_out(pf, r, "forces.png");
}

/* plots.txt written and run; the exit code. */
isw_status isw_report_plots(const isw_cube *cu, const isw_report *r, isw_err *err)
{
    char plots[4096];
    snprintf(plots, sizeof plots, "%s/plots.txt", r->dir);
    FILE *pf = fopen(plots, "w");
    if (!pf) {
        return isw_err_set(err, ISW_ERR_IO, "%s: cannot write", plots);
    }
    plot_lines(pf, cu, r, plots);
    if (fclose(pf) != 0) {
        return isw_err_set(err, ISW_ERR_IO, "%s: write failed", plots);
    }
    char *pargv[] = {(char *)r->py, (char *)r->tool, "batch", plots, NULL};
    int rc = isw_report_spawn(pargv, NULL, NULL);
    if (rc != 0)
        return isw_err_set(err, ISW_ERR_IO, "the plotting tool failed (exit %d): %s %s batch %s",
                           rc, r->py, r->tool, plots);
    return ISW_OK;
}

/* index.html's table of what the cube holds. */
static void html_cube(FILE *html, const isw_cube *cu, const isw_report *r)
{
    size_t nl = cu->nlevels;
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
    if (r->have_frag) {
        fprintf(html, "%zu regular", r->frag.regular);
        for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
            if (r->frag.flagged[b])
                fprintf(html, ", %s %zu", isw_frag_flag_key(1u << b), r->frag.flagged[b]);
    } else {
        fprintf(html, "none (run <code>isosweep fragility</code> for fitted curves)");
    }
    fprintf(html, "</td></tr>\n</table>\n");
}

/* index.html's plots. */
static void html_plots(FILE *html, const isw_cube *cu, const isw_report *r)
{
    fprintf(html, "<h2>Plots</h2>\n<h3>Fragility curves (cases");
    for (int i = 0; i < r->nchosen; i++)
        fprintf(html, " %ld", r->chosen[i]);
    fprintf(html, ")</h3>\n<p><img src=\"fragility.png\" alt=\"fragility curves\"></p>\n");
    const isw_iso *bp = &cu->cases[r->barcase];
    if (r->have_bars) {
        fprintf(html, "<h3>Exceedance versus h0/h1 at %g g (", r->pga);
        for (int i = 0, n = 0; i < ISW_NISO_PARAMS; i++)
            if (bars_param(i, bp->law))
                fprintf(html, "%s%s %g", n++ ? ", " : "", isw_iso_param_key(i),
                        isw_iso_param_get(bp, i));
        fprintf(html, ")</h3>\n<p><img src=\"bars.png\" alt=\"bar chart\"></p>\n");
    }
    for (int k = 0; k < ISW_REPORT_NPRESETS; k++)
        fprintf(html,
                "<h3>Pareto scatter, preset %s</h3>\n<p><img src=\"pareto-%s.png\" "
                "alt=\"Pareto %s\"></p>\n",
                isw_report_presets[k], isw_report_presets[k], isw_report_presets[k]);
    if (!r->nforces) return;
    fprintf(html, "<h3>Forces of the presets' cases (Figure 13)</h3>\n<p>");
    for (int k = 0; k < ISW_REPORT_NPRESETS; k++)
        if (r->best[k] >= 0)
            fprintf(html, "%s: case %ld, %s. ", isw_report_presets[k], r->best[k],
                    r->nfeas[k] ? "the best feasible case"
                                : "no feasible case: the case closest to feasible");
    fprintf(html, "</p>\n<p><img src=\"forces.png\" alt=\"forces\"></p>\n");
}

/* index.html; the exit code. */
isw_status isw_report_page(const isw_cube *cu, const isw_report *r, isw_err *err)
{
    char index[4096];
    snprintf(index, sizeof index, "%s/index.html", r->dir);
    FILE *html = fopen(index, "w");
    if (!html) {
        return isw_err_set(err, ISW_ERR_IO, "%s: cannot write", index);
    }
    fprintf(html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
                  "<title>isosweep report: ");
    html_text(html, r->cube_path);
    fprintf(html, "</title>\n<style>body{font-family:sans-serif;max-width:1400px;margin:1em auto;"
                  "padding:0 1em}table{border-collapse:collapse;margin:.5em 0;font-size:90%%}"
                  "td,th{border:1px solid #bbb;padding:2px 6px;text-align:right}"
                  "th{background:#eee}img{max-width:100%%;border:1px solid #ddd}"
                  "</style></head><body>\n<h1>isosweep report: ");
    html_text(html, r->cube_path);
    html_cube(html, cu, r);
    fprintf(html,
            "<p>Tables: empirical exceedance probabilities (records exceeding / records) at "
            "%s %g g. The presets are explained in docs/optimize.md. CSV files: "
            "<a href=\"museum.csv\">museum.csv</a>, "
            "<a href=\"museum-pareto.csv\">museum-pareto.csv</a>, "
            "<a href=\"displacement.csv\">displacement.csv</a>, "
            "<a href=\"displacement-pareto.csv\">displacement-pareto.csv</a>.</p>\n",
            isw_cube_level_name(cu), r->pga);
    fwrite(r->tables, 1, r->tables_len, html);
    html_plots(html, cu, r);
    fprintf(html, "</body></html>\n");
    if (fclose(html) != 0) {
        return isw_err_set(err, ISW_ERR_IO, "%s: write failed", index);
    }
    return ISW_OK;
}
