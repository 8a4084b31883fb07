/* cmd_records_info.c - `isosweep records info`: npts, dt, duration, PGA, PGV, PGD, Arias
 * intensity and D5-95 of records (raw: no baseline correction), and with two records or more
 * the suite summary, as a table or JSON (the work is records.h's). */
#include <getopt.h>
#include <inttypes.h>
#include <stdio.h>

#include "cli.h"
#include "isosweep/records.h"
#include "isosweep/units.h"

static void info_help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep records info [--json] [--verbose] [--format F] [--dt S] [--unit U]\n"
            "                             [--max-pga G] [--g G] SPEC...\n\n"
            "Prints per record: npts, dt_s, duration_s, PGA (g), PGV (m/s), PGD (m), Arias\n"
            "intensity (m/s) = pi/(2g) * integral of a^2 dt, and significant duration D5-95 (s).\n"
            "Velocity and displacement are raw integrals of the record as given (piecewise\n"
            "linear, from rest): no baseline correction, no filtering.\n\n"
            "With two records or more, a suite summary follows: each record scaled by one\n"
            "factor to the GB 50011 site III group 1 spectrum at PGA 1 g (5 %% damping; log\n"
            "least squares over 0.1-6 s, as a job's default scaling), then the median and\n"
            "16-84 %% range over records of the scaled PGA, PGV/PGA, PGD/PGA (PGV and PGD\n"
            "after the exact baseline correction: a - c0 - c1 t making the end velocity and\n"
            "displacement zero), D5-95, Sd(T) = PSA/omega^2 at 1, 4, 6, 10, 15 s and\n"
            "Sd(T)/Sd(1 s), and the suite-mean log misfit to the target over 0.1-6 s.\n\n"
            "SPEC is a record file, LIB.h5 (all its records), LIB.h5:NAME, a folder of\n"
            "*.AT2/*.txt/*.dat records (other files, and text that is clearly not a record such\n"
            "as MetaData.txt, are skipped: --verbose lists them), @LIST (a file naming one of\n"
            "these per line), or synth:model=M,seed=S,count=N:I (a cube's source string of a "
            "synthetic\n"
            "record; docs/records.md). A record whose PGA as read is above 5 g is refused.\n\n"
            "  --json        one JSON object {\"records\": [...]} instead of the table\n"
            "  --format F    %s for text files (auto)\n"
            "  --dt S        time step of one-column (txt1) files, s\n" ISW_CLI_UNIT_HELP
            "  --verbose     list the files of a folder that are skipped, on stderr\n"
            "  --g G         standard gravity for PGV, PGD and Arias (and --unit), m/s^2 (%.2f)\n",
            isw_record_formats("|", 0).s, ISW_G_MPS2);
}

static void print_range(const char *label, const char *key, isw_gm_range r, int json, int *first)
{
    if (json) {
        printf("%s\"%s\": {\"median\": %.17g, \"p16\": %.17g, \"p84\": %.17g}", *first ? "" : ", ",
               key, r.med, r.p16, r.p84);
        *first = 0;
    } else {
        printf("  %-22s %9.4g  [%.4g - %.4g]\n", label, r.med, r.p16, r.p84);
    }
}

/* The suite summary (records.h) of every record given, scaled to the default target. */
static int print_summary(const char *cmd, isw_records_info *in, double g, int json)
{
    isw_err err = {0};
    isw_status st = isw_records_info_summarise(in, g, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "suite summary: %s", err.msg);
        return isw_cli_exit_for(st);
    }
    const isw_gm_summary *sm = &in->summary;
    int first = 1;
    char label[64], key[64];
    if (json) {
        printf(", \"suite\": {\"records\": %zu, \"target\": ", in->nrec);
        isw_json_string(stdout, in->target->name);
        printf(", \"scaling\": \"logls\", \"band_lo_s\": %.17g, \"band_hi_s\": %.17g, "
               "\"misfit_log\": %.17g",
               sm->band_lo_s, sm->band_hi_s, sm->misfit_log);
        first = 0;
    } else {
        printf("\nsuite: %zu records, each scaled to %s (log least squares over %g-%g s);\n"
               "median [16 - 84 %%] over records:\n",
               in->nrec, in->target->name, sm->band_lo_s, sm->band_hi_s);
    }
    print_range("PGA (g)", "pga_g", sm->pga_g, json, &first);
    print_range("PGV/PGA ((m/s)/g)", "pgv_pga_mps_per_g", sm->pgv_pga, json, &first);
    print_range("PGD/PGA (m/g)", "pgd_pga_m_per_g", sm->pgd_pga, json, &first);
    print_range("D5-95 (s)", "d5_95_s", sm->d5_95_s, json, &first);
    for (int k = 0; k < ISW_GM_NSD; k++) {
        double t = isw_gm_sd_period_s[k];
        snprintf(label, sizeof label, "Sd(%g s) (m)", t);
        snprintf(key, sizeof key, "sd_%g_s_m", t);
        print_range(label, key, sm->sd_m[k], json, &first);
    }
    for (int k = 1; k < ISW_GM_NSD; k++) {
        double t = isw_gm_sd_period_s[k];
        snprintf(label, sizeof label, "Sd(%g s)/Sd(1 s)", t);
        snprintf(key, sizeof key, "sd_%g_s_over_sd_1_s", t);
        print_range(label, key, sm->sd_ratio[k], json, &first);
    }
    if (json)
        printf("}");
    else
        printf("  %-22s %9.4g  (suite mean of each record's rms ln(f PSA/target))\n", "log misfit",
               sm->misfit_log);
    return ISW_EXIT_OK;
}

