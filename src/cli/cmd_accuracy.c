/* cmd_accuracy.c - `isosweep accuracy`: the integrators' accuracy/cost table, so the integrator
 * is chosen by measurement. The sample, the runs and the comparison are study.h's; this file
 * parses the options and prints the table or JSON. MODEL.md's tolerances follow the reference:
 * 0.1 % / 1 mm against the 16x finer run, 0.5 % / 2 mm against the independent one. */
#include <getopt.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "cli_accuracy.h"

#ifndef ISW_SHARED_DIR_DEFAULT
#define ISW_SHARED_DIR_DEFAULT "../shared"
#endif
#define FEMA_DEFAULT ISW_SHARED_DIR_DEFAULT "/ground-motions/fema-p695-far-field"

static void help(FILE *fp)
{
    char laws[128];
    isw_law_keys("|", laws, sizeof laws);
    fprintf(fp,
            "usage: isosweep accuracy [--records SPEC | --synthetic] [--records-max N]\n"
            "                         [--cases N] [--levels N] [--ref-substeps N]\n"
            "                         [--reference event|independent] [--law %s]\n"
            "                         [--candidates LIST] [--seed N] [--count N] [--start-large]\n"
            "                         [--json]\n\n"
            "Accuracy and cost of integration methods, measured: a deterministic sample of\n"
            "analyses is run with a reference (the default event method at --ref-substeps\n"
            "sub-steps per record interval) and with every candidate, on one thread. Per\n"
            "candidate: ns per analysis-step (its own steps, tail included; this thread's\n"
            "CPU time, so other load on the machine does not count; one kernel call per\n"
            "record of cases x levels analyses, best a multiple of the kernel's %d lanes),\n"
            "ms per analysis; and against the reference per measure the max and the 99th\n"
            "percentile (nearest rank) of its error, the share of analyses whose Table 2\n"
            "damage state differs (per measure and in any), and whether MODEL.md's accuracy\n"
            "holds (every analysis within the tolerances on every measure). A relative\n"
            "error is |new - ref| / max(|ref|, floor). The measures, with their tolerances\n"
            "against --reference event / independent:\n",
            laws, ISW_LANES);
    isw_cli_acc_help_measures(fp);
    fprintf(fp,
            "\nThe sample: per record, N Table 3 cases from a stratified design over the\n"
            "records (every C, K, h1/h0, mu0, r value appears once per design block, so all\n"
            "appear when records x cases >= 11), each at L levels, level l drawn in the l-th\n"
            "of L equal bands of 0.05-1.0 g and rounded to 0.01 g. Records are scaled to\n"
            "GB 50011 (site III, group 1) at PGA 1 g, as in 'isosweep bench'. With a --law\n"
            "other than %s the cases use that friction law and the design's r values\n"
            "become its parameter's: 0.001, 0.0015, 0.002, 0.0025, 0.003 1/m (Section 7's\n"
            "range of Vd).\n\n"
            "  --records SPEC     records (file, folder, LIB.h5, @LIST); default\n"
            "                     " FEMA_DEFAULT "\n"
            "                     when it exists, else the built-in synthetic suite\n"
            "  --synthetic        use the built-in synthetic suite\n"
            "  --count N          synthetic records to generate (4)\n"
            "  --records-max N    use at most N records, spread evenly over the set (all)\n"
            "  --cases N          Table 3 cases per record (16)\n"
            "  --levels N         intensity levels per case (4)\n"
            "  --ref-substeps N   the reference's sub-steps (64)\n"
            "  --reference KIND   event: the event method at --ref-substeps (default; the\n"
            "                     first tolerances above); independent: the GSL rk8pd\n"
            "                     integrator with bisected events that shares no code with\n"
            "                     the kernel (the second tolerances; tens of ms per\n"
            "                     analysis)\n"
            "  --law LAW          the cases' friction law, one of %s\n"
            "                     (default %s, Table 3's)\n"
            "  --candidates LIST  comma-separated METHOD:SUBSTEPS[:PATH], PATH one of\n"
            "                     auto scalar generic avx2 avx512 (default:\n"
            "                     event:1,event:2,event:4,event32:1,paper:1,paper:4,paper:16,\n"
            "                     paper:64)\n"
            "  --seed N           the sample design's seed (1)\n"
            "  --start-large      add three variants of every used record whose first sample\n"
            "                     is large (NAME@peak: from its largest sample on; NAME+step:\n"
            "                     plus 0.25 x PGA at t = 0 decaying as exp(-t / 1 s);\n"
            "                     NAME@peak-2s: the first 2 s of NAME@peak), each scaled by its\n"
            "                     record's factor: they test the initial state (friction holds\n"
            "                     the structure at the first sample, or it breaks away there)\n"
            "  --json             one JSON object on stdout instead of the table\n",
            isw_law_key((int)isw_iso_default().law), laws, isw_law_key((int)isw_iso_default().law));
}

typedef struct acc_args {
    const char *spec, *list;
    long count, maxrec, ncases, nlevels, refsub, seed;
    int json, synthetic, independent, law, start_large;
} acc_args;

