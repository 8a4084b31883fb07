/* cmd_records_gm.c - `isosweep records spectrum | scale | synth`: response spectra of records,
 * scale factors and suite misfit against a target (GB 50011-2010 or a user table), and the
 * built-in synthetic suite written as an HDF5 record library. */
#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "isosweep/reclib.h"
#include "isosweep/record.h"
#include "isosweep/spectrum.h"
#include "isosweep/stochastic.h"
#include "isosweep/synth.h"

/* ---- record loading ------------------------------------------------------------------- */

typedef struct reclist {
    isw_record **r;
    size_t n, cap;
} reclist;

static void reclist_free(reclist *l)
{
    isw_synth_free_suite(l->r, l->n);
    l->r = NULL;
    l->n = l->cap = 0;
}

static isw_status reclist_push(reclist *l, isw_record *rec, isw_err *err)
{
    if (l->n == l->cap) {
        size_t nc = l->cap ? 2 * l->cap : 16;
        isw_record **nr = isw_realloc(l->r, nc * sizeof *nr);
        if (!nr) {
            isw_record_free(rec);
            return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        }
        l->r = nr;
        l->cap = nc;
    }
    l->r[l->n++] = rec;
    return ISW_OK;
}

/* Load one record source (a file, LIB.h5, LIB.h5:NAME, a directory or @LIST; see reclib.h)
 * and append its records to l. */
static isw_status load_source(const char *cmd, const char *spec, reclist *l, isw_err *err)
{
    (void)cmd;
    isw_record **r = NULL;
    size_t n = 0;
    isw_record_opts ro = isw_record_opts_default();
    isw_status st = isw_records_load(spec, &ro, &r, &n, err);
    for (size_t i = 0; st == ISW_OK && i < n; i++) {
        st = reclist_push(l, r[i], err);
        r[i] = NULL;
    }
    isw_records_free(r, n);
    return st;
}

/* s starts with KEY=, KEY a word (the next key of a synth: string). */
static int is_key_value(const char *s)
{
    size_t n = 0;
    while (isalnum((unsigned char)s[n]) || s[n] == '_')
        n++;
    return n > 0 && s[n] == '=';
}

/* Several sources separated by commas (a path with a comma must be given on its own). */
static isw_status load_sources(const char *cmd, const char *spec, reclist *l, isw_err *err)
{
    struct stat sb;
    if (stat(spec, &sb) == 0 || !strchr(spec, ',')) return load_source(cmd, spec, l, err);
    char *copy = isw_strdup(spec);
    if (!copy) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    isw_status st = ISW_OK;
    /* A synth: source string has commas of its own (synth:seed=1,count=20:3): a piece that
     * continues it (KEY=VALUE...) stays with it. */
    for (char *tok = copy; tok && st == ISW_OK;) {
        char *end = strchr(tok, ',');
        while (end && strncmp(tok, "synth:", 6) == 0 && is_key_value(end + 1))
            end = strchr(end + 1, ',');
        if (end) *end++ = '\0';
        st = load_source(cmd, tok, l, err);
        tok = end;
    }
    isw_free(copy);
    return st;
}

/* ---- shared target options ------------------------------------------------------------ */

typedef struct target_args {
    const char *kind; /* "gb50011" */
    const char *file; /* --target-file */
    const char *site;
    long group;
    double zeta, pga_g;
    int tail;
    isw_peak_mode peak; /* how the records' spectra take their peak */
} target_args;

