/* cli_frag_ci.c - the confidence-interval part of `isosweep fragility` (cli_frag_ci.h). */
#include "cli_frag_ci.h"

#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "isosweep/fragility_ci.h"

#define CMD "fragility"

/* The intervals as JSON members (null: no interval; "inf": not bounded above by the data). */
static void json_ci(const isw_frag_ci *ci)
{
    const double v[4] = {ci->theta_lo_g, ci->theta_hi_g, ci->beta_lo, ci->beta_hi};
    static const char *const key[4] = {"theta_lo_g", "theta_hi_g", "beta_lo", "beta_hi"};
    for (int i = 0; i < 4; i++) {
        printf(", \"%s\": ", key[i]);
        if (isinf(v[i]))
            printf("\"inf\"");
        else
            printf(isfinite(v[i]) ? "%.6g" : "null", v[i]);
    }
}

static void print_num(double v)
{
    if (isfinite(v))
        printf("%.6g", v);
    else
        printf("null");
}

void isw_cli_frag_json_case(const isw_cube *cu, const isw_frag *fits, const isw_frag_ci *ci,
                            size_t c, int meas, int first)
{
    const isw_iso *p = &cu->cases[c];
    printf("%s\n  {\"case\": %zu", first ? "" : ",", c);
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        printf(", \"%s\": %g", isw_iso_param_key(i), isw_iso_param_get(p, i));
    printf(", \"law\": \"%s\"", isw_law_key(p->law));
    for (int m = 0; m < ISW_NMEASURES; m++) {
        if (meas >= 0 && m != meas) continue;
        printf(",\n   \"%s\": [", isw_measure_name(m));
        for (int k = 0; k < ISW_NDS; k++) {
            const isw_frag *f = &fits[c * ISW_FRAG_PER_CASE + (size_t)m * ISW_NDS + (size_t)k];
            char fl[128];
            isw_frag_flags_str(f->flags, fl, sizeof fl);
            printf("%s{\"ds\": \"DS%d\", \"theta_g\": ", k ? ", " : "", k + 1);
            print_num(f->theta_g);
            printf(", \"beta\": ");
            print_num(f->beta);
            printf(", \"loglik\": ");
            print_num(f->loglik);
            if (ci) json_ci(&ci[c * ISW_FRAG_PER_CASE + (size_t)m * ISW_NDS + (size_t)k]);
            printf(", \"flag\": %u, \"flags\": ", f->flags);
            isw_json_string(stdout, fl);
            printf("}");
        }
        printf("]");
    }
    printf("}");
}

/* One table row; ci NULL: no intervals computed (printed as "-"). */
static void frag_row(size_t c, int m, int k, const isw_frag *f, const isw_frag_ci *ci)
{
    char fl[128], tci[48] = "-", bci[48] = "-";
    isw_frag_flags_str(f->flags, fl, sizeof fl);
    if (ci) {
        snprintf(tci, sizeof tci, "%.4g..%.4g", ci->theta_lo_g, ci->theta_hi_g);
        snprintf(bci, sizeof bci, "%.3g..%.3g", ci->beta_lo, ci->beta_hi);
    }
    printf("%6zu %-13s DS%d %10.5g %8.4g %11.5g %21s %17s  %s\n", c, isw_measure_name(m), k + 1,
           f->theta_g, f->beta, f->loglik, tci, bci, fl);
}

void isw_cli_frag_table_header(void)
{
    printf("%6s %-13s %-3s %10s %8s %11s %-21s %-17s %s\n", "case", "measure", "DS", "theta_g",
           "beta", "loglik", " theta_lo..theta_hi", " beta_lo..beta_hi", "flags");
}

