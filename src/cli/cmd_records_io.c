/* cmd_records_io.c - `isosweep records info` (npts, dt, duration, PGA, PGV, PGD, Arias
 * intensity, D5-95 of records, raw: no baseline correction) and `isosweep records export`
 * (the records of a library, or any record spec, as two-column or .AT2 text files). */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "isosweep/gmstats.h"
#include "isosweep/reclib.h"
#include "isosweep/recsrc.h"
#include "isosweep/spectrum.h"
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

/* The record options shared by info, export and pack. Returns 0, or -1 after a message. */
static int record_opt(const char *cmd, int c, const char *arg, isw_record_opts *o, isw_cli_unit *u)
{
    if (c == 'f') {
        int f = isw_record_format_parse(arg);
        if (f < 0) {
            isw_cli_error(cmd, "--format: '%s' is not %s", arg, isw_record_formats("|", 0).s);
            return -1;
        }
        o->format = (isw_record_format)f;
        return 0;
    }
    if (c == 'd') return isw_cli_double(cmd, "dt", arg, &o->dt_s);
    return isw_cli_unit_opt(cmd, c == 'U' ? "unit" : c == 'P' ? "max-pga" : "unit-g", arg, u, o);
}

static void skipped(void *user, const char *path, const char *why)
{
    fprintf(stderr, "isosweep: %s: skipped %s: %s\n", (const char *)user, path, why);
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

/* The suite summary (gmstats.h) of every record given, scaled to the default target. */
static int print_summary(const char *cmd, isw_record ***sets, const size_t *counts, size_t nspec,
                         size_t total, double g, int json)
{
    const isw_record **all = calloc(total, sizeof *all);
    if (!all) {
        isw_cli_error(cmd, "out of memory");
        return ISW_EXIT_FAIL;
    }
    size_t n = 0;
    for (size_t k = 0; k < nspec; k++)
        for (size_t i = 0; i < counts[k]; i++)
            all[n++] = sets[k][i];
    isw_err err = {0};
    isw_target *tgt = NULL;
    isw_gm_summary sm;
    isw_scale_opts so = isw_scale_opts_default();
    isw_status st = isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &tgt, &err);
    if (st == ISW_OK) st = isw_gm_summarise(all, n, tgt, &so, g, &sm, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "suite summary: %s", err.msg);
        free(all);
        isw_target_free(tgt);
        return isw_cli_exit_for(st);
    }
    int first = 1;
    char label[64], key[64];
    if (json) {
        printf(", \"suite\": {\"records\": %zu, \"target\": ", n);
        isw_cli_json_string(stdout, tgt->name);
        printf(", \"scaling\": \"logls\", \"band_lo_s\": %.17g, \"band_hi_s\": %.17g, "
               "\"misfit_log\": %.17g",
               sm.band_lo_s, sm.band_hi_s, sm.misfit_log);
        first = 0;
    } else {
        printf("\nsuite: %zu records, each scaled to %s (log least squares over %g-%g s);\n"
               "median [16 - 84 %%] over records:\n",
               n, tgt->name, sm.band_lo_s, sm.band_hi_s);
    }
    print_range("PGA (g)", "pga_g", sm.pga_g, json, &first);
    print_range("PGV/PGA ((m/s)/g)", "pgv_pga_mps_per_g", sm.pgv_pga, json, &first);
    print_range("PGD/PGA (m/g)", "pgd_pga_m_per_g", sm.pgd_pga, json, &first);
    print_range("D5-95 (s)", "d5_95_s", sm.d5_95_s, json, &first);
    for (int k = 0; k < ISW_GM_NSD; k++) {
        double t = isw_gm_sd_period_s[k];
        snprintf(label, sizeof label, "Sd(%g s) (m)", t);
        snprintf(key, sizeof key, "sd_%g_s_m", t);
        print_range(label, key, sm.sd_m[k], json, &first);
    }
    for (int k = 1; k < ISW_GM_NSD; k++) {
        double t = isw_gm_sd_period_s[k];
        snprintf(label, sizeof label, "Sd(%g s)/Sd(1 s)", t);
        snprintf(key, sizeof key, "sd_%g_s_over_sd_1_s", t);
        print_range(label, key, sm.sd_ratio[k], json, &first);
    }
    if (json)
        printf("}");
    else
        printf("  %-22s %9.4g  (suite mean of each record's rms ln(f PSA/target))\n", "log misfit",
               sm.misfit_log);
    free(all);
    isw_target_free(tgt);
    return ISW_EXIT_OK;
}

