/* cli_util.c - helpers shared by the subcommands: diagnostics, strict number parsing, JSON. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>

#include "cli.h"

void isw_cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "isosweep: %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int isw_cli_double(const char *cmd, const char *opt, const char *text, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(text, &end);
    if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v)) {
        isw_cli_error(cmd, "--%s: '%s' is not a finite number", opt, text);
        return -1;
    }
    *out = v;
    return 0;
}

int isw_cli_long(const char *cmd, const char *opt, const char *text, long *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE) {
        isw_cli_error(cmd, "--%s: '%s' is not an integer", opt, text);
        return -1;
    }
    *out = v;
    return 0;
}

int isw_cli_exit_for(isw_status st)
{
    if (st == ISW_OK)
        return ISW_EXIT_OK;
    if (st == ISW_ERR_USAGE)
        return ISW_EXIT_USAGE;
    if (st == ISW_ERR_INTERRUPTED)
        return ISW_EXIT_RESUMABLE;
    return ISW_EXIT_FAIL;
}

void isw_cli_json_string(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}