static target_args target_args_default(void)
{
    target_args t = {"gb50011", NULL, "III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, ISW_PEAK_SUBSTEPS};
    return t;
}

/* --peak sub-steps|in-step; 0 on success. */
static int parse_peak(const char *cmd, const char *arg, isw_peak_mode *out)
{
    int m = isw_peak_mode_parse(arg);
    if (m < 0) {
        isw_cli_error(cmd, "--peak: '%s' is not sub-steps or in-step", arg);
        return -1;
    }
    *out = (isw_peak_mode)m;
    return 0;
}

#define TARGET_LONGOPTS                                                                            \
    {"target", required_argument, NULL, 1001}, {"target-file", required_argument, NULL, 1002},     \
        {"site", required_argument, NULL, 1003}, {"group", required_argument, NULL, 1004},         \
        {"damping", required_argument, NULL, 1005}, {"pga", required_argument, NULL, 1006},        \
        {"tail", required_argument, NULL, 1007},                                                   \
    {                                                                                              \
        "peak", required_argument, NULL, 1008                                                      \
    }

static const char *target_help(void)
{
    return "target (the spectrum matched to):\n"
           "  --target gb50011    GB 50011-2010 design spectrum (default)\n"
           "  --site CLASS        site class I0, I1, II, III, IV (III)\n"
           "  --group N           design group 1, 2, 3 (1)\n"
           "  --damping Z         damping ratio of spectra and target (0.05)\n"
           "  --pga G             target PGA in g; alpha_max = 2.25 PGA (1)\n"
           "  --tail MODE         beyond 6 s: constant_sd (Sa(6 s) (6/T)^2, constant spectral\n"
           "                      displacement), linear (last branch continued to 10 s), clamp,\n"
           "                      none (constant_sd)\n"
           "  --target-file F     a two-column table 'T_s Sa_g' instead (log-log interpolated)\n"
           "  --peak P            the records' spectral peak: sub-steps, the largest response at\n"
           "                      the sub-steps dt/k <= T/10 as in published (PEER) spectra\n"
           "                      (default); in-step, the true maximum between them (up to 5 %\n"
           "                      higher near T = 10 dt)\n";
}

/* 1 if c was a target option (handled), 0 if not, -1 on a bad value. */
static int target_opt(const char *cmd, int c, const char *arg, target_args *t)
{
    switch (c) {
    case 1001:
        if (strcmp(arg, "gb50011") != 0) {
            isw_cli_error(cmd, "--target: unknown target '%s' (gb50011, or use --target-file)",
                          arg);
            return -1;
        }
        t->kind = arg;
        return 1;
    case 1002:
        t->file = arg;
        return 1;
    case 1003:
        t->site = arg;
        return 1;
    case 1004:
        return isw_cli_long(cmd, "group", arg, &t->group) == 0 ? 1 : -1;
    case 1005:
        return isw_cli_double(cmd, "damping", arg, &t->zeta) == 0 ? 1 : -1;
    case 1006:
        return isw_cli_double(cmd, "pga", arg, &t->pga_g) == 0 ? 1 : -1;
    case 1007:
        t->tail = isw_gb_tail_parse(arg);
        if (t->tail < 0) {
            isw_cli_error(cmd, "--tail: '%s' is not constant_sd, linear, clamp or none", arg);
            return -1;
        }
        return 1;
    case 1008:
        return parse_peak(cmd, arg, &t->peak) == 0 ? 1 : -1;
    default:
        return 0;
    }
}

static isw_status make_target(const target_args *t, isw_target **out, isw_err *err)
{
    if (t->file) return isw_target_load(t->file, out, err);
    if (t->group < 1 || t->group > 3)
        return isw_err_set(err, ISW_ERR_USAGE, "--group %ld: design group must be 1, 2 or 3",
                           t->group);
    isw_status st = isw_target_gb50011(t->site, (int)t->group, t->zeta, t->pga_g,
                                       (isw_gb_tail)t->tail, out, err);
    return st == ISW_ERR_RANGE ? ISW_ERR_USAGE : st; /* a bad option, not bad data */
}

static void json_array(FILE *fp, const double *v, size_t n, size_t stride)
{
    fputc('[', fp);
    for (size_t i = 0; i < n; i++)
        fprintf(fp, "%s%.9g", i ? ", " : "", v[i * stride]);
    fputc(']', fp);
}

/* ---- spectrum ------------------------------------------------------------------------- */

static void spectrum_help(FILE *fp)
{
    fprintf(
        fp,
        "usage: isosweep records spectrum --record FILE [--record FILE ...] [FILE ...]\n"
        "           [--periods SPEC] [--damping Z] [--peak sub-steps|in-step] [--json]\n\n"
        "Pseudo-spectral acceleration PSA(T) = omega^2 max|u| in g (Nigam-Jennings, exact for\n"
        "piecewise-linear records; each step dt cut into the fewest k equal sub-steps with\n"
        "dt/k <= T/10).\n\n"
        "  --record FILE   a two-column 'time_s acc_g' file, a folder of them, LIB.h5 (every\n"
        "                  record) or LIB.h5:NAME; repeatable; comma lists accepted\n"
        "  --periods SPEC  A:B:Nlog (log-spaced), A:B:N (uniform) or T1,T2,... (0.05:10:120log)\n"
        "  --damping Z     damping ratio (0.05)\n"
        "  --peak P        sub-steps: the largest |u| at the sub-steps, as in published (PEER)\n"
        "                  spectra (default); in-step: the true maximum between them too (up\n"
        "                  to 5 %% higher near T = 10 dt)\n"
        "  --json          {\"periods\": [...], \"psa_g\": [...]} for one record; with several,\n"
        "                  \"psa_g\" is a list of lists and \"names\" gives the records; \"peak\"\n"
        "                  names the convention\n"
        "Without --json: CSV, a period_s column and one column per record.\n");
}

static int cmd_spectrum(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"record", required_argument, NULL, 'r'},
                                         {"periods", required_argument, NULL, 'p'},
                                         {"damping", required_argument, NULL, 'd'},
                                         {"peak", required_argument, NULL, 'k'},
                                         {"json", no_argument, NULL, 'j'},
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "records spectrum";
    const char *pspec = "0.05:10:120log";
    isw_psa_opts po = isw_psa_opts_default();
    int json = 0, c;
    reclist l = {0};
    isw_err err = {0};
    isw_status st = ISW_OK;
    double *periods = NULL, *psa = NULL;
    size_t np = 0;
    int rc = ISW_EXIT_OK;
    optind = 0;
    const char **srcs = isw_calloc((size_t)argc + 1, sizeof *srcs);
    size_t nsrc = 0;
    if (!srcs) {
        isw_cli_error(cmd, "out of memory");
        return ISW_EXIT_FAIL;
    }
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (c == 'h') {
            spectrum_help(stdout);
            goto out;
        } else if (c == 'r') {
            srcs[nsrc++] = optarg;
        } else if (c == 'p') {
            pspec = optarg;
        } else if (c == 'd') {
            if (isw_cli_double(cmd, "damping", optarg, &po.zeta) != 0) {
                rc = ISW_EXIT_USAGE;
                goto out;
            }
        } else if (c == 'k') {
            if (parse_peak(cmd, optarg, &po.peak) != 0) {
                rc = ISW_EXIT_USAGE;
                goto out;
            }
        } else if (c == 'j') {
            json = 1;
        } else {
            spectrum_help(stderr);
            rc = ISW_EXIT_USAGE;
            goto out;
        }
    }
    for (int i = optind; i < argc; i++)
        srcs[nsrc++] = argv[i];
    if (nsrc == 0) {
        isw_cli_error(cmd, "no record given (--record FILE)");
        rc = ISW_EXIT_USAGE;
        goto out;
    }
    if (!(po.zeta >= 0.0 && po.zeta < 1.0)) {
        isw_cli_error(cmd, "--damping %g: must be in [0, 1)", po.zeta);
        rc = ISW_EXIT_USAGE;
        goto out;
    }
    if ((st = isw_periods_parse(pspec, &periods, &np, &err)) != ISW_OK) {
        isw_cli_error(cmd, "--periods: %s", err.msg);
        rc = ISW_EXIT_USAGE;
        goto out;
    }
    for (size_t i = 0; i < nsrc && st == ISW_OK; i++)
        st = load_sources(cmd, srcs[i], &l, &err);
    if (st == ISW_OK && !(psa = isw_alloc(l.n * np * sizeof *psa)))
        st = isw_err_set(&err, ISW_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < l.n && st == ISW_OK; i++)
        st = isw_psa_record(l.r[i], periods, np, &po, psa + i * np, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        rc = isw_cli_exit_for(st);
        goto out;
    }
    if (json) {
        printf("{\"periods\": ");
        json_array(stdout, periods, np, 1);
        printf(", \"damping\": %g, \"peak\": \"%s\"", po.zeta, isw_peak_mode_name(po.peak));
        if (l.n == 1) {
            printf(", \"name\": ");
            isw_cli_json_string(stdout, l.r[0]->name);
            printf(", \"psa_g\": ");
            json_array(stdout, psa, np, 1);
        } else {
            printf(", \"names\": [");
            for (size_t i = 0; i < l.n; i++) {
                printf("%s", i ? ", " : "");
                isw_cli_json_string(stdout, l.r[i]->name);
            }
            printf("], \"psa_g\": [");
            for (size_t i = 0; i < l.n; i++) {
                printf("%s", i ? ", " : "");
                json_array(stdout, psa + i * np, np, 1);
            }
            printf("]");
        }
        printf("}\n");
    } else {
        printf("period_s");
        for (size_t i = 0; i < l.n; i++)
            printf(",%s", l.r[i]->name);
        printf("\n");
        for (size_t j = 0; j < np; j++) {
            printf("%.9g", periods[j]);
            for (size_t i = 0; i < l.n; i++)
                printf(",%.9g", psa[i * np + j]);
            printf("\n");
        }
    }
