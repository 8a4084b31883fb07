/* main.c - the isosweep executable: global options, then a subcommand from the table. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "cli_progress.h"
#include "isosweep_version.h"

typedef struct command {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *help;
} command;

static const command commands[] = {
    {"simulate", isw_cmd_simulate, "one time-history analysis; JSON measures, CSV history"},
    {"records", isw_cmd_records, "ground motions: info, spectra, scaling, synthetic suite"},
    {"bench", isw_cmd_bench, "integration speed per method and path (ns/step, analyses/s)"},
    {"forces", isw_cmd_forces, "spring and friction force versus displacement (Figure 13)"},
    {"run", isw_cmd_run, "run a sweep (alone or under mpiexec) into a fragility cube"},
    {"show", isw_cmd_show, "what a fragility cube holds; exceedance tables per case and level"},
    {"check", isw_cmd_check, "validate a job file and print its cases, records, analyses"},
    {"fragility", isw_cmd_fragility, "fit lognormal fragility curves to a cube (/fragility)"},
    {"optimize", isw_cmd_optimize, "rank a cube's cases by an objective; constraints; Pareto set"},
    {"accuracy", isw_cmd_accuracy, "error and cost of integration methods against a refined run"},
    {"report", isw_cmd_report, "a folder of plots and an HTML page summarising a cube"},
    {"export", isw_cmd_export, "a cube's counts, peaks, fits, ranking as long CSV tables"},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *fp)
{
    fprintf(fp, "usage: isosweep [--help] [--version] [--progress|--no-progress] COMMAND [ARGS]\n\n"
                "Parameter sweeps of a vertical spring - viscous damper - Coulomb friction\n"
                "isolation system: stick-slip time histories, fragility cubes, optimisation.\n\n"
                "commands:\n");
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(fp, "  %-10s %s\n", commands[i].name, commands[i].help);
    fprintf(fp, "  %-10s %s\n", "help", "this text, or 'help COMMAND' for a command's options");
    fprintf(fp, "\n'isosweep COMMAND --help' describes each command. Commands that can take\n"
                "long (records synth, check, ...) show their progress on stderr when it is a\n"
                "terminal; --progress shows it always (one line every 5 s when not a terminal),\n"
                "--no-progress never. run has its own (--progress SECONDS, --quiet).\n");
}

static const command *find(const char *name)
{
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0) return &commands[i];
    return NULL;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"version", no_argument, NULL, 'V'},
                                         {"progress", no_argument, NULL, 'p'},
                                         {"no-progress", no_argument, NULL, 'q'},
                                         {NULL, 0, NULL, 0}};
    int c, progress = -1;
    while ((c = getopt_long(argc, argv, "+hV", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            usage(stdout);
            return ISW_EXIT_OK;
        case 'V':
            printf("isosweep %s (%s)\n", ISW_VERSION, ISW_GIT_REV);
            return ISW_EXIT_OK;
        case 'p':
        case 'q':
            progress = c == 'p';
            break;
        default:
            usage(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind >= argc) {
        usage(stderr);
        return ISW_EXIT_USAGE;
    }
    isw_cli_progress_init(progress);
    const char *name = argv[optind];
    if (strcmp(name, "help") == 0) {
        if (optind + 1 < argc) {
            const command *cmd = find(argv[optind + 1]);
            if (!cmd) {
                fprintf(stderr, "isosweep: unknown command '%s'\n", argv[optind + 1]);
                return ISW_EXIT_USAGE;
            }
            char *sub[] = {argv[optind + 1], "--help", NULL};
            optind = 0;
            return cmd->fn(2, sub);
        }
        usage(stdout);
        return ISW_EXIT_OK;
    }
    const command *cmd = find(name);
    if (!cmd) {
        fprintf(stderr, "isosweep: unknown command '%s' (see 'isosweep help')\n", name);
        return ISW_EXIT_USAGE;
    }
    int sub_argc = argc - optind;
    char **sub_argv = argv + optind;
    optind = 0; /* reset getopt for the command's own option loop */
    return cmd->fn(sub_argc, sub_argv);
}
