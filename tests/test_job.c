/* test_job.c - the job-file parser: every error path (status, "file:line", key), exact decimal
 * ranges, case order and union, the hash's invariance and sensitivity, the shipped jobs, record
 * file listing, and every allocation failure. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/job.h"

/* A valid job, 10 lines; malformed jobs below prepend or append to it. */
#define M                                                                                          \
    "[grid a]\n"       /* 1 */                                                                     \
    "C = 0\n"          /* 2 */                                                                     \
    "K = 100\n"        /* 3 */                                                                     \
    "h1h0 = 1.0/0.8\n" /* 4 */                                                                     \
    "mu0 = 0.005\n"    /* 5 */                                                                     \
    "r = 0.01\n"       /* 6 */                                                                     \
    "[records]\n"      /* 7 */                                                                     \
    "source = synth\n" /* 8 */                                                                     \
    "[levels]\n"       /* 9 */                                                                     \
    "pga = 0.1, 0.2\n" /* 10 */

/* M without [levels] (8 lines). */
#define M8                                                                                         \
    "[grid a]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n[records]\nsource = synth\n"
/* M without [records] and [levels] (6 lines). */
#define M6 "[grid a]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n"
/* A prefix grid b: complete but for what the entry adds. */
#define GB(x) "[grid b]\n" x

typedef struct bad_job {
    const char *text;
    isw_status code;
    const char *where; /* "t.job:LINE:" */
    const char *what;  /* the key (or section) and/or a word of the problem */
} bad_job;