out:
    isw_free(srcs);
    isw_free(periods);
    isw_free(psa);
    reclist_free(&l);
    return rc;
}

/* ---- scale ---------------------------------------------------------------------------- */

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
        target_help());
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

static int cmd_scale(int argc, char **argv)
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
                                         TARGET_LONGOPTS,
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "records scale";
    const char *plot_spec = NULL;
    double *pp = NULL, *ppsa = NULL;
    size_t npp = 0;
    target_args ta = target_args_default();
    isw_scale_opts so = isw_scale_opts_default();
    int json = 0, c, rc = ISW_EXIT_OK;
    long nper = 100;
    reclist l = {0};
    isw_err err = {0};
    isw_target *tgt = NULL;
    isw_scale_result *res = NULL;
    optind = 0;
    const char **srcs = isw_calloc((size_t)argc + 1, sizeof *srcs);
    size_t nsrc = 0;
    if (!srcs) {
        isw_cli_error(cmd, "out of memory");
        return ISW_EXIT_FAIL;
    }
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int t = target_opt(cmd, c, optarg, &ta);
        if (t < 0) {
            rc = ISW_EXIT_USAGE;
            goto out;
        }
        if (t > 0) continue;
        if (c == 'h') {
            scale_help(stdout);
            goto out;
        } else if (c == 'r') {
            srcs[nsrc++] = optarg;
        } else if (c == 'm') {
            int m = isw_scale_method_parse(optarg);
            if (m < 0) {
                isw_cli_error(cmd, "--method: '%s' is not logls, pga, sat1 or sa", optarg);
                rc = ISW_EXIT_USAGE;
                goto out;
            }
            so.method = (isw_scale_method)m;
        } else if (c == 'b') {
            if (parse_band(cmd, optarg, &so.band_lo_s, &so.band_hi_s) != 0) {
                rc = ISW_EXIT_USAGE;
                goto out;
            }
        } else if (c == 'n') {
            if (isw_cli_long(cmd, "nper", optarg, &nper) != 0 || nper < 2 || nper > 100000) {
                if (nper < 2 || nper > 100000) isw_cli_error(cmd, "--nper: must be in [2, 100000]");
                rc = ISW_EXIT_USAGE;
                goto out;
            }
        } else if (c == 'g') {
            if (strcmp(optarg, "log") == 0)
                so.log_grid = 1;
            else if (strcmp(optarg, "uniform") == 0)
                so.log_grid = 0;
            else {
                isw_cli_error(cmd, "--grid: '%s' is not log or uniform", optarg);
                rc = ISW_EXIT_USAGE;
                goto out;
            }
        } else if (c == 't') {
            if (isw_cli_double(cmd, "t1", optarg, &so.t1_s) != 0) {
                rc = ISW_EXIT_USAGE;
                goto out;
            }
        } else if (c == 'j') {
            json = 1;
        } else if (c == 'P') {
            plot_spec = optarg;
        } else {
            scale_help(stderr);
            rc = ISW_EXIT_USAGE;
            goto out;
        }
    }
    for (int i = optind; i < argc; i++)
        srcs[nsrc++] = argv[i];
    if (nsrc == 0) {
        isw_cli_error(cmd, "no records given (--records SPEC)");
        rc = ISW_EXIT_USAGE;
        goto out;
    }
    so.nper = (size_t)nper;
    so.psa.zeta = ta.zeta;
    so.psa.peak = ta.peak;
    so.target_pga_g = ta.pga_g;
    isw_status st = make_target(&ta, &tgt, &err);
    for (size_t i = 0; i < nsrc && st == ISW_OK; i++)
        st = load_sources(cmd, srcs[i], &l, &err);
    if (st == ISW_OK)
        st = isw_scale_suite((const isw_record *const *)l.r, l.n, tgt, &so, &res, &err);
    if (st == ISW_OK && plot_spec) {
        st = isw_periods_parse(plot_spec, &pp, &npp, &err);
        if (st == ISW_ERR_PARSE || st == ISW_ERR_RANGE) st = ISW_ERR_USAGE;
        if (st == ISW_OK && !(ppsa = isw_alloc(l.n * npp * sizeof *ppsa)))
            st = isw_err_set(&err, ISW_ERR_NOMEM, "out of memory");
        for (size_t i = 0; st == ISW_OK && i < l.n; i++)
            st = isw_psa_record(l.r[i], pp, npp, &so.psa, ppsa + i * npp, &err);
    }
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        rc = isw_cli_exit_for(st);
        goto out;
    }
    static const char *methods[] = {"logls", "pga", "sat1", "sa"}; /* isw_scale_method order */
    double fsum = 0, pmin = INFINITY, pmax = 0;
    for (size_t i = 0; i < res->nrec; i++) {
        fsum += res->factor[i];
        pmin = res->scaled_pga_g[i] < pmin ? res->scaled_pga_g[i] : pmin;
        pmax = res->scaled_pga_g[i] > pmax ? res->scaled_pga_g[i] : pmax;
    }
    if (json) {
        printf("{\"target\": ");
        isw_cli_json_string(stdout, tgt->name);
        printf(", \"method\": \"%s\", \"damping\": %g, \"peak\": \"%s\", \"band_s\": [%g, %g], "
               "\"grid\": \"%s\"",
               methods[so.method], so.psa.zeta, isw_peak_mode_name(so.psa.peak), so.band_lo_s,
               so.band_hi_s, so.log_grid ? "log" : "uniform");
        printf(",\n \"periods\": ");
        json_array(stdout, res->period_s, res->nper, 1);
        printf(",\n \"target_g\": ");
        json_array(stdout, res->target_g, res->nper, 1);
        printf(",\n \"mean_scaled_g\": ");
        json_array(stdout, res->mean_scaled_g, res->nper, 1);
        printf(",\n \"misfit_max_pct\": %.6g, \"misfit_mean_pct\": %.6g, \"worst_period_s\": %.6g",
               res->misfit_max_pct, res->misfit_mean_pct, res->worst_period_s);
        printf(",\n \"mean_factor\": %.6g, \"scaled_pga_min_g\": %.6g, \"scaled_pga_max_g\": %.6g",
               fsum / (double)res->nrec, pmin, pmax);
        printf(",\n \"records\": [");
        for (size_t i = 0; i < res->nrec; i++) {
            printf("%s\n  {\"name\": ", i ? "," : "");
            isw_cli_json_string(stdout, l.r[i]->name);
            printf(", \"factor\": %.9g, \"pga_g\": %.9g, \"scaled_pga_g\": %.9g, \"psa_g\": ",
                   res->factor[i], res->pga_g[i], res->scaled_pga_g[i]);
            json_array(stdout, res->psa_g + i * res->nper, res->nper, 1);
            printf("}");
        }
        printf("]");
        if (pp) {
            printf(",\n \"plot\": {\"periods\": ");
            json_array(stdout, pp, npp, 1);
            printf(",\n  \"target_g\": [");
            for (size_t j = 0; j < npp; j++) {
                double t = isw_target_sa_g(tgt, pp[j]);
                if (isfinite(t))
                    printf("%s%.9g", j ? ", " : "", t);
                else
                    printf("%snull", j ? ", " : "");
            }
            printf("],\n  \"mean_scaled_g\": [");
            for (size_t j = 0; j < npp; j++) {
                double m = 0;
                for (size_t i = 0; i < l.n; i++)
                    m += res->factor[i] * ppsa[i * npp + j];
                printf("%s%.9g", j ? ", " : "", m / (double)l.n);
            }
            printf("],\n  \"scaled_psa_g\": [");
            for (size_t i = 0; i < l.n; i++) {
                printf("%s\n   [", i ? "," : "");
                for (size_t j = 0; j < npp; j++)
                    printf("%s%.9g", j ? ", " : "", res->factor[i] * ppsa[i * npp + j]);
                printf("]");
            }
            printf("]}");
        }
        printf("}\n");
    } else {
        printf("# target: %s; method %s; band %g-%g s, %zu %s periods; %s peaks\n", tgt->name,
               methods[so.method], so.band_lo_s, so.band_hi_s, res->nper,
               so.log_grid ? "log-spaced" : "uniform", isw_peak_mode_name(so.psa.peak));
        printf("%-28s %10s %10s %12s\n", "record", "factor", "pga_g", "scaled_pga_g");
        for (size_t i = 0; i < res->nrec; i++)
            printf("%-28s %10.4f %10.4f %12.4f\n", l.r[i]->name, res->factor[i], res->pga_g[i],
                   res->scaled_pga_g[i]);
        printf("# %zu records: mean factor %.4f; scaled PGA %.4f-%.4f g\n", res->nrec,
               fsum / (double)res->nrec, pmin, pmax);
        printf("# suite mean spectrum (arithmetic mean of scaled PSA) vs target: max %.2f %% "
               "(at %.3g s), mean %.2f %%\n",
               res->misfit_max_pct, res->worst_period_s, res->misfit_mean_pct);
    }
