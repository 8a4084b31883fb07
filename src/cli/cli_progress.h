/* cli_progress.h - the progress of long commands on stderr (progress.h's hook): throttled
 * lines with the elapsed time and an ETA, rewritten in place on a terminal. */
#ifndef ISOSWEEP_CLI_PROGRESS_H
#define ISOSWEEP_CLI_PROGRESS_H

/* Install the printer: mode 1 always (--progress), 0 never (--no-progress), -1 only when
 * stderr is a terminal. Only rank 0 prints. */
void isw_cli_progress_init(int mode);

#endif
