/* cmd_records_scale.c - `isosweep records scale`: each record's scale factor to a target
 * spectrum, the scaled PGAs and the suite mean's misfit, as text or JSON (the work is
 * records.h's, through the one scaled-suite path of suite.h). */
#include <getopt.h>
#include <math.h>
#include <string.h>

#include "cli.h"
#include "cli_target.h"
#include "isosweep/records.h"

static void scale_help(FILE *fp)
{
    fprintf(
        fp,
        "usage: isosweep records scale --records SPEC [TARGET OPTIONS] [--method M]\n"
        "           [--band A:B] [--nper N] [--grid log|uniform] [--t1 S] [--json]\n\n"
        "Scale factors matching each record to the target (at its PGA, 1 g by default), the\n"
        "scaled PGAs, and the misfit of the suite's mean spectrum (arithmetic mean of the\n"
        "scaled PSA; max and mean |mean/target - 1| over the band's periods).\n\n"
        "  --records SPEC  a folder of two-column files, LIB.h5, LIB.h5:NAME, a file, or a\n"
        "                  comma list of these (repeatable)\n"
        "  --method M      logls: least squares of ln(target/PSA) over the band (default);\n"
        "                  pga: target PGA/PGA; sat1: target Sa(T1)/PSA(T1); sa: 1 g/PSA(T1)\n"
        "  --band A:B      period band of the fit and the misfit, s (0.1:6)\n"
        "  --nper N        periods in the band (100)\n"
        "  --grid G        log (default) or uniform spacing of those periods\n"
        "  --t1 S          period for --method sat1 and sa (1.0)\n"
        "  --json          everything as JSON (with the spectra, for tools/plot_spectra.py)\n"
        "  --plot-periods SPEC  with --json: also a \"plot\" object with the target and the\n"
        "                  scaled spectra (and their mean) on this grid, e.g. 0.05:10:150log\n\n"
        "%s",
        isw_cli_target_help());
}

static int parse_band(const char *cmd, const char *s, double *lo, double *hi)
{
    const char *c = strchr(s, ':');
    char buf[64];
    if (!c || (size_t)(c - s) >= sizeof buf) {
        isw_cli_error(cmd, "--band: '%s' is not A:B", s);
        return -1;
    }
    memcpy(buf, s, (size_t)(c - s));
    buf[c - s] = '\0';
    if (isw_cli_double(cmd, "band", buf, lo) != 0 || isw_cli_double(cmd, "band", c + 1, hi) != 0)
        return -1;
    if (!(*lo > 0.0 && *hi > *lo)) {
        isw_cli_error(cmd, "--band %s: need 0 < A < B", s);
        return -1;
    }
    return 0;
}

typedef struct scale_args {
    const char **srcs; /* [argc] the record specs */
    size_t nsrc;
    isw_cli_target ta;
    isw_scale_opts so;
    const char *plot_spec;
    int json;
} scale_args;

/* One option of the scale's own (not a target option); 0, 1 after --help, or the exit code. */
static int scale_opt(const char *cmd, int c, scale_args *a, long *nper)
{
    if (c == 'h') {
        scale_help(stdout);
        return 1;
    } else if (c == 'r') {
        a->srcs[a->nsrc++] = optarg;
    } else if (c == 'm') {
        int m = isw_scale_method_parse(optarg);
        if (m < 0) {
            isw_cli_error(cmd, "--method: '%s' is not logls, pga, sat1 or sa", optarg);
            return ISW_EXIT_USAGE;
        }
        a->so.method = (isw_scale_method)m;
    } else if (c == 'b') {
        if (parse_band(cmd, optarg, &a->so.band_lo_s, &a->so.band_hi_s) != 0) return ISW_EXIT_USAGE;
    } else if (c == 'n') {
        if (isw_cli_long(cmd, "nper", optarg, nper) != 0 || *nper < 2 || *nper > 100000) {
            if (*nper < 2 || *nper > 100000) isw_cli_error(cmd, "--nper: must be in [2, 100000]");
            return ISW_EXIT_USAGE;
        }
    } else if (c == 'g') {
        if (strcmp(optarg, "log") == 0)
            a->so.log_grid = 1;
        else if (strcmp(optarg, "uniform") == 0)
            a->so.log_grid = 0;
        else {
            isw_cli_error(cmd, "--grid: '%s' is not log or uniform", optarg);
            return ISW_EXIT_USAGE;
        }
    } else if (c == 't') {
        if (isw_cli_double(cmd, "t1", optarg, &a->so.t1_s) != 0) return ISW_EXIT_USAGE;
    } else if (c == 'j') {
        a->json = 1;
    } else if (c == 'P') {
        a->plot_spec = optarg;
    } else {
        scale_help(stderr);
        return ISW_EXIT_USAGE;
    }
    return 0;
}

