/* cli_util.c - helpers shared by the subcommands: diagnostics, strict number parsing, JSON. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

#include "isosweep/record.h"

void isw_cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "isosweep: %s: ", cmd);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

static int status_fd = -1;

void isw_cli_status_put(int rc)
{
    if (status_fd < 0) return;
    char b[4] = {(char)('0' + rc / 100 % 10), (char)('0' + rc / 10 % 10), (char)('0' + rc % 10),
                 '\n'};
    if (pwrite(status_fd, b, sizeof b, 0) != (ssize_t)sizeof b) status_fd = -1;
}

void isw_cli_status_open(const char *cmd, const char *path)
{
    status_fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (status_fd < 0)
        isw_cli_error(cmd, "--status-file %s: %s; going on without it", path, strerror(errno));
    isw_cli_status_put(ISW_EXIT_FAIL); /* until the run says otherwise */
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
    if (st == ISW_OK) return ISW_EXIT_OK;
    if (st == ISW_ERR_USAGE) return ISW_EXIT_USAGE;
    if (st == ISW_ERR_INTERRUPTED) return ISW_EXIT_RESUMABLE;
    return ISW_EXIT_FAIL;
}

int isw_cli_unit_opt(const char *cmd, const char *opt, const char *arg, isw_cli_unit *u,
                     isw_record_opts *o)
{
    if (strcmp(opt, "unit") == 0) {
        if (isw_record_unit_parse(arg) < 0) {
            isw_cli_error(cmd, "--unit: '%s' is not one of " ISW_RECORD_UNITS, arg);
            return -1;
        }
        u->unit = arg;
        return 0;
    }
    if (strcmp(opt, "max-pga") == 0) {
        if (isw_cli_double(cmd, "max-pga", arg, &o->max_pga_g)) return -1;
        if (!(o->max_pga_g > 0)) {
            isw_cli_error(cmd, "--max-pga: %g must be > 0 (g)", o->max_pga_g);
            return -1;
        }
        return 0;
    }
    /* --unit-g */
    if (isw_cli_double(cmd, "unit-g", arg, &o->unit_g)) return -1;
    if (!(o->unit_g > 0)) {
        isw_cli_error(cmd, "--unit-g: %g must be > 0", o->unit_g);
        return -1;
    }
    o->unit = ISW_UNIT_FACTOR;
    u->factor_given = 1;
    return 0;
}

int isw_cli_unit_apply(const char *cmd, const isw_cli_unit *u, double g_mps2, isw_record_opts *o)
{
    if (!u->unit) return 0;
    if (u->factor_given) {
        isw_cli_error(cmd, "--unit and --unit-g exclude each other (--unit-g is deprecated)");
        return -1;
    }
    isw_err err;
    if (isw_record_opts_unit(o, u->unit, g_mps2, &err) != ISW_OK) {
        isw_cli_error(cmd, "--unit: %s", err.msg);
        return -1;
    }
    return 0;
}

void isw_cli_json_array(FILE *fp, const double *v, size_t n)
{
    fputc('[', fp);
    for (size_t i = 0; i < n; i++)
        fprintf(fp, "%s%.9g", i ? ", " : "", v[i]);
    fputc(']', fp);
}

int isw_cli_record_opt(const char *cmd, int c, const char *arg, isw_record_opts *o, isw_cli_unit *u)
{
    if (c == 'f') {
        int f = isw_record_format_parse(arg);
        if (f < 0) {
            isw_cli_error(cmd, "--format: '%s' is not %s", arg, isw_record_formats("|", 0).s);
            return -1;
        }
        o->format = (isw_record_format)f;
        return 0;
    }
    if (c == 'd') return isw_cli_double(cmd, "dt", arg, &o->dt_s);
    return isw_cli_unit_opt(cmd, c == 'U' ? "unit" : c == 'P' ? "max-pga" : "unit-g", arg, u, o);
}
