/* cmd_check.c - `isosweep check JOB`: validate a job file completely and print its size: cases
 * (per grid, with merged duplicates), records, levels, analyses, the hash a resumed run must
 * match, and a run-time estimate from a short calibration (run.h). Nothing is written. */
#include <getopt.h>
#include <inttypes.h>
#include <stdint.h>
#include <string.h>

#include "cli.h"
#include "isosweep/job.h"
#include "isosweep/run.h"

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep check [--json] [--no-estimate] [--verbose] JOB\n\n"
            "Validates the job file JOB (docs/job-format.md) and prints the number of\n"
            "cases, records, levels and analyses, the job's content hash, and an estimated\n"
            "run time: the records are loaded (or generated) and scaled as by run, and a\n"
            "few work items are timed on one thread. Nothing is written. Exit status 0\n"
            "when the job and its records are valid, 1 when they are not: a record read in\n"
            "the wrong unit (PGA above [records] max_pga, 5 g) is refused with the likely\n"
            "unit; a folder is read as by records info (docs/records.md).\n\n"
            "  --json         one JSON object on stdout instead of the text summary\n"
            "  --no-estimate  validate the job file only (records counted, not read)\n"
            "  --verbose      list the files of a records folder that are skipped, on stderr\n");
}

static void skipped(void *user, const char *path, const char *why)
{
    (void)user;
    fprintf(stderr, "isosweep: check: skipped %s: %s\n", path, why);
}

static size_t grid_cases(const isw_job *job, size_t g)
{
    size_t n = 0;
    for (size_t i = 0; i < job->ncases; i++)
        n += job->case_grid[i] == g;
    return n;
}

static void print_json(const isw_job *job, const isw_run_plan *p)
{
    printf("{\"job\": ");
    isw_json_string(stdout, job->path);
    printf(", \"name\": ");
    isw_json_string(stdout, job->name);
    printf(", \"hash\": \"%016" PRIx64 "\", \"grids\": [", isw_job_hash(job));
    for (size_t g = 0; g < job->ngrids; g++) {
        printf("%s{\"name\": ", g ? ", " : "");
        isw_json_string(stdout, job->grids[g]);
        printf(", \"cases\": %zu}", grid_cases(job, g));
    }
    printf("], \"cases\": %zu, \"duplicates\": %zu, \"case_stride\": %zu, "
           "\"case_offset\": %zu, \"cases_full\": %zu, \"records_source\": \"%s\", ",
           job->ncases, job->nduplicates, job->case_stride, job->case_offset, job->ncases_full,
           isw_job_recsrc_name(job->records.source));
    if (p->rec_known)
        printf("\"records\": %zu, \"levels\": %zu, \"analyses\": %zu, ", p->nrec, job->nlevels,
               p->analyses);
    else
        printf("\"records\": null, \"levels\": %zu, \"analyses\": null, ", job->nlevels);
    if (p->est_known)
        printf("\"estimated_s\": %.3f}\n", p->est.total_s);
    else
        printf("\"estimated_s\": null}\n");
}

static void print_text(const isw_job *job, const isw_run_plan *p)
{
    printf("job       %s (%s)\n", job->name, job->path);
    printf("hash      %016" PRIx64 "\n", isw_job_hash(job));
    printf("cases     %zu", job->ncases);
    if (job->nduplicates) printf(" (%zu repeated in later grids, run once)", job->nduplicates);
    if (job->case_stride > 1)
        printf(" (a sample: 1 case in %zu of the %zu, from position %zu)", job->case_stride,
               job->ncases_full, job->case_offset);
    printf("\n");
    for (size_t g = 0; g < job->ngrids; g++)
        printf("  grid %-20s %zu new cases\n", job->grids[g], grid_cases(job, g));
    if (job->records.source == ISW_RECSRC_SYNTH)
        printf("records   %zu (built-in synthetic suite, model %s, seed %" PRIu64 ")\n", p->nrec,
               isw_job_synth_model_name(job->records.model), job->records.seed);
    else if (p->rec_known)
        printf("records   %zu (files from %s)\n", p->nrec, job->records.path_abs);
    else
        printf("records   counted when loaded (library %s)\n", job->records.path_abs);
    printf("levels    %zu (%g to %g g)\n", job->nlevels, job->levels_g[0],
           job->levels_g[job->nlevels - 1]);
    if (p->rec_known)
        printf("analyses  %zu\n", p->analyses);
    else
        printf("analyses  %zu per record\n", job->ncases * job->nlevels);
    if (p->est_known)
        printf("estimate  %.0f s on this machine's %ld cores (records prepared in %.1f s; "
               "from a one-thread calibration on a sample of the work items)\n",
               p->est.total_s, p->est.cores, p->est.prep_s);
    else
        printf("estimate  not computed (--no-estimate)\n");
}

int isw_cmd_check(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"json", no_argument, NULL, 'j'},
                                         {"no-estimate", no_argument, NULL, 'n'},
                                         {"verbose", no_argument, NULL, 'v'},
                                         {NULL, 0, NULL, 0}};
    int json = 0, estimate = 1, verbose = 0, c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (c == 'h') {
            help(stdout);
            return ISW_EXIT_OK;
        } else if (c == 'j') {
            json = 1;
        } else if (c == 'n') {
            estimate = 0;
        } else if (c == 'v') {
            verbose = 1;
        } else {
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind + 1 != argc) {
        isw_cli_error("check", optind >= argc ? "missing JOB" : "more than one JOB");
        help(stderr);
        return ISW_EXIT_USAGE;
    }
    isw_job *job = NULL;
    isw_err err;
    isw_status st = isw_job_load(argv[optind], &job, &err);
    if (st != ISW_OK) {
        isw_cli_error("check", "%s", err.msg);
        return ISW_EXIT_FAIL;
    }
    isw_run_plan p;
    st = isw_run_plan_job(job, estimate, verbose ? skipped : NULL, NULL, &p, &err);
    if (st != ISW_OK)
        isw_cli_error("check", "%s: [records]: %s", job->path, err.msg);
    else if (json)
        print_json(job, &p);
    else
        print_text(job, &p);
    isw_job_free(job);
    return st == ISW_OK ? ISW_EXIT_OK : ISW_EXIT_FAIL;
}
