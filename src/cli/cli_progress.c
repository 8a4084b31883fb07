/* cli_progress.c - see cli_progress.h. */
#include "cli_progress.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "isosweep/progress.h"
#include "isosweep/sched.h"
#include "isosweep/status.h"

typedef struct pstate {
    int tty;
    char what[96]; /* the task being shown; "" between tasks */
    double t0;     /* when it started */
    double last;   /* when a line was last printed */
    int shown;     /* a line of this task was printed */
} pstate;

static pstate state;

static void span(double s, char *buf, size_t n)
{
    long t = (long)(s + 0.5);
    if (t >= 3600)
        snprintf(buf, n, "%ldh%02ldm", t / 3600, t / 60 % 60);
    else if (t >= 60)
        snprintf(buf, n, "%ldm%02lds", t / 60, t % 60);
    else
        snprintf(buf, n, "%lds", t);
}

/* A task's first line waits for the interval, then a line each interval: 0.5 s on a terminal
 * (rewritten in place; a task that ends before the first leaves nothing), 5 s otherwise. */
static void print(void *user, const char *what, double done, double total)
{
    pstate *s = user;
    if (isw_par_rank() != 0) return; /* (MPI starts after the printer is installed) */
    double now = isw_now_s();
    if (strcmp(what, s->what) != 0) {
        snprintf(s->what, sizeof s->what, "%s", what);
        s->t0 = s->last = now;
        s->shown = 0;
    }
    int end = done >= total;
    double iv = s->tty ? 0.5 : 5.0;
    /* off a terminal (asked for: a log) the end line always comes, with the task's time */
    if (now - s->last < iv && !(end && (s->shown || !s->tty))) {
        if (end) s->what[0] = '\0';
        return;
    }
    char el[32], eta[32] = "";
    span(now - s->t0, el, sizeof el);
    if (!end && done > 0) {
        char e[24];
        span((now - s->t0) * (total - done) / done, e, sizeof e);
        snprintf(eta, sizeof eta, ", ETA %s", e);
    }
    fprintf(stderr, "%sisosweep: %s: %.0f/%.0f (%.0f %%), %s%s%s", s->tty ? "\r" : "", what, done,
            total, 100.0 * done / total, el, eta, s->tty ? "\033[K" : "\n");
    if (end && s->tty) fputc('\n', stderr);
    fflush(stderr);
    s->shown = 1;
    s->last = now;
    if (end) s->what[0] = '\0';
}

void isw_cli_progress_init(int mode)
{
    int tty = isatty(2);
    if (mode == 0 || (mode < 0 && !tty)) {
        isw_progress_set(NULL, NULL);
        return;
    }
    memset(&state, 0, sizeof state);
    state.tty = tty;
    isw_progress_set(print, &state);
}
