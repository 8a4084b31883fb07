/* cli_cube.c - see cli_cube.h. */
#include "cli_cube.h"

#include "cli.h"

int isw_cli_one_cube(const char *cmd, int optind, int argc)
{
    if (optind + 1 == argc) return ISW_EXIT_OK;
    isw_cli_error(cmd, optind >= argc ? "missing CUBE.h5 (see --help)"
                                      : "one cube at a time (see --help)");
    return ISW_EXIT_USAGE;
}

int isw_cli_cube_open(const char *cmd, const char *path, int need_complete, isw_cube **out)
{
    isw_err err = {0};
    isw_status st = isw_cube_open(path, out, &err);
    if (st != ISW_OK) {
        *out = NULL;
        isw_cli_error(cmd, "%s", err.msg);
        return isw_cli_exit_for(st);
    }
    if (need_complete && !(*out)->complete) {
        isw_cli_error(cmd,
                      "%s: the cube is not complete (root attribute complete != 1): finish "
                      "the run first",
                      path);
        isw_cube_free(*out);
        *out = NULL;
        return ISW_EXIT_FAIL;
    }
    return ISW_EXIT_OK;
}
