/* cmd_records_synth.c - `isosweep records synth`: the built-in synthetic suite (boore03, or
 * matched to a target) written as an HDF5 record library, with a summary on stderr (the work
 * is records.h's). */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_target.h"
#include "isosweep/records.h"
#include "isosweep/stochastic.h"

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
            isw_cli_target_help());
}

typedef struct synth_args {
    isw_records_synth_opts o;
    isw_cli_target ta;
    int matched_only; /* an option of the matched model was given */
} synth_args;

/* --model NAME into *m; 0, or -1 after a message. */
static int parse_model(const char *cmd, const char *arg, isw_synth_model *m)
{
    const char *boore = isw_job_synth_model_name(ISW_SYNTH_BOORE03);
    const char *matched = isw_job_synth_model_name(ISW_SYNTH_MATCHED);
    if (strcmp(arg, matched) == 0)
        *m = ISW_SYNTH_MATCHED;
    else if (strcmp(arg, boore) == 0)
        *m = ISW_SYNTH_BOORE03;
    else {
        isw_cli_error(cmd, "--model: '%s' is not %s or %s", arg, boore, matched);
        return -1;
    }
    return 0;
}

/* --seed: an unsigned integer; 0, or -1 after a message. */
static int parse_seed(const char *cmd, const char *arg, uint64_t *seed)
{
    char *end = NULL;
    errno = 0;
    unsigned long long s = strtoull(arg, &end, 10);
    if (end == arg || *end || errno == ERANGE || arg[0] == '-') {
        isw_cli_error(cmd, "--seed: '%s' is not an unsigned integer", arg);
        return -1;
    }
    *seed = (uint64_t)s;
    return 0;
}

/* An option with an integer value in [lo, hi]; 0, or -1 after a message (why the range). */
static int parse_count(const char *cmd, const char *opt, const char *arg, long lo, long hi,
                       const char *range, size_t *out)
{
    long v;
    if (isw_cli_long(cmd, opt, arg, &v) != 0) return -1;
    if (v < lo || v > hi) {
        isw_cli_error(cmd, "--%s %ld: %s", opt, v, range);
        return -1;
    }
    *out = (size_t)v;
    return 0;
}

/* One of the synth's own options (not a target option); 0, 1 after --help, or -1 on a bad
 * value (after a message; the usage on stderr for an unknown option). */
static int synth_opt(const char *cmd, int c, synth_args *a)
{
    static const char check_range[] = "give 0 (none) or 2 to 100000";
    isw_synth_opts *so = &a->o.synth;
    size_t v;
    switch (c) {
    case 'm':
        return parse_model(cmd, optarg, &a->o.model);
    case 'h':
        synth_help(stdout);
        return 1;
    case 'o':
        a->o.out = optarg;
        return 0;
    case 'c':
        return parse_count(cmd, "count", optarg, 1, 9999, "must be in [1, 9999]", &so->count);
    case 's':
        return parse_seed(cmd, optarg, &so->seed);
    case 'd':
        return isw_cli_double(cmd, "dt", optarg, &so->dt_s);
    case 'n':
        return parse_count(cmd, "npts", optarg, 1, LONG_MAX, "must be positive", &so->npts);
    case 'p':
        if (parse_count(cmd, "passes", optarg, 1, 1000, "must be in [1, 1000]", &v)) return -1;
        so->passes = (unsigned)v;
        return 0;
    case 'L':
        if (isw_cli_double(cmd, "lowcut", optarg, &so->lowcut_hz) != 0) return -1;
        if (!(so->lowcut_hz >= 0.0 && so->lowcut_hz <= 1.0 / so->band_hi_s)) {
            isw_cli_error(cmd, "--lowcut %g: must be in [0, %g] Hz (0: none)", so->lowcut_hz,
                          1.0 / so->band_hi_s);
            return -1;
        }
        return 0;
    case 'C': /* one period is no grid */
        if (parse_count(cmd, "check-periods", optarg, 0, 100000, check_range, &so->check_n))
            return -1;
        if (so->check_n == 1) isw_cli_error(cmd, "--check-periods 1: %s", check_range);
        return so->check_n == 1 ? -1 : 0;
    case 'f':
        a->o.force = 1;
        return 0;
    default:
        synth_help(stderr);
        return -1;
    }
}

