/* cmd_records_spectrum.c - `isosweep records spectrum`: the response spectra of records as CSV
 * or JSON (the work is records.h's). */
#include <getopt.h>
#include <string.h>

#include "cli.h"
#include "cli_target.h"
#include "isosweep/records.h"
#include "isosweep/spectrum.h"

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

typedef struct spectrum_args {
    const char **srcs; /* [argc] the record specs */
    size_t nsrc;
    const char *periods;
    isw_psa_opts po;
    int json;
} spectrum_args;

/* Parse the command line into a; ISW_EXIT_OK to go on, -1 after --help, or the exit code. */
static int parse_args(const char *cmd, int argc, char **argv, spectrum_args *a)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"record", required_argument, NULL, 'r'},
                                         {"periods", required_argument, NULL, 'p'},
                                         {"damping", required_argument, NULL, 'd'},
                                         {"peak", required_argument, NULL, 'k'},
                                         {"json", no_argument, NULL, 'j'},
                                         {NULL, 0, NULL, 0}};
    int c;
    optind = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (c == 'h') {
            spectrum_help(stdout);
            return -1;
        } else if (c == 'r') {
            a->srcs[a->nsrc++] = optarg;
        } else if (c == 'p') {
            a->periods = optarg;
        } else if (c == 'd') {
            if (isw_cli_double(cmd, "damping", optarg, &a->po.zeta) != 0) return ISW_EXIT_USAGE;
        } else if (c == 'k') {
            if (isw_cli_peak(cmd, optarg, &a->po.peak) != 0) return ISW_EXIT_USAGE;
        } else if (c == 'j') {
            a->json = 1;
        } else {
            spectrum_help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    for (int i = optind; i < argc; i++)
        a->srcs[a->nsrc++] = argv[i];
    if (a->nsrc == 0) {
        isw_cli_error(cmd, "no record given (--record FILE)");
        return ISW_EXIT_USAGE;
    }
    if (!(a->po.zeta >= 0.0 && a->po.zeta < 1.0)) {
        isw_cli_error(cmd, "--damping %g: must be in [0, 1)", a->po.zeta);
        return ISW_EXIT_USAGE;
    }
    return ISW_EXIT_OK;
}

static void print_json(const spectrum_args *a, const double *periods, size_t np,
                       const isw_records_spectra *s)
{
    printf("{\"periods\": ");
    isw_cli_json_array(stdout, periods, np);
    printf(", \"damping\": %g, \"peak\": \"%s\"", a->po.zeta, isw_peak_mode_name(a->po.peak));
    if (s->nrec == 1) {
        printf(", \"name\": ");
        isw_json_string(stdout, s->recs[0]->name);
        printf(", \"psa_g\": ");
        isw_cli_json_array(stdout, s->psa_g, np);
    } else {
        printf(", \"names\": [");
        for (size_t i = 0; i < s->nrec; i++) {
            printf("%s", i ? ", " : "");
            isw_json_string(stdout, s->recs[i]->name);
        }
        printf("], \"psa_g\": [");
        for (size_t i = 0; i < s->nrec; i++) {
            printf("%s", i ? ", " : "");
            isw_cli_json_array(stdout, s->psa_g + i * np, np);
        }
        printf("]");
    }
    printf("}\n");
}

static void print_csv(const double *periods, size_t np, const isw_records_spectra *s)
{
    printf("period_s");
    for (size_t i = 0; i < s->nrec; i++)
        printf(",%s", s->recs[i]->name);
    printf("\n");
    for (size_t j = 0; j < np; j++) {
        printf("%.9g", periods[j]);
        for (size_t i = 0; i < s->nrec; i++)
            printf(",%.9g", s->psa_g[i * np + j]);
        printf("\n");
    }
}

int isw_cmd_records_spectrum(int argc, char **argv)
{
    const char *cmd = "records spectrum";
    spectrum_args a = {.periods = "0.05:10:120log", .po = isw_psa_opts_default()};
    isw_records_spectra s = {0};
    isw_err err = {0};
    double *periods = NULL;
    size_t np = 0;
    if (!(a.srcs = isw_calloc((size_t)argc + 1, sizeof *a.srcs))) {
        isw_cli_error(cmd, "out of memory");
        return ISW_EXIT_FAIL;
    }
    int rc = parse_args(cmd, argc, argv, &a);
    if (rc == ISW_EXIT_OK && isw_periods_parse(a.periods, &periods, &np, &err) != ISW_OK) {
        isw_cli_error(cmd, "--periods: %s", err.msg);
        rc = ISW_EXIT_USAGE;
    }
    if (rc == ISW_EXIT_OK) {
        isw_status st = isw_records_spectra_compute(a.srcs, a.nsrc, periods, np, &a.po, &s, &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            rc = isw_cli_exit_for(st);
        } else if (a.json) {
            print_json(&a, periods, np, &s);
        } else {
            print_csv(periods, np, &s);
        }
    }
    isw_free(a.srcs);
    isw_free(periods);
    isw_records_spectra_free(&s);
    return rc < 0 ? ISW_EXIT_OK : rc;
}