out:
    isw_free(pp);
    isw_free(ppsa);
    isw_free(srcs);
    isw_scale_result_free(res);
    isw_target_free(tgt);
    reclist_free(&l);
    return rc;
}

/* ---- synth ---------------------------------------------------------------------------- */

static void synth_help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep records synth -o LIB.h5 [--model M] [--count N] [--seed S]\n"
            "           [--dt S] [--force] [matched only: TARGET OPTIONS --npts N --passes N\n"
            "           --lowcut HZ --check-periods N]\n\n"
            "Generates a built-in suite of N records named synth-01.., deterministic for a\n"
            "seed, written as an HDF5 record library. A summary goes to stderr.\n\n"
            "Model boore03 (default): far-field records from the stochastic method of Boore\n"
            "(2003): a Brune point source, M 6.5-7.6 and 10-30 km drawn per record, path\n"
            "attenuation, kappa and a soft-soil site (docs/records.md), with a zero-phase\n"
            "0.05 Hz low-cut and a baseline correction. They are not matched to a spectrum: a\n"
            "run scales each by one factor, like real records.\n"
            "Model matched: spectrum-compatible artificial accelerograms (each within +-10 %%\n"
            "of the target over 0.1-6 s, the suite mean within +-5 %%; end velocity and\n"
            "displacement zero), for sensitivity studies.\n\n"
            "  -o, --out FILE  the library to write (refuses to overwrite without --force)\n"
            "  --model M       boore03 or matched (boore03)\n"
            "  --count N       records (20)\n"
            "  --seed S        seed, an unsigned integer (1)\n"
            "  --dt S          sample step, s (0.01)\n"
            "  --npts N        matched: samples per record (4096 = 40.96 s)\n"
            "  --passes N      matched: correction passes per attempt (20)\n"
            "  --lowcut HZ     matched: zero-phase low-cut corner applied in every pass (0.05;\n"
            "                  0: none)\n"
            "  --check-periods N  matched: log-spaced periods over 0.1-6 s checked besides the\n"
            "                  100 matching ones (391; 0: the matching ones only)\n"
            "  --force         overwrite an existing output\n\n"
            "The former suite (linear tail beyond 6 s, no low-cut, matching periods only):\n"
            "  --tail linear --lowcut 0 --check-periods 0\n\n"
            "%s",
            target_help());
}

