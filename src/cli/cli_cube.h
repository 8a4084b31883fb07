/* cli_cube.h - what the cube-reading commands (show, fragility, optimize, report) share: one
 * CUBE.h5 operand, and opening it with the error messages and exit codes of STYLE.md. */
#ifndef ISOSWEEP_CLI_CUBE_H
#define ISOSWEEP_CLI_CUBE_H

#include "isosweep/cube.h"

/* ISW_EXIT_OK when argv[optind] is the only operand left; else prints why and returns
 * ISW_EXIT_USAGE. */
int isw_cli_one_cube(const char *cmd, int optind, int argc);

/* Opens path into *out. need_complete: a cube whose run has not finished is refused. Returns
 * ISW_EXIT_OK, or prints the problem and returns the exit code (*out is then NULL). */
int isw_cli_cube_open(const char *cmd, const char *path, int need_complete, isw_cube **out);

#endif