void isw_cli_frag_rows(const isw_frag *fits, const isw_frag_ci *ci, size_t c, int meas)
{
    for (int m = 0; m < ISW_NMEASURES; m++) {
        if (meas >= 0 && m != meas) continue;
        for (int k = 0; k < ISW_NDS; k++) {
            size_t j = c * ISW_FRAG_PER_CASE + (size_t)m * ISW_NDS + (size_t)k;
            frag_row(c, m, k, &fits[j], ci ? &ci[j] : NULL);
        }
    }
}

/* Printing only: the cases --case / --where select (a new mask), else NULL (all). */
static unsigned char *select_cases(const isw_cube *cu, long case_i, const isw_where *wh, int nwh)
{
    if (case_i < 0 && !wh) return NULL;
    unsigned char *m = isw_calloc(cu->ncases, 1);
    for (size_t i = 0; m && i < cu->ncases; i++)
        m[i] = case_i >= 0 ? i == (size_t)case_i
                           : isw_where_match(&cu->cases[i], cu->case_grid ? cu->case_grid[i] : NULL,
                                             wh, nwh);
    return m;
}

/* --ci-level, --replicates, --seed, --no-ci (replicates 0). Returns 0, or -1 after a message. */
int isw_cli_frag_ci_option(int c, const char *arg, isw_frag_ci_opts *o)
{
    long v = 0;
    double d = 0;
    if (c == 'N') {
        o->replicates = 0;
        return 0;
    }
    if (c == 'L') {
        if (isw_cli_double(CMD, "ci-level", arg, &d) != 0) return -1;
        if (!(d > 0 && d < 1)) {
            isw_cli_error(CMD, "--ci-level %g: must be between 0 and 1 (0.90 for 90%%)", d);
            return -1;
        }
        o->level = d;
        return 0;
    }
    if (isw_cli_long(CMD, c == 'B' ? "replicates" : "seed", arg, &v) != 0) return -1;
    if (c == 'B' && (v < 1 || v > 1000000)) {
        isw_cli_error(CMD, "--replicates %ld: must be 1..1000000", v);
        return -1;
    }
    if (c == 'S' && v < 0) {
        isw_cli_error(CMD, "--seed %ld: must be >= 0", v);
        return -1;
    }
    if (c == 'B') o->replicates = (unsigned)v;
    if (c == 'S') o->seed = (uint64_t)v;
    return 0;
}

int isw_cli_frag_ci(const char *path, const isw_cube *cu, const isw_frag *fits, int nowrite,
                    long case_i, const isw_where *wh, int nwh, int threads, isw_cli_ci *s)
{
    if (s->o.replicates == 0) return ISW_EXIT_OK;
    isw_err err = {0};
    isw_status st = isw_frag_ci_check(&s->o, &err);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return ISW_EXIT_USAGE;
    }
    s->ci = isw_alloc(cu->ncases * ISW_FRAG_PER_CASE * sizeof *s->ci);
    unsigned char *only = nowrite ? select_cases(cu, case_i, wh, nwh) : NULL;
    if (!s->ci || (nowrite && (case_i >= 0 || wh) && !only)) {
        isw_free(only);
        isw_cli_error(CMD, "out of memory for %zu intervals", cu->ncases * ISW_FRAG_PER_CASE);
        return ISW_EXIT_FAIL;
    }
    double t0 = isw_now_s();
    st = isw_fragility_ci(path, cu, fits, only, &s->o, threads, s->ci, &s->method, &err);
    s->secs = isw_now_s() - t0;
    isw_free(only);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s: confidence intervals: %s", path, err.msg);
        return isw_cli_exit_for(st);
    }
    return ISW_EXIT_OK;
}

void isw_cli_frag_ci_summary(FILE *fp, const isw_cli_ci *s)
{
    if (!s->ci) return;
    fprintf(fp,
            "  %g%% intervals of theta and beta: %s bootstrap, %u replicates, seed %llu, %.3f s\n",
            100 * s->o.level, isw_frag_ci_method_key(s->method), s->o.replicates,
            (unsigned long long)s->o.seed, s->secs);
}
