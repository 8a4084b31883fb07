/* cmd_check.c - `isosweep check JOB`: validate a job file completely and print its size: cases
 * (per grid, with merged duplicates), records, levels, analyses, the hash a resumed run must
 * match, and a run-time estimate from a short calibration. Nothing is written. */
#include <getopt.h>
#include <inttypes.h>
#include <stdint.h>
#include <string.h>

#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "isosweep/job.h"
#include "isosweep/progress.h"
#include "isosweep/reclib.h"
#include "isosweep/recsrc.h"
#include "isosweep/sweep.h"
#include "run_impl.h"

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

/* Estimated wall time of the whole job on this machine, from a short calibration: the job's
 * records are loaded (or generated) and scaled as `run` does, a few work items spread over the
 * job are run through the kernel on one thread, and the time per analysis is scaled by the
 * analyses and this machine's cores. *nrec receives the record count. */
static isw_status estimate_seconds(const isw_job *job, char **paths, size_t npaths, size_t *nrec,
                                   double *secs, double *prep_s, isw_err *err)
{
    isw_record **recs = NULL;
    double *factor = NULL, misfit = 0;
    size_t n = 0;
    double t0 = isw_now_s();
    isw_status st = isw_run_load_records(job, paths, npaths, &recs, &n, &factor, &misfit, err);
    *prep_s = isw_now_s() - t0;
    isw_run_sweep rsw;
    memset(&rsw, 0, sizeof rsw);
    if (st == ISW_OK) st = isw_run_make_sweep(job, recs, n, factor, &rsw, err);
    const isw_sweep sw = rsw.sw;
    /* Up to 8 items spread evenly over the item range (items vary by record and case). */
    size_t nsample = 0, nan = 0;
    double tsum = 0;
    if (st == ISW_OK) {
        size_t ns = sw.nitems < 8 ? sw.nitems : 8, maxa = 0;
        for (size_t k = 0; k < ns; k++) {
            size_t a = isw_sweep_item_analyses(&sw, (2 * k + 1) * sw.nitems / (2 * ns));
            maxa = a > maxa ? a : maxa;
        }
        isw_iso *sets = isw_alloc(maxa * sizeof *sets);
        double *scales = isw_alloc(maxa * sizeof *scales);
        isw_result *res = isw_alloc(maxa * sizeof *res);
        double *vals = isw_alloc(maxa * ISW_SWEEP_NVALS * sizeof *vals);
        if (!sets || !scales || !res || !vals)
            st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        for (size_t k = 0; st == ISW_OK && k < ns; k++) {
            size_t item = (2 * k + 1) * sw.nitems / (2 * ns);
            size_t a = isw_sweep_item_analyses(&sw, item);
            double t1 = isw_now_s();
            st = isw_sweep_run_analyses(&sw, item, 0, a, sets, scales, res, vals, err);
            tsum += isw_now_s() - t1;
            isw_progress_report("timing a sample of the work items", (double)k + 1, (double)ns);
            nan += a;
            nsample++;
        }
        isw_free(sets);
        isw_free(scales);
        isw_free(res);
        isw_free(vals);
    }
    if (st == ISW_OK) {
        long cores = sysconf(_SC_NPROCESSORS_ONLN);
        cores = cores > 0 ? cores : 1;
        *nrec = n;
        *secs = *prep_s + tsum / (double)nan * (double)sw.nanalyses / (double)cores;
    }
    isw_run_sweep_free(&rsw);
    isw_free(factor);
    isw_records_free(recs, n);
    return st;
}

static void skipped(void *user, const char *path, const char *why)
{
    (void)user;
    fprintf(stderr, "isosweep: check: skipped %s: %s\n", path, why);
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

    /* Records: the synth count is in the job; files are counted; a library's count is known
     * once it is read (by the estimate). */
    size_t nrec = 0;
    int rec_known = 1;
    char **paths = NULL;
    size_t npaths = 0;
    if (job->records.source == ISW_RECSRC_SYNTH) {
        nrec = job->records.count;
    } else if (job->records.source == ISW_RECSRC_FILES) {
        st = isw_job_record_files(job, &paths, &npaths, &err);
        if (st != ISW_OK) {
            isw_cli_error("check", "%s: [records]: %s", job->path, err.msg);
            isw_job_free(job);
            return ISW_EXIT_FAIL;
        }
        nrec = npaths;
        if (verbose) { /* the same scan again, telling what it skips */
            char *spec = isw_recsrc_job_spec(job);
            isw_recsrc_opts ro = isw_recsrc_job_opts(job);
            ro.skipped = skipped;
            char **again = NULL;
            size_t nagain = 0;
            if (spec) isw_recsrc_files(spec, &ro, &again, &nagain, &err);
            isw_recsrc_paths_free(again, nagain);
            isw_free(spec);
        }
    } else {
        rec_known = 0;
    }
    double est = 0, prep = 0;
    int est_known = 0;
    if (estimate) {
        st = estimate_seconds(job, paths, npaths, &nrec, &est, &prep, &err);
        if (st != ISW_OK) {
            isw_cli_error("check", "%s: [records]: %s", job->path, err.msg);
            isw_job_paths_free(paths, npaths);
            isw_job_free(job);
            return ISW_EXIT_FAIL;
        }
        est_known = rec_known = 1;
    }
    isw_job_paths_free(paths, npaths);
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
        printf("], \"cases\": %zu, \"duplicates\": %zu, \"case_stride\": %zu, "
               "\"case_offset\": %zu, \"cases_full\": %zu, \"records_source\": \"%s\", ",
               job->ncases, job->nduplicates, job->case_stride, job->case_offset, job->ncases_full,
               isw_job_recsrc_name(job->records.source));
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
        if (job->case_stride > 1)
            printf(" (a sample: 1 case in %zu of the %zu, from position %zu)", job->case_stride,
                   job->ncases_full, job->case_offset);
        printf("\n");
        for (size_t g = 0; g < job->ngrids; g++) {
            size_t n = 0;
            for (size_t i = 0; i < job->ncases; i++)
                n += job->case_grid[i] == g;
            printf("  grid %-20s %zu new cases\n", job->grids[g], n);
        }
        if (job->records.source == ISW_RECSRC_SYNTH)
            printf("records   %zu (built-in synthetic suite, model %s, seed %" PRIu64 ")\n", nrec,
                   isw_job_synth_model_name(job->records.model), job->records.seed);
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
            printf("estimate  %.0f s on this machine's %ld cores (records prepared in %.1f s; "
                   "from a one-thread calibration on a sample of the work items)\n",
                   est, sysconf(_SC_NPROCESSORS_ONLN), prep);
        else
            printf("estimate  not computed (--no-estimate)\n");
    }
    isw_job_free(job);
    return ISW_EXIT_OK;
}