/* Parse the command line into a; ISW_EXIT_OK to go on, -1 after --help, or the exit code. */
static int parse_args(const char *cmd, int argc, char **argv, scale_args *a)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"records", required_argument, NULL, 'r'},
                                         {"method", required_argument, NULL, 'm'},
                                         {"band", required_argument, NULL, 'b'},
                                         {"nper", required_argument, NULL, 'n'},
                                         {"grid", required_argument, NULL, 'g'},
                                         {"t1", required_argument, NULL, 't'},
                                         {"json", no_argument, NULL, 'j'},
                                         {"plot-periods", required_argument, NULL, 'P'},
                                         ISW_CLI_TARGET_LONGOPTS,
                                         {NULL, 0, NULL, 0}};
    long nper = 100;
    int c, rc;
    optind = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int t = isw_cli_target_opt(cmd, c, optarg, &a->ta);
        if (t < 0) return ISW_EXIT_USAGE;
        if (t > 0) continue;
        if ((rc = scale_opt(cmd, c, a, &nper)) != 0) return rc == 1 ? -1 : rc;
    }
    for (int i = optind; i < argc; i++)
        a->srcs[a->nsrc++] = argv[i];
    if (a->nsrc == 0) {
        isw_cli_error(cmd, "no records given (--records SPEC)");
        return ISW_EXIT_USAGE;
    }
    a->so.nper = (size_t)nper;
    a->so.psa.zeta = a->ta.t.zeta;
    a->so.psa.peak = a->ta.peak;
    a->so.target_pga_g = a->ta.t.pga_g;
    return ISW_EXIT_OK;
}

/* A JSON array of n numbers, null where one is not finite. */
static void json_or_null(const double *v, size_t n)
{
    printf("[");
    for (size_t j = 0; j < n; j++) {
        if (isfinite(v[j]))
            printf("%s%.9g", j ? ", " : "", v[j]);
        else
            printf("%snull", j ? ", " : "");
    }
    printf("]");
}

static void print_plot(const isw_records_scaled *s)
{
    size_t np = s->nplot;
    printf(",\n \"plot\": {\"periods\": ");
    isw_cli_json_array(stdout, s->plot_period_s, np);
    printf(",\n  \"target_g\": ");
    json_or_null(s->plot_target_g, np);
    printf(",\n  \"mean_scaled_g\": ");
    isw_cli_json_array(stdout, s->plot_mean_g, np);
    printf(",\n  \"scaled_psa_g\": [");
    for (size_t i = 0; i < s->suite.nrec; i++) {
        printf("%s\n   ", i ? "," : "");
        isw_cli_json_array(stdout, s->plot_scaled_g + i * np, np);
    }
    printf("]}");
}

