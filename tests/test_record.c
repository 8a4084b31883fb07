/* test_record.c - the text record readers (AT2 both header styles, two-column with the uniform
 * step check, one-column), every malformed-input error with its file:line, the writers' round
 * trip, every row of the format table, the record hash, and the record measures against
 * closed forms. */
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/record.h"

static char fixture[1024];

static const char *fx(const char *name)
{
    const char *src = getenv("ISW_SOURCE_DIR");
    snprintf(fixture, sizeof fixture, "%s/tests/data/records/%s", src ? src : ".", name);
    return fixture;
}

/* Parse text with a format; returns the status, leaves the message in err. */
static isw_status parse(const char *text, const char *name, isw_record_format fmt, double dt,
                        isw_record **out, isw_err *err)
{
    isw_record_opts o = isw_record_opts_default();
    o.format = fmt;
    o.dt_s = dt;
    isw_err_clear(err);
    return isw_record_parse(text, strlen(text), name, &o, out, err);
}

/* A malformed text must fail with code and a message holding every needle, and no record. */
static void expect_fail(const char *text, isw_record_format fmt, isw_status code, const char *where,
                        const char *what)
{
    isw_record *r = (isw_record *)1;
    isw_err err;
    isw_status st = parse(text, "bad.rec", fmt, 0.01, &r, &err);
    CHECK(st == code);
    CHECK(r == NULL);
    CHECK_STR_CONTAINS(err.msg, where);
    CHECK_STR_CONTAINS(err.msg, what);
    if (st != code) fprintf(stderr, "  (status %d, message '%s')\n", (int)st, err.msg);
}

static void test_at2_files(void)
{
    isw_record *r = NULL;
    isw_err err = {0};
    CHECK(isw_record_load(fx("ngaw2.AT2"), NULL, &r, &err) == ISW_OK);
    if (r) {
        CHECK(r->npts == 7);
        CHECK_NEAR(r->dt_s, 0.01, 1e-15);
        CHECK_NEAR(r->acc_g[0], 0.01, 1e-15);
        CHECK_NEAR(r->acc_g[5], -0.06, 1e-15);
        CHECK_NEAR(r->acc_g[6], 0.007, 1e-15);
        CHECK(strcmp(r->name, "ngaw2") == 0);
        CHECK_STR_CONTAINS(r->source, "ngaw2.AT2");
        CHECK_NEAR(isw_record_pga_g(r), 0.06, 1e-15);
        isw_record_free(r);
    }
    /* the older "npts dt" header with touching fixed-width values */
    CHECK(isw_record_load(fx("oldstyle.AT2"), NULL, &r, &err) == ISW_OK);
    if (r) {
        CHECK(r->npts == 6);
        CHECK_NEAR(r->dt_s, 0.005, 1e-15);
        const double want[6] = {-1e-3, -2e-3, 3e-3, 4e-3, 5e-3, -6e-3};
        for (int i = 0; i < 6; i++)
            CHECK_NEAR(r->acc_g[i], want[i], 1e-15);
        CHECK(strcmp(r->name, "oldstyle") == 0);
        isw_record_free(r);
    } else
        fprintf(stderr, "oldstyle: %s\n", err.msg);
    /* header variants: spacing, case, order, separators, Fortran D exponents */
    static const char *variants[] = {
        "a\nb\nc\nNPTS= 3, DT= 0.01 SEC\n1 2 3\n",
        "a\nb\nc\nnpts=3 dt=.01\n1 2 3\n",
        "a\nb\nc\n DT=   .0100 SEC,  NPTS=     3\n1 2\n3\n",
        "a\nb\nc\nNPTS: 3, DT: 1.0D-02 SEC,\n1.0D0 2 3.0E+00\n",
        "a\nb\nc\n3 0.01\n1\n\n2 3\n",
        "a\r\nb\r\nc\r\n    3    .0100    NPTS, DT\r\n 1 2 3\r\n",
    };
    for (size_t i = 0; i < sizeof variants / sizeof variants[0]; i++) {
        isw_status st = parse(variants[i], "v.AT2", ISW_FMT_AUTO, 0, &r, &err);
        CHECK(st == ISW_OK);
        if (st != ISW_OK) {
            fprintf(stderr, "  variant %zu: %s\n", i, err.msg);
            continue;
        }
        CHECK(r->npts == 3);
        CHECK_NEAR(r->dt_s, 0.01, 1e-15);
        CHECK_NEAR(r->acc_g[2], 3.0, 1e-15);
        isw_record_free(r);
    }
    /* unit factor: a file in cm/s^2 */
    isw_record_opts o = isw_record_opts_default();
    o.unit_g = 1.0 / 981.0;
    const char *cm = "a\nb\nc\nNPTS=2, DT=0.02\n981 -490.5\n";
    CHECK(isw_record_parse(cm, strlen(cm), "cm.AT2", &o, &r, &err) == ISW_OK);
    if (r) {
        CHECK_NEAR(r->acc_g[0], 1.0, 1e-15);
        CHECK_NEAR(r->acc_g[1], -0.5, 1e-15);
        isw_record_free(r);
    }
}

