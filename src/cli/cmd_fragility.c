/* cmd_fragility.c - `isosweep fragility CUBE.h5`: a lognormal fragility curve fitted by
 * binomial maximum likelihood (frag.h) to every case x measure x damage state of a complete
 * cube, written into the cube as /fragility (cube_frag.h) and printed for chosen cases.
 * The fits are independent: an OpenMP loop over cases. */
#include <getopt.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "cli_cube.h"
#include "cli_frag_ci.h"
#include "cli_select.h"
#include "isosweep/cube.h"
#include "isosweep/cube_frag.h"
#include "isosweep/frag.h"

#define CMD "fragility"

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep fragility CUBE.h5 [--case I | --where 'K=100,C=0,...']\n"
            "                          [--measure acc|disp|resid] [--table] [--json]\n"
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
            "  --measure M   print only measure M (acc, disp, resid); all are fitted\n"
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
            "Flags (/fragility/flag bits; 0 = a regular fit):\n");
    for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
        fprintf(fp, "  %3u %-12s %s\n", 1u << b, isw_frag_flag_key(1u << b),
                isw_frag_flag_text(1u << b));
    fprintf(fp, "\nWithout --table/--json a summary is printed: fits, time, fits per second and\n"
                "how many fits carry each flag.\n");
}

/* Fit every (case, measure, DS) of the cube into fits[case * ISW_FRAG_PER_CASE + m * ISW_NDS + k],
 * and flag the medians out of DS order (isw_frag_flag_crossing). Levels <= 0 (a job may include PGA
 * 0) carry no information and are skipped. */
static isw_status fit_all(const isw_cube *cu, isw_frag *fits, int threads, isw_err *err)
{
    size_t nl = cu->nlevels, l0 = 0;
    while (l0 < nl && !(cu->levels_g[l0] > 0))
        l0++;
    const size_t stride = ISW_NMEASURES * ISW_NDS;
    long nc = (long)cu->ncases, bad = -1;
    isw_status st = ISW_OK;
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads) if (threads != 1)
    for (long c = 0; c < nc; c++) {
        for (int j = 0; j < (int)stride; j++) {
            const uint32_t *k =
                cu->counts + isw_counts_index(nl, (size_t)c, l0, j / ISW_NDS, j % ISW_NDS);
            isw_err e = {0};
            isw_status s =
                isw_frag_fit(cu->levels_g + l0, k, stride, nl - l0, (uint32_t)cu->nrecords,
                             &fits[(size_t)c * stride + (size_t)j], &e);
            if (j % ISW_NDS == ISW_NDS - 1) /* a measure's four fits are done */
                isw_frag_flag_crossing(&fits[(size_t)c * stride + (size_t)(j + 1 - ISW_NDS)],
                                       ISW_NDS);
            if (s != ISW_OK) {
#pragma omp critical(isw_frag_err)
                if (bad < 0 || c < bad) {
                    bad = c;
                    st = isw_err_set(err, s, "case %ld, %s DS%d: %s", c,
                                     isw_measure_name(j / ISW_NDS), j % ISW_NDS + 1, e.msg);
                }
            }
        }
    }
    return st;
}

static void print_num(double v)
{
    if (isfinite(v))
        printf("%.6g", v);
    else
        printf("null");
}

static void print_json_case(const isw_cube *cu, const isw_frag *fits, const isw_frag_ci *ci,
                            size_t c, int meas, int first)
{
    const isw_iso *p = &cu->cases[c];
    printf("%s\n  {\"case\": %zu, \"K\": %g, \"C\": %g, \"h1\": %g, \"h0\": %g, \"mu0\": %g, "
           "\"r\": %g, \"vd\": %g, \"law\": \"%s\", \"mass\": %g",
           first ? "" : ",", c, p->k_kn_m, p->c_kns_m, p->h1_m, p->h0_m, p->mu0, p->r_per_m,
           p->vd_per_m, isw_law_key(p->law), p->mass_t);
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
            if (ci)
                isw_cli_frag_json_ci(&ci[c * ISW_FRAG_PER_CASE + (size_t)m * ISW_NDS + (size_t)k]);
            printf(", \"flag\": %u, \"flags\": ", f->flags);
            isw_cli_json_string(stdout, fl);
            printf("}");
        }
        printf("]");
    }
    printf("}");
}