/* One option into *a (name: the long option's); -1 to go on, else the exit code. */
static int parse_opt(int c, const char *name, acc_args *a)
{
    const char *cmd = "accuracy";
    const struct {
        long *v;
        long lo, hi;
        const char *name;
    } lim[] = {{&a->count, 1, 100, "count"},          {&a->maxrec, 1, 100000, "records-max"},
               {&a->ncases, 1, 7920, "cases"},        {&a->nlevels, 1, 100, "levels"},
               {&a->refsub, 1, 4096, "ref-substeps"}, {&a->seed, 0, 2147483647L, "seed"}};
    for (size_t k = 0; name && k < sizeof lim / sizeof lim[0]; k++) {
        if (strcmp(name, lim[k].name) != 0) continue;
        if (isw_cli_long(cmd, lim[k].name, optarg, lim[k].v) != 0) return ISW_EXIT_USAGE;
        if (*lim[k].v < lim[k].lo || *lim[k].v > lim[k].hi) {
            isw_cli_error(cmd, "--%s: need %ld to %ld", lim[k].name, lim[k].lo, lim[k].hi);
            return ISW_EXIT_USAGE;
        }
        return -1;
    }
    switch (c) {
    case 'h':
        help(stdout);
        return ISW_EXIT_OK;
    case 'r':
        a->spec = optarg;
        return -1;
    case 'S':
        a->synthetic = 1;
        return -1;
    case 'C':
        a->list = optarg;
        return -1;
    case 'F':
        if (strcmp(optarg, "independent") != 0 && strcmp(optarg, "event") != 0) {
            isw_cli_error(cmd, "--reference: '%s' is not 'event' or 'independent'", optarg);
            return ISW_EXIT_USAGE;
        }
        a->independent = strcmp(optarg, "independent") == 0;
        return -1;
    case 'j':
        a->json = 1;
        return -1;
    case 'P':
        a->start_large = 1;
        return -1;
    case 'L':
        if ((a->law = isw_law_parse(optarg)) < 0) {
            char laws[128];
            isw_cli_error(cmd, "--law: '%s' is not one of %s", optarg,
                          isw_law_keys("|", laws, sizeof laws));
            return ISW_EXIT_USAGE;
        }
        return -1;
    default:
        help(stderr);
        return ISW_EXIT_USAGE;
    }
}

/* The options into *a; -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, acc_args *a)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"records", required_argument, NULL, 'r'},
                                         {"synthetic", no_argument, NULL, 'S'},
                                         {"count", required_argument, NULL, 'n'},
                                         {"records-max", required_argument, NULL, 'R'},
                                         {"cases", required_argument, NULL, 'c'},
                                         {"levels", required_argument, NULL, 'l'},
                                         {"ref-substeps", required_argument, NULL, 'f'},
                                         {"reference", required_argument, NULL, 'F'},
                                         {"candidates", required_argument, NULL, 'C'},
                                         {"seed", required_argument, NULL, 's'},
                                         {"json", no_argument, NULL, 'j'},
                                         {"law", required_argument, NULL, 'L'},
                                         {"start-large", no_argument, NULL, 'P'},
                                         {NULL, 0, NULL, 0}};
    int c, li = -1, rc;
    while ((c = getopt_long(argc, argv, "h", opts, &li)) != -1) {
        rc = parse_opt(c, c != '?' && c != 'h' && li >= 0 ? opts[li].name : NULL, a);
        if (rc >= 0) return rc;
        li = -1;
    }
    if (optind < argc) {
        isw_cli_error("accuracy", "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (a->spec && a->synthetic) {
        isw_cli_error("accuracy", "--records and --synthetic exclude each other");
        return ISW_EXIT_USAGE;
    }
    return -1;
}

int isw_cmd_accuracy(int argc, char **argv)
{
    const char *cmd = "accuracy";
    acc_args a = {.count = 4,
                  .ncases = 16,
                  .nlevels = 4,
                  .refsub = 64,
                  .seed = 1,
                  .law = (int)isw_iso_default().law};
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    static isw_study_candidate cands[ISW_STUDY_MAX_CANDIDATES];
    size_t nc = 0;
    isw_err err = {0};
    if (isw_study_candidates(a.list, cands, &nc, &err) != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        return a.list ? ISW_EXIT_USAGE : ISW_EXIT_FAIL; /* a bad built-in line fails the test */
    }
    isw_study_candidate ref;
    isw_study_reference(a.independent, (int)a.refsub, &ref);
    struct stat sb;
    if (!a.spec && !a.synthetic) {
        if (stat(FEMA_DEFAULT, &sb) == 0)
            a.spec = FEMA_DEFAULT;
        else
            isw_cli_error(cmd, "note: %s is absent; using the built-in synthetic suite",
                          FEMA_DEFAULT);
    }
    isw_study_opts so = {a.spec,           (size_t)a.count,   (size_t)a.maxrec, a.start_large,
                         (size_t)a.ncases, (size_t)a.nlevels, (uint64_t)a.seed, a.law};
    isw_study s;
    isw_status st = isw_study_run(&so, &ref, cands, nc, &s, &err);
    if (st == ISW_OK && a.json)
        isw_cli_acc_json(&s, &ref, cands, nc, so.ncases, so.nlevels);
    else if (st == ISW_OK)
        isw_cli_acc_text(&s, &ref, cands, nc, so.ncases, so.nlevels);
    else
        isw_cli_error(cmd, "%s", err.msg);
    isw_study_free(&s, &ref, cands, nc);
    return isw_cli_exit_for(st);
}
