/* cmd_fragility.c - `isosweep fragility CUBE.h5`: a lognormal fragility curve fitted by
 * binomial maximum likelihood (frag.h) to every case x measure x damage state of a complete
 * cube (fragility.h), written into the cube as /fragility (cube_frag.h) and printed for
 * chosen cases. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_cube.h"
#include "cli_frag_ci.h"
#include "cli_select.h"
#include "isosweep/cube.h"
#include "isosweep/cube_frag.h"
#include "isosweep/frag.h"
#include "isosweep/fragility.h"

#define CMD "fragility"

static void help(FILE *fp)
{
    char bar[128], comma[128];
    isw_measure_keys("|", bar, sizeof bar);
    isw_measure_keys(", ", comma, sizeof comma);
    fprintf(fp,
            "usage: isosweep fragility CUBE.h5 [--case I | --where 'K=100,C=0,...']\n"
            "                          [--measure %s] [--table] [--json]\n"
            "                          [--threads N] [--no-write | --write]\n"
            "                          [--ci-level P] [--replicates B] [--seed S] [--no-ci]\n\n"
            "Fits P(exceed DS | PGA) = Phi(ln(PGA/theta)/beta) to the exceedance counts of\n"
            "every case, measure and damage state of a complete cube (binomial maximum\n"
            "likelihood over all levels, Baker 2015). Without --case/--where/--table/--json\n"
            "it writes /fragility/theta (g), beta, loglik and flag, each [case][measure][DS],\n"
            "into the cube (an existing /fragility is replaced) and prints a summary; with\n"
            "any of them it fits and prints only, leaving the cube unchanged (add --write to\n"
            "store the fits as well). Failed analyses count as not exceeding, as in /counts.\n\n"
            "  --case I      print the fits of case I (0-based)\n"
            "  --where LIST  print the cases matching every KEY=VALUE (keys: mass C K h1 h0\n"
            "                mu0 r vd law grid; as in 'isosweep show')\n"
            "  --measure M   print only measure M (%s); all are fitted\n"
            "  --table       print the fits as a table (all cases without --case/--where)\n"
            "  --json        print the fits as JSON (NaN as null) instead\n"
            "  --threads N   OpenMP threads for the fits (default: OMP_NUM_THREADS or all)\n"
            "  --no-write    fit and print the summary, but leave the cube unchanged\n"
            "  --write       write /fragility also when printing fits\n"
            "  --ci-level P  two-sided level of the confidence intervals of theta and beta\n"
            "                (default 0.90): a bootstrap over records when the cube kept its\n"
            "                peaks, else a parametric bootstrap of the IDA; stored as\n"
            "                /fragility/theta_lo, theta_hi, beta_lo, beta_hi\n"
            "  --replicates B  bootstrap replicates (default 200); --seed S (default 1)\n"
            "  --no-ci       fit only, no intervals\n\n"
            "Flags (/fragility/flag bits; 0 = a regular fit):\n",
            bar, comma);
    for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
        fprintf(fp, "  %3u %-12s %s\n", 1u << b, isw_frag_flag_key(1u << b),
                isw_frag_flag_text(1u << b));
    fprintf(fp, "\nWithout --table/--json a summary is printed: fits, time, fits per second and\n"
                "how many fits carry each flag.\n");
}

typedef struct frag_args {
    long case_i, threads;
    const char *where;
    isw_where wh[ISW_WHERE_MAX];
    int nwh;
    int meas, table, json, nowrite, write;
    isw_cli_ci cis; /* the intervals' options and, once computed, the intervals */
} frag_args;

