/* cli_iso.c - the isolator options shared by simulate and forces: one per case parameter of
 * schema.h's list, --g and --law; the friction laws come from schema.h's law table. */
#include <getopt.h>
#include <string.h>

#include "cli_iso.h"

/* 1 when case parameter i enters some friction law (mu0 and the laws' own parameters). */
static int friction_param(int i)
{
    for (int l = 0; l < ISW_NLAWS; l++)
        if (isw_law_uses(l, i)) return 1;
    return 0;
}

int isw_cli_iso_opt(const char *cmd, const char *name, const char *value, isw_iso *p,
                    isw_cli_iso_seen *seen)
{
    if (strcmp(name, "law") == 0) {
        int l = isw_law_parse(value);
        if (l < 0) {
            char keys[128];
            isw_cli_error(cmd, "--law: '%s' is not one of %s", value,
                          isw_law_keys(", ", keys, sizeof keys));
            return -1;
        }
        seen->law = l + 1;
        return 1;
    }
    /* The case parameters of schema.h's list, and g. */
    int param = isw_iso_param_find(name);
    if (param >= 0 || strcmp(name, "g") == 0) {
        double v;
        if (isw_cli_double(cmd, name, value, &v) != 0) return -1;
        *(param >= 0 ? isw_iso_param_ptr(p, param) : &p->g_mps2) = v;
        if (param >= 0) seen->params |= 1u << param;
        return 1;
    }
    return 0;
}

/* The law of the parameters given (no --law): the first law that uses every law-owned
 * parameter given, p's own when none was given; -1 after printing which two exclude each
 * other. */
static int infer_law(const char *cmd, const isw_iso *p, unsigned given)
{
    unsigned owned = 0;
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        if ((given & (1u << i)) && isw_law_owns(i)) owned |= 1u << i;
    if (!owned) return (int)p->law;
    for (int l = 0; l < ISW_NLAWS; l++) {
        int all = 1;
        for (int i = 0; i < ISW_NISO_PARAMS && all; i++)
            all = !(owned & (1u << i)) || isw_law_uses(l, i);
        if (all) return l;
    }
    /* No law takes them all: name two given parameters that no one law takes together. */
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        for (int j = i + 1; j < ISW_NISO_PARAMS; j++) {
            if (!(owned & (1u << i)) || !(owned & (1u << j))) continue;
            int both = 0;
            for (int l = 0; l < ISW_NLAWS && !both; l++)
                both = isw_law_uses(l, i) && isw_law_uses(l, j);
            if (!both) {
                isw_cli_error(cmd,
                              "--%s and --%s belong to different friction laws: give one, "
                              "or --law NAME",
                              isw_iso_param_key(i), isw_iso_param_key(j));
                return -1;
            }
        }
    isw_cli_error(cmd, "no friction law takes all the law parameters given");
    return -1;
}

int isw_cli_iso_finish(const char *cmd, isw_iso *p, const isw_cli_iso_seen *seen)
{
    int law = seen->law > 0 ? seen->law - 1 : infer_law(cmd, p, seen->params);
    if (law < 0) return -1;
    for (int i = 0; i < ISW_NISO_PARAMS; i++) {
        if (!isw_law_owns(i) || isw_law_uses(law, i)) continue;
        if (seen->params & (1u << i)) {
            isw_cli_error(cmd, "--%s: the friction law %s does not use it (it takes %s--%s)",
                          isw_iso_param_key(i), isw_law_key(law),
                          isw_law_uses_mu0(law) ? "--mu0 and " : "", isw_law_param(law));
            return -1;
        }
        *isw_iso_param_ptr(p, i) = 0.0;
    }
    p->law = (isw_law)law;
    return 0;
}

int isw_cli_iso_argv(const isw_iso *p, char vals[ISW_CLI_ISO_MAXARGV / 2][32], char **argv)
{
    /* "--" + each parameter's key (static: argv keeps pointers). */
    static char opt[ISW_NISO_PARAMS][24];
    int n = 0, k = 0;
    argv[n++] = "--law";
    argv[n++] = (char *)isw_law_key(p->law);
    for (int i = 0; i < ISW_NISO_PARAMS; i++) {
        if (friction_param(i) && !isw_law_uses(p->law, i)) continue;
        snprintf(opt[i], sizeof opt[i], "--%s", isw_iso_param_key(i));
        snprintf(vals[k], sizeof vals[k], "%.17g", isw_iso_param_get(p, i));
        argv[n++] = opt[i];
        argv[n++] = vals[k++];
    }
    snprintf(vals[k], sizeof vals[k], "%.17g", p->g_mps2);
    argv[n++] = "--g";
    argv[n++] = vals[k];
    return n;
}

const char *isw_cli_iso_help(void)
{
    /* Built once from schema.h's tables and the default case (a new parameter or law appears
     * here without an edit). */
    static char buf[2048];
    if (buf[0]) return buf;
    isw_iso d = isw_iso_default();
    size_t n = (size_t)snprintf(buf, sizeof buf, "%s",
                                "isolator (paper Table 1; defaults are the case of Figures "
                                "4(d)-6(d)):\n");
    for (int i = 0; i < ISW_NISO_PARAMS && n < sizeof buf; i++) {
        char opt[32];
        snprintf(opt, sizeof opt, "--%s V", isw_iso_param_key(i));
        const char *unit = isw_iso_param_unit(i);
        n += (size_t)snprintf(buf + n, sizeof buf - n, "  %-13s %s%s%s", opt, isw_iso_param_desc(i),
                              strcmp(unit, "1") ? ", " : "", strcmp(unit, "1") ? unit : "");
        if (!friction_param(i) || isw_law_uses(d.law, i))
            n += (size_t)snprintf(buf + n, n < sizeof buf ? sizeof buf - n : 0, " (%g)",
                                  isw_iso_param_get(&d, i));
        for (int l = 0, k = 0; l < ISW_NLAWS && isw_law_owns(i); l++)
            if (isw_law_uses(l, i))
                n += (size_t)snprintf(buf + n, n < sizeof buf ? sizeof buf - n : 0, "%s%s",
                                      k++ ? ", " : "; law ", isw_law_key(l));
        n += (size_t)snprintf(buf + n, n < sizeof buf ? sizeof buf - n : 0, "\n");
    }
    if (n < sizeof buf)
        n += (size_t)snprintf(buf + n, sizeof buf - n, "  %-13s gravity, m/s^2 (%g)\n", "--g MPS2",
                              d.g_mps2);
    if (n < sizeof buf)
        n += (size_t)snprintf(buf + n, sizeof buf - n,
                              "  --law NAME    the friction law (default: the law of the law "
                              "parameter given, else %s):\n",
                              isw_law_key(d.law));
    for (int l = 0; l < ISW_NLAWS && n < sizeof buf; l++)
        n += (size_t)snprintf(buf + n, sizeof buf - n, "                  %-9s %s; takes %s%s\n",
                              isw_law_key(l), isw_law_name(l), isw_law_uses_mu0(l) ? "mu0, " : "",
                              isw_law_param(l));
    return buf;
}
