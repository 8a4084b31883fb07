/* faults.h - the crash-test hooks of the output path, driven by the environment (each read
 * once per process):
 *
 *   ISW_DEBUG_KILL_AT=NAME or NAME:N  the N-th (1st) isw_faults_point(NAME) kills the process
 *       with SIGKILL. Points: journal-created (new header fsync'd, before rename),
 *       batch-before-write, batch-mid-write (half a batch written), batch-before-fsync,
 *       batch-after-fsync, journal-complete (every item fsync'd), cube-create, cube-tmp
 *       (PATH.tmp written, not yet renamed), cube-renamed (before the journal's removal).
 *   ISW_DEBUG_SLOW_JOURNAL=MS  isw_faults_pause() sleeps MS ms; the journal pauses in the
 *       middle of each batch write and before its fsync, so that random kills land inside
 *       journal writes.
 *
 * Without either variable every call returns at once. Thread-safety: call from one thread
 * (the output path runs on rank 0's scheduling thread). */
#ifndef ISOSWEEP_FAULTS_H
#define ISOSWEEP_FAULTS_H

/* Kill the process here when ISW_DEBUG_KILL_AT names this point (and this is its N-th pass). */
void isw_faults_point(const char *name);

/* A kill point or slow mode is set: a writer then splits its writes in two, so that a kill can
 * land between the halves (a torn record). */
int isw_faults_armed(void);

/* Sleep ISW_DEBUG_SLOW_JOURNAL ms (retrying after signals); nothing when it is not set. */
void isw_faults_pause(void);

#endif
