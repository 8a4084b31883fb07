/* status.c - error text, the error buffer, and the allocation wrappers (with a failure hook
 * for testing every out-of-memory path). */
#include "isosweep/status.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

const char *isw_strerror(isw_status s)
{
    switch (s) {
#define ISW_X_(name, text)                                                                         \
    case name:                                                                                     \
        return text;
        ISW_STATUS_LIST(ISW_X_)
#undef ISW_X_
    }
    return "unknown status";
}

isw_status isw_err_set(isw_err *err, isw_status s, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        err->code = s;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return s;
}

void isw_err_clear(isw_err *err)
{
    if (err) {
        err->code = ISW_OK;
        err->msg[0] = '\0';
    }
}

#ifndef NDEBUG
void isw_assert_fail(const char *expr, const char *file, int line)
{
    fprintf(stderr, "isosweep: internal error: %s:%d: assertion '%s' failed\n", file, line, expr);
    abort();
}
#endif

static long fail_countdown; /* 0: off; k: the k-th next allocation fails */

static int should_fail(void)
{
    if (fail_countdown <= 0) return 0;
    return --fail_countdown == 0;
}

void isw_alloc_fail_after(long n)
{
    fail_countdown = n;
}

void *isw_alloc(size_t nbytes)
{
    return should_fail() ? NULL : malloc(nbytes ? nbytes : 1);
}

void *isw_calloc(size_t n, size_t size)
{
    return should_fail() ? NULL : calloc(n ? n : 1, size ? size : 1);
}

void *isw_realloc(void *p, size_t nbytes)
{
    return should_fail() ? NULL : realloc(p, nbytes ? nbytes : 1);
}

void *isw_alloc_aligned(size_t nbytes)
{
    void *p = NULL;
    if (should_fail()) return NULL;
    nbytes = (nbytes + 63) / 64 * 64;
    if (posix_memalign(&p, 64, nbytes ? nbytes : 64) != 0) return NULL;
    return p;
}

void isw_free(void *p)
{
    free(p);
}

char *isw_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = isw_alloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

double isw_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
