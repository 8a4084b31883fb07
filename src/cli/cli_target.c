/* cli_target.c - the target options of records scale and synth (cli_target.h). */
#include "cli_target.h"

#include <string.h>

#include "cli.h"

isw_cli_target isw_cli_target_default(void)
{
    isw_cli_target t = {isw_records_target_default(), ISW_PEAK_SUBSTEPS};
    return t;
}

int isw_cli_peak(const char *cmd, const char *arg, isw_peak_mode *out)
{
    int m = isw_peak_mode_parse(arg);
    if (m < 0) {
        isw_cli_error(cmd, "--peak: '%s' is not sub-steps or in-step", arg);
        return -1;
    }
    *out = (isw_peak_mode)m;
    return 0;
}

const char *isw_cli_target_help(void)
{
    return "target (the spectrum matched to):\n"
           "  --target gb50011    GB 50011-2010 design spectrum (default)\n"
           "  --site CLASS        site class I0, I1, II, III, IV (III)\n"
           "  --group N           design group 1, 2, 3 (1)\n"
           "  --damping Z         damping ratio of spectra and target (0.05)\n"
           "  --pga G             target PGA in g; alpha_max = 2.25 PGA (1)\n"
           "  --tail MODE         beyond 6 s: constant_sd (Sa(6 s) (6/T)^2, constant spectral\n"
           "                      displacement), linear (last branch continued to 10 s), clamp,\n"
           "                      none (constant_sd)\n"
           "  --target-file F     a two-column table 'T_s Sa_g' instead (log-log interpolated)\n"
           "  --peak P            the records' spectral peak: sub-steps, the largest response at\n"
           "                      the sub-steps dt/k <= T/10 as in published (PEER) spectra\n"
           "                      (default); in-step, the true maximum between them (up to 5 %\n"
           "                      higher near T = 10 dt)\n";
}

int isw_cli_target_opt(const char *cmd, int c, const char *arg, isw_cli_target *t)
{
    int tail;
    switch (c) {
    case 1001:
        if (strcmp(arg, "gb50011") != 0) {
            isw_cli_error(cmd, "--target: unknown target '%s' (gb50011, or use --target-file)",
                          arg);
            return -1;
        }
        return 1;
    case 1002:
        t->t.file = arg;
        return 1;
    case 1003:
        t->t.site = arg;
        return 1;
    case 1004:
        return isw_cli_long(cmd, "group", arg, &t->t.group) == 0 ? 1 : -1;
    case 1005:
        return isw_cli_double(cmd, "damping", arg, &t->t.zeta) == 0 ? 1 : -1;
    case 1006:
        return isw_cli_double(cmd, "pga", arg, &t->t.pga_g) == 0 ? 1 : -1;
    case 1007:
        if ((tail = isw_gb_tail_parse(arg)) < 0) {
            isw_cli_error(cmd, "--tail: '%s' is not constant_sd, linear, clamp or none", arg);
            return -1;
        }
        t->t.tail = (isw_gb_tail)tail;
        return 1;
    case 1008:
        return isw_cli_peak(cmd, arg, &t->peak) == 0 ? 1 : -1;
    default:
        return 0;
    }
}