int isw_cmd_records_info(int argc, char **argv)
{
    static const struct option opts[] = {
        {"help", no_argument, NULL, 'h'},       {"json", no_argument, NULL, 'j'},
        {"verbose", no_argument, NULL, 'v'},    {"format", required_argument, NULL, 'f'},
        {"dt", required_argument, NULL, 'd'},   {"unit-g", required_argument, NULL, 'u'},
        {"unit", required_argument, NULL, 'U'}, {"max-pga", required_argument, NULL, 'P'},
        {"g", required_argument, NULL, 'g'},    {NULL, 0, NULL, 0}};
    const char *cmd = "records info";
    isw_record_opts o = isw_record_opts_default();
    isw_cli_unit unit = {0};
    double g = ISW_G_MPS2;
    int json = 0, verbose = 0, c;
    optind = 0;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (c == 'h') {
            info_help(stdout);
            return ISW_EXIT_OK;
        } else if (c == 'j') {
            json = 1;
        } else if (c == 'v') {
            verbose = 1;
        } else if (c == 'f' || c == 'd' || c == 'u' || c == 'U' || c == 'P') {
            if (record_opt(cmd, c, optarg, &o, &unit)) return ISW_EXIT_USAGE;
        } else if (c == 'g') {
            if (isw_cli_double(cmd, "g", optarg, &g)) return ISW_EXIT_USAGE;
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
    if (!(g > 0)) {
        isw_cli_error(cmd, "--g must be > 0");
        return ISW_EXIT_USAGE;
    }
    if (isw_cli_unit_apply(cmd, &unit, g, &o)) return ISW_EXIT_USAGE;
    /* Load everything first: a bad record fails the command before any output. */
    size_t nspec = (size_t)(argc - optind), total = 0;
    isw_record ***sets = calloc(nspec, sizeof *sets);
    size_t *counts = calloc(nspec, sizeof *counts);
    int rc = ISW_EXIT_OK;
    if (!sets || !counts) {
        isw_cli_error(cmd, "out of memory");
        rc = ISW_EXIT_FAIL;
    }
    isw_recsrc_opts ro = isw_recsrc_opts_default();
    ro.rec = o;
    if (verbose) {
        ro.skipped = skipped;
        ro.user = (void *)cmd;
    }
    for (size_t k = 0; rc == ISW_EXIT_OK && k < nspec; k++) {
        isw_err err = {0};
        isw_status st = isw_recsrc_load(argv[optind + (int)k], &ro, &sets[k], &counts[k], &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            rc = isw_cli_exit_for(st);
        }
        total += counts[k];
    }
    if (rc == ISW_EXIT_OK) {
        if (json)
            printf("{\"g_mps2\": %.17g, \"baseline_corrected\": false, \"records\": [", g);
        else
            printf("%-32s %8s %9s %10s %8s %9s %9s %10s %8s\n", "name", "npts", "dt_s",
                   "duration_s", "pga_g", "pgv_mps", "pgd_m", "arias_mps", "d5_95_s");
        size_t done = 0;
        for (size_t k = 0; k < nspec; k++)
            for (size_t i = 0; i < counts[k]; i++) {
                const isw_record *r = sets[k][i];
                isw_record_stats s;
                isw_record_stats_compute(r, g, &s);
                if (json) {
                    printf("%s\n  {\"name\": ", done ? "," : "");
                    isw_cli_json_string(stdout, r->name);
                    printf(", \"source\": ");
                    isw_cli_json_string(stdout, r->source);
                    printf(", \"npts\": %zu, \"dt_s\": %.17g, \"duration_s\": %.17g, "
                           "\"pga_g\": %.17g, \"pgv_mps\": %.17g, \"pgd_m\": %.17g, "
                           "\"arias_mps\": %.17g, \"t5_s\": %.17g, \"t95_s\": %.17g, "
                           "\"d5_95_s\": %.17g, \"hash\": \"%016" PRIx64 "\"}",
                           s.npts, s.dt_s, s.duration_s, s.pga_g, s.pgv_mps, s.pgd_m, s.arias_mps,
                           s.t5_s, s.t95_s, s.d5_95_s, isw_record_hash(r));
                } else {
                    printf("%-32s %8zu %9.6g %10.4f %8.5f %9.5f %9.5f %10.5f %8.3f\n", r->name,
                           s.npts, s.dt_s, s.duration_s, s.pga_g, s.pgv_mps, s.pgd_m, s.arias_mps,
                           s.d5_95_s);
                }
                done++;
            }
        if (json) printf("\n]");
        if (total >= 2) rc = print_summary(cmd, sets, counts, nspec, total, g, json);
        if (json) printf("}\n");
    }
    for (size_t k = 0; sets && counts && k < nspec; k++)
        isw_records_free(sets[k], counts[k]);
    free(sets);
    free(counts);
    return rc;
}

static void export_help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep records export SPEC --format F --out-dir DIR [--force]\n\n"
            "Writes each record of SPEC (usually LIB.h5; any record spec works) as DIR/NAME.txt\n"
            "(two columns: time s, acc g) or DIR/NAME.AT2 (NGA-West2 header). Values are\n"
            "printed with enough digits to read back identically. DIR is created if missing.\n"
            "Existing files are an error (nothing is written) unless --force.\n\n"
            "  --format F    %s (required)\n"
            "  --out-dir D   output folder (required)\n"
            "  --force       overwrite existing files\n"
            "  --dt S, --unit U, --max-pga G, --in-format F   how to read text SPECs (see\n"
            "                records info)\n",
            isw_record_formats(" or ", 1).s);
}

