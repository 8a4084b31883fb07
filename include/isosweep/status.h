/* status.h - one error enum and one message buffer for the whole library.
 *
 * A fallible function returns isw_status and fills an isw_err (which may be NULL) with a
 * context message of the form "path:line: what". Library code never prints or exits. */
#ifndef ISOSWEEP_STATUS_H
#define ISOSWEEP_STATUS_H

#include <stddef.h>

#define ISW_STATUS_LIST(X)                                                                         \
    X(ISW_OK, "success")                                                                           \
    X(ISW_ERR_NOMEM, "out of memory")                                                              \
    X(ISW_ERR_IO, "input/output error")                                                            \
    X(ISW_ERR_PARSE, "malformed input")                                                            \
    X(ISW_ERR_RANGE, "value out of range")                                                         \
    X(ISW_ERR_NUMERIC, "non-finite response")                                                      \
    X(ISW_ERR_MPI, "MPI call failed")                                                              \
    X(ISW_ERR_STALE, "checkpoint does not match the job")                                          \
    X(ISW_ERR_USAGE, "invalid usage")                                                              \
    X(ISW_ERR_EXISTS, "output exists")                                                             \
    X(ISW_ERR_INTERRUPTED, "interrupted")                                                          \
    X(ISW_ERR_LOCKED, "output held by another run")

typedef enum isw_status {
#define ISW_X_(name, text) name,
    ISW_STATUS_LIST(ISW_X_)
#undef ISW_X_
} isw_status;

typedef struct isw_err {
    isw_status code;
    char msg[512]; /* context text; empty when code == ISW_OK */
} isw_err;

/* Static text for a status code; never NULL. */
const char *isw_strerror(isw_status s);

/* Record s and a printf-style message in err (err may be NULL); returns s. */
isw_status isw_err_set(isw_err *err, isw_status s, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Clear err to ISW_OK. */
void isw_err_clear(isw_err *err);

/* Programmer mistakes (never bad input): abort with a message in Debug and CI builds. */
#ifdef NDEBUG
#define ISW_ASSERT(c) ((void)0)
#else
void isw_assert_fail(const char *expr, const char *file, int line);
#define ISW_ASSERT(c) ((c) ? (void)0 : isw_assert_fail(#c, __FILE__, __LINE__))
#endif

/* Seconds on a monotonic clock (CLOCK_MONOTONIC), for durations. Thread-safe. */
double isw_now_s(void);

/* Allocation goes through these so that failure paths can be tested (see isw_alloc_fail_after).
 * isw_alloc_aligned returns 64-byte aligned memory released with isw_free. */
void *isw_alloc(size_t nbytes);
void *isw_calloc(size_t n, size_t size);
void *isw_realloc(void *p, size_t nbytes);
void *isw_alloc_aligned(size_t nbytes);
void isw_free(void *p);
char *isw_strdup(const char *s);
/* Test hook: make the n-th following allocation fail (n >= 1); 0 disables. Not thread-safe. */
void isw_alloc_fail_after(long n);

#endif
