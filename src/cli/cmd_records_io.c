/* cmd_records_io.c - `isosweep records export` (the records of a library, or any record spec,
 * as two-column or .AT2 text files) and `isosweep records pack` (record files into one HDF5
 * record library); the work is records.h's. */
#include <getopt.h>
#include <stdio.h>

#include "cli.h"
#include "isosweep/records.h"
#include "isosweep/units.h"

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

/* --format of the output: a writable format; 0, or -1 after a message. */
static int parse_out_format(const char *cmd, const char *arg, isw_record_format *fmt)
{
    int f = isw_record_format_parse(arg);
    if (f < 0 || !isw_record_format_writable((isw_record_format)f)) {
        isw_cli_error(cmd, "--format: '%s' is not %s", arg, isw_record_formats("|", 1).s);
        return -1;
    }
    *fmt = (isw_record_format)f;
    return 0;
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
            if (parse_out_format(cmd, optarg, &fmt)) return ISW_EXIT_USAGE;
        } else if (c == 'o') {
            outdir = optarg;
        } else if (c == 'x') {
            force = 1;
        } else if (c == 'f' || c == 'd' || c == 'u' || c == 'U' || c == 'P') {
            if (isw_cli_record_opt(cmd, c, optarg, &o, &unit)) return ISW_EXIT_USAGE;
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
    size_t n = 0;
    const char *ext = NULL;
    isw_err err = {0};
    isw_status st = isw_records_export(argv[optind], &o, fmt, outdir, force, &n, &ext, &err);
    if (st != ISW_OK)
        isw_cli_error(cmd, "%s", err.msg);
    else
        fprintf(stderr, "isosweep: %s: wrote %zu %s files to %s\n", cmd, n, ext, outdir);
    return isw_cli_exit_for(st);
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
            if (isw_cli_record_opt(cmd, c, optarg, &o, &unit)) return ISW_EXIT_USAGE;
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
    size_t n = 0;
    isw_err err = {0};
    isw_status st = isw_records_pack((const char *const *)argv + optind, (size_t)(argc - optind),
                                     &o, out, force, &n, &err);
    if (st != ISW_OK)
        isw_cli_error(cmd, "%s", err.msg);
    else
        fprintf(stderr, "isosweep: %s: wrote %zu records to %s\n", cmd, n, out);
    return isw_cli_exit_for(st);
}