static void test_text_files(void)
{
    isw_record *r = NULL;
    isw_err err = {0};
    CHECK(isw_record_load(fx("twocol.txt"), NULL, &r, &err) == ISW_OK);
    if (r) {
        CHECK(r->npts == 5);
        CHECK_NEAR(r->dt_s, 0.02, 1e-15);
        CHECK_NEAR(r->acc_g[4], 0.005, 1e-15);
        CHECK(strcmp(r->name, "twocol") == 0);
        isw_record_free(r);
    } else
        fprintf(stderr, "twocol: %s\n", err.msg);
    /* one column: needs dt */
    isw_record_opts o = isw_record_opts_default();
    CHECK(isw_record_load(fx("onecol.dat"), &o, &r, &err) == ISW_ERR_USAGE);
    CHECK(r == NULL);
    CHECK_STR_CONTAINS(err.msg, "onecol.dat");
    CHECK_STR_CONTAINS(err.msg, "time step");
    o.dt_s = 0.01;
    CHECK(isw_record_load(fx("onecol.dat"), &o, &r, &err) == ISW_OK);
    if (r) {
        CHECK(r->npts == 3);
        CHECK_NEAR(r->dt_s, 0.01, 0);
        CHECK_NEAR(r->acc_g[1], -0.25, 0);
        isw_record_free(r);
    }
    o.format = ISW_FMT_TXT1;
    o.dt_s = -1;
    CHECK(isw_record_load(fx("onecol.dat"), &o, &r, &err) == ISW_ERR_USAGE);
    /* comma separated two-column */
    CHECK(parse("0.0,1\n0.5, 2\n1.0 ,3\n", "c.csv", ISW_FMT_AUTO, 0, &r, &err) == ISW_OK);
    if (r) {
        CHECK(r->npts == 3);
        CHECK_NEAR(r->dt_s, 0.5, 0);
        isw_record_free(r);
    }
    CHECK(isw_record_load(fx("no-such-file.txt"), NULL, &r, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "no-such-file.txt");
}

/* Times printed with rounding (as %.3f and %g do) must pass; real non-uniformity must not. */
static void test_uniform_step(void)
{
    size_t cap = 64 * 1024;
    char *buf = malloc(cap);
    const char *fmts[] = {"%.3f %g\n", "%g %g\n", "%.17g %g\n"};
    for (int f = 0; f < 3; f++) {
        size_t len = 0;
        for (int i = 0; i < 2000; i++)
            len += (size_t)snprintf(buf + len, cap - len, fmts[f], i * 0.0025, 0.001 * (i % 7));
        isw_record_opts o = isw_record_opts_default();
        isw_record *r = NULL;
        isw_err err = {0};
        CHECK(isw_record_parse(buf, len, "round.txt", &o, &r, &err) == ISW_OK);
        if (r) {
            CHECK(r->npts == 2000);
            CHECK_REL(r->dt_s, 0.0025, 1e-5);
            isw_record_free(r);
        } else
            fprintf(stderr, "  format %d: %s\n", f, err.msg);
    }
    free(buf);
    /* a missing sample (line 5), a shifted sample (line 4), a doubled step at the end */
    expect_fail("0.000 1\n0.010 2\n0.020 3\n0.030 4\n0.050 5\n0.060 6\n0.070 7\n0.080 8\n",
                ISW_FMT_TXT2, ISW_ERR_PARSE, "bad.rec:", "non-uniform time step");
    expect_fail("0.0000 1\n0.0100 2\n0.0200 3\n0.0325 4\n0.0400 5\n0.0500 6\n", ISW_FMT_AUTO,
                ISW_ERR_PARSE, "bad.rec:4:", "non-uniform time step");
    expect_fail("0 1\n0.01 2\n0.02 3\n0.03 4\n0.04 5\n0.05 6\n0.06 7\n0.08 8\n", ISW_FMT_AUTO,
                ISW_ERR_PARSE, "bad.rec:", "non-uniform");
    expect_fail("0 1\n0.01 2\n0.01 3\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:3:", "time must increase");
    expect_fail("0.02 1\n0.01 2\n", ISW_FMT_TXT2, ISW_ERR_PARSE,
                "bad.rec:2:", "time must increase");
    expect_fail("# one sample\n0 1\n", ISW_FMT_TXT2, ISW_ERR_PARSE,
                "bad.rec:2:", "at least 2 samples");
}

static void test_malformed(void)
{
    /* missing header */
    expect_fail("line1\nline2\nline3\n0.1 0.2\n", ISW_FMT_AT2, ISW_ERR_PARSE,
                "bad.rec:4:", "missing AT2 header");
    expect_fail("line1\nline2\nline3\n0.1 0.2\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:1:", "not a ground-motion record");
    expect_fail("PEER\nrecord\n", ISW_FMT_AT2, ISW_ERR_PARSE, "bad.rec:2:", "missing AT2 header");
    /* NPTS mismatch */
    expect_fail("a\nb\nc\nNPTS=5, DT=0.01\n1 2\n3\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:6:", "only 3 values, NPTS=5");
    expect_fail("a\nb\nc\nNPTS=2, DT=0.01\n1 2 3\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:5:", "more values than NPTS=2");
    expect_fail("a\nb\nc\nNPTS=0, DT=0.01\n", ISW_FMT_AUTO, ISW_ERR_PARSE, "bad.rec:4:", "NPTS 0");
    /* non-numeric tokens, NaN, Inf */
    expect_fail("a\nb\nc\nNPTS=3, DT=0.01\n0.1 abc 0.3\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:5:", "non-numeric token 'abc'");
    expect_fail("a\nb\nc\nNPTS=3, DT=0.01\n0.1 0.2\nNaN\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:6:", "non-finite value 'NaN'");
    expect_fail("0 1\n0.01 -inf\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:2:", "non-finite value '-inf'");
    expect_fail("0 1\n0.01 1e999\n", ISW_FMT_AUTO, ISW_ERR_PARSE, "bad.rec:2:", "Inf");
    expect_fail("0.5\n0x1p3\n", ISW_FMT_TXT1, ISW_ERR_PARSE,
                "bad.rec:2:", "non-numeric token '0x1p3'");
    expect_fail("time acc\n0 1\n0.01 2\n", ISW_FMT_TXT2, ISW_ERR_PARSE,
                "bad.rec:1:", "non-numeric token 'time'");
    expect_fail("0 1\n0.01 2 3\n", ISW_FMT_AUTO, ISW_ERR_PARSE, "bad.rec:2:", "expected 2 numbers");
    expect_fail("0.1\n0.2 0.3\n", ISW_FMT_TXT1, ISW_ERR_PARSE, "bad.rec:2:", "expected 1 number");
    expect_fail("1 2 3\n", ISW_FMT_AUTO, ISW_ERR_PARSE, "bad.rec:1:", "3 numbers");
    /* zero and negative dt */
    expect_fail("a\nb\nc\nNPTS= 3, DT= 0.0 SEC\n1 2 3\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:4:", "DT 0 must be > 0");
    expect_fail("a\nb\nc\n3 -0.01\n1 2 3\n", ISW_FMT_AUTO, ISW_ERR_PARSE,
                "bad.rec:4:", "DT -0.01 must be > 0");
    /* empty files */
    expect_fail("", ISW_FMT_AUTO, ISW_ERR_PARSE, "bad.rec:1:", "empty file");
    expect_fail("# only a comment\n\n", ISW_FMT_AUTO, ISW_ERR_PARSE, "bad.rec:2:", "empty file");
    expect_fail("", ISW_FMT_AT2, ISW_ERR_PARSE, "bad.rec:1:", "empty file");
    expect_fail("", ISW_FMT_TXT2, ISW_ERR_PARSE, "bad.rec:1:", "empty file");
    /* long lines and binary data */
    char *longline = malloc(6000);
    memset(longline, '1', 5000);
    strcpy(longline + 5000, "\n");
    expect_fail(longline, ISW_FMT_AUTO, ISW_ERR_PARSE, "bad.rec:1:", "line longer than 4096");
    free(longline);
    isw_record *r = (isw_record *)1;
    isw_err err;
    const char bin[] = "0 1\n0.01 \0 2\n";
    isw_record_opts o = isw_record_opts_default();
    CHECK(isw_record_parse(bin, sizeof bin - 1, "bin.txt", &o, &r, &err) == ISW_ERR_PARSE);
    CHECK(r == NULL);
    CHECK_STR_CONTAINS(err.msg, "bin.txt:2:");
    CHECK_STR_CONTAINS(err.msg, "NUL byte");
    /* huge files: the sample limit (lowered for the test) and a huge NPTS claim */
    o.max_npts = 4;
    o.dt_s = 0.01;
    const char *five = "1\n2\n3\n4\n5\n6\n";
    CHECK(isw_record_parse(five, strlen(five), "big.txt", &o, &r, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "big.txt:5:");
    CHECK_STR_CONTAINS(err.msg, "more than 4 samples");
    const char *huge = "a\nb\nc\nNPTS=100000000000, DT=0.01\n1 2\n";
    o.max_npts = 0;
    CHECK(isw_record_parse(huge, strlen(huge), "huge.AT2", &o, &r, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "huge.AT2:4:");
    CHECK_STR_CONTAINS(err.msg, "too large");
    /* bad options */
    o.unit_g = 0;
    CHECK(isw_record_parse(five, strlen(five), "u.txt", &o, &r, &err) == ISW_ERR_USAGE);
    CHECK(isw_record_format_parse("at2") == ISW_FMT_AT2);
    CHECK(isw_record_format_parse("txt1") == ISW_FMT_TXT1);
    CHECK(isw_record_format_parse("csv") == -1);
}

/* Every allocation failure is a clean ISW_ERR_NOMEM (and leak-free under ASan). */
static void test_nomem(void)
{
    const char *t = "a\nb\nc\nNPTS=3, DT=0.01\n1 2 3\n";
    int ok = 0;
    for (long k = 1; k < 50 && !ok; k++) {
        isw_record *r = NULL;
        isw_err err = {0};
        isw_alloc_fail_after(k);
        isw_status st = isw_record_parse(t, strlen(t), "m.AT2", NULL, &r, &err);
        isw_alloc_fail_after(0);
        if (st == ISW_OK) {
            ok = 1;
            isw_record_free(r);
        } else {
            CHECK(st == ISW_ERR_NOMEM);
            CHECK(r == NULL);
        }
    }
    CHECK(ok);
}

static void test_hash(void)
{
    const double a[5] = {0.1, -0.2, 0.3, 0.0, 0.05};
    isw_record *r1 = NULL, *r2 = NULL;
    CHECK(isw_record_create("x", "x.txt", 0.01, a, 5, &r1, NULL) == ISW_OK);
    CHECK(isw_record_create("renamed", "y.txt", 0.01, a, 5, &r2, NULL) == ISW_OK);
    uint64_t h = isw_record_hash(r1);
    CHECK(h == isw_record_hash(r2));
    r2->acc_g[3] = 1e-300;
    CHECK(h != isw_record_hash(r2));
    r2->acc_g[3] = 0.0;
    CHECK(h == isw_record_hash(r2));
    r2->dt_s = 0.02;
    CHECK(h != isw_record_hash(r2));
    r2->dt_s = 0.01;
    r2->npts = 4;
    CHECK(h != isw_record_hash(r2));
    isw_record_free(r1);
    isw_record_free(r2);
}

static void test_measures(void)
{
    const double g = 9.81, T = 10.0, c = 0.2;
    const size_t n = 1001;
    isw_record *r = NULL;
    CHECK(isw_record_create("c", "c", T / (double)(n - 1), NULL, n, &r, NULL) == ISW_OK);
    for (size_t i = 0; i < n; i++)
        r->acc_g[i] = c;
    isw_record_stats s;
    isw_record_stats_compute(r, g, &s);
    /* constant acceleration from rest: v = c g t, d = c g t^2 / 2, Arias = pi/2g (cg)^2 T */
    CHECK_REL(s.pgv_mps, c * g * T, 1e-12);
    CHECK_REL(s.pgd_m, 0.5 * c * g * T * T, 1e-12);
    CHECK_REL(s.arias_mps, 3.14159265358979323846 / (2 * g) * c * c * g * g * T, 1e-12);
    CHECK_REL(s.t5_s, 0.05 * T, 1e-9);
    CHECK_REL(s.t95_s, 0.95 * T, 1e-9);
    CHECK_REL(s.d5_95_s, 0.9 * T, 1e-9);
    CHECK_REL(s.duration_s, T, 1e-12);
    CHECK(s.npts == n);
    /* a = A sin(w t) over whole periods: v = A g (1 - cos w t) / w peaks at 2 A g / w,
     * d = A g (t - sin(w t) / w) / w ends at A g T / w, Arias = pi/2g (A g)^2 T / 2. The
     * trapezoid rule's error, (w dt)^2 / 12 = 3.3e-4 here, sets the tolerance. */
    const double A = 0.3, w = 2 * 3.14159265358979323846;
    for (size_t i = 0; i < n; i++)
        r->acc_g[i] = A * sin(w * (double)i * r->dt_s);
    isw_record_stats_compute(r, g, &s);
    CHECK_REL(s.pgv_mps, 2 * A * g / w, 5e-4);
    CHECK_REL(s.pgd_m, A * g * T / w, 5e-4);
    CHECK_REL(s.arias_mps, 3.14159265358979323846 / (2 * g) * A * A * g * g * T / 2, 1e-4);
    CHECK_REL(s.d5_95_s, 0.9 * T, 2e-2);
    CHECK_NEAR(s.pga_g, A, 1e-6);
    /* a zero record */
    memset(r->acc_g, 0, n * sizeof(double));
    isw_record_stats_compute(r, g, &s);
    CHECK(s.pgv_mps == 0 && s.pgd_m == 0 && s.arias_mps == 0 && s.d5_95_s == 0);
    isw_record_free(r);
}

static void test_save(void)
{
    char dir[] = "/tmp/isw_test_record_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    isw_record *r = NULL, *back = NULL;
    isw_err err = {0};
    CHECK(isw_record_load(fx("oldstyle.AT2"), NULL, &r, &err) == ISW_OK);
    if (!r) return;
    r->acc_g[2] = 0.1 + 0.2; /* needs 17 digits */
    char path[2048];
    const isw_record_format fmts[2] = {ISW_FMT_TXT2, ISW_FMT_AT2};
    const char *ext[2] = {"txt", "AT2"};
    for (int f = 0; f < 2; f++) {
        snprintf(path, sizeof path, "%s/out.%s", dir, ext[f]);
        CHECK(isw_record_save(path, r, fmts[f], 0, &err) == ISW_OK);
        CHECK(isw_record_save(path, r, fmts[f], 0, &err) == ISW_ERR_EXISTS);
        CHECK_STR_CONTAINS(err.msg, path);
        CHECK(isw_record_save(path, r, fmts[f], 1, &err) == ISW_OK);
        CHECK(isw_record_load(path, NULL, &back, &err) == ISW_OK);
        if (back) {
            CHECK(back->npts == r->npts);
            CHECK_REL(back->dt_s, r->dt_s, 1e-12);
            CHECK(memcmp(back->acc_g, r->acc_g, r->npts * sizeof(double)) == 0);
            CHECK(strcmp(back->name, "out") == 0);
            isw_record_free(back);
        } else
            fprintf(stderr, "  reread: %s\n", err.msg);
        unlink(path);
    }
    CHECK(isw_record_save(path, r, ISW_FMT_TXT1, 0, &err) == ISW_ERR_USAGE);
    /* a file over the byte limit is refused from its size alone (a sparse file: no disk use) */
    snprintf(path, sizeof path, "%s/huge.txt", dir);
    FILE *fp = fopen(path, "w");
    CHECK(fp != NULL);
    if (fp) {
        CHECK(ftruncate(fileno(fp), (off_t)ISW_RECORD_MAX_BYTES + 1) == 0);
        fclose(fp);
        CHECK(isw_record_load(path, NULL, &back, &err) == ISW_ERR_PARSE);
        CHECK(back == NULL);
        CHECK_STR_CONTAINS(err.msg, "huge.txt:1:");
        CHECK_STR_CONTAINS(err.msg, "larger than");
        unlink(path);
    }
    isw_record_free(r);
    rmdir(dir);
}

/* Random corruptions of valid records: every parse ends in a status, never a crash (this is
 * the test to run under ASan/UBSan), and a failure never leaves a record behind. */
static void test_mutations(void)
{
    static const char *seeds[] = {
        "PEER\nx\ny\nNPTS=  5, DT=   .0050 SEC,\n -.1E-02 .2E-02\n .3E-02-.4E-02  5.0E-3\n",
        "# t a\n0 0.001\n0.005 -0.002\n0.01 3e-3\n0.015 4\n", "0.5\n-0.25\n1e-3\n"};
    static const char alphabet[] = "0123456789.-+eEdD, \t\n\r#NPTSDT=:nainf\0x";
    unsigned long x = 12345;
    int ok = 0, failed = 0;
    for (int it = 0; it < 3000; it++) {
        const char *seed = seeds[it % 3];
        size_t len = strlen(seed);
        char buf[256];
        memcpy(buf, seed, len);
        int nmut = 1 + it % 4;
        for (int m = 0; m < nmut; m++) {
            x = x * 6364136223846793005UL + 1442695040888963407UL;
            size_t pos = (size_t)(x >> 33) % len;
            char c = alphabet[(x >> 20) % (sizeof alphabet - 1)];
            if ((x >> 12) % 5 == 0 && len + 1 < sizeof buf) { /* insert */
                memmove(buf + pos + 1, buf + pos, len - pos);
                len++;
            } else if ((x >> 12) % 5 == 1 && len > 1) { /* delete */
                memmove(buf + pos, buf + pos + 1, len - pos - 1);
                len--;
                continue;
            }
            buf[pos] = c;
        }
        isw_record_opts o = isw_record_opts_default();
        o.format = (isw_record_format)(it % 4);
        o.dt_s = 0.01;
        isw_record *r = (isw_record *)1;
        isw_err err = {0};
        isw_status st = isw_record_parse(buf, len, "mut.rec", &o, &r, &err);
        if (st == ISW_OK) {
            ok++;
            CHECK(r && r->npts >= 1 && r->dt_s > 0 && isfinite(r->acc_g[r->npts - 1]));
            isw_record_free(r);
        } else {
            failed++;
            CHECK(r == NULL);
            /* RANGE: a mutated value far above the plausible PGA */
            CHECK(st == ISW_ERR_PARSE || st == ISW_ERR_USAGE ||
                  (st == ISW_ERR_RANGE && strstr(err.msg, "implausible")));
            CHECK_STR_CONTAINS(err.msg, "mut.rec");
        }
    }
    CHECK(ok > 100 && failed > 100); /* both outcomes exercised */
}

/* A PGA as read above the limit is refused, naming the file, the PGA and the unit that would
 * make it plausible; the unit names and the limit override are honoured. */
static void test_plausible_pga(void)
{
    const char *cms2 = "0 0\n0.01 474\n0.02 -200\n0.03 0\n";
    isw_record_opts o = isw_record_opts_default();
    isw_record *r = (isw_record *)1;
    isw_err err = {0};
    CHECK(isw_record_parse(cms2, strlen(cms2), "q.txt", &o, &r, &err) == ISW_ERR_RANGE);
    CHECK(r == NULL);
    CHECK_STR_CONTAINS(err.msg, "q.txt: PGA 474 g as read in g: implausible (limit 5 g)");
    CHECK_STR_CONTAINS(err.msg, "cm/s^2? (unit = cm/s2");
    /* read as m/s^2 it is still 48 g: cm/s^2 is named again */
    CHECK(isw_record_opts_unit(&o, "m/s2", 9.81, &err) == ISW_OK);
    CHECK(isw_record_parse(cms2, strlen(cms2), "q.txt", &o, &r, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "PGA 48.3 g as read in m/s^2");
    CHECK_STR_CONTAINS(err.msg, "unit = cm/s2");
    static const char *const ok_units[] = {"cm/s2", "gal", "GAL", "mm/s2"};
    for (int i = 0; i < 4; i++) {
        CHECK(isw_record_opts_unit(&o, ok_units[i], 9.81, &err) == ISW_OK);
        CHECK(isw_record_parse(cms2, strlen(cms2), "q.txt", &o, &r, &err) == ISW_OK);
        if (r) CHECK_NEAR(isw_record_pga_g(r), 474 * (i == 3 ? 0.001 : 0.01) / 9.81, 1e-15);
        isw_record_free(r);
    }
    CHECK(isw_record_opts_unit(&o, "ft/s2", 9.81, &err) == ISW_ERR_USAGE);
    CHECK_STR_CONTAINS(err.msg, "g|m/s2|cm/s2|gal|mm/s2");
    o = isw_record_opts_default();
    o.max_pga_g = 500;
    CHECK(isw_record_parse(cms2, strlen(cms2), "q.txt", &o, &r, &err) == ISW_OK);
    isw_record_free(r);
    /* nothing makes 1e9 plausible */
    const char *huge = "0 1e9\n0.01 0\n";
    o = isw_record_opts_default();
    CHECK(isw_record_parse(huge, strlen(huge), "h.txt", &o, &r, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "no unit makes it plausible");
}

/* Every row of the format table: its name parses back to it and is in the names list, and a
 * record in that format (written by the format's writer, or a hand sample for a format that is
 * only read) is detected as it by auto and read back with the same samples. */
static void test_format_table(void)
{
    static const char *const samples[ISW_NFMTS] = {[ISW_FMT_TXT1] = "0.5\n-0.25\n0.125\n"};
    const double want[3] = {0.5, -0.25, 0.125};
    char dir[] = "/tmp/isw_test_recfmt_XXXXXX", path[2048], names[128];
    CHECK(mkdtemp(dir) != NULL);
    isw_err err = {0};
    isw_record *r = NULL, *back = NULL;
    CHECK(isw_record_create("x", "test", 0.01, want, 3, &r, &err) == ISW_OK);
    if (!r) return;
    snprintf(names, sizeof names, "%s", isw_record_formats("|", 0).s);
    CHECK(strcmp(names, "auto|at2|txt2|txt1") == 0);
    CHECK(strcmp(isw_record_formats(" or ", 1).s, "at2 or txt2") == 0);
    for (int f = 0; f < ISW_NFMTS; f++) {
        const char *nm = isw_record_format_name((isw_record_format)f);
        CHECK(isw_record_format_parse(nm) == f);
        CHECK_STR_CONTAINS(names, nm);
        if (f == ISW_FMT_AUTO) continue;
        snprintf(path, sizeof path, "%s/r%d", dir, f);
        if (isw_record_format_writable((isw_record_format)f)) {
            CHECK(isw_record_save(path, r, (isw_record_format)f, 0, &err) == ISW_OK);
        } else {
            CHECK(samples[f] != NULL); /* a format only read needs a sample here */
            FILE *fp = samples[f] ? fopen(path, "w") : NULL;
            if (!fp) continue;
            fputs(samples[f], fp);
            fclose(fp);
        }
        isw_record_format got = ISW_FMT_AUTO;
        CHECK(isw_record_detect(path, &got, &err) == ISW_OK && got == (isw_record_format)f);
        isw_record_opts o = isw_record_opts_default();
        o.dt_s = 0.01;
        CHECK(isw_record_load(path, &o, &back, &err) == ISW_OK);
        if (back) {
            CHECK(back->npts == 3 && memcmp(back->acc_g, want, sizeof want) == 0);
            isw_record_free(back);
            back = NULL;
        } else
            fprintf(stderr, "  format %s: %s\n", nm, err.msg);
        unlink(path);
    }
    CHECK(isw_record_format_parse("nope") < 0);
    CHECK(strcmp(isw_record_format_name(ISW_NFMTS), "unknown") == 0);
    CHECK(isw_record_save(path, r, ISW_FMT_AUTO, 0, &err) == ISW_ERR_USAGE);
    CHECK_STR_CONTAINS(err.msg, "can write only at2 or txt2");
    isw_record_free(r);
    rmdir(dir);
}

int main(void)
{
    test_at2_files();
    test_text_files();
    test_uniform_step();
    test_malformed();
    test_plausible_pga();
    test_nomem();
    test_hash();
    test_measures();
    test_save();
    test_mutations();
    test_format_table();
    return check_report("record");
}
