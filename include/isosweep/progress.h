/* progress.h - how far a long computation is, for the program to show: a process-wide hook
 * that the program installs once (the CLI prints throttled lines with an ETA on stderr) and
 * that long loops of the library call. With no hook, a report costs one load and a branch.
 *
 * Not for the sweep itself (the engine has its own progress with rates across ranks). */
#ifndef ISOSWEEP_PROGRESS_H
#define ISOSWEEP_PROGRESS_H

/* done of total units of the task named what (a short phrase: "generating records") are
 * finished; total > 0, 0 <= done <= total. done == total ends the task. Called from the thread
 * that runs the loop; the hook must not call back into the library. */
typedef void (*isw_progress_fn)(void *user, const char *what, double done, double total);

/* Install fn (NULL: none) with its user pointer. Not thread-safe: call it before the work. */
void isw_progress_set(isw_progress_fn fn, void *user);

/* Tell the hook, if one is installed. */
void isw_progress_report(const char *what, double done, double total);

#endif