/* The suite as an HDF5 record library, with its generation parameters as root attributes. */
static isw_status write_suite(const char *out, isw_record **recs, const isw_synth_opts *so,
                              const char *target, const char *tail, int force, isw_err *err)
{
    const isw_reclib_attr attrs[] = {
        {.name = "generator", .kind = ISW_RECLIB_ATTR_STRING, .s = "isosweep records synth"},
        {.name = "seed", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->seed},
        {.name = "dt_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->dt_s},
        {.name = "npts", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->npts},
        {.name = "zeta", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->zeta},
        {.name = "peak", .kind = ISW_RECLIB_ATTR_STRING, .s = isw_peak_mode_name(so->peak)},
        {.name = "passes", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->passes},
        {.name = "band_lo_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->band_lo_s},
        {.name = "band_hi_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->band_hi_s},
        {.name = "target", .kind = ISW_RECLIB_ATTR_STRING, .s = target},
        {.name = "target_tail", .kind = ISW_RECLIB_ATTR_STRING, .s = tail},
        {.name = "lowcut_hz", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->lowcut_hz},
        {.name = "check_periods", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->check_n},
    };
    return isw_reclib_write(out, (const isw_record *const *)recs, so->count, attrs,
                            sizeof attrs / sizeof attrs[0], force ? ISW_RECLIB_OVERWRITE : 0u, err);
}

/* The boore03 suite as a library: the model, its parameters and each record's scenario as
 * root attributes. */
static int synth_boore(const char *cmd, const char *out, size_t count, uint64_t seed, double dt,
                       int force)
{
    isw_stoch_opts o = isw_stoch_opts_default();
    o.count = count;
    o.seed = seed;
    o.dt_s = dt;
    isw_err err = {0};
    isw_record **recs = NULL;
    isw_stoch_event *ev = NULL;
    char *desc = NULL;
    struct stat sb;
    isw_status st = ISW_OK;
    if (!force && stat(out, &sb) == 0)
        st = isw_err_set(&err, ISW_ERR_EXISTS, "%s: exists (use --force to overwrite)", out);
    if (st == ISW_OK) st = isw_stoch_suite(&o, &recs, &ev, &err);
    if (st == ISW_OK) st = isw_stoch_describe(&o, ev, count, &desc, &err);
    if (st == ISW_OK) {
        const isw_reclib_attr attrs[] = {
            {.name = "generator", .kind = ISW_RECLIB_ATTR_STRING, .s = "isosweep records synth"},
            {.name = "model", .kind = ISW_RECLIB_ATTR_STRING, .s = ISW_STOCH_MODEL},
            {.name = "model_description", .kind = ISW_RECLIB_ATTR_STRING, .s = desc},
            {.name = "seed", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)seed},
            {.name = "dt_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = dt},
            {.name = "m_lo", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.m_lo},
            {.name = "m_hi", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.m_hi},
            {.name = "rjb_lo_km", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.r_lo_km},
            {.name = "rjb_hi_km", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.r_hi_km},
            {.name = "stress_bar", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.stress_bar},
            {.name = "kappa_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.kappa_s},
            {.name = "q0", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.q0},
            {.name = "q_eta", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.q_eta},
            {.name = "site_vs30_mps", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.vs30_mps},
            {.name = "lowcut_hz", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o.lowcut_hz},
            {.name = "lowcut_order", .kind = ISW_RECLIB_ATTR_INT, .i = o.lowcut_order},
        };
        st = isw_reclib_write(out, (const isw_record *const *)recs, count, attrs,
                              sizeof attrs / sizeof attrs[0], force ? ISW_RECLIB_OVERWRITE : 0u,
                              &err);
    }
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
    } else {
        double pmin = INFINITY, pmax = 0, mmin = INFINITY, mmax = 0, rmin = INFINITY, rmax = 0;
        size_t nmin = (size_t)-1, nmax = 0;
        for (size_t i = 0; i < count; i++) {
            pmin = fmin(pmin, ev[i].pga_g);
            pmax = fmax(pmax, ev[i].pga_g);
            mmin = fmin(mmin, ev[i].m);
            mmax = fmax(mmax, ev[i].m);
            rmin = fmin(rmin, ev[i].rjb_km);
            rmax = fmax(rmax, ev[i].rjb_km);
            nmin = recs[i]->npts < nmin ? recs[i]->npts : nmin;
            nmax = recs[i]->npts > nmax ? recs[i]->npts : nmax;
        }
        fprintf(stderr,
                "isosweep: %s: wrote %zu records (model %s, seed %llu) to %s\n"
                "isosweep: %s: M %.2f-%.2f, Rjb %.1f-%.1f km, %zu-%zu samples of %g s, "
                "unscaled PGA %.3f-%.3f g\n",
                cmd, count, ISW_STOCH_MODEL, (unsigned long long)seed, out, cmd, mmin, mmax, rmin,
                rmax, nmin, nmax, dt, pmin, pmax);
    }
    isw_synth_free_suite(recs, count);
    isw_free(ev);
    isw_free(desc);
    return isw_cli_exit_for(st);
}

static int cmd_synth(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"out", required_argument, NULL, 'o'},
                                         {"count", required_argument, NULL, 'c'},
                                         {"seed", required_argument, NULL, 's'},
                                         {"dt", required_argument, NULL, 'd'},
                                         {"npts", required_argument, NULL, 'n'},
                                         {"passes", required_argument, NULL, 'p'},
                                         {"lowcut", required_argument, NULL, 'L'},
                                         {"check-periods", required_argument, NULL, 'C'},
                                         {"force", no_argument, NULL, 'f'},
                                         {"model", required_argument, NULL, 'm'},
                                         TARGET_LONGOPTS,
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "records synth";
    target_args ta = target_args_default();
    isw_synth_opts so = isw_synth_opts_default();
    const char *out = NULL;
    int force = 0, c, matched = 0, matched_only = 0;
    long v;
    optind = 0;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        int t = target_opt(cmd, c, optarg, &ta);
        if (t < 0) return ISW_EXIT_USAGE;
        if (t > 0 || c == 'n' || c == 'p') matched_only = 1;
        if (t > 0) continue;
        switch (c) {
        case 'm':
            if (strcmp(optarg, "matched") == 0)
                matched = 1;
            else if (strcmp(optarg, ISW_STOCH_MODEL) == 0)
                matched = 0;
            else {
                isw_cli_error(cmd, "--model: '%s' is not %s or matched", optarg, ISW_STOCH_MODEL);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'h':
            synth_help(stdout);
            return ISW_EXIT_OK;
        case 'o':
            out = optarg;
            break;
        case 'c':
            if (isw_cli_long(cmd, "count", optarg, &v) != 0) return ISW_EXIT_USAGE;
            if (v < 1 || v > 9999) {
                isw_cli_error(cmd, "--count %ld: must be in [1, 9999]", v);
                return ISW_EXIT_USAGE;
            }
            so.count = (size_t)v;
            break;
        case 's': {
            char *end = NULL;
            errno = 0;
            unsigned long long s = strtoull(optarg, &end, 10);
            if (end == optarg || *end || errno == ERANGE || optarg[0] == '-') {
                isw_cli_error(cmd, "--seed: '%s' is not an unsigned integer", optarg);
                return ISW_EXIT_USAGE;
            }
            so.seed = (uint64_t)s;
            break;
        }
        case 'd':
            if (isw_cli_double(cmd, "dt", optarg, &so.dt_s) != 0) return ISW_EXIT_USAGE;
            break;
        case 'n':
            if (isw_cli_long(cmd, "npts", optarg, &v) != 0) return ISW_EXIT_USAGE;
            if (v < 1) {
                isw_cli_error(cmd, "--npts %ld: must be positive", v);
                return ISW_EXIT_USAGE;
            }
            so.npts = (size_t)v;
            break;
        case 'p':
            if (isw_cli_long(cmd, "passes", optarg, &v) != 0) return ISW_EXIT_USAGE;
            if (v < 1 || v > 1000) {
                isw_cli_error(cmd, "--passes %ld: must be in [1, 1000]", v);
                return ISW_EXIT_USAGE;
            }
            so.passes = (unsigned)v;
            break;
        case 'L':
            if (isw_cli_double(cmd, "lowcut", optarg, &so.lowcut_hz) != 0) return ISW_EXIT_USAGE;
            if (!(so.lowcut_hz >= 0.0 && so.lowcut_hz <= 1.0 / so.band_hi_s)) {
                isw_cli_error(cmd, "--lowcut %g: must be in [0, %g] Hz (0: none)", so.lowcut_hz,
                              1.0 / so.band_hi_s);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'C':
            if (isw_cli_long(cmd, "check-periods", optarg, &v) != 0) return ISW_EXIT_USAGE;
            if (v < 0 || v == 1 || v > 100000) {
                isw_cli_error(cmd, "--check-periods %ld: give 0 (none) or 2 to 100000", v);
                return ISW_EXIT_USAGE;
            }
            so.check_n = (size_t)v;
            break;
        case 'f':
            force = 1;
            break;
        default:
            synth_help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind < argc) {
        isw_cli_error(cmd, "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (!out) {
        isw_cli_error(cmd, "no output given (-o LIB.h5)");
        return ISW_EXIT_USAGE;
    }
    if (!matched && matched_only) {
        isw_cli_error(cmd,
                      "target options, --npts and --passes apply to --model matched only "
                      "(%s records are not matched to a spectrum)",
                      ISW_STOCH_MODEL);
        return ISW_EXIT_USAGE;
    }
    if (!matched) {
        if (!(so.dt_s >= 0.001 && so.dt_s <= 0.02)) {
            isw_cli_error(cmd, "--dt %g: must be in [0.001, 0.02] s for %s", so.dt_s,
                          ISW_STOCH_MODEL);
            return ISW_EXIT_USAGE;
        }
        return synth_boore(cmd, out, so.count, so.seed, so.dt_s, force);
    }
    if (so.count == 1) so.tol_mean = so.tol_record; /* a one-record suite's mean is the record */
    so.zeta = ta.zeta;
    so.peak = ta.peak;
    isw_err err = {0};
    isw_target *tgt = NULL;
    isw_record **recs = NULL;
    isw_synth_report *rep = NULL;
    struct stat sb;
    isw_status st = ISW_OK;
    if (!force && stat(out, &sb) == 0)
        st = isw_err_set(&err, ISW_ERR_EXISTS, "%s: exists (use --force to overwrite)", out);
    if (st == ISW_OK) st = make_target(&ta, &tgt, &err);
    if (st == ISW_OK) st = isw_synth_suite(tgt, &so, &recs, &rep, &err);
    if (st == ISW_OK)
        st = write_suite(out, recs, &so, tgt->name,
                         tgt->kind == ISW_TARGET_GB50011 ? isw_gb_tail_name(tgt->gb.tail) : "file",
                         force, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
    } else {
        double pmin = INFINITY, pmax = 0;
        for (size_t i = 0; i < so.count; i++) {
            pmin = rep->pga_g[i] < pmin ? rep->pga_g[i] : pmin;
            pmax = rep->pga_g[i] > pmax ? rep->pga_g[i] : pmax;
        }
        fprintf(stderr,
                "isosweep: %s: wrote %zu records (seed %llu, %zu x %g s) to %s\n"
                "isosweep: %s: %g-%g s: worst record %.2f %%, suite mean max %.2f %% (mean "
                "%.2f %%)\n"
                "isosweep: %s: %g-%g s: worst record %.2f %%, suite mean max %.2f %% (mean "
                "%.2f %%); PGA %.3f-%.3f g\n",
                cmd, so.count, (unsigned long long)so.seed, so.npts, so.dt_s, out, cmd,
                so.band_lo_s, so.band_hi_s, rep->record_worst_pct, rep->mean_worst_pct,
                rep->mean_avg_pct, cmd, so.long_lo_s, so.long_hi_s, rep->long_record_worst_pct,
                rep->long_mean_worst_pct, rep->long_mean_avg_pct, pmin, pmax);
        if (so.check_n)
            fprintf(stderr,
                    "isosweep: %s: %zu + %zu periods checked; between them a record's spectrum "
                    "dips to %.2f %% off at worst (not covered by the tolerance)\n",
                    cmd, so.nper, so.check_n, rep->record_dip_pct);
    }
    isw_synth_free_suite(recs, so.count);
    isw_synth_report_free(rep);
    isw_target_free(tgt);
    return isw_cli_exit_for(st);
}

/* The records subcommands this file provides (cmd_records.c's table points here). */
int isw_cmd_records_spectrum(int argc, char **argv)
{
    return cmd_spectrum(argc, argv);
}

int isw_cmd_records_scale(int argc, char **argv)
{
    return cmd_scale(argc, argv);
}

int isw_cmd_records_synth(int argc, char **argv)
{
    return cmd_synth(argc, argv);
}
