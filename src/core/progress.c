/* progress.c - the process-wide progress hook (progress.h). */
#include "isosweep/progress.h"

#include <stddef.h>

static isw_progress_fn hook;
static void *hook_user;

void isw_progress_set(isw_progress_fn fn, void *user)
{
    hook = fn;
    hook_user = user;
}

void isw_progress_report(const char *what, double done, double total)
{
    if (hook && total > 0) hook(hook_user, what, done, total);
}
