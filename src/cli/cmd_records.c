/* cmd_records.c - `isosweep records SUBCOMMAND`: ground-motion record tools. */
#include <string.h>

#include "cli.h"

typedef struct subcommand {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *help;
} subcommand;

static const subcommand subs[] = {
    {"info", isw_cmd_records_info, "npts, dt, PGA, PGV, PGD, Arias intensity, D5-95 of records"},
    {"export", isw_cmd_records_export, "write a library's records as two-column or .AT2 files"},
    {"pack", isw_cmd_records_pack, "collect record files into one HDF5 record library"},
    {"spectrum", isw_cmd_records_spectrum, "pseudo-spectral acceleration of records (CSV/JSON)"},
    {"scale", isw_cmd_records_scale, "scale factors and suite misfit against a target spectrum"},
    {"synth", isw_cmd_records_synth, "generate the built-in spectrum-compatible suite (HDF5)"},
    {NULL, NULL, NULL} /* sentinel; entries are added above it */
};

static void usage(FILE *fp)
{
    fprintf(fp, "usage: isosweep records SUBCOMMAND [ARGS]\n\nsubcommands:\n");
    for (const subcommand *s = subs; s->name; s++)
        fprintf(fp, "  %-10s %s\n", s->name, s->help);
    fprintf(fp, "\nWherever a record file is accepted, LIB.h5:NAME names one record of an HDF5\n"
                "record library. 'isosweep records SUBCOMMAND --help' describes each.\n");
}

int isw_cmd_records(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? ISW_EXIT_USAGE : ISW_EXIT_OK;
    }
    for (const subcommand *s = subs; s->name; s++)
        if (strcmp(s->name, argv[1]) == 0) return s->fn(argc - 1, argv + 1);
    isw_cli_error("records", "unknown subcommand '%s'", argv[1]);
    usage(stderr);
    return ISW_EXIT_USAGE;
}