/* Parse the command line into a; ISW_EXIT_OK to go on, -1 after --help, or the exit code. */
static int parse_args(const char *cmd, int argc, char **argv, synth_args *a)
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
                                         ISW_CLI_TARGET_LONGOPTS,
                                         {NULL, 0, NULL, 0}};
    int c, rc;
    optind = 0;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        int t = isw_cli_target_opt(cmd, c, optarg, &a->ta);
        if (t < 0) return ISW_EXIT_USAGE;
        if (t > 0 || c == 'n' || c == 'p') a->matched_only = 1;
        if (t > 0) continue;
        if ((rc = synth_opt(cmd, c, a)) != 0) return rc > 0 ? -1 : ISW_EXIT_USAGE;
    }
    const char *boore = isw_job_synth_model_name(ISW_SYNTH_BOORE03);
    if (optind < argc) {
        isw_cli_error(cmd, "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (!a->o.out) {
        isw_cli_error(cmd, "no output given (-o LIB.h5)");
        return ISW_EXIT_USAGE;
    }
    if (a->o.model != ISW_SYNTH_MATCHED && a->matched_only) {
        isw_cli_error(cmd,
                      "target options, --npts and --passes apply to --model matched only "
                      "(%s records are not matched to a spectrum)",
                      boore);
        return ISW_EXIT_USAGE;
    }
    double dt = a->o.synth.dt_s;
    if (a->o.model != ISW_SYNTH_MATCHED && !(dt >= 0.001 && dt <= 0.02)) {
        isw_cli_error(cmd, "--dt %g: must be in [0.001, 0.02] s for %s", dt, boore);
        return ISW_EXIT_USAGE;
    }
    a->o.target = a->ta.t;
    a->o.synth.peak = a->ta.peak;
    return ISW_EXIT_OK;
}

static void print_boore(const char *cmd, const isw_records_synth_opts *o,
                        const isw_records_synth_result *r)
{
    fprintf(stderr,
            "isosweep: %s: wrote %zu records (model %s, seed %llu) to %s\n"
            "isosweep: %s: M %.2f-%.2f, Rjb %.1f-%.1f km, %zu-%zu samples of %g s, "
            "unscaled PGA %.3f-%.3f g\n",
            cmd, r->count, ISW_STOCH_MODEL, (unsigned long long)o->synth.seed, o->out, cmd,
            r->m_min, r->m_max, r->rjb_min_km, r->rjb_max_km, r->npts_min, r->npts_max,
            o->synth.dt_s, r->pga_min_g, r->pga_max_g);
}

static void print_matched(const char *cmd, const isw_records_synth_opts *o,
                          const isw_records_synth_result *r)
{
    const isw_synth_opts *so = &o->synth;
    const isw_synth_report *rep = r->report;
    fprintf(stderr,
            "isosweep: %s: wrote %zu records (seed %llu, %zu x %g s) to %s\n"
            "isosweep: %s: %g-%g s: worst record %.2f %%, suite mean max %.2f %% (mean "
            "%.2f %%)\n"
            "isosweep: %s: %g-%g s: worst record %.2f %%, suite mean max %.2f %% (mean "
            "%.2f %%); PGA %.3f-%.3f g\n",
            cmd, so->count, (unsigned long long)so->seed, so->npts, so->dt_s, o->out, cmd,
            so->band_lo_s, so->band_hi_s, rep->record_worst_pct, rep->mean_worst_pct,
            rep->mean_avg_pct, cmd, so->long_lo_s, so->long_hi_s, rep->long_record_worst_pct,
            rep->long_mean_worst_pct, rep->long_mean_avg_pct, r->pga_min_g, r->pga_max_g);
    if (so->check_n)
        fprintf(stderr,
                "isosweep: %s: %zu + %zu periods checked; between them a record's spectrum "
                "dips to %.2f %% off at worst (not covered by the tolerance)\n",
                cmd, so->nper, so->check_n, rep->record_dip_pct);
}

int isw_cmd_records_synth(int argc, char **argv)
{
    const char *cmd = "records synth";
    synth_args a = {.ta = isw_cli_target_default()};
    a.o.model = ISW_SYNTH_BOORE03;
    a.o.synth = isw_synth_opts_default();
    int rc = parse_args(cmd, argc, argv, &a);
    if (rc != ISW_EXIT_OK) return rc < 0 ? ISW_EXIT_OK : rc;
    isw_records_synth_result r;
    isw_err err = {0};
    isw_status st = isw_records_synth(&a.o, &r, &err);
    if (st != ISW_OK)
        isw_cli_error(cmd, "%s", err.msg);
    else if (a.o.model == ISW_SYNTH_MATCHED)
        print_matched(cmd, &a.o, &r);
    else
        print_boore(cmd, &a.o, &r);
    isw_records_synth_result_free(&r);
    return isw_cli_exit_for(st);
}