static void print_records(const isw_records_info *in, double g, int json)
{
    if (json)
        printf("{\"g_mps2\": %.17g, \"baseline_corrected\": false, \"records\": [", g);
    else
        printf("%-32s %8s %9s %10s %8s %9s %9s %10s %8s\n", "name", "npts", "dt_s", "duration_s",
               "pga_g", "pgv_mps", "pgd_m", "arias_mps", "d5_95_s");
    for (size_t i = 0; i < in->nrec; i++) {
        const isw_record *r = in->recs[i];
        const isw_record_stats *s = &in->stats[i];
        if (json) {
            printf("%s\n  {\"name\": ", i ? "," : "");
            isw_json_string(stdout, r->name);
            printf(", \"source\": ");
            isw_json_string(stdout, r->source);
            printf(", \"npts\": %zu, \"dt_s\": %.17g, \"duration_s\": %.17g, "
                   "\"pga_g\": %.17g, \"pgv_mps\": %.17g, \"pgd_m\": %.17g, "
                   "\"arias_mps\": %.17g, \"t5_s\": %.17g, \"t95_s\": %.17g, "
                   "\"d5_95_s\": %.17g, \"hash\": \"%016" PRIx64 "\"}",
                   s->npts, s->dt_s, s->duration_s, s->pga_g, s->pgv_mps, s->pgd_m, s->arias_mps,
                   s->t5_s, s->t95_s, s->d5_95_s, in->hash[i]);
        } else {
            printf("%-32s %8zu %9.6g %10.4f %8.5f %9.5f %9.5f %10.5f %8.3f\n", r->name, s->npts,
                   s->dt_s, s->duration_s, s->pga_g, s->pgv_mps, s->pgd_m, s->arias_mps,
                   s->d5_95_s);
        }
    }
    if (json) printf("\n]");
}

static void skipped(void *user, const char *path, const char *why)
{
    fprintf(stderr, "isosweep: %s: skipped %s: %s\n", (const char *)user, path, why);
}

/* Parse the command line into o, g and json; ISW_EXIT_OK to go on, -1 after --help, or the
 * exit code. */
static int parse_args(const char *cmd, int argc, char **argv, isw_recsrc_opts *o, double *g,
                      int *json)
{
    static const struct option opts[] = {
        {"help", no_argument, NULL, 'h'},       {"json", no_argument, NULL, 'j'},
        {"verbose", no_argument, NULL, 'v'},    {"format", required_argument, NULL, 'f'},
        {"dt", required_argument, NULL, 'd'},   {"unit-g", required_argument, NULL, 'u'},
        {"unit", required_argument, NULL, 'U'}, {"max-pga", required_argument, NULL, 'P'},
        {"g", required_argument, NULL, 'g'},    {NULL, 0, NULL, 0}};
    isw_cli_unit unit = {0};
    int c;
    optind = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (c == 'h') {
            info_help(stdout);
            return -1;
        } else if (c == 'j') {
            *json = 1;
        } else if (c == 'v') {
            o->skipped = skipped;
            o->user = (void *)cmd;
        } else if (c == 'f' || c == 'd' || c == 'u' || c == 'U' || c == 'P') {
            if (isw_cli_record_opt(cmd, c, optarg, &o->rec, &unit)) return ISW_EXIT_USAGE;
        } else if (c == 'g') {
            if (isw_cli_double(cmd, "g", optarg, g)) return ISW_EXIT_USAGE;
        } else {
            info_help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind >= argc) {
        isw_cli_error(cmd, "no record given (SPEC...)");
        info_help(stderr);
        return ISW_EXIT_USAGE;
    }
    if (!(*g > 0)) {
        isw_cli_error(cmd, "--g must be > 0");
        return ISW_EXIT_USAGE;
    }
    return isw_cli_unit_apply(cmd, &unit, *g, &o->rec) ? ISW_EXIT_USAGE : ISW_EXIT_OK;
}

int isw_cmd_records_info(int argc, char **argv)
{
    const char *cmd = "records info";
    isw_recsrc_opts o = isw_recsrc_opts_default();
    double g = ISW_G_MPS2;
    int json = 0;
    int rc = parse_args(cmd, argc, argv, &o, &g, &json);
    if (rc != ISW_EXIT_OK) return rc < 0 ? ISW_EXIT_OK : rc;
    /* Load everything first: a bad record fails the command before any output. */
    isw_records_info in;
    isw_err err = {0};
    isw_status st = isw_records_info_load((const char *const *)argv + optind,
                                          (size_t)(argc - optind), &o, g, &in, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        return isw_cli_exit_for(st);
    }
    print_records(&in, g, json);
    if (in.nrec >= 2) rc = print_summary(cmd, &in, g, json);
    if (json) printf("}\n");
    isw_records_info_free(&in);
    return rc;
}
