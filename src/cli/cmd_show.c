/* cmd_show.c - `isosweep show CUBE.h5`: what a fragility cube holds, and the exceedance table
 * P(DS1..DS4) per response measure for chosen cases at one level (the paper's Figures 4-12). */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "cli_cube.h"
#include "cli_select.h"
#include "isosweep/cube.h"
#include "isosweep/cube_frag.h"

#define CMD "show"

static void help(FILE *fp)
{
    char keys[256];
    fprintf(fp,
            "usage: isosweep show CUBE.h5 [--case I | --where 'K=100,C=0,...'] [--pga G]\n"
            "                     [--max N]\n\n"
            "Prints what the cube holds (cases, records, levels, run) and, for the chosen\n"
            "cases, the probability that each response exceeds DS1..DS4 at one level:\n"
            "records exceeding / records (failed analyses exceed nothing). When the cube has\n"
            "fitted curves (/fragility, from 'isosweep fragility'), their flags are counted\n"
            "and a chosen case's fitted medians out of DS order (flag crossing) are named.\n\n"
            "  --case I      case index (0-based, the cube's case axis)\n"
            "  --where LIST  cases whose parameters match every KEY=VALUE of the list; keys:\n"
            "                %s\n"
            "  --pga G       level (target PGA, g): the nearest level of the cube (default\n"
            "                0.8, or the highest level when 0.8 is beyond it)\n"
            "  --max N       print at most N matching cases (20)\n"
            "  --curves      for each chosen case, P(DS1..DS4) at every level instead (the\n"
            "                fragility points of the paper's Figures 4-12)\n",
            isw_where_keys(1, keys, sizeof keys));
}

static void print_case(const isw_cube *cu, size_t c, size_t l)
{
    const isw_iso *p = &cu->cases[c];
    printf("\ncase %zu%s%s: m %g t, K %g kN/m, C %g kN s/m, h1 %g m, h0 %g m, ", c,
           cu->case_grid ? " grid " : "", cu->case_grid ? cu->case_grid[c] : "", p->mass_t,
           p->k_kn_m, p->c_kns_m, p->h1_m, p->h0_m);
    if (isw_law_uses_mu0(p->law)) printf("mu0 %g, ", p->mu0);
    printf("%s %g 1/m, law %s (%s)\n", isw_law_param(p->law), isw_law_param_value(p),
           isw_law_key(p->law), isw_law_name(p->law));
    size_t nl = cu->nlevels;
    uint32_t failed = cu->failed[c * nl + l], unsettled = cu->unsettled[c * nl + l];
    printf("  %s %.4g g, %zu records (failed %u, unsettled %u)\n", isw_cube_level_name(cu),
           cu->levels_g[l], cu->nrecords, failed, unsettled);
    printf("  %-22s", "P(exceed)");
    for (int k = 0; k < ISW_NDS; k++)
        printf(" %8s", isw_ds_name(k));
    printf("\n");
    for (int m = 0; m < ISW_NMEASURES; m++) {
        printf("  %-22s", isw_measure_name(m));
        for (int k = 0; k < ISW_NDS; k++) {
            uint32_t n = cu->counts[isw_counts_index(nl, c, l, m, k)];
            printf(" %7.1f%%", 100.0 * (double)n / (double)cu->nrecords);
        }
        printf("\n");
    }
    printf("  thresholds (exceeded when greater):");
    for (int m = 0; m < ISW_NMEASURES; m++) {
        printf("%s %s ", m ? ";" : "", isw_measure_name(m));
        for (int k = 0; k < ISW_NDS; k++)
            printf("%s%g", k ? "/" : "", cu->ds[m][k]);
        printf(" %s", isw_measure_unit(m));
    }
    printf("\n");
}

/* The fits of case c whose fitted medians are out of damage-state order (flag crossing). */
static void print_crossing(const isw_frag *fits, size_t c)
{
    for (int m = 0; m < ISW_NMEASURES; m++) {
        const isw_frag *f = &fits[c * ISW_FRAG_PER_CASE + (size_t)m * ISW_NDS];
        int any = 0;
        for (int k = 0; k < ISW_NDS; k++)
            any |= (f[k].flags & ISW_FRAG_CROSSING) != 0;
        if (!any) continue;
        printf("  fitted %s medians out of DS order (flag crossing): theta", isw_measure_name(m));
        for (int k = 0; k < ISW_NDS; k++)
            printf(" DS%d %.4g g%s", k + 1, f[k].theta_g, k < ISW_NDS - 1 ? "," : "\n");
    }
}

