/* check.h - the project's tiny test harness. A test file defines main(), calls CHECK*() and
 * returns check_report(); a failing check prints file:line and the values, never aborts.
 * A test that cannot run (missing optional data) returns CHECK_SKIP (77) with a reason; a
 * sub-case it cannot run here (a CPU path this machine lacks) is reported with
 * CHECK_SKIP_CASE and counted in check_report's line, never passed silently. */
#ifndef ISOSWEEP_CHECK_H
#define ISOSWEEP_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK_SKIP 77

static int check_failures_;
static int check_count_;
static int check_skipped_;

/* A sub-case not run on this machine: prints "SKIP: <reason>" (printf-style) and counts it. */
#define CHECK_SKIP_CASE(...)                                                                       \
    do {                                                                                           \
        check_skipped_++;                                                                          \
        fprintf(stderr, "SKIP: " __VA_ARGS__);                                                     \
        fputc('\n', stderr);                                                                       \
    } while (0)

#define CHECK(cond)                                                                                \
    do {                                                                                           \
        check_count_++;                                                                            \
        if (!(cond)) {                                                                             \
            check_failures_++;                                                                     \
            fprintf(stderr, "%s:%d: CHECK(%s) failed\n", __FILE__, __LINE__, #cond);               \
        }                                                                                          \
    } while (0)

/* |a - b| <= tol, with both values printed on failure. */
#define CHECK_NEAR(a, b, tol)                                                                      \
    do {                                                                                           \
        double ca_ = (double)(a), cb_ = (double)(b), ct_ = (double)(tol);                          \
        check_count_++;                                                                            \
        if (!(fabs(ca_ - cb_) <= ct_)) {                                                           \
            check_failures_++;                                                                     \
            fprintf(stderr, "%s:%d: CHECK_NEAR(%s, %s, %s): %.17g vs %.17g (diff %.3g)\n",         \
                    __FILE__, __LINE__, #a, #b, #tol, ca_, cb_, fabs(ca_ - cb_));                  \
        }                                                                                          \
    } while (0)

/* |a - b| <= rel * max(|a|, |b|) */
#define CHECK_REL(a, b, rel)                                                                       \
    do {                                                                                           \
        double ra_ = (double)(a), rb_ = (double)(b), rr_ = (double)(rel);                          \
        double rm_ = fabs(ra_) > fabs(rb_) ? fabs(ra_) : fabs(rb_);                                \
        check_count_++;                                                                            \
        if (!(fabs(ra_ - rb_) <= rr_ * rm_)) {                                                     \
            check_failures_++;                                                                     \
            fprintf(stderr, "%s:%d: CHECK_REL(%s, %s, %s): %.17g vs %.17g (rel %.3g)\n", __FILE__, \
                    __LINE__, #a, #b, #rel, ra_, rb_, rm_ > 0 ? fabs(ra_ - rb_) / rm_ : 0.0);      \
        }                                                                                          \
    } while (0)

#define CHECK_STR_CONTAINS(hay, needle)                                                            \
    do {                                                                                           \
        const char *ch_ = (hay), *cn_ = (needle);                                                  \
        check_count_++;                                                                            \
        if (!ch_ || !strstr(ch_, cn_)) {                                                           \
            check_failures_++;                                                                     \
            fprintf(stderr, "%s:%d: '%s' does not contain '%s'\n", __FILE__, __LINE__,             \
                    ch_ ? ch_ : "(null)", cn_);                                                    \
        }                                                                                          \
    } while (0)

static inline int check_report(const char *name)
{
    if (check_skipped_)
        fprintf(stderr, "%s: %d checks, %d failed, %d sub-cases skipped\n", name, check_count_,
                check_failures_, check_skipped_);
    else
        fprintf(stderr, "%s: %d checks, %d failed\n", name, check_count_, check_failures_);
    return check_failures_ ? 1 : 0;
}

#endif
