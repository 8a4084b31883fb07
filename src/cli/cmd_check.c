/* cmd_check.c - `isosweep check JOB`: validate a job file completely and print its size: cases
 * (per grid, with merged duplicates), records, levels, analyses, and the hash a resumed run must
 * match. Nothing is computed and nothing is written. */
#include <getopt.h>
#include <inttypes.h>
#include <stdint.h>
#include <string.h>

#include "cli.h"
#include "isosweep/job.h"

static void help(FILE *fp)
{
    fprintf(fp, "usage: isosweep check [--json] JOB\n\n"
                "Validates the job file JOB (docs/job-format.md) and prints the number of\n"
                "cases, records, levels and analyses, and the job's content hash. Record files\n"
                "are counted, not read. Exit status 0 when the job is valid, 1 when it is not.\n\n"
                "  --json        one JSON object on stdout instead of the text summary\n");
}

/* Estimated wall time of the whole job on this machine, from a short kernel calibration.
 * Returns 0 and sets *secs when available, -1 when not.
 * TODO(lead): time a few batches of the job's own cases on one record with isw_kernel_run and
 * scale by the analyses and the cores (#4); until the kernel lands there is no estimate. */
static int estimate_seconds(const isw_job *job, size_t nrecords, double *secs)
{
    (void)job;
    (void)nrecords;
    (void)secs;
    return -1;
}

int isw_cmd_check(int argc, char **argv)
{
    static const struct option opts[] = {
        {"help", no_argument, NULL, 'h'}, {"json", no_argument, NULL, 'j'}, {NULL, 0, NULL, 0}};
    int json = 0, c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (c == 'h') {
            help(stdout);
            return ISW_EXIT_OK;
        } else if (c == 'j') {
            json = 1;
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

    /* Records: the synth count is in the job; files are counted; a library's count needs the
     * HDF5 reader, which check leaves to run (reported as unknown). */
    size_t nrec = 0;
    int rec_known = 1;
    if (job->records.source == ISW_RECSRC_SYNTH) {
        nrec = job->records.count;
    } else if (job->records.source == ISW_RECSRC_FILES) {
        char **paths = NULL;
        st = isw_job_record_files(job, &paths, &nrec, &err);
        if (st != ISW_OK) {
            isw_cli_error("check", "%s: [records]: %s", job->path, err.msg);
            isw_job_free(job);
            return ISW_EXIT_FAIL;
        }
        isw_job_paths_free(paths, nrec);
    } else {
        rec_known = 0;
    }
    double est = 0;
    int est_known = rec_known && estimate_seconds(job, nrec, &est) == 0;
    size_t analyses = rec_known ? isw_job_analyses(job, nrec) : 0;

    if (json) {
        printf("{\"job\": ");
        isw_cli_json_string(stdout, job->path);
        printf(", \"name\": ");
        isw_cli_json_string(stdout, job->name);
        printf(", \"hash\": \"%016" PRIx64 "\", \"grids\": [", isw_job_hash(job));
        for (size_t g = 0; g < job->ngrids; g++) {
            size_t n = 0;
            for (size_t i = 0; i < job->ncases; i++)
                n += job->case_grid[i] == g;
            printf("%s{\"name\": ", g ? ", " : "");
            isw_cli_json_string(stdout, job->grids[g]);
            printf(", \"cases\": %zu}", n);
        }
        printf("], \"cases\": %zu, \"duplicates\": %zu, \"records_source\": \"%s\", ", job->ncases,
               job->nduplicates, isw_job_recsrc_name(job->records.source));
        if (rec_known)
            printf("\"records\": %zu, \"levels\": %zu, \"analyses\": %zu, ", nrec, job->nlevels,
                   analyses);
        else
            printf("\"records\": null, \"levels\": %zu, \"analyses\": null, ", job->nlevels);
        if (est_known)
            printf("\"estimated_s\": %.3f}\n", est);
        else
            printf("\"estimated_s\": null}\n");
    } else {
        printf("job       %s (%s)\n", job->name, job->path);
        printf("hash      %016" PRIx64 "\n", isw_job_hash(job));
        printf("cases     %zu", job->ncases);
        if (job->nduplicates) printf(" (%zu repeated in later grids, run once)", job->nduplicates);
        printf("\n");
        for (size_t g = 0; g < job->ngrids; g++) {
            size_t n = 0;
            for (size_t i = 0; i < job->ncases; i++)
                n += job->case_grid[i] == g;
            printf("  grid %-20s %zu new cases\n", job->grids[g], n);
        }
        if (job->records.source == ISW_RECSRC_SYNTH)
            printf("records   %zu (built-in synthetic suite, seed %" PRIu64 ")\n", nrec,
                   job->records.seed);
        else if (rec_known)
            printf("records   %zu (files from %s)\n", nrec, job->records.path_abs);
        else
            printf("records   counted when loaded (library %s)\n", job->records.path_abs);
        printf("levels    %zu (%g to %g g)\n", job->nlevels, job->levels_g[0],
               job->levels_g[job->nlevels - 1]);
        if (rec_known)
            printf("analyses  %zu\n", analyses);
        else
            printf("analyses  %zu per record\n", job->ncases * job->nlevels);
        if (est_known)
            printf("estimate  %.0f s\n", est);
        else
            printf("estimate  not available yet (needs the kernel calibration)\n");
    }
    isw_job_free(job);
    return ISW_EXIT_OK;
}