/* The options into *a; -1 to go on, else the exit code. */
static int parse_opts(int argc, char **argv, frag_args *a)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"case", required_argument, NULL, 'c'},
                                         {"where", required_argument, NULL, 'w'},
                                         {"measure", required_argument, NULL, 'm'},
                                         {"table", no_argument, NULL, 't'},
                                         {"json", no_argument, NULL, 'j'},
                                         {"threads", required_argument, NULL, 'T'},
                                         {"no-write", no_argument, NULL, 'n'},
                                         {"write", no_argument, NULL, 'W'},
                                         ISW_CLI_FRAG_CI_OPTIONS,
                                         {NULL, 0, NULL, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'c':
            if (isw_cli_long(CMD, "case", optarg, &a->case_i) != 0) return ISW_EXIT_USAGE;
            if (a->case_i < 0) {
                isw_cli_error(CMD, "--case %ld: must be >= 0", a->case_i);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'w':
            a->where = optarg;
            break;
        case 'm':
            a->meas = isw_measure_parse(optarg);
            if (a->meas < 0) {
                char keys[128];
                isw_cli_error(CMD, "--measure '%s': not one of %s", optarg,
                              isw_measure_keys(", ", keys, sizeof keys));
                return ISW_EXIT_USAGE;
            }
            break;
        case 't':
            a->table = 1;
            break;
        case 'j':
            a->json = 1;
            break;
        case 'T':
            if (isw_cli_long(CMD, "threads", optarg, &a->threads) != 0) return ISW_EXIT_USAGE;
            if (a->threads < 1 || a->threads > 4096) {
                isw_cli_error(CMD, "--threads %ld: must be 1..4096", a->threads);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'n':
            a->nowrite = 1;
            break;
        case 'W':
            a->write = 1;
            break;
        case 'L': /* the ISW_CLI_FRAG_CI_OPTIONS */
        case 'B':
        case 'S':
        case 'N':
            if (isw_cli_frag_ci_option(c, optarg, &a->cis.o) != 0) return ISW_EXIT_USAGE;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    return -1;
}

/* The options, checked together; -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, frag_args *a)
{
    int rc = parse_opts(argc, argv, a);
    if (rc >= 0) return rc;
    if (isw_cli_one_cube(CMD, optind, argc) != ISW_EXIT_OK) return ISW_EXIT_USAGE;
    if (a->case_i >= 0 && a->where) {
        isw_cli_error(CMD, "--case and --where exclude each other");
        return ISW_EXIT_USAGE;
    }
    if (a->table && a->json) {
        isw_cli_error(CMD, "--table and --json exclude each other");
        return ISW_EXIT_USAGE;
    }
    if (a->write && a->nowrite) {
        isw_cli_error(CMD, "--write and --no-write exclude each other");
        return ISW_EXIT_USAGE;
    }
    if (a->where && isw_where_parse(CMD, a->where, a->wh, &a->nwh) != 0) return ISW_EXIT_USAGE;
    if ((a->case_i >= 0 || a->where) && !a->table && !a->json)
        a->table = 1; /* a selection is a request to see those fits */
    if ((a->table || a->json) && !a->write)
        a->nowrite = 1; /* printing is reading: the cube is written only when asked */
    return -1;
}

/* The summary: stdout when it is what was asked for, stderr beside a table or JSON. */
static void print_summary(const frag_args *a, const char *path, const isw_cube *cu,
                          const isw_frag *fits, double secs, int nthreads)
{
    FILE *sfp = a->table || a->json ? stderr : stdout;
    isw_fragility_tally t;
    isw_fragility_tally_of(fits, cu->ncases * ISW_FRAG_PER_CASE, &t);
    fprintf(sfp,
            "%s: %zu fits (%zu cases x %d measures x %d DS, %zu levels, %zu records) in "
            "%.3f s on %d threads: %.0f fits/s%s\n",
            path, t.nfits, cu->ncases, ISW_NMEASURES, ISW_NDS, cu->nlevels, cu->nrecords, secs,
            nthreads, secs > 0 ? (double)t.nfits / secs : 0.0,
            !a->nowrite           ? "; wrote /fragility"
            : a->table || a->json ? " (not written: printing only; --write stores them)"
                                  : " (not written: --no-write)");
    fprintf(sfp, "  %zu optimised (mean %.1f iterations); regular %zu", t.optimised,
            t.optimised ? (double)t.iterations / (double)t.optimised : 0.0, t.regular);
    for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
        if (t.flagged[b]) fprintf(sfp, ", %s %zu", isw_frag_flag_key(1u << b), t.flagged[b]);
    fprintf(sfp, "\n");
    isw_cli_frag_ci_summary(sfp, &a->cis);
}

/* The selected cases' fits as a table or JSON; the exit code. */
static int print_fits(const frag_args *a, const isw_cube *cu, const isw_frag *fits)
{
    size_t shown = 0;
    if (a->table)
        isw_cli_frag_table_header();
    else
        printf("[");
    for (size_t i = 0; i < cu->ncases; i++) {
        if (a->case_i >= 0 && i != (size_t)a->case_i) continue;
        if (a->where &&
            !isw_where_match(&cu->cases[i], cu->case_grid ? cu->case_grid[i] : NULL, a->wh, a->nwh))
            continue;
        if (a->json)
            isw_cli_frag_json_case(cu, fits, a->cis.ci, i, a->meas, shown == 0);
        else
            isw_cli_frag_rows(fits, a->cis.ci, i, a->meas);
        shown++;
    }
    if (a->json) printf("%s]\n", shown ? "\n" : "");
    if (shown == 0 && a->where) {
        isw_cli_error(CMD, "no case matches --where '%s'", a->where);
        return ISW_EXIT_FAIL;
    }
    return ISW_EXIT_OK;
}

/* /fragility: the fits, and their intervals when computed. */
static isw_status write_fits(const char *path, const isw_cube *cu, const isw_frag *fits,
                             const isw_cli_ci *cis, isw_err *err)
{
    isw_status st =
        isw_cube_write_fragility(path, cu->ncases, fits, cu->nrecords, cu->nlevels, err);
    if (st == ISW_OK && cis->ci)
        st = isw_cube_write_fragility_ci(path, cu->ncases, cis->ci, cis->method, &cis->o, err);
    return st;
}

/* Fit, compute the intervals, write when asked, print; the exit code. */
static int fit_and_print(frag_args *a, const char *path, const isw_cube *cu)
{
    if (a->case_i >= 0 && (size_t)a->case_i >= cu->ncases) {
        isw_cli_error(CMD, "--case %ld: the cube has cases 0..%zu", a->case_i, cu->ncases - 1);
        return ISW_EXIT_USAGE;
    }
    isw_frag *fits = isw_calloc(cu->ncases * ISW_FRAG_PER_CASE, sizeof *fits);
    if (!fits) {
        isw_cli_error(CMD, "out of memory for %zu fits", cu->ncases * ISW_FRAG_PER_CASE);
        return ISW_EXIT_FAIL;
    }
    isw_err err = {0};
    int nthreads = 0, rc = ISW_EXIT_OK;
    double secs = 0;
    isw_status st = isw_fragility_fit_cube(cu, (int)a->threads, fits, &nthreads, &secs, &err);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s: %s", path, err.msg);
        rc = isw_cli_exit_for(st);
    } else if ((rc = isw_cli_frag_ci(path, cu, fits, a->nowrite, a->case_i, a->where ? a->wh : NULL,
                                     a->nwh, nthreads, &a->cis)) != ISW_EXIT_OK) {
        /* reported */
    } else if (!a->nowrite && (st = write_fits(path, cu, fits, &a->cis, &err)) != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        rc = isw_cli_exit_for(st);
    } else {
        print_summary(a, path, cu, fits, secs, nthreads);
        if (a->table || a->json) rc = print_fits(a, cu, fits);
    }
    isw_free(fits);
    return rc;
}

int isw_cmd_fragility(int argc, char **argv)
{
    frag_args a = {.case_i = -1, .meas = -1, .cis = ISW_CLI_CI_INIT};
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    const char *path = argv[optind];
    isw_cube *cu = NULL;
    if ((rc = isw_cli_cube_open(CMD, path, 1, &cu)) != ISW_EXIT_OK) return rc;
    rc = fit_and_print(&a, path, cu);
    isw_free(a.cis.ci);
    isw_cube_free(cu);
    return rc;
}
