/* faults.c - the crash-test hooks of the output path (faults.h). */
#define _GNU_SOURCE /* nanosleep with -std=c11 */
#include "isosweep/faults.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* ISW_DEBUG_KILL_AT as NAME and N; want[0] == '\0' when unset. */
static const char *kill_name(long *nth)
{
    static int init;
    static char want[64];
    static long n = 1;
    if (!init) {
        init = 1;
        const char *e = getenv("ISW_DEBUG_KILL_AT");
        if (e && *e) {
            snprintf(want, sizeof want, "%s", e);
            char *colon = strchr(want, ':');
            if (colon) {
                *colon = '\0';
                n = strtol(colon + 1, NULL, 10);
                if (n < 1) n = 1;
            }
        }
    }
    *nth = n;
    return want;
}

void isw_faults_point(const char *name)
{
    static long hits;
    long nth;
    const char *want = kill_name(&nth);
    if (want[0] && strcmp(want, name) == 0 && ++hits == nth) kill(getpid(), SIGKILL);
}

static long slow_ms(void)
{
    static long ms = -1;
    if (ms < 0) {
        const char *e = getenv("ISW_DEBUG_SLOW_JOURNAL");
        ms = e ? strtol(e, NULL, 10) : 0;
        if (ms < 0) ms = 0;
    }
    return ms;
}

int isw_faults_armed(void)
{
    return slow_ms() > 0 || getenv("ISW_DEBUG_KILL_AT") != NULL;
}

void isw_faults_pause(void)
{
    long ms = slow_ms();
    if (ms <= 0) return;
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}
