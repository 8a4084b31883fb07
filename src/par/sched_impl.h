/* sched_impl.h - what the serial and MPI schedulers share: walking the item space in order,
 * skipping finished items, cutting the rest into guided chunks. Not installed. */
#ifndef ISOSWEEP_SCHED_IMPL_H
#define ISOSWEEP_SCHED_IMPL_H

#include <time.h>

#include "isosweep/sched.h"

/* Results of one task at most, in bytes: bounds the per-rank buffers. */
#define ISW_SCHED_TASK_BYTES ((size_t)16 << 20)

typedef struct isw_cursor {
    const isw_sweep *sw;
    const uint8_t *skip;
    size_t next;      /* first item not yet considered */
    size_t remaining; /* items not yet handed out and not skipped */
    size_t max_chunk;
} isw_cursor;

static inline void isw_cursor_init(isw_cursor *c, const isw_sweep *sw, const isw_sched_opts *o)
{
    c->sw = sw;
    c->skip = o->skip;
    c->next = 0;
    c->remaining = sw->nitems;
    if (o->skip)
        for (size_t i = 0; i < sw->nitems; i++)
            c->remaining -= o->skip[i] != 0;
    size_t per_item = isw_sweep_max_item_nvals(sw) * sizeof(double);
    size_t cap = ISW_SCHED_TASK_BYTES / (per_item ? per_item : 1);
    cap = cap ? cap : 1;
    c->max_chunk = o->max_chunk && o->max_chunk < cap ? o->max_chunk : cap;
}

/* The next task of at most want items (consecutive, none skipped); 0 when nothing is left. */
static inline int isw_cursor_take(isw_cursor *c, size_t want, isw_task *t)
{
    const size_t n = c->sw->nitems;
    while (c->next < n && c->skip && c->skip[c->next])
        c->next++;
    if (c->next >= n || want == 0) return 0;
    if (want > c->max_chunk) want = c->max_chunk;
    t->item0 = c->next;
    t->nitems = 0;
    while (c->next < n && t->nitems < want && !(c->skip && c->skip[c->next])) {
        c->next++;
        t->nitems++;
    }
    c->remaining -= t->nitems;
    return 1;
}

/* Deliver a finished task's items to the sink, one call per item. Returns 0 or < 0. */
static inline int isw_sink_task(const isw_sink *sink, const isw_sweep *sw, const isw_task *t,
                                const double *vals, int rank, isw_err *err)
{
    if (!sink || !sink->on_item) return 0;
    for (size_t i = 0; i < t->nitems; i++) {
        size_t item = t->item0 + i;
        if (sink->on_item(sink->user, item, vals, rank, err) < 0) return -1;
        vals += isw_sweep_item_nvals(sw, item);
    }
    return 0;
}

#endif