/* P(exceed DS1..DS4) at every level, one block per measure. */
static void print_curves(const isw_cube *cu, size_t c)
{
    size_t nl = cu->nlevels;
    printf("  %-10s", strcmp(isw_cube_level_name(cu), "PGA") ? "Sa(T1) (g)" : "PGA (g)");
    for (int m = 0; m < ISW_NMEASURES; m++) {
        printf(" | %-12s", isw_measure_name(m));
        for (int k = 0; k < ISW_NDS; k++)
            printf("  %s", isw_ds_name(k));
    }
    printf(" | failed\n");
    for (size_t l = 0; l < nl; l++) {
        printf("  %-10.4g", cu->levels_g[l]);
        for (int m = 0; m < ISW_NMEASURES; m++) {
            printf(" | %-12s", "");
            for (int k = 0; k < ISW_NDS; k++)
                printf(" %4.0f", 100.0 * (double)cu->counts[isw_counts_index(nl, c, l, m, k)] /
                                     (double)cu->nrecords);
        }
        printf(" | %u\n", cu->failed[c * nl + l]);
    }
    printf("  (percent of %zu records)\n", cu->nrecords);
}

/* The command line of `show`: the selection (--case or --where), the level and the limits. */
typedef struct show_opts {
    long case_i, maxn;
    const char *where;
    double pga;
    int curves;
} show_opts;

/* Parse the options into s (argv[optind] is then the cube). Returns -1 to go on, or the exit
 * status to return at once (after --help, or on a usage error, with the message printed). */
static int parse_opts(int argc, char **argv, show_opts *s)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"case", required_argument, NULL, 'c'},
                                         {"where", required_argument, NULL, 'w'},
                                         {"pga", required_argument, NULL, 'p'},
                                         {"max", required_argument, NULL, 'm'},
                                         {"curves", no_argument, NULL, 'C'},
                                         {NULL, 0, NULL, 0}};
    *s = (show_opts){-1, 20, NULL, NAN, 0};
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'c':
            if (isw_cli_long(CMD, "case", optarg, &s->case_i) != 0) return ISW_EXIT_USAGE;
            break;
        case 'w':
            s->where = optarg;
            break;
        case 'p':
            if (isw_cli_double(CMD, "pga", optarg, &s->pga) != 0) return ISW_EXIT_USAGE;
            break;
        case 'm':
            if (isw_cli_long(CMD, "max", optarg, &s->maxn) != 0) return ISW_EXIT_USAGE;
            break;
        case 'C':
            s->curves = 1;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (isw_cli_one_cube(CMD, optind, argc) != ISW_EXIT_OK) return ISW_EXIT_USAGE;
    if (s->case_i >= 0 && s->where) {
        isw_cli_error(CMD, "--case and --where exclude each other");
        return ISW_EXIT_USAGE;
    }
    return -1;
}

/* What the cube at path holds: provenance, the axes, the records, the run, the failures. */
static void print_summary(const char *path, const isw_cube *cu)
{
    size_t nl = cu->nlevels, nc = cu->ncases;
    uint64_t failed = 0, unsettled = 0;
    for (size_t i = 0; i < nc * nl; i++) {
        failed += cu->failed[i];
        unsettled += cu->unsettled[i];
    }
    printf("%s: %s cube, isosweep %s (%s), job hash %s\n", path,
           cu->complete ? "complete" : "INCOMPLETE", cu->version, cu->git_rev, cu->job_hash);
    printf("  %zu cases x %zu records x %zu levels (%.4g .. %.4g g) = %zu analyses; peaks %s\n", nc,
           cu->nrecords, nl, cu->levels_g[0], cu->levels_g[nl - 1], nc * cu->nrecords * nl,
           cu->has_peaks ? "kept" : "not kept");
    printf("  records:");
    for (size_t r = 0; r < cu->nrecords && r < 8; r++)
        printf(" %s", cu->record_name[r]);
    printf("%s\n", cu->nrecords > 8 ? " ..." : "");
    printf("  run %s .. %s, %ld ranks x %ld threads, %.1f s wall, %s, method %s\n", cu->start_time,
           cu->end_time, cu->ranks, cu->threads, cu->wall_s, cu->topology, cu->method);
    printf("  failed analyses %llu, unsettled %llu\n", (unsigned long long)failed,
           (unsigned long long)unsettled);
}

