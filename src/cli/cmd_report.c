/* cmd_report.c - placeholder while it is written. */
#include "cli.h"
int isw_cmd_report(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    return ISW_EXIT_FAIL;
}