int isw_cmd_records_export(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"format", required_argument, NULL, 'F'},
                                         {"out-dir", required_argument, NULL, 'o'},
                                         {"force", no_argument, NULL, 'x'},
                                         {"in-format", required_argument, NULL, 'f'},
                                         {"dt", required_argument, NULL, 'd'},
                                         {"unit-g", required_argument, NULL, 'u'},
                                         {"unit", required_argument, NULL, 'U'},
                                         {"max-pga", required_argument, NULL, 'P'},
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "records export", *outdir = NULL;
    isw_record_opts o = isw_record_opts_default();
    isw_cli_unit unit = {0};
    isw_record_format fmt = ISW_FMT_AUTO;
    int force = 0, c;
    optind = 0;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        if (c == 'h') {
            export_help(stdout);
            return ISW_EXIT_OK;
        } else if (c == 'F') {
            int f = isw_record_format_parse(optarg);
            if (f < 0 || !isw_record_format_writable((isw_record_format)f)) {
                isw_cli_error(cmd, "--format: '%s' is not %s", optarg,
                              isw_record_formats("|", 1).s);
                return ISW_EXIT_USAGE;
            }
            fmt = (isw_record_format)f;
        } else if (c == 'o') {
            outdir = optarg;
        } else if (c == 'x') {
            force = 1;
        } else if (c == 'f' || c == 'd' || c == 'u' || c == 'U' || c == 'P') {
            if (record_opt(cmd, c, optarg, &o, &unit)) return ISW_EXIT_USAGE;
        } else {
            export_help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind != argc - 1 || !outdir || fmt == ISW_FMT_AUTO) {
        isw_cli_error(cmd, optind >= argc      ? "no SPEC given"
                           : optind < argc - 1 ? "give exactly one SPEC"
                                               : "--format and --out-dir are required");
        export_help(stderr);
        return ISW_EXIT_USAGE;
    }
    if (isw_cli_unit_apply(cmd, &unit, ISW_G_MPS2, &o)) return ISW_EXIT_USAGE;
    isw_record **recs = NULL;
    size_t n = 0;
    isw_err err = {0};
    isw_status st = isw_records_load(argv[optind], &o, &recs, &n, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        return isw_cli_exit_for(st);
    }
    int rc = ISW_EXIT_OK;
    struct stat sb;
    if (stat(outdir, &sb) != 0) {
        if (mkdir(outdir, 0777) != 0) {
            isw_cli_error(cmd, "%s: cannot create directory: %s", outdir, strerror(errno));
            rc = ISW_EXIT_FAIL;
        }
    } else if (!S_ISDIR(sb.st_mode)) {
        isw_cli_error(cmd, "%s: not a directory", outdir);
        rc = ISW_EXIT_FAIL;
    }
    const char *ext = fmt == ISW_FMT_TXT2 ? "txt" : "AT2";
    size_t plen = strlen(outdir) + 16;
    for (size_t i = 0; i < n; i++) {
        size_t l = strlen(recs[i]->name) + strlen(outdir) + 16;
        plen = l > plen ? l : plen;
    }
    char *path = malloc(plen);
    if (rc == ISW_EXIT_OK && !path) {
        isw_cli_error(cmd, "out of memory");
        rc = ISW_EXIT_FAIL;
    }
    /* Check every target first, so that a refused export writes nothing. */
    for (size_t i = 0; rc == ISW_EXIT_OK && i < n; i++) {
        for (size_t j = 0; j < i; j++)
            if (strcmp(recs[i]->name, recs[j]->name) == 0) {
                isw_cli_error(cmd, "two records are named '%s' (%s, %s)", recs[i]->name,
                              recs[j]->source, recs[i]->source);
                rc = ISW_EXIT_FAIL;
                break;
            }
        snprintf(path, plen, "%s/%s.%s", outdir, recs[i]->name, ext);
        if (rc == ISW_EXIT_OK && !force && access(path, F_OK) == 0) {
            isw_cli_error(cmd, "%s: exists (use --force to overwrite); nothing written", path);
            rc = ISW_EXIT_FAIL;
        }
    }
    for (size_t i = 0; rc == ISW_EXIT_OK && i < n; i++) {
        snprintf(path, plen, "%s/%s.%s", outdir, recs[i]->name, ext);
        st = isw_record_save(path, recs[i], fmt, force, &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            rc = isw_cli_exit_for(st);
        }
    }
    if (rc == ISW_EXIT_OK)
        fprintf(stderr, "isosweep: %s: wrote %zu %s files to %s\n", cmd, n, ext, outdir);
    free(path);
    isw_records_free(recs, n);
    return rc;
}