static const bad_job bad_jobs[] = {
    /* syntax and structure */
    {"this is not ini\n" M, ISW_ERR_PARSE, "t.job:1:", "syntax error"},
    {M "[grid c\nC = 0\n", ISW_ERR_PARSE, "t.job:11:", "syntax error"},
    {"C = 0\n" M, ISW_ERR_PARSE, "t.job:1:", "'C'"},
    {"[foo]\nx = 1\n" M, ISW_ERR_PARSE, "t.job:1:", "unknown section [foo]"},
    {"[foo]\n" M, ISW_ERR_PARSE, "t.job:1:", "[foo]"},
    {"[grid]\n" M, ISW_ERR_PARSE, "t.job:1:", "needs a name"},
    {"[grid a/b]\n" M, ISW_ERR_PARSE, "t.job:1:", "grid name"},
    {"[job x]\n" M, ISW_ERR_PARSE, "t.job:1:", "takes no name"},
    {"[job] extra\n" M, ISW_ERR_PARSE, "t.job:1:", "text after"},
    {M "[records]\nsource = synth\n", ISW_ERR_PARSE, "t.job:11:", "duplicate section [records]"},
    {M "[grid a]\nC = 0\n", ISW_ERR_PARSE, "t.job:11:", "duplicate section [grid a]"},
    {M "[job]\n[job]\n", ISW_ERR_PARSE, "t.job:12:", "duplicate section [job]"},
    {GB("C = 0\nkk = 1\n") M, ISW_ERR_PARSE, "t.job:3:", "key 'kk': unknown key"},
    {GB("C = 0\nC = 1\n") M, ISW_ERR_PARSE, "t.job:3:", "key 'C': duplicate key"},
    {GB("C = 0\nc = 1\n") M, ISW_ERR_PARSE, "t.job:3:", "key 'C': duplicate key"},
    {M "[output]\npeaks = yes\n  peaks = no\n", ISW_ERR_PARSE, "t.job:13:", "'peaks': duplicate"},
    {GB("= 5\n") M, ISW_ERR_PARSE, "t.job:2:", "empty key"},
    {"[grid b]\n" M, ISW_ERR_PARSE, "t.job:1:", "[grid b]: empty grid"},
    {M6 "[levels]\npga = 0.1\n", ISW_ERR_PARSE, "t.job:1:", "missing section [records]"},
    {M8, ISW_ERR_PARSE, "t.job:1:", "missing section [levels]"},
    {"[records]\nsource = synth\n[levels]\npga = 0.1\n", ISW_ERR_PARSE, "t.job:1:", "no [grid"},
    /* numbers, lists, ranges */
    {GB("C = abc\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C': 'abc' is not a number"},
    {GB("C = 0x10\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C'"},
    {GB("C = nan\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C'"},
    {GB("C = inf\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C'"},
    {GB("C = 1e\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C'"},
    {GB("C = 1e999\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C'"},
    {GB("C = 5 kN\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C'"},
    {GB("C =\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C': empty list"},
    {GB("C = 1,,2\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C': empty item"},
    {GB("C = 1,\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'C': empty item"},
    {GB("C = 0:10:3\n") M, ISW_ERR_PARSE, "t.job:2:", "whole number of steps"},
    {GB("C = 0:10\n") M, ISW_ERR_PARSE, "t.job:2:", "start:stop:step"},
    {GB("C = 0:10:5:1\n") M, ISW_ERR_PARSE, "t.job:2:", "start:stop:step"},
    {GB("C = 10:0:1\n") M, ISW_ERR_PARSE, "t.job:2:", "below start"},
    {GB("C = 0:10:0\n") M, ISW_ERR_PARSE, "t.job:2:", "step must be > 0"},
    {GB("C = 0:10:-1\n") M, ISW_ERR_PARSE, "t.job:2:", "step must be > 0"},
    {GB("C = 0:x:1\n") M, ISW_ERR_PARSE, "t.job:2:", "'x' is not a number"},
    {GB("C = 0:1000000:1\n") M, ISW_ERR_RANGE, "t.job:2:", "more than"},
    {GB("C = 0, 50, 0\n") M, ISW_ERR_PARSE, "t.job:2:", "appears twice"},
    {GB("C = 0:100:50, 50\n") M, ISW_ERR_PARSE, "t.job:2:", "appears twice"},
    /* physically impossible values */
    {GB("C = -1\n") M, ISW_ERR_RANGE, "t.job:2:", "key 'C'"},
    {GB("C = 0\nK = -100\n") M, ISW_ERR_RANGE, "t.job:3:", "key 'K'"},
    {GB("C = 0\nK = 1\nh1h0 = 0/0.1\n") M, ISW_ERR_RANGE, "t.job:4:", "key 'h1h0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1/-0.1\n") M, ISW_ERR_RANGE, "t.job:4:", "key 'h1h0'"},
    {GB("C = 0\nK = 1\nh1 = 0\nh0 = 0\n") M, ISW_ERR_RANGE, "t.job:4:", "key 'h1'"},
    {GB("C = 0\nK = 1\nh1 = 1\nh0 = -1\n") M, ISW_ERR_RANGE, "t.job:5:", "key 'h0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1/1\nmu0 = -0.1\n") M, ISW_ERR_RANGE, "t.job:5:", "key 'mu0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1/1\nmu0 = 0\nr = -1\n") M, ISW_ERR_RANGE, "t.job:6:", "key 'r'"},
    {GB("law = variable\nC = 0\nK = 1\nh1h0 = 1/1\nvd = -1\n") M, ISW_ERR_RANGE,
     "t.job:6:", "key 'vd'"},
    /* N = m g + K (h1 - h0) = 2943 - 600 * 19.9 < 0: uplift at rest */
    {GB("C = 0\nK = 600\nh1h0 = 0.1/20\nmu0 = 0\nr = 0\n") M, ISW_ERR_RANGE, "t.job:4:", "uplift"},
    {"[job]\nmass = 0\n" M, ISW_ERR_RANGE, "t.job:2:", "key 'mass'"},
    {"[job]\nmass = -300\n" M, ISW_ERR_RANGE, "t.job:2:", "key 'mass'"},
    {"[job]\ng = 0\n" M, ISW_ERR_RANGE, "t.job:2:", "key 'g'"},
    {"[job]\nname =\n" M, ISW_ERR_PARSE, "t.job:2:", "key 'name'"},
    /* grid structure */
    {GB("law = linear\n") M, ISW_ERR_PARSE, "t.job:2:", "key 'law'"},
    {GB("C = 0\n") M, ISW_ERR_PARSE, "t.job:1:", "missing key 'K'"},
    {GB("K = 0\n") M, ISW_ERR_PARSE, "t.job:1:", "missing key 'C'"},
    {GB("C = 0\nK = 1\n") M, ISW_ERR_PARSE, "t.job:1:", "missing key 'h1'"},
    {GB("C = 0\nK = 1\nh1 = 1\n") M, ISW_ERR_PARSE, "t.job:1:", "missing key 'h0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1/1\nr = 0\n") M, ISW_ERR_PARSE, "t.job:1:", "missing key 'mu0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1/1\nmu0 = 0\n") M, ISW_ERR_PARSE, "t.job:1:", "missing key 'r'"},
    {GB("law = variable\nC = 0\nK = 1\nh1h0 = 1/1\n") M, ISW_ERR_PARSE,
     "t.job:1:", "missing key 'vd'"},
    {GB("C = 0\nK = 1\nh1h0 = 1.0-0.8\n") M, ISW_ERR_PARSE, "t.job:4:", "key 'h1h0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1.0/x\n") M, ISW_ERR_PARSE, "t.job:4:", "key 'h1h0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1.0/0.8,\n") M, ISW_ERR_PARSE, "t.job:4:", "key 'h1h0'"},
    {GB("C = 0\nK = 1\nh1h0 =\n") M, ISW_ERR_PARSE, "t.job:4:", "key 'h1h0'"},
    {GB("C = 0\nK = 1\nh1h0 = 1/0.5, 1/0.5\n") M, ISW_ERR_PARSE, "t.job:4:", "appears twice"},
    {GB("C = 0\nK = 1\nh1h0 = 1/1\nh1 = 1\n") M, ISW_ERR_PARSE, "t.job:5:", "key 'h1'"},
    {GB("C = 0\nK = 1\nh1h0 = 1/1\nmu0 = 0\nr = 0\nvd = 0.1\n") M, ISW_ERR_PARSE,
     "t.job:7:", "key 'vd'"},
    {GB("law = variable\nC = 0\nK = 1\nh1h0 = 1/1\nr = 0\nvd = 0.1\n") M, ISW_ERR_PARSE,
     "t.job:6:", "key 'r'"},
    /* the whole reason, from the law table: the owner of the key, the grid's law and its key */
    {GB("C = 0\nK = 1\nh1h0 = 1/1\nmu0 = 0\nr = 0\nvd = 0.1\n") M, ISW_ERR_PARSE,
     "t.job:7:", "only valid with law = variable (law const takes r)"},
    {GB("law = variable\nC = 0\nK = 1\nh1h0 = 1/1\nr = 0\nvd = 0.1\n") M, ISW_ERR_PARSE,
     "t.job:6:", "only valid with law = const (law variable takes vd)"},
    /* levels */
    {M8 "[levels]\npga = 0, 0.1\n", ISW_ERR_RANGE, "t.job:10:", "key 'pga'"},
    {M8 "[levels]\npga = -0.1\n", ISW_ERR_RANGE, "t.job:10:", "key 'pga'"},
    {M8 "[levels]\npga = 0.2, 0.1\n", ISW_ERR_RANGE, "t.job:10:", "must increase"},
    {M8 "[levels]\npga = 0.1, 0.1\n", ISW_ERR_PARSE, "t.job:10:", "appears twice"},
    /* levels are in g: percent written for g is refused unless max_level allows it */
    {M8 "[levels]\npga = 10:100:10\n", ISW_ERR_RANGE, "t.job:10:", "percent"},
    {M8 "[levels]\npga = 0.5, 3.5\n", ISW_ERR_RANGE, "t.job:10:", "3.5 g exceed 3 g"},
    {M8 "[levels]\npga = 10:100:10\nmax_level = 50\n", ISW_ERR_RANGE, "t.job:10:", "50 g"},
    {M8 "[levels]\npga = 0.1\nmax_level = 0\n", ISW_ERR_RANGE, "t.job:11:", "'max_level'"},
    {M8 "[levels]\npga =\n", ISW_ERR_PARSE, "t.job:10:", "key 'pga': empty list"},
    {M8 "[levels]\n", ISW_ERR_PARSE, "t.job:9:", "missing key 'pga'"},
    /* damage states */
    {M "[damage_states]\nacc = 0.25, 0.5, 0.75\n", ISW_ERR_RANGE, "t.job:12:", "key 'acc'"},
    {M "[damage_states]\ndisp = 0.2, 0.4, 0.8, 1.6, 3.2\n", ISW_ERR_RANGE,
     "t.job:12:", "key 'disp'"},
    {M "[damage_states]\nresid = 0.04, 0.02, 0.08, 0.16\n", ISW_ERR_RANGE,
     "t.job:12:", "key 'resid'"},
    {M "[damage_states]\nacc = 0, 0.5, 0.75, 1\n", ISW_ERR_RANGE, "t.job:12:", "key 'acc'"},
    /* a measure word the table does not have (test_bad_table checks that premise) */
    {M "[damage_states]\njerk = 1, 2, 3, 4\n", ISW_ERR_PARSE, "t.job:12:", "key 'jerk'"},
    /* integration */
    {M "[integration]\nmethod = rk4\n", ISW_ERR_PARSE, "t.job:12:", "key 'method'"},
    {M "[integration]\nsubsteps = 0\n", ISW_ERR_RANGE, "t.job:12:", "key 'substeps'"},
    {M "[integration]\nsubsteps = 1.5\n", ISW_ERR_PARSE, "t.job:12:", "key 'substeps'"},
    {M "[integration]\nsubsteps = -2\n", ISW_ERR_PARSE, "t.job:12:", "key 'substeps'"},
    {M "[integration]\ntail = -1\n", ISW_ERR_RANGE, "t.job:12:", "key 'tail'"},
    /* output */
    {M "[output]\npeaks = maybe\n", ISW_ERR_PARSE, "t.job:12:", "key 'peaks'"},
    {M "[output]\ncheckpoint_interval = 0\n", ISW_ERR_RANGE,
     "t.job:12:", "key 'checkpoint_interval'"},
    {M "[output]\ncases_per_item = 0\n", ISW_ERR_RANGE, "t.job:12:", "key 'cases_per_item'"},
    {M "[output]\ncases_per_item = 99999999999999999999999\n", ISW_ERR_RANGE,
     "t.job:12:", "key 'cases_per_item'"},
    /* records */
    {M6 "[records]\nsource = web\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:8:", "key 'source'"},
    {M6 "[records]\ncount = 3\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:7:", "missing key 'source'"},
    {M6 "[records]\nsource = synth\ncount = 0\n[levels]\npga = 0.1\n", ISW_ERR_RANGE,
     "t.job:9:", "key 'count'"},
    {M6 "[records]\nsource = synth\nseed = x\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:9:", "key 'seed'"},
    {M6 "[records]\nsource = synth\npath = x\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:9:", "key 'path'"},
    {M6 "[records]\nsource = files\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:7:", "missing key 'path'"},
    {M6 "[records]\nsource = files\npath = @\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:9:", "key 'path'"},
    {M6 "[records]\nsource = files\npath = d\ncount = 2\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:10:", "key 'count'"},
    {M6 "[records]\nsource = files\npath = d\nmodel = matched\n[levels]\npga = 0.1\n",
     ISW_ERR_PARSE, "t.job:10:", "key 'model'"},
    {M6 "[records]\nsource = synth\nmodel = gauss\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:9:", "key 'model'"},
    {M6 "[records]\nsource = files\npath = d\nformat = csv\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:10:", "key 'format'"},
    {M6 "[records]\nsource = files\npath = d\nformat = txt1\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:7:", "missing key 'dt'"},
    {M6 "[records]\nsource = files\npath = d\nformat = txt1\ndt = 0\n[levels]\npga = 0.1\n",
     ISW_ERR_RANGE, "t.job:11:", "key 'dt'"},
    {M6 "[records]\nsource = files\npath = d\nformat = at2\ndt = 0.01\n[levels]\npga = 0.1\n",
     ISW_ERR_PARSE, "t.job:11:", "key 'dt'"},
    {M6 "[records]\nsource = files\npath = d\nunit = ft/s2\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:10:", "key 'unit'"},
    {M6 "[records]\nsource = files\npath = d\nexclude = a,,b\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:10:", "key 'exclude'"},
    {M6 "[records]\nsource = files\npath = @l.txt\nexclude = a\n[levels]\npga = 0.1\n",
     ISW_ERR_PARSE, "t.job:10:", "key 'exclude'"},
    {GB("C = -9000000000000000000:9000000000000000000:1\n") M, ISW_ERR_RANGE,
     "t.job:2:", "more than"},
    {M6 "[records]\nsource = library\npath = l.h5\nunit = g\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:10:", "key 'unit'"},
    {M6 "[records]\nsource = synth\nmax_pga = 10\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:9:", "key 'max_pga'"},
    {M6 "[records]\nsource = files\npath = d\nmax_pga = -1\n[levels]\npga = 0.1\n", ISW_ERR_RANGE,
     "t.job:10:", "key 'max_pga'"},
    /* target */
    {M "[target]\nspectrum = asce7\n", ISW_ERR_PARSE, "t.job:12:", "key 'spectrum'"},
    {M "[target]\nsite_class = V\n", ISW_ERR_PARSE, "t.job:12:", "key 'site_class'"},
    {M "[target]\ndesign_group = 4\n", ISW_ERR_RANGE, "t.job:12:", "key 'design_group'"},
    {M "[target]\ndamping = 0\n", ISW_ERR_RANGE, "t.job:12:", "key 'damping'"},
    {M "[target]\ndamping = 1\n", ISW_ERR_RANGE, "t.job:12:", "key 'damping'"},
    {M "[target]\nbeyond_6s = maybe\n", ISW_ERR_PARSE, "t.job:12:", "key 'beyond_6s'"},
    {M "[target]\nspectrum = file\n", ISW_ERR_PARSE, "t.job:11:", "missing key 'file'"},
    {M "[target]\nfile = t.txt\n", ISW_ERR_PARSE, "t.job:12:", "key 'file'"},
    {M "[target]\nspectrum = file\nfile = t.txt\nsite_class = II\n", ISW_ERR_PARSE,
     "t.job:14:", "key 'site_class'"},
    /* scaling */
    {M "[scaling]\nmethod = best\n", ISW_ERR_PARSE, "t.job:12:", "key 'method'"},
    {M "[scaling]\nband = 6:0.1\n", ISW_ERR_RANGE, "t.job:12:", "key 'band'"},
    {M "[scaling]\nband = 0.1\n", ISW_ERR_PARSE, "t.job:12:", "key 'band'"},
    {M "[scaling]\nperiods = 1\n", ISW_ERR_RANGE, "t.job:12:", "key 'periods'"},
    {M "[scaling]\ngrid = random\n", ISW_ERR_PARSE, "t.job:12:", "key 'grid'"},
    {M "[scaling]\npeak = hermite\n", ISW_ERR_PARSE, "t.job:12:", "sub-steps|in-step"},
    {M "[scaling]\nt1 = 4\n", ISW_ERR_PARSE, "t.job:12:", "key 't1'"},
    {M "[scaling]\nmethod = sat1\n", ISW_ERR_PARSE, "t.job:11:", "missing key 't1'"},
    {M "[scaling]\nmethod = sat1\nt1 = 0\n", ISW_ERR_RANGE, "t.job:13:", "key 't1'"},
    {M "[scaling]\nmethod = pga\nband = 0.1:6\n", ISW_ERR_PARSE, "t.job:13:", "key 'band'"},
    /* Sa(T1) levels and factor limits */
    {M8 "[scaling]\nmethod = sa\n[levels]\nsa = 0.1\n", ISW_ERR_PARSE,
     "t.job:9:", "missing key 't1'"},
    {M8 "[scaling]\nmethod = sa\nt1 = 2\n[levels]\npga = 0.1\n", ISW_ERR_PARSE,
     "t.job:13:", "key 'pga': only valid without [scaling] method = sa"},
    {M8 "[scaling]\nmethod = sa\nt1 = 2\n[levels]\n", ISW_ERR_PARSE,
     "t.job:12:", "missing key 'sa'"},
    {M8 "[levels]\nsa = 0.1\n", ISW_ERR_PARSE, "t.job:10:", "key 'sa': only valid with [scaling]"},
    {M8 "[scaling]\nmethod = sa\nt1 = 0\n[levels]\nsa = 0.1\n", ISW_ERR_RANGE,
     "t.job:11:", "key 't1'"},
    {M "[scaling]\nmax_factor = 0\n", ISW_ERR_RANGE, "t.job:12:", "key 'max_factor'"},
    {M "[scaling]\nmin_factor = -1\n", ISW_ERR_RANGE, "t.job:12:", "key 'min_factor'"},
    {M "[scaling]\nmin_factor = 2\nmax_factor = 1\n", ISW_ERR_RANGE,
     "t.job:13:", "key 'max_factor': 1 is below min_factor 2"},
    {M "[scaling]\noutside = drop\n", ISW_ERR_PARSE,
     "t.job:12:", "key 'outside': only valid with min_factor or max_factor"},
    {M "[scaling]\nmax_factor = 4\noutside = skip\n", ISW_ERR_PARSE,
     "t.job:13:", "'skip' is not one of refuse|drop"},
    /* M's levels 0.1-0.2 g span a factor 2: limits 1-1.5 leave no record room */
    {M "[scaling]\nmin_factor = 1\nmax_factor = 1.5\n", ISW_ERR_RANGE,
     "t.job:13:", "no record can keep its factor within 1-1.5"},
    /* case sampling */
    {"[job]\ncase_stride = 0\n" M, ISW_ERR_RANGE, "t.job:2:", "key 'case_stride'"},
    {"[job]\ncase_stride = -2\n" M, ISW_ERR_PARSE, "t.job:2:", "key 'case_stride'"},
    {"[job]\ncase_offset = 0\n" M, ISW_ERR_PARSE, "t.job:2:", "no effect"},
    {"[job]\ncase_stride = 4\ncase_offset = 4\n" M, ISW_ERR_RANGE, "t.job:3:", "case_offset"},
    {"[job]\ncase_stride = 4\ncase_offset = 1\n" M, ISW_ERR_RANGE, "t.job:3:", "only 1 cases"},
};

static void test_bad_table(void)
{
    CHECK(isw_measure_parse("jerk") < 0);
    for (size_t i = 0; i < sizeof bad_jobs / sizeof bad_jobs[0]; i++) {
        isw_job *job = (isw_job *)1;
        isw_err err;
        isw_status st =
            isw_job_parse(bad_jobs[i].text, strlen(bad_jobs[i].text), "t.job", &job, &err);
        if (st != bad_jobs[i].code || !strstr(err.msg, bad_jobs[i].where) ||
            !strstr(err.msg, bad_jobs[i].what))
            fprintf(stderr, "bad[%zu]: status %d (want %d): %s\n", i, (int)st,
                    (int)bad_jobs[i].code, err.msg);
        CHECK(st == bad_jobs[i].code);
        CHECK(err.code == bad_jobs[i].code);
        CHECK_STR_CONTAINS(err.msg, bad_jobs[i].where);
        CHECK_STR_CONTAINS(err.msg, bad_jobs[i].what);
        CHECK(job == NULL);
    }
}

static isw_job *parse_ok(const char *text, const char *path)
{
    isw_job *job = NULL;
    isw_err err;
    isw_status st = isw_job_parse(text, strlen(text), path, &job, &err);
    if (st != ISW_OK) fprintf(stderr, "unexpected error: %s\n", err.msg);
    CHECK(st == ISW_OK);
    return job;
}

static void test_syntax_odds(void)
{
    /* A line longer than inih's buffer is an error, not two lines. */
    char big[600];
    snprintf(big, sizeof big, M "[job]\nname = %0300d\n", 7);
    isw_job *job = (isw_job *)1;
    isw_err err;
    CHECK(isw_job_parse(big, strlen(big), "t.job", &job, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "t.job:12:");
    CHECK_STR_CONTAINS(err.msg, "longer than");
    /* The longest accepted line is 198 characters. */
    char edge[600];
    snprintf(edge, sizeof edge, M "[job]\nname = %0191d\n", 7);
    CHECK(isw_job_parse(edge, strlen(edge), "t.job", &job, &err) == ISW_OK);
    CHECK(job && strlen(job->name) == 191);
    isw_job_free(job);
    snprintf(edge, sizeof edge, M "[job]\nname = %0192d\n", 7);
    CHECK(isw_job_parse(edge, strlen(edge), "t.job", &job, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "longer than 198");
    /* A job at the file system root resolves paths without '//'. */
    job = parse_ok(M6 "[records]\nsource = files\npath = d\n[levels]\npga = 0.1\n", "/x.job");
    if (job) CHECK(strcmp(job->records.path_abs, "/d") == 0);
    isw_job_free(job);
    /* A NUL byte inside the given length. */
    char nul[] = M "[job]\nname = a\0b\n";
    CHECK(isw_job_parse(nul, sizeof nul - 1, "t.job", &job, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "t.job:12:");
    /* The length bounds the text: what follows is not read. */
    const char *cut = M "[bogus]\n";
    CHECK(isw_job_parse(cut, strlen(M), "t.job", &job, &err) == ISW_OK);
    isw_job_free(job);
    /* No path: messages name "<string>". */
    CHECK(isw_job_parse("[x]\n", 4, NULL, &job, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "<string>:1:");
    job = parse_ok(M, NULL);
    if (job)
        CHECK(strcmp(job->name, "job") == 0 && strcmp(job->path, "<string>") == 0 &&
              strcmp(job->dir, ".") == 0);
    isw_job_free(job);
    /* err may be NULL. */
    CHECK(isw_job_parse("[x]\n", 4, NULL, &job, NULL) == ISW_ERR_PARSE);
    CHECK(job == NULL);
}

static void test_defaults_and_layout(void)
{
    /* Indentation, CRLF, a BOM, both comment styles, quotes, case-insensitive names. */
    const char *t = "\xEF\xBB\xBF; comment\r\n"
                    "# comment\r\n"
                    "[Grid a]\r\n"
                    "   C = 0, 50   ; inline\r\n"
                    "\tK = 100 # inline\r\n"
                    "  H1H0 = \"1.0/0.8, 0.5/0.4\"\r\n"
                    "mu0 = 0.005\r\n"
                    "r = 0.01\r\n"
                    "[RECORDS]\r\n"
                    "source = SYNTH\r\n"
                    "[levels]\r\n"
                    "pga = 0.1\r\n";
    isw_job *job = parse_ok(t, "dir/x.job");
    if (!job) return;
    CHECK(job->ncases == 4);
    CHECK(strcmp(job->name, "x") == 0);
    CHECK(strcmp(job->dir, "dir") == 0);
    CHECK(job->mass_t == 300.0 && job->g_mps2 == 9.81);
    CHECK(job->records.source == ISW_RECSRC_SYNTH && job->records.count == 20 &&
          job->records.seed == 1);
    CHECK(job->target.kind == ISW_TARGET_GB50011 && job->target.site_class == ISW_SITE_III &&
          job->target.design_group == 1 && job->target.damping == 0.05 &&
          job->target.beyond_6s == ISW_GB_TAIL_SD);
    CHECK(job->scaling.method == ISW_SCALE_LOGLS && job->scaling.band_lo_s == 0.1 &&
          job->scaling.band_hi_s == 6.0 && job->scaling.periods == 100 &&
          job->scaling.grid == ISW_PGRID_LOG && job->scaling.peak == ISW_PEAK_SUBSTEPS);
    CHECK(job->ds[0][0] == 0.25 && job->ds[1][3] == 1.6 && job->ds[2][1] == 0.04);
    CHECK(job->kopts.method == ISW_METHOD_EVENT && job->kopts.substeps == 1 &&
          job->kopts.tail_s == 60.0);
    CHECK(job->keep_peaks == 0 && job->checkpoint_interval_s == 30.0 && job->cases_per_item == 16);
    CHECK(job->text_len == strlen(t) && memcmp(job->text, t, job->text_len) == 0);
    /* Order: mu0, C, K, (h1, h0), r; pairs in the order written. */
    CHECK(job->cases[0].c_kns_m == 0 && job->cases[0].h1_m == 1.0 && job->cases[0].h0_m == 0.8);
    CHECK(job->cases[1].c_kns_m == 0 && job->cases[1].h1_m == 0.5 && job->cases[1].h0_m == 0.4);
    CHECK(job->cases[2].c_kns_m == 50 && job->cases[2].h1_m == 1.0);
    isw_job_free(job);

    /* Every option set away from its default. */
    const char *u = "[job]\nname = my job\nmass = 150\ng = 9.80665\n"
                    "[grid v]\nlaw = variable\nC = 10\nK = 100\nh1 = 1.0\nh0 = 0.6, 0.8\n"
                    "vd = 0.001\n"
                    "[records]\nsource = files\npath = @lists/suite.txt\nformat = txt1\n"
                    "dt = 0.01\nunit = cm/s2\n"
                    "[target]\nspectrum = file\nfile = /abs/t.txt\ndamping = 0.02\n"
                    "[scaling]\nmethod = sat1\nt1 = 4.5\npeak = In-Step\n"
                    "[levels]\npga = 0.1:0.3:0.1, 0.5\n"
                    "[damage_states]\nacc = 1, 2, 3, 4\n"
                    "[integration]\nmethod = paper\nsubsteps = 16\ntail = 0\n"
                    "[output]\npeaks = yes\ncheckpoint_interval = 5\ncases_per_item = 3\n";
    job = parse_ok(u, "jobs/u.job");
    if (!job) return;
    CHECK(strcmp(job->name, "my job") == 0);
    CHECK(job->ncases == 2 && job->cases[0].law == ISW_LAW_VAR && job->cases[0].mu0 == 0 &&
          job->cases[1].h0_m == 0.8 && job->cases[0].vd_per_m == 0.001 &&
          job->cases[0].r_per_m == 0 && job->cases[0].mass_t == 150 &&
          job->cases[0].g_mps2 == 9.80665);
    CHECK(job->records.source == ISW_RECSRC_FILES && job->records.is_list &&
          strcmp(job->records.path, "lists/suite.txt") == 0 &&
          strcmp(job->records.path_abs, "jobs/lists/suite.txt") == 0 &&
          job->records.opts.format == ISW_FMT_TXT1 && job->records.opts.dt_s == 0.01);
    CHECK_NEAR(job->records.opts.unit_g, 0.01 / 9.80665, 1e-18);
    CHECK(job->target.kind == ISW_TARGET_TABLE && strcmp(job->target.file_abs, "/abs/t.txt") == 0 &&
          job->target.damping == 0.02);
    CHECK(job->scaling.method == ISW_SCALE_SAT1 && job->scaling.t1_s == 4.5 &&
          job->scaling.peak == ISW_PEAK_INSTEP);
    CHECK(job->nlevels == 4 && job->levels_g[2] == 0.3 && job->levels_g[3] == 0.5);
    CHECK(job->ds[0][3] == 4 && job->ds[1][0] == 0.2);
    CHECK(job->kopts.method == ISW_METHOD_PAPER && job->kopts.substeps == 16 &&
          job->kopts.tail_s == 0);
    CHECK(job->keep_peaks == 1 && job->checkpoint_interval_s == 5 && job->cases_per_item == 3);
    CHECK(isw_job_analyses(job, 7) == 2 * 7 * 4);
    isw_job_free(job);
    /* the single-precision common step is a method of its own */
    job = parse_ok(M "[integration]\nmethod = event32\n", "t.job");
    if (!job) return;
    CHECK(job->kopts.method == ISW_METHOD_EVENT32);
    isw_job_free(job);
    /* the built-in suite's generator: boore03 unless model = matched */
    job = parse_ok(M, "t.job");
    if (!job) return;
    CHECK(job->records.model == ISW_SYNTH_BOORE03);
    isw_job_free(job);
    job = parse_ok(M6 "[records]\nsource = synth\nmodel = matched\n[levels]\npga = 0.1\n", "t.job");
    if (!job) return;
    CHECK(job->records.model == ISW_SYNTH_MATCHED);
    CHECK(strcmp(isw_job_synth_model_name(job->records.model), "matched") == 0);
    isw_job_free(job);
}

/* One unit spelling for every reader: the job accepts the names isw_record_unit_parse does,
 * gal as cm/s2; max_pga and max_level are read. */
static void test_units_and_limits(void)
{
    static const char *const names[] = {"g", "m/s2", "cm/s2", "gal", "mm/s2", "CM/S2"};
    static const double mps2[] = {0, 1, 0.01, 0.01, 0.001, 0.01};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 M6 "[records]\nsource = files\npath = d\nunit = %s\n[levels]\npga = 0.1\n",
                 names[i]);
        isw_job *j = parse_ok(text, "u.job");
        if (!j) continue;
        CHECK(j->records.opts.unit_g == (i == 0 ? 1.0 : mps2[i] / j->g_mps2));
        CHECK(j->records.opts.max_pga_g == 0); /* the reader's default limit */
        isw_job_free(j);
    }
    isw_job *j = parse_ok(M6 "[records]\nsource = files\npath = d\nmax_pga = 12\n"
                             "[levels]\npga = 10:100:10\nmax_level = 100\n",
                          "u.job");
    if (j) CHECK(j->records.opts.max_pga_g == 12 && j->nlevels == 10);
    isw_job_free(j);
}

/* The tail of the GB 50011 target beyond 6 s: constant spectral displacement by default, the
 * former linear extension under either of its names. */
static void test_tail_words(void)
{
    static const struct {
        const char *word;
        isw_gb_tail tail;
    } w[] = {{"constant_sd", ISW_GB_TAIL_SD},
             {"extend", ISW_GB_TAIL_LINEAR},
             {"linear", ISW_GB_TAIL_LINEAR},
             {"clamp", ISW_GB_TAIL_CLAMP},
             {"none", ISW_GB_TAIL_NONE}};
    for (size_t i = 0; i < sizeof w / sizeof w[0]; i++) {
        char text[512];
        snprintf(text, sizeof text, "%s[target]\nbeyond_6s = %s\n", M, w[i].word);
        isw_job *job = parse_ok(text, "t.job");
        CHECK(job && job->target.beyond_6s == w[i].tail);
        isw_job_free(job);
    }
    isw_job *job = parse_ok(M, "t.job");
    CHECK(job && job->target.beyond_6s == ISW_GB_TAIL_DEFAULT);
    /* the matched generator's low-cut and check grid: defaults, values, errors */
    CHECK(job && job->records.lowcut_hz == 0.05 && job->records.check_periods == 391);
    isw_job_free(job);
    job = parse_ok(M6 "[records]\nsource = synth\nmodel = matched\nlowcut = 0\ncheck_periods = 0\n"
                      "[levels]\npga = 0.1\n",
                   "t.job");
    CHECK(job && job->records.lowcut_hz == 0.0 && job->records.check_periods == 0);
    isw_job_free(job);
    static const struct {
        const char *text, *msg;
    } bad[] = {
        {M6 "[records]\nsource = synth\nmodel = matched\nlowcut = 0.5\n[levels]\npga = 0.1\n",
         "key 'lowcut'"},
        {M6 "[records]\nsource = synth\nmodel = matched\ncheck_periods = 1\n[levels]\npga = 0.1\n",
         "key 'check_periods'"},
        {M6 "[records]\nsource = synth\nlowcut = 0\n[levels]\npga = 0.1\n", "with model = boore03"},
        {M6 "[records]\nsource = files\npath = d\nlowcut = 0\n[levels]\npga = 0.1\n",
         "with source = synth"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        isw_job *j = NULL;
        isw_err err = {0};
        CHECK(isw_job_parse(bad[i].text, strlen(bad[i].text), "t.job", &j, &err) != ISW_OK);
        CHECK_STR_CONTAINS(err.msg, bad[i].msg);
        isw_job_free(j);
    }
}

static void test_ranges(void)
{
    isw_job *job = parse_ok(M8 "[levels]\npga = 0.01:1.00:0.01\n", "t.job");
    if (!job) return;
    CHECK(job->nlevels == 100);
    int exact = 1;
    for (size_t k = 1; k <= job->nlevels; k++) {
        char buf[48];
        snprintf(buf, sizeof buf, "%zu.%02zu", k / 100, k % 100);
        double want = strtod(buf, NULL);
        if (job->levels_g[k - 1] != want || job->levels_g[k - 1] != (double)k / 100.0) exact = 0;
    }
    CHECK(exact);
    isw_job_free(job);
    /* The naive start + i*step is off in the last bit here (0.1 + 2 * 0.1 != 0.3). */
    job = parse_ok(M8 "[levels]\npga = 0.1:0.7:0.1, 1e0, 12.5e-1:1.5:.25\n", "t.job");
    if (!job) return;
    const double want[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 1.0, 1.25, 1.5};
    CHECK(job->nlevels == 10);
    for (size_t i = 0; i < 10 && i < job->nlevels; i++)
        CHECK(job->levels_g[i] == want[i]);
    isw_job_free(job);
    job = parse_ok(GB("C = 0:250:50\nK = 100:600:100\nh1 = 0.5, 1\nh0 = 0.1:0.5:0.1\n"
                      "mu0 = 0.005\nr = 0:0.04:0.01\n") M,
                   "t.job");
    if (!job) return;
    CHECK(job->ncases == 6 * 6 * 2 * 5 * 5 + 1);
    CHECK(job->cases[4].r_per_m == 0.04 && job->cases[3].r_per_m == 0.03);
    CHECK(job->cases[5].h0_m == 0.2 && job->cases[5].h1_m == 0.5);
    CHECK(job->cases[25].h1_m == 1.0 && job->cases[25].h0_m == 0.1);
    isw_job_free(job);
}

static void test_union(void)
{
    /* Grid b repeats two of grid a's cases: they stay at a's positions, once. */
    const char *t = "[grid a]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0, 0.01\n"
                    "[grid b]\nC = 0, 50\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01, 0\n"
                    "[records]\nsource = synth\n[levels]\npga = 0.1\n";
    isw_job *job = parse_ok(t, "t.job");
    if (!job) return;
    CHECK(job->ncases == 4 && job->nduplicates == 2 && job->ngrids == 2);
    CHECK(strcmp(job->grids[1], "b") == 0);
    CHECK(job->case_grid[0] == 0 && job->case_grid[1] == 0 && job->case_grid[2] == 1 &&
          job->case_grid[3] == 1);
    CHECK(job->cases[0].r_per_m == 0 && job->cases[1].r_per_m == 0.01);
    CHECK(job->cases[2].c_kns_m == 50 && job->cases[2].r_per_m == 0.01);
    CHECK(job->cases[3].c_kns_m == 50 && job->cases[3].r_per_m == 0);
    isw_job_free(job);
}

/* [job] case_stride/case_offset: every stride-th case of the union (after the merge of
 * repeated cases), in order; the sample is in the hash, and unsampled hashes do not change. */
static void test_sample(void)
{
#define S7                                                                                         \
    "[grid a]\nC = 0, 50\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0:0.06:0.01\n"                 \
    "[grid b]\nC = 50\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.07, 0.01\n"                     \
    "[records]\nsource = synth\n[levels]\npga = 0.1\n"
    isw_job *full = parse_ok(S7, "t.job");
    isw_job *s3 = parse_ok("[job]\ncase_stride = 3\ncase_offset = 1\n" S7, "t.job");
    isw_job *s1 = parse_ok("[job]\ncase_stride = 1\n" S7, "t.job");
    isw_job *s3b = parse_ok("[job]\ncase_stride = 3\ncase_offset = 2\n" S7, "t.job");
    isw_job *big = parse_ok("[job]\ncase_stride = 1000\n" S7, "t.job");
    if (full && s3 && s1 && s3b && big) {
        /* 14 cases in a, 2 in b of which one (C 50, r 0.01) repeats a's: a union of 15. */
        CHECK(full->ncases == 15 && full->ncases_full == 15 && full->case_stride == 1);
        CHECK(s3->ncases == 5 && s3->ncases_full == 15);
        CHECK(s3->case_stride == 3 && s3->case_offset == 1);
        for (size_t i = 0; i < s3->ncases; i++) {
            CHECK(memcmp(&s3->cases[i], &full->cases[1 + 3 * i], sizeof s3->cases[i]) == 0);
            CHECK(s3->case_grid[i] == full->case_grid[1 + 3 * i]);
        }
        CHECK(s3->case_grid[4] == 0 && s3->cases[4].r_per_m == 0.06); /* 13: a's last */
        CHECK(s3b->ncases == 5 && s3b->cases[0].r_per_m == full->cases[2].r_per_m);
        CHECK(s3b->case_grid[4] == 1 && s3b->cases[4].r_per_m == 0.07); /* 14: grid b */
        CHECK(big->ncases == 1);
        CHECK(memcmp(&big->cases[0], &full->cases[0], sizeof big->cases[0]) == 0);
        CHECK(isw_job_hash(s1) == isw_job_hash(full));
        CHECK(isw_job_hash(s3) != isw_job_hash(full));
        CHECK(isw_job_hash(s3) != isw_job_hash(s3b));
        char *canon = NULL;
        CHECK(isw_job_canonical(s3, &canon, NULL, NULL) == ISW_OK);
        CHECK_STR_CONTAINS(canon ? canon : "", "\nsample 3 1 15\n");
        isw_free(canon);
        CHECK(isw_job_canonical(full, &canon, NULL, NULL) == ISW_OK);
        CHECK(canon && !strstr(canon, "sample"));
        isw_free(canon);
    }
    isw_job_free(full);
    isw_job_free(s3);
    isw_job_free(s1);
    isw_job_free(s3b);
    isw_job_free(big);
#undef S7
}

static uint64_t hash_of(const char *text)
{
    isw_job *job = parse_ok(text, "t.job");
    uint64_t h = job ? isw_job_hash(job) : 0;
    isw_job_free(job);
    return h;
}

static void test_hash(void)
{
    uint64_t h0 = hash_of(M);
    /* Same meaning: comments, blank lines, indentation, key and section order, spelling of
     * numbers, ranges for lists, defaults written out, job and grid names, and the checkpoint
     * interval. */
    const char *same[] = {
        "; a comment\n\n" M "\n# another\n",
        "[levels]\npga = 0.10, 2e-1\n[records]\nsource = synth\n[grid zz]\n  r = 0.010\n"
        "mu0 = 5e-3\nK = 100.0\nC = 0.0\nh1 = 1\nh0 = 0.8\n",
        "[grid a] ; g\nC = 0 ; c\nK = 100 # k\n  h1h0 = \"1.0/0.8\"\nmu0 = 0.005\nr = 0.01\n"
        "[records]\nsource = synth\n[levels]\npga = 0.1,0.2\n",
        "[job]\nname = other\nmass = 300\ng = 9.81\n" M,
        M "[damage_states]\nacc = 0.25:1:0.25\ndisp = 0.2, 0.4, 0.8, 1.6\n",
        M "[integration]\nmethod = event\nsubsteps = 1\ntail = 60\n",
        M "[output]\npeaks = no\ncheckpoint_interval = 999\ncases_per_item = 16\n",
        M "[target]\nspectrum = gb50011\nsite_class = III\ndesign_group = 1\n",
        M "[scaling]\nmethod = logls\nband = 0.1:6\nperiods = 100\ngrid = log\n",
        M "[scaling]\npeak = sub-steps\n",
        "[grid a]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n"
        "[grid b]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n"
        "[records]\nsource = synth\ncount = 20\nseed = 1\n[levels]\npga = 0.1:0.2:0.1\n",
    };
    for (size_t i = 0; i < sizeof same / sizeof same[0]; i++) {
        uint64_t h = hash_of(same[i]);
        if (h != h0) fprintf(stderr, "hash changed by same[%zu]\n", i);
        CHECK(h == h0);
    }
    /* Any change of meaning changes it. */
    const char *diff[] = {
        "[grid a]\nC = 1\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n[records]\n"
        "source = synth\n[levels]\npga = 0.1, 0.2\n",
        "[grid a]\nC = 0\nK = 100\nh1h0 = 1.0/0.7\nmu0 = 0.005\nr = 0.01\n[records]\n"
        "source = synth\n[levels]\npga = 0.1, 0.2\n",
        "[grid a]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01, 0\n[records]\n"
        "source = synth\n[levels]\npga = 0.1, 0.2\n",
        M8 "[levels]\npga = 0.1, 0.21\n",
        M8 "[levels]\npga = 0.1\n",
        "[job]\nmass = 301\n" M,
        "[job]\ng = 9.80665\n" M,
        M6 "[records]\nsource = synth\ncount = 21\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = synth\nseed = 2\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = synth\nmodel = matched\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = synth\nmodel = matched\nlowcut = 0\n[levels]\npga = 0.1, 0.2\n",
        M6
        "[records]\nsource = synth\nmodel = matched\ncheck_periods = 0\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = files\npath = d\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = files\npath = e\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = files\npath = @d\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = files\npath = d\nexclude = M*\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = files\npath = d\nunit = m/s2\n[levels]\npga = 0.1, 0.2\n",
        M6 "[records]\nsource = library\npath = d\n[levels]\npga = 0.1, 0.2\n",
        M "[damage_states]\nacc = 0.25, 0.5, 0.75, 1.01\n",
        M "[damage_states]\nresid = 0.02, 0.04, 0.08, 0.17\n",
        M "[integration]\nmethod = paper\n",
        M "[integration]\nmethod = event32\n",
        M "[integration]\nsubsteps = 2\n",
        M "[integration]\ntail = 30\n",
        M "[output]\npeaks = yes\n",
        M "[output]\ncases_per_item = 4\n",
        M "[target]\ndesign_group = 2\n",
        M "[target]\nsite_class = II\n",
        M "[target]\ndamping = 0.02\n",
        M "[target]\nbeyond_6s = clamp\n",
        M "[target]\nbeyond_6s = extend\n",
        M "[target]\nspectrum = file\nfile = t.txt\n",
        M "[scaling]\nmethod = pga\n",
        M "[scaling]\nband = 0.2:6\n",
        M "[scaling]\nperiods = 200\n",
        M "[scaling]\ngrid = uniform\n",
        M "[scaling]\npeak = in-step\n",
        M "[scaling]\nmethod = sat1\nt1 = 2\n",
        M8 "[scaling]\nmethod = sa\nt1 = 2\n[levels]\nsa = 0.1, 0.2\n",
        M8 "[scaling]\nmethod = sa\nt1 = 2.5\n[levels]\nsa = 0.1, 0.2\n",
        M "[scaling]\nmax_factor = 10\n",
        M "[scaling]\nmax_factor = 10\noutside = drop\n",
        M "[scaling]\nmin_factor = 0.1\nmax_factor = 10\n",
        "[grid a]\nlaw = variable\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nvd = 0.01\n"
        "[records]\nsource = synth\n[levels]\npga = 0.1, 0.2\n",
        /* the same cases in another order: a different case axis */
        M6 "[grid b]\nC = 5\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n"
           "[records]\nsource = synth\n[levels]\npga = 0.1, 0.2\n",
        GB("C = 5\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0.01\n") M,
    };
    uint64_t seen[64];
    size_t nseen = 0;
    seen[nseen++] = h0;
    for (size_t i = 0; i < sizeof diff / sizeof diff[0]; i++) {
        uint64_t h = hash_of(diff[i]);
        int fresh = 1;
        for (size_t j = 0; j < nseen; j++)
            fresh &= h != seen[j];
        if (!fresh) fprintf(stderr, "hash not changed (or collides) for diff[%zu]\n", i);
        CHECK(fresh);
        seen[nseen++] = h;
    }
    /* outside = refuse is the default */
    CHECK(hash_of(M "[scaling]\nmax_factor = 10\n") ==
          hash_of(M "[scaling]\nmax_factor = 10\noutside = refuse\n"));
    /* The canonical text is what is hashed, and it is exact. */
    isw_job *job = parse_ok(M, "t.job");
    char *c = NULL;
    size_t n = 0;
    if (job && isw_job_canonical(job, &c, &n, NULL) == ISW_OK) {
        CHECK(n == strlen(c));
        CHECK_STR_CONTAINS(c, "isosweep-job 1\n");
        CHECK_STR_CONTAINS(c, "levels 2 0x1.999999999999ap-4 0x1.999999999999ap-3\n");
        /* the spectral peak convention is always there (jobs hashed without it are refused) */
        CHECK_STR_CONTAINS(c, "\nscaling 0 0 100 peak 0 ");
    }
    CHECK(c != NULL);
    isw_free(c);
    isw_job_free(job);
}

static isw_job *load_shipped(const char *name)
{
    const char *src = getenv("ISW_SOURCE_DIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/jobs/%s", src ? src : ".", name);
    isw_job *job = NULL;
    isw_err err;
    isw_status st = isw_job_load(path, &job, &err);
    if (st != ISW_OK) fprintf(stderr, "%s: %s\n", name, err.msg);
    CHECK(st == ISW_OK);
    return job;
}

static void test_shipped(void)
{
    isw_job *j = load_shipped("paper-table3.job");
    if (j) {
        CHECK(j->ncases == 7920 && j->nlevels == 100 && j->records.count == 20);
        CHECK(isw_job_analyses(j, j->records.count) == 15840000);
        CHECK(j->nduplicates == 0 && j->keep_peaks == 0);
        /* Table 3's sets, counted over the case list. */
        int nc0 = 0, nh = 0, nr = 0;
        for (size_t i = 0; i < j->ncases; i++) {
            nc0 += j->cases[i].c_kns_m == 250 && j->cases[i].k_kn_m == 600;
            nh += j->cases[i].h1_m == 0.5 && j->cases[i].h0_m == 0.3;
            nr += j->cases[i].r_per_m == 0.1 && j->cases[i].mu0 == 0.1;
        }
        CHECK(nc0 == 11 * 4 * 5 && nh == 6 * 6 * 4 * 5 && nr == 6 * 6 * 11);
        CHECK(j->cases[j->ncases - 1].mu0 == 0.1 && j->cases[j->ncases - 1].c_kns_m == 250 &&
              j->cases[j->ncases - 1].h0_m == 1.0 && j->cases[j->ncases - 1].r_per_m == 0.1);
    }
    isw_job_free(j);
    j = load_shipped("paper-figures.job");
    if (j) {
        CHECK(j->ncases == 136 && j->nduplicates == 4 && j->nlevels == 100 && j->ngrids == 5);
        int r0 = 0, ref = 0;
        for (size_t i = 0; i < j->ncases; i++) {
            const isw_iso *q = &j->cases[i];
            r0 += q->r_per_m == 0;
            ref += q->mu0 == 0.005 && q->r_per_m == 0.01 && q->k_kn_m == 100 && q->c_kns_m == 0 &&
                   q->h1_m == 1.0 && q->h0_m == 0.8;
        }
        CHECK(r0 > 0 && ref == 1);
    }
    isw_job_free(j);
    j = load_shipped("paper-section7.job");
    if (j) {
        CHECK(j->ncases == 6 && j->cases[0].law == ISW_LAW_VAR && j->cases[0].mu0 == 0.001);
        CHECK(j->cases[2].vd_per_m == 0.003 && j->cases[5].c_kns_m == 10);
    }
    isw_job_free(j);
    j = load_shipped("demo.job");
    if (j) CHECK(j->ncases == 292 && j->nlevels == 40 && j->records.count == 20 && j->keep_peaks);
    isw_job_free(j);
    j = load_shipped("fema-p695.job");
    if (j) {
        CHECK(j->ncases == 7920 && j->nlevels == 100 && j->records.source == ISW_RECSRC_FILES);
        CHECK_STR_CONTAINS(j->records.path_abs, "jobs/../../shared/ground-motions/");
        struct stat sb;
        if (stat(j->records.path_abs, &sb) == 0) {
            char **paths = NULL;
            size_t n = 0;
            isw_err err;
            CHECK(isw_job_record_files(j, &paths, &n, &err) == ISW_OK);
            CHECK(n == 44);
            isw_job_paths_free(paths, n);
        } else {
            fprintf(stderr, "note: %s absent, FEMA record count not checked\n",
                    j->records.path_abs);
        }
    }
    isw_job_free(j);
}

/* The example in docs/job-format.md is a valid job of the size its comment states. */
static void test_doc_example(void)
{
    const char *src = getenv("ISW_SOURCE_DIR");
    char path[4096], text[8192];
    snprintf(path, sizeof path, "%s/docs/job-format.md", src ? src : ".");
    FILE *fp = fopen(path, "r");
    CHECK(fp != NULL);
    if (!fp) return;
    size_t n = fread(text, 1, sizeof text - 1, fp);
    fclose(fp);
    text[n] = '\0';
    char *b = strstr(text, "```ini\n");
    char *e = b ? strstr(b + 7, "```") : NULL;
    CHECK(b && e);
    if (!b || !e) return;
    isw_job *job = NULL;
    isw_err err;
    CHECK(isw_job_parse(b + 7, (size_t)(e - b - 7), "doc", &job, &err) == ISW_OK);
    if (job) CHECK(job->ncases == 48 && job->records.count == 20 && job->nlevels == 20);
    isw_job_free(job);
}

static void touch(const char *dir, const char *name)
{
    char p[512];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *fp = fopen(p, "w");
    if (fp) {
        fputs("0 0\n0.01 0.1\n", fp);
        fclose(fp);
    }
}

static void test_record_files(void)
{
    char dir[] = "/tmp/isw_test_job_XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(0);
        return;
    }
    char sub[600], job[600], list[600];
    snprintf(sub, sizeof sub, "%s/recs", dir);
    mkdir(sub, 0700);
    touch(sub, "b.txt");
    touch(sub, "a.txt");
    touch(sub, "MetaData.txt");
    touch(sub, ".hidden");
    snprintf(list, sizeof list, "%s/recs/sub", dir);
    mkdir(list, 0700); /* a folder inside is not a record */
    snprintf(list, sizeof list, "%s/list.txt", dir);
    FILE *fp = fopen(list, "w");
    if (fp) {
        fputs("# the suite\nrecs/b.txt\n\n  recs/a.txt  \n", fp);
        fclose(fp);
    }
    snprintf(job, sizeof job, "%s/x.job", dir);
    const char *texts[] = {
        M6 "[records]\nsource = files\npath = recs\nexclude = Meta*\n[levels]\npga = 0.1\n",
        M6 "[records]\nsource = files\npath = @list.txt\n[levels]\npga = 0.1\n",
        M6 "[records]\nsource = files\npath = recs/a.txt\n[levels]\npga = 0.1\n",
        M6 "[records]\nsource = files\npath = recs\ninclude = *.txt\n[levels]\npga = 0.1\n",
    };
    const size_t want_n[] = {2, 2, 1, 3};
    const char *want_first[] = {"recs/a.txt", "recs/b.txt", "recs/a.txt", "recs/MetaData.txt"};
    for (int i = 0; i < 4; i++) {
        isw_job *j = parse_ok(texts[i], job);
        char **paths = NULL;
        size_t n = 0;
        isw_err err;
        if (!j) continue;
        isw_status st = isw_job_record_files(j, &paths, &n, &err);
        if (st != ISW_OK) fprintf(stderr, "record_files[%d]: %s\n", i, err.msg);
        CHECK(st == ISW_OK);
        CHECK(n == want_n[i]);
        if (n > 0) CHECK_STR_CONTAINS(paths[0], want_first[i]);
        isw_job_paths_free(paths, n);
        isw_job_free(j);
    }
    /* Missing folder, missing listed file, nothing selected, not a files source. */
    fp = fopen(list, "a");
    if (fp) {
        fputs("recs/zz.txt\n", fp);
        fclose(fp);
    }
    const char *bad[] = {
        M6 "[records]\nsource = files\npath = nowhere\n[levels]\npga = 0.1\n",
        M6 "[records]\nsource = files\npath = @list.txt\n[levels]\npga = 0.1\n",
        M6 "[records]\nsource = files\npath = recs\ninclude = *.AT2\n[levels]\npga = 0.1\n",
        M,
    };
    const isw_status bad_st[] = {ISW_ERR_IO, ISW_ERR_IO, ISW_ERR_PARSE, ISW_ERR_USAGE};
    const char *bad_msg[] = {"nowhere", "list.txt:5:", "no record files", "source = synth"};
    for (int i = 0; i < 4; i++) {
        isw_job *j = parse_ok(bad[i], job);
        char **paths = (char **)1;
        size_t n = 1;
        isw_err err;
        if (!j) continue;
        CHECK(isw_job_record_files(j, &paths, &n, &err) == bad_st[i]);
        CHECK_STR_CONTAINS(err.msg, bad_msg[i]);
        CHECK(paths == NULL && n == 0);
        isw_job_free(j);
    }
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0);
}

static void test_load_errors(void)
{
    isw_job *j = (isw_job *)1;
    isw_err err;
    CHECK(isw_job_load("/nonexistent/x.job", &j, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "/nonexistent/x.job");
    CHECK(j == NULL);
}

/* Fail the n-th allocation for n = 1, 2, ... until the parse succeeds: each must report
 * ISW_ERR_NOMEM and leak nothing (ASan run). */
static void test_nomem(void)
{
    const char *t = "[job]\nname = n\n"
                    "[grid a]\nC = 0:100:50\nK = 100\nh1h0 = 1.0/0.8, 0.5/0.4\nmu0 = 0.005\n"
                    "r = 0, 0.01\n"
                    "[grid b]\nlaw = variable\nC = 0\nK = 100\nh1 = 1\nh0 = 0.8\nvd = 0.001\n"
                    "[grid c]\nC = 0\nK = 100\nh1h0 = 1.0/0.8\nmu0 = 0.005\nr = 0\n"
                    "[records]\nsource = files\npath = d\nexclude = M*, *.csv\n"
                    "[target]\nspectrum = file\nfile = s.txt\n"
                    "[levels]\npga = 0.01:1.00:0.01\n"
                    "[damage_states]\nacc = 1, 2, 3, 4\n";
    int ok = 0, bad = 0;
    long n;
    for (n = 1; n < 10000; n++) {
        isw_job *j = NULL;
        isw_err err;
        isw_alloc_fail_after(n);
        isw_status st = isw_job_parse(t, strlen(t), "t.job", &j, &err);
        isw_alloc_fail_after(0);
        if (st == ISW_OK) {
            ok = j != NULL && j->ncases == 13 && j->nduplicates == 1;
            isw_job_free(j);
            break;
        }
        if (st != ISW_ERR_NOMEM || j != NULL) {
            fprintf(stderr, "allocation %ld: status %d: %s\n", n, (int)st, err.msg);
            bad++;
        }
    }
    CHECK(ok);
    CHECK(bad == 0);
    CHECK(n > 10);
}

/* Deterministic mutations of a valid job (byte flips, deletions, insertions of syntax
 * characters): each must parse or fail with "t.job:LINE: ...", never crash (ASan run). */
static void test_mutations(void)
{
    const char *base = "[job]\nname = m\nmass = 300\n"
                       "[grid a]\nC = 0:100:50\nK = 100, 200\nh1h0 = 1.0/0.8, 0.5/0.4\n"
                       "mu0 = 0.005\nr = 0, 0.01 ; c\n"
                       "[grid b]\nlaw = variable\nC = 0\nK = 100\nh1 = 1\nh0 = 0.8\nvd = 1e-3\n"
                       "[records]\nsource = files\npath = @l.txt\nformat = txt1\ndt = 0.01\n"
                       "[target]\nsite_class = II\n[scaling]\nband = 0.1:6\n"
                       "[levels]\npga = 0.01:1.00:0.01\n[damage_states]\nacc = 1,2,3,4\n"
                       "[integration]\nsubsteps = 2\n[output]\npeaks = yes\n";
    const char alphabet[] = "[]=:;#,/ \n\t.-e0123456789\"@x";
    size_t n = strlen(base);
    char buf[1024];
    uint64_t x = 88172645463325252u; /* xorshift64: the same mutations on every run */
    int ok = 0, bad_msg = 0;
    for (int it = 0; it < 4000; it++) {
        memcpy(buf, base, n);
        size_t len = n;
        for (int m = 0; m < 1 + it % 4; m++) {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            size_t pos = (size_t)(x % len);
            char ch = alphabet[(x >> 32) % (sizeof alphabet - 1)];
            int op = (int)((x >> 40) % 3);
            if (op == 0) {
                buf[pos] = ch;
            } else if (op == 1 && len > 1) {
                memmove(buf + pos, buf + pos + 1, len - pos - 1);
                len--;
            } else if (len + 1 < sizeof buf) {
                memmove(buf + pos + 1, buf + pos, len - pos);
                buf[pos] = ch;
                len++;
            }
        }
        isw_job *job = NULL;
        isw_err err;
        isw_status st = isw_job_parse(buf, len, "t.job", &job, &err);
        if (st == ISW_OK) {
            ok++;
            CHECK(job != NULL && job->ncases > 0 && job->nlevels > 0);
            isw_job_free(job);
            continue;
        }
        int line = 0;
        char c = 0;
        if (job != NULL || (st != ISW_ERR_PARSE && st != ISW_ERR_RANGE) ||
            sscanf(err.msg, "t.job:%d%c", &line, &c) != 2 || c != ':' || line < 1) {
            if (bad_msg++ < 5)
                fprintf(stderr, "mutation %d: status %d, message '%s'\n", it, (int)st, err.msg);
        }
    }
    fprintf(stderr, "mutations: %d of 4000 still valid\n", ok);
    CHECK(bad_msg == 0);
    CHECK(ok > 0); /* some mutations are harmless (a digit in a comment, say) */
}

/* Sa(T1) levels with factor limits: what the job holds. */
static void test_sa_levels(void)
{
    isw_job *job = parse_ok(M8 "[scaling]\nmethod = SA\nt1 = 2.5\nmin_factor = 0.2\n"
                               "max_factor = 40\noutside = drop\n[levels]\nsa = 0.05:0.5:0.05\n",
                            "t.job");
    if (!job) return;
    CHECK(job->scaling.method == ISW_SCALE_SA && job->scaling.t1_s == 2.5);
    CHECK(job->scaling.min_factor == 0.2 && job->scaling.max_factor == 40 &&
          job->scaling.drop_outside == 1);
    CHECK(job->nlevels == 10 && job->levels_g[0] == 0.05 && job->levels_g[9] == 0.5);
    isw_job_free(job);
    /* without limits nothing is set, and refuse is the default */
    job = parse_ok(M, "t.job");
    if (job)
        CHECK(job->scaling.min_factor == 0 && job->scaling.max_factor == 0 &&
              job->scaling.drop_outside == 0);
    isw_job_free(job);
}

int main(void)
{
    test_sa_levels();
    test_bad_table();
    test_syntax_odds();
    test_defaults_and_layout();
    test_tail_words();
    test_ranges();
    test_units_and_limits();
    test_union();
    test_sample();
    test_hash();
    test_shipped();
    test_doc_example();
    test_record_files();
    test_load_errors();
    test_nomem();
    test_mutations();
    return check_report("job");
}
