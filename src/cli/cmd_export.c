/* cmd_export.c - `isosweep export CUBE`: the cube's results as long CSV tables (export.h). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "cli_cube.h"
#include "isosweep/export.h"

#define CMD "export"

static void help(FILE *fp)
{
    fprintf(fp, "usage: isosweep export CUBE.h5 [--what counts|peaks|fits|ranking] [-o FILE|DIR]\n"
                "         [--preset museum|displacement] [--pga G]\n\n"
                "Writes the cube's results as long CSV tables, one row per item, with a header\n"
                "row whose column names carry their units (docs/export.md):\n"
                "  counts   case x level x measure x DS: the case's parameters, pga_g, the\n"
                "           threshold, count, nrecords, p_exceed, failed, unsettled\n"
                "  peaks    case x record x level: acc_m_s2, disp_m, resid_m (the cube must keep\n"
                "           peaks: the job's [output] peaks = yes)\n"
                "  fits     case x measure x DS: every field of /fragility (theta_g, beta, flag\n"
                "           and its meanings, ...; written by 'isosweep fragility')\n"
                "  ranking  one row per case: rank (empty: infeasible), objective, feasible and\n"
                "           the 12 probabilities, at one level from the counts\n\n"
                "  --what T      one table, into FILE (-o) or onto stdout\n"
                "  -o PATH       with --what: the file; without: a folder (created if missing)\n"
                "                receiving counts.csv, ranking.csv, and peaks.csv and fits.csv\n"
                "                when the cube has them\n"
                "  --preset P    ranking: the optimiser's preset (museum; see 'optimize --help')\n"
                "  --pga G       ranking: the cube level nearest G g (0.8)\n\n"
                "Exit status: 0 written; 1 bad cube, a table the cube lacks, or I/O; 2 usage.\n");
}

int isw_cmd_export(int argc, char **argv)
{
    static const struct option opts[] = {
        {"help", no_argument, NULL, 'h'},         {"what", required_argument, NULL, 'w'},
        {"output", required_argument, NULL, 'o'}, {"preset", required_argument, NULL, 'P'},
        {"pga", required_argument, NULL, 'p'},    {NULL, 0, NULL, 0}};
    isw_export_opts o = {-1, NULL, NULL, NAN};
    int c;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'w':
            if ((o.what = isw_export_parse(optarg)) < 0) {
                isw_cli_error(CMD, "--what: '%s' is not counts, peaks, fits or ranking", optarg);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'o':
            o.out = optarg;
            break;
        case 'P':
            o.preset = optarg;
            break;
        case 'p':
            if (isw_cli_double(CMD, "pga", optarg, &o.pga_g) != 0) return ISW_EXIT_USAGE;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (isw_cli_one_cube(CMD, optind, argc) != ISW_EXIT_OK) return ISW_EXIT_USAGE;
    if (o.what < 0 && !o.out) {
        isw_cli_error(CMD, "every table needs a folder: -o DIR (or one table: --what T)");
        return ISW_EXIT_USAGE;
    }
    isw_export_result res;
    isw_err err = {0};
    isw_status st = isw_export(argv[optind], &o, &res, &err);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return st == ISW_ERR_RANGE ? ISW_EXIT_FAIL : isw_cli_exit_for(st);
    }
    if (res.incomplete)
        isw_cli_error(CMD, "%s is not complete: its counts are partial", argv[optind]);
    for (int w = 0; w < ISW_EXPORT_NTABLES; w++) {
        if (!res.path[w][0]) continue;
        fprintf(stderr, "isosweep: export: %s: %zu rows -> %s", isw_export_name(w), res.rows[w],
                res.path[w][0] == '-' ? "stdout" : res.path[w]);
        if (w == ISW_EXPORT_RANKING) fprintf(stderr, " (at %g g)", res.pga_g);
        fputc('\n', stderr);
    }
    return ISW_EXIT_OK;
}