static void pack_help(FILE *fp)
{
    fprintf(fp, "usage: isosweep records pack SPEC... -o LIB.h5 [--force] [--format F] [--dt S]\n"
                "                             [--unit U] [--max-pga G]\n\n"
                "Collects the records of the SPECs (files, directories, libraries, @lists; see\n"
                "records info) into one HDF5 record library, in the order given (a directory in\n"
                "name order). Record names must be unique. An existing LIB.h5 is an error unless\n"
                "--force. The library is written to LIB.h5.tmp and renamed when complete.\n");
}

int isw_cmd_records_pack(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"out", required_argument, NULL, 'o'},
                                         {"force", no_argument, NULL, 'x'},
                                         {"format", required_argument, NULL, 'f'},
                                         {"dt", required_argument, NULL, 'd'},
                                         {"unit-g", required_argument, NULL, 'u'},
                                         {"unit", required_argument, NULL, 'U'},
                                         {"max-pga", required_argument, NULL, 'P'},
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "records pack", *out = NULL;
    isw_record_opts o = isw_record_opts_default();
    isw_cli_unit unit = {0};
    int force = 0, c;
    optind = 0;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        if (c == 'h') {
            pack_help(stdout);
            return ISW_EXIT_OK;
        } else if (c == 'o') {
            out = optarg;
        } else if (c == 'x') {
            force = 1;
        } else if (c == 'f' || c == 'd' || c == 'u' || c == 'U' || c == 'P') {
            if (record_opt(cmd, c, optarg, &o, &unit)) return ISW_EXIT_USAGE;
        } else {
            pack_help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind >= argc || !out) {
        isw_cli_error(cmd, optind >= argc ? "no SPEC given" : "-o LIB.h5 is required");
        pack_help(stderr);
        return ISW_EXIT_USAGE;
    }
    if (isw_cli_unit_apply(cmd, &unit, ISW_G_MPS2, &o)) return ISW_EXIT_USAGE;
    isw_record **all = NULL;
    size_t n = 0, cap = 0;
    int rc = ISW_EXIT_OK;
    for (int k = optind; rc == ISW_EXIT_OK && k < argc; k++) {
        isw_record **recs = NULL;
        size_t m = 0;
        isw_err err = {0};
        isw_status st = isw_records_load(argv[k], &o, &recs, &m, &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            rc = isw_cli_exit_for(st);
            break;
        }
        if (n + m > cap) {
            size_t ncap = (n + m) * 2;
            isw_record **na = realloc(all, ncap * sizeof *na);
            if (!na) {
                isw_cli_error(cmd, "out of memory");
                isw_records_free(recs, m);
                rc = ISW_EXIT_FAIL;
                break;
            }
            all = na;
            cap = ncap;
        }
        memcpy(all + n, recs, m * sizeof *recs);
        n += m;
        isw_free(recs); /* the records now belong to all */
    }
    if (rc == ISW_EXIT_OK) {
        const isw_reclib_attr attrs[1] = {
            {.name = "generator", .kind = ISW_RECLIB_ATTR_STRING, .s = "isosweep records pack"}};
        isw_err err = {0};
        isw_status st = isw_reclib_write(out, (const isw_record *const *)all, n, attrs, 1,
                                         force ? ISW_RECLIB_OVERWRITE : 0, &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            rc = isw_cli_exit_for(st) == ISW_EXIT_USAGE ? ISW_EXIT_FAIL : isw_cli_exit_for(st);
        } else
            fprintf(stderr, "isosweep: %s: wrote %zu records to %s\n", cmd, n, out);
    }
    for (size_t i = 0; i < n; i++)
        isw_record_free(all[i]);
    free(all);
    return rc;
}