/* How many of the nc cases' stored fits are regular, and how many carry each flag. */
static void print_fit_flags(const isw_frag *fits, size_t nc)
{
    size_t tally[ISW_FRAG_NFLAGS] = {0}, regular = 0;
    for (size_t i = 0; i < nc * ISW_FRAG_PER_CASE; i++) {
        regular += fits[i].flags == 0;
        for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
            tally[b] += (fits[i].flags >> b) & 1u;
    }
    printf("  fragility fits: regular %zu", regular);
    for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
        if (tally[b]) printf(", %s %zu", isw_frag_flag_key(1u << b), tally[b]);
    printf("\n");
}

/* The level nearest to pga (NaN: 0.8 g, or the highest level below it), with a note on stderr
 * when the cube has no level at pga itself. */
static size_t pick_level(const isw_cube *cu, double pga)
{
    size_t nl = cu->nlevels;
    if (isnan(pga)) pga = 0.8 <= cu->levels_g[nl - 1] ? 0.8 : cu->levels_g[nl - 1];
    size_t l = 0;
    for (size_t i = 1; i < nl; i++)
        if (fabs(cu->levels_g[i] - pga) < fabs(cu->levels_g[l] - pga)) l = i;
    if (fabs(cu->levels_g[l] - pga) > 1e-9 * fmax(1.0, pga))
        fprintf(stderr, "isosweep: %s: no level at %g g: showing the nearest, %g g\n", CMD, pga,
                cu->levels_g[l]);
    return l;
}

/* Everything shown for one chosen case c at level l; fits is NULL when the cube has none. */
static void show_case(const isw_cube *cu, const isw_frag *fits, size_t c, size_t l, int curves)
{
    print_case(cu, c, l);
    if (fits) print_crossing(fits, c);
    if (curves) print_curves(cu, c);
}

/* The cases matching the --where conditions, at most s->maxn of them; the exit status. */
static int show_matching(const isw_cube *cu, const isw_frag *fits, const show_opts *s,
                         const isw_where *cs, int ncond, size_t l)
{
    long shown = 0, found = 0;
    for (size_t i = 0; i < cu->ncases; i++)
        if (isw_where_match(&cu->cases[i], cu->case_grid ? cu->case_grid[i] : NULL, cs, ncond)) {
            found++;
            if (shown < s->maxn) {
                show_case(cu, fits, i, l, s->curves);
                shown++;
            }
        }
    if (found == 0) {
        isw_cli_error(CMD, "no case matches --where '%s'", s->where);
        return ISW_EXIT_FAIL;
    }
    if (found > shown) printf("\n(%ld more matching cases not shown; --max N)\n", found - shown);
    return ISW_EXIT_OK;
}

int isw_cmd_show(int argc, char **argv)
{
    show_opts s;
    int prc = parse_opts(argc, argv, &s);
    if (prc >= 0) return prc;
    isw_where cs[ISW_WHERE_MAX];
    int ncond = 0;
    if (s.where && isw_where_parse(CMD, s.where, cs, &ncond) != 0) return ISW_EXIT_USAGE;
    const char *path = argv[optind];
    isw_cube *cu = NULL;
    int orc = isw_cli_cube_open(CMD, path, 0, &cu);
    if (orc != ISW_EXIT_OK) return orc;
    size_t nc = cu->ncases;
    print_summary(path, cu);
    /* The stored fits (isosweep fragility), when there are any: their flags. */
    isw_frag *fits = isw_alloc(nc * ISW_FRAG_PER_CASE * sizeof *fits);
    int have_frag = 0;
    isw_err ferr = {0};
    if (fits && isw_cube_read_fragility(path, nc, fits, &have_frag, &ferr) == ISW_OK && have_frag)
        print_fit_flags(fits, nc);
    else
        have_frag = 0;
    const isw_frag *shown_fits = have_frag ? fits : NULL;

    int rc = ISW_EXIT_OK;
    if (s.case_i >= 0 || s.where) {
        size_t l = pick_level(cu, s.pga);
        if (s.where) {
            rc = show_matching(cu, shown_fits, &s, cs, ncond, l);
        } else if ((size_t)s.case_i >= nc) {
            isw_cli_error(CMD, "--case %ld: the cube has cases 0..%zu", s.case_i, nc - 1);
            rc = ISW_EXIT_USAGE;
        } else {
            show_case(cu, shown_fits, (size_t)s.case_i, l, s.curves);
        }
    }
    isw_free(fits);
    isw_cube_free(cu);
    return rc;
}