static void print_table_header(void)
{
    printf("%6s %-13s %-3s %10s %8s %11s %-21s %-17s %s\n", "case", "measure", "DS", "theta_g",
           "beta", "loglik", " theta_lo..theta_hi", " beta_lo..beta_hi", "flags");
}

int isw_cmd_fragility(int argc, char **argv)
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
    isw_cli_ci cis = ISW_CLI_CI_INIT;
    long case_i = -1, threads = 0;
    const char *where = NULL;
    int meas = -1, table = 0, json = 0, nowrite = 0, write = 0, c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'c':
            if (isw_cli_long(CMD, "case", optarg, &case_i) != 0) return ISW_EXIT_USAGE;
            if (case_i < 0) {
                isw_cli_error(CMD, "--case %ld: must be >= 0", case_i);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'w':
            where = optarg;
            break;
        case 'm':
            meas = isw_measure_parse(optarg);
            if (meas < 0) {
                char keys[128];
                isw_cli_error(CMD, "--measure '%s': not one of %s", optarg,
                              isw_measure_keys(", ", keys, sizeof keys));
                return ISW_EXIT_USAGE;
            }
            break;
        case 't':
            table = 1;
            break;
        case 'j':
            json = 1;
            break;
        case 'T':
            if (isw_cli_long(CMD, "threads", optarg, &threads) != 0) return ISW_EXIT_USAGE;
            if (threads < 1 || threads > 4096) {
                isw_cli_error(CMD, "--threads %ld: must be 1..4096", threads);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'n':
            nowrite = 1;
            break;
        case 'W':
            write = 1;
            break;
        case 'L': /* the ISW_CLI_FRAG_CI_OPTIONS */
        case 'B':
        case 'S':
        case 'N':
            if (isw_cli_frag_ci_option(c, optarg, &cis.o) != 0) return ISW_EXIT_USAGE;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (isw_cli_one_cube(CMD, optind, argc) != ISW_EXIT_OK) return ISW_EXIT_USAGE;
    if (case_i >= 0 && where) {
        isw_cli_error(CMD, "--case and --where exclude each other");
        return ISW_EXIT_USAGE;
    }
    if (table && json) {
        isw_cli_error(CMD, "--table and --json exclude each other");
        return ISW_EXIT_USAGE;
    }
    if (write && nowrite) {
        isw_cli_error(CMD, "--write and --no-write exclude each other");
        return ISW_EXIT_USAGE;
    }
    isw_where wh[ISW_WHERE_MAX];
    int nwh = 0;
    if (where && isw_where_parse(CMD, where, wh, &nwh) != 0) return ISW_EXIT_USAGE;
    if ((case_i >= 0 || where) && !table && !json)
        table = 1; /* a selection is a request to see those fits */
    if ((table || json) && !write)
        nowrite = 1; /* printing is reading: the cube is written only when asked */
    const char *path = argv[optind];

    isw_cube *cu = NULL;
    isw_frag *fits = NULL;
    isw_err err = {0};
    int rc = ISW_EXIT_OK;
    isw_status st;
    if ((rc = isw_cli_cube_open(CMD, path, 1, &cu)) != ISW_EXIT_OK) return rc;
    if (case_i >= 0 && (size_t)case_i >= cu->ncases) {
        isw_cli_error(CMD, "--case %ld: the cube has cases 0..%zu", case_i, cu->ncases - 1);
        rc = ISW_EXIT_USAGE;
        goto out;
    }
    fits = isw_calloc(cu->ncases * ISW_FRAG_PER_CASE, sizeof *fits);
    if (!fits) {
        isw_cli_error(CMD, "out of memory for %zu fits", cu->ncases * ISW_FRAG_PER_CASE);
        rc = ISW_EXIT_FAIL;
        goto out;
    }
    int nthreads = threads > 0 ? (int)threads : omp_get_max_threads();
    double t0 = isw_now_s();
    st = fit_all(cu, fits, nthreads, &err);
    double secs = isw_now_s() - t0;
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s: %s", path, err.msg);
        rc = isw_cli_exit_for(st);
        goto out;
    }
    size_t nfits = cu->ncases * ISW_FRAG_PER_CASE;
    rc = isw_cli_frag_ci(path, cu, fits, nowrite, case_i, where ? wh : NULL, nwh, nthreads, &cis);
    if (rc != ISW_EXIT_OK) goto out;
    if (!nowrite) {
        st = isw_cube_write_fragility(path, cu->ncases, fits, cu->nrecords, cu->nlevels, &err);
        if (st == ISW_OK && cis.ci)
            st = isw_cube_write_fragility_ci(path, cu->ncases, cis.ci, cis.method, &cis.o, &err);
        if (st != ISW_OK) {
            isw_cli_error(CMD, "%s", err.msg);
            rc = isw_cli_exit_for(st);
            goto out;
        }
    }

    /* The summary: stdout when it is what was asked for, stderr beside a table or JSON. */
    FILE *sfp = table || json ? stderr : stdout;
    size_t tally[ISW_FRAG_NFLAGS] = {0}, regular = 0, iters = 0, optimised = 0;
    for (size_t i = 0; i < nfits; i++) {
        regular += fits[i].flags == 0;
        iters += (size_t)fits[i].iterations;
        optimised += fits[i].iterations > 0;
        for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
            tally[b] += (fits[i].flags >> b) & 1u;
    }
    fprintf(sfp,
            "%s: %zu fits (%zu cases x %d measures x %d DS, %zu levels, %zu records) in "
            "%.3f s on %d threads: %.0f fits/s%s\n",
            path, nfits, cu->ncases, ISW_NMEASURES, ISW_NDS, cu->nlevels, cu->nrecords, secs,
            nthreads, secs > 0 ? (double)nfits / secs : 0.0,
            !nowrite        ? "; wrote /fragility"
            : table || json ? " (not written: printing only; --write stores them)"
                            : " (not written: --no-write)");
    fprintf(sfp, "  %zu optimised (mean %.1f iterations); regular %zu", optimised,
            optimised ? (double)iters / (double)optimised : 0.0, regular);
    for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
        if (tally[b]) fprintf(sfp, ", %s %zu", isw_frag_flag_key(1u << b), tally[b]);
    fprintf(sfp, "\n");
    isw_cli_frag_ci_summary(sfp, &cis);

    if (table || json) {
        size_t shown = 0;
        if (table)
            print_table_header();
        else
            printf("[");
        for (size_t i = 0; i < cu->ncases; i++) {
            if (case_i >= 0 && i != (size_t)case_i) continue;
            if (where &&
                !isw_where_match(&cu->cases[i], cu->case_grid ? cu->case_grid[i] : NULL, wh, nwh))
                continue;
            if (json) {
                print_json_case(cu, fits, cis.ci, i, meas, shown == 0);
            } else {
                for (int m = 0; m < ISW_NMEASURES; m++) {
                    if (meas >= 0 && m != meas) continue;
                    for (int k = 0; k < ISW_NDS; k++) {
                        size_t j = i * ISW_FRAG_PER_CASE + (size_t)m * ISW_NDS + (size_t)k;
                        isw_cli_frag_row(i, m, k, &fits[j], cis.ci ? &cis.ci[j] : NULL);
                    }
                }
            }
            shown++;
        }
        if (json) printf("%s]\n", shown ? "\n" : "");
        if (shown == 0 && where) {
            isw_cli_error(CMD, "no case matches --where '%s'", where);
            rc = ISW_EXIT_FAIL;
        }
    }
out:
    isw_free(fits);
    isw_free(cis.ci);
    isw_cube_free(cu);
    return rc;
}