static void print_json(const scale_args *a, const isw_records_scaled *s)
{
    const isw_scale_result *res = s->suite.scale;
    const isw_scale_opts *so = &a->so;
    printf("{\"target\": ");
    isw_json_string(stdout, s->suite.target->name);
    printf(", \"method\": \"%s\", \"damping\": %g, \"peak\": \"%s\", \"band_s\": [%g, %g], "
           "\"grid\": \"%s\"",
           isw_scale_method_name(so->method), so->psa.zeta, isw_peak_mode_name(so->psa.peak),
           so->band_lo_s, so->band_hi_s, so->log_grid ? "log" : "uniform");
    printf(",\n \"periods\": ");
    isw_cli_json_array(stdout, res->period_s, res->nper);
    printf(",\n \"target_g\": ");
    isw_cli_json_array(stdout, res->target_g, res->nper);
    printf(",\n \"mean_scaled_g\": ");
    isw_cli_json_array(stdout, res->mean_scaled_g, res->nper);
    printf(",\n \"misfit_max_pct\": %.6g, \"misfit_mean_pct\": %.6g, \"worst_period_s\": %.6g",
           res->misfit_max_pct, res->misfit_mean_pct, res->worst_period_s);
    printf(",\n \"mean_factor\": %.6g, \"scaled_pga_min_g\": %.6g, \"scaled_pga_max_g\": %.6g",
           s->mean_factor, s->pga_min_g, s->pga_max_g);
    printf(",\n \"records\": [");
    for (size_t i = 0; i < res->nrec; i++) {
        printf("%s\n  {\"name\": ", i ? "," : "");
        isw_json_string(stdout, s->suite.recs[i]->name);
        printf(", \"factor\": %.9g, \"pga_g\": %.9g, \"scaled_pga_g\": %.9g, \"psa_g\": ",
               res->factor[i], res->pga_g[i], res->scaled_pga_g[i]);
        isw_cli_json_array(stdout, res->psa_g + i * res->nper, res->nper);
        printf("}");
    }
    printf("]");
    if (s->nplot) print_plot(s);
    printf("}\n");
}

static void print_text(const scale_args *a, const isw_records_scaled *s)
{
    const isw_scale_result *res = s->suite.scale;
    const isw_scale_opts *so = &a->so;
    printf("# target: %s; method %s; band %g-%g s, %zu %s periods; %s peaks\n",
           s->suite.target->name, isw_scale_method_name(so->method), so->band_lo_s, so->band_hi_s,
           res->nper, so->log_grid ? "log-spaced" : "uniform", isw_peak_mode_name(so->psa.peak));
    printf("%-28s %10s %10s %12s\n", "record", "factor", "pga_g", "scaled_pga_g");
    for (size_t i = 0; i < res->nrec; i++)
        printf("%-28s %10.4f %10.4f %12.4f\n", s->suite.recs[i]->name, res->factor[i],
               res->pga_g[i], res->scaled_pga_g[i]);
    printf("# %zu records: mean factor %.4f; scaled PGA %.4f-%.4f g\n", res->nrec, s->mean_factor,
           s->pga_min_g, s->pga_max_g);
    printf("# suite mean spectrum (arithmetic mean of scaled PSA) vs target: max %.2f %% "
           "(at %.3g s), mean %.2f %%\n",
           res->misfit_max_pct, res->worst_period_s, res->misfit_mean_pct);
}

int isw_cmd_records_scale(int argc, char **argv)
{
    const char *cmd = "records scale";
    scale_args a = {.ta = isw_cli_target_default(), .so = isw_scale_opts_default()};
    isw_records_scaled s = {0};
    isw_err err = {0};
    if (!(a.srcs = isw_calloc((size_t)argc + 1, sizeof *a.srcs))) {
        isw_cli_error(cmd, "out of memory");
        return ISW_EXIT_FAIL;
    }
    int rc = parse_args(cmd, argc, argv, &a);
    if (rc == ISW_EXIT_OK) {
        isw_status st = isw_records_scale(a.srcs, a.nsrc, &a.ta.t, &a.so, a.plot_spec, &s, &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            rc = isw_cli_exit_for(st);
        } else if (a.json) {
            print_json(&a, &s);
        } else {
            print_text(&a, &s);
        }
    }
    isw_free(a.srcs);
    isw_records_scaled_free(&s);
    return rc < 0 ? ISW_EXIT_OK : rc;
}
