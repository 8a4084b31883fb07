/* test_faults.c - faults.h: without the variables nothing happens; ISW_DEBUG_KILL_AT=NAME:N
 * kills at the N-th pass through NAME only (other names do not count); slow mode pauses. */
#define _GNU_SOURCE /* setenv with -std=c11 */
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/faults.h"

/* Run body in a child with the environment set first (the hooks read it once per process);
 * returns the child's wait status. */
static int in_child(const char *kill_at, const char *slow, int (*body)(void))
{
    pid_t pid = fork();
    if (pid == 0) {
        if (kill_at) setenv("ISW_DEBUG_KILL_AT", kill_at, 1);
        if (slow) setenv("ISW_DEBUG_SLOW_JOURNAL", slow, 1);
        _exit(body());
    }
    int ws = 0;
    if (pid < 0 || waitpid(pid, &ws, 0) != pid) return -1;
    return ws;
}

/* Exit code: the number of passes survived (3 means none killed). */
static int passes(void)
{
    int n = 0;
    isw_faults_point("a");
    n++;
    isw_faults_point("b");
    n++;
    isw_faults_point("a");
    n++;
    return n;
}

static int armed(void)
{
    return isw_faults_armed();
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int pause_ms(void)
{
    double t0 = now_s();
    isw_faults_pause();
    return (int)((now_s() - t0) * 1000.0 + 0.5) >= 50 ? 1 : 0;
}

int main(void)
{
    unsetenv("ISW_DEBUG_KILL_AT");
    unsetenv("ISW_DEBUG_SLOW_JOURNAL");
    int ws = in_child(NULL, NULL, passes);
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 3);
    ws = in_child(NULL, NULL, armed);
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 0);
    /* a:2 is the second pass through a (the third call), not the second call */
    ws = in_child("a:2", NULL, passes);
    CHECK(WIFSIGNALED(ws) && WTERMSIG(ws) == SIGKILL);
    ws = in_child("a", NULL, passes); /* the first pass */
    CHECK(WIFSIGNALED(ws) && WTERMSIG(ws) == SIGKILL);
    ws = in_child("a:3", NULL, passes); /* never reached */
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 3);
    ws = in_child("c", NULL, passes); /* another name */
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 3);
    ws = in_child("c", NULL, armed);
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 1);
    ws = in_child(NULL, "60", armed);
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 1);
    ws = in_child(NULL, "60", pause_ms);
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 1);
    ws = in_child(NULL, NULL, pause_ms); /* no slow mode: no pause */
    CHECK(WIFEXITED(ws) && WEXITSTATUS(ws) == 0);
    return check_report("faults");
}
