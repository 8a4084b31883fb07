/* test_run.c - the run pipeline (run.h) without the command line: a job run writes the complete
 * cube with the suite's factors and no journal left; running it again does nothing; a run
 * stopped before any work keeps its journal and the next run resumes it (saying so) to the same
 * counts bit for bit; another job's cube is refused as stale; check's plan counts the records
 * and estimates a plausible time. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/cube.h"
#include "isosweep/run.h"

static char dir[] = "/tmp/isw_test_run_XXXXXX";
static char said[4096]; /* the say lines, one per line */

static void say(void *user, const char *line)
{
    (void)user;
    size_t n = strlen(said);
    snprintf(said + n, sizeof said - n, "%s\n", line);
}

/* A small job: 4 cases x 3 records x 2 levels; seed varies the records. */
static void write_job(const char *name, int seed, char *path, size_t len)
{
    snprintf(path, len, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return;
    fprintf(f,
            "[job]\nname = t\n[grid g]\nC = 0, 50\nK = 100, 200\nh1h0 = 1.0/0.8\nmu0 = 0.02\n"
            "r = 0.01\n[records]\nsource = synth\nmodel = boore03\ncount = 3\nseed = %d\n"
            "[levels]\npga = 0.3, 0.6\n",
            seed);
    fclose(f);
}

static isw_run_opts opts(const char *out)
{
    isw_run_opts o = isw_run_opts_default();
    o.out = out;
    o.threads = 1;
    o.pin = 0;
    o.say = say;
    return o;
}

/* prepare + execute; *res filled. */
static isw_status run_job(const char *job, const isw_run_opts *o, isw_run_result *res, isw_err *err)
{
    isw_run r;
    isw_status st = isw_run_prepare(job, o, &r, err);
    if (st == ISW_OK) st = isw_run_execute(&r, o, res, err);
    isw_run_free(&r);
    return st;
}

static int exists(const char *path)
{
    return access(path, F_OK) == 0;
}

static void test_run_and_rerun(const char *job, const char *out)
{
    isw_run_opts o = opts(out);
    isw_run r;
    isw_run_result res;
    isw_err err = {ISW_OK, ""};
    CHECK(isw_run_prepare(job, &o, &r, &err) == ISW_OK);
    CHECK(r.suite.nrec == 3 && r.rs.sw.nanalyses == 4 * 3 * 2);
    CHECK(isw_run_execute(&r, &o, &res, &err) == ISW_OK);
    CHECK(!res.complete && res.engine.analyses_done == 24 && res.replayed == 0);
    char journal[4200];
    snprintf(journal, sizeof journal, "%s.journal", out);
    CHECK(exists(out) && !exists(journal));
    isw_cube *c = NULL;
    CHECK(isw_cube_open(out, &c, &err) == ISW_OK);
    if (c && r.suite.nrec == 3) {
        CHECK(c->complete && c->ncases == 4 && c->nrecords == 3 && c->nlevels == 2);
        CHECK(memcmp(c->record_scale, r.suite.factor, 3 * sizeof(double)) == 0);
        CHECK(strcmp(c->record_source[1], r.suite.recs[1]->source) == 0);
    }
    isw_cube_free(c);
    isw_run_free(&r);
    said[0] = '\0';
    CHECK(run_job(job, &o, &res, &err) == ISW_OK);
    CHECK(res.complete && res.engine.analyses_done == 0 && said[0] == '\0');
}

static void test_resume(const char *job, const char *out, const char *ref)
{
    volatile sig_atomic_t stop = 1;
    isw_run_opts o = opts(out);
    o.stop = &stop;
    isw_run_result res;
    isw_err err = {ISW_OK, ""};
    CHECK(run_job(job, &o, &res, &err) == ISW_ERR_INTERRUPTED);
    char journal[4200];
    snprintf(journal, sizeof journal, "%s.journal", out);
    CHECK(!exists(out) && exists(journal));
    stop = 0;
    said[0] = '\0';
    CHECK(run_job(job, &o, &res, &err) == ISW_OK);
    CHECK(strncmp(said, "resuming from ", 14) == 0 && strstr(said, journal) != NULL);
    CHECK(exists(out) && !exists(journal));
    isw_cube *a = NULL, *b = NULL;
    CHECK(isw_cube_open(ref, &a, &err) == ISW_OK && isw_cube_open(out, &b, &err) == ISW_OK);
    if (a && b) {
        size_t n = a->ncases * a->nlevels * ISW_NMEASURES * ISW_NDS;
        CHECK(memcmp(a->counts, b->counts, n * sizeof *a->counts) == 0);
    }
    isw_cube_free(a);
    isw_cube_free(b);
}

static void test_stale(const char *other, const char *out)
{
    isw_run_opts o = opts(out);
    isw_run_result res;
    isw_err err = {ISW_OK, ""};
    CHECK(run_job(other, &o, &res, &err) == ISW_ERR_STALE);
    CHECK(strstr(err.msg, "is the cube of another job") != NULL);
    o.force = 1;
    CHECK(run_job(other, &o, &res, &err) == ISW_OK && !res.complete);
}

static void test_plan(const char *job)
{
    isw_job *j = NULL;
    isw_err err = {ISW_OK, ""};
    CHECK(isw_job_load(job, &j, &err) == ISW_OK);
    if (!j) return;
    isw_run_plan p;
    CHECK(isw_run_plan_job(j, 0, NULL, NULL, &p, &err) == ISW_OK);
    CHECK(p.rec_known && p.nrec == 3 && p.analyses == 24 && !p.est_known);
    CHECK(isw_run_plan_job(j, 1, NULL, NULL, &p, &err) == ISW_OK);
    CHECK(p.est_known && p.est.nrec == 3 && p.est.cores >= 1);
    CHECK(isfinite(p.est.total_s) && p.est.total_s >= p.est.prep_s && p.est.total_s < 60);
    isw_job_free(j);
}

int main(int argc, char **argv)
{
    isw_err err = {ISW_OK, ""};
    if (isw_par_init(&argc, &argv, &err) != ISW_OK || !mkdtemp(dir)) {
        fprintf(stderr, "setup: %s\n", err.msg);
        return 1;
    }
    char job[512], other[512], out1[512], out2[512];
    write_job("a.job", 2, job, sizeof job);
    write_job("b.job", 3, other, sizeof other);
    snprintf(out1, sizeof out1, "%s/one.h5", dir);
    snprintf(out2, sizeof out2, "%s/two.h5", dir);
    test_run_and_rerun(job, out1);
    test_resume(job, out2, out1);
    test_stale(other, out1);
    test_plan(job);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) fprintf(stderr, "note: %s left behind\n", dir);
    isw_par_finalize();
    return check_report("run");
}
