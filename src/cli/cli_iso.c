/* cli_iso.c - the isolator options shared by simulate and forces:
 * --mass --K --C --h1 --h0 (--mu0 --r | --vd) --g */
#include <getopt.h>
#include <string.h>

#include "cli_iso.h"

int isw_cli_iso_opt(const char *cmd, const char *name, const char *value, isw_iso *p, int *law_seen)
{
    /* The case parameters of schema.h's list, and g. */
    int param = isw_iso_param_find(name);
    if (param >= 0 || strcmp(name, "g") == 0) {
        double v;
        if (isw_cli_double(cmd, name, value, &v) != 0) return -1;
        *(param >= 0 ? isw_iso_param_ptr(p, param) : &p->g_mps2) = v;
        /* A law's own parameter selects the law; two laws' parameters exclude each other. */
        for (int l = 0; l < ISW_NLAWS; l++) {
            if (strcmp(name, isw_law_param(l)) != 0) continue;
            for (int o = 0; o < ISW_NLAWS; o++)
                if (o != l && (*law_seen & (1 << o))) {
                    isw_cli_error(cmd, "--%s (law %s) and --%s (law %s) exclude each other",
                                  isw_law_param(l), isw_law_key(l), isw_law_param(o),
                                  isw_law_key(o));
                    return -1;
                }
            p->law = (isw_law)l;
            *law_seen |= 1 << l;
        }
        return 1;
    }
    return 0;
}

void isw_cli_iso_finish(isw_iso *p, int law_seen)
{
    for (int l = 0; l < ISW_NLAWS; l++)
        if (l != (int)p->law && !(law_seen & (1 << l)))
            *isw_iso_param_ptr(p, isw_iso_param_find(isw_law_param(l))) = 0.0;
}

int isw_cli_iso_argv(const isw_iso *p, char vals[ISW_CLI_ISO_MAXARGV / 2][32], char **argv)
{
    /* The law's option names, "--" + its parameter's key (static: argv keeps pointers). */
    static char law_opt[ISW_NLAWS][16];
    for (int l = 0; l < ISW_NLAWS; l++)
        snprintf(law_opt[l], sizeof law_opt[l], "--%s", isw_law_param(l));
    const struct {
        const char *opt;
        double v;
    } common[] = {{"--mass", p->mass_t}, {"--K", p->k_kn_m}, {"--C", p->c_kns_m},
                  {"--h1", p->h1_m},     {"--h0", p->h0_m},  {"--g", p->g_mps2}},
      law[] = {{"--mu0", p->mu0}, {law_opt[p->law], isw_law_param_value(p)}};
    int n = 0, k = 0;
    for (size_t i = 0; i < sizeof common / sizeof common[0]; i++, k++) {
        snprintf(vals[k], sizeof vals[k], "%.17g", common[i].v);
        argv[n++] = (char *)common[i].opt;
        argv[n++] = vals[k];
    }
    for (size_t i = isw_law_uses_mu0(p->law) ? 0 : 1; i < 2; i++, k++) {
        snprintf(vals[k], sizeof vals[k], "%.17g", law[i].v);
        argv[n++] = (char *)law[i].opt;
        argv[n++] = vals[k];
    }
    return n;
}

const char *isw_cli_iso_help(void)
{
    return "isolator (paper Table 1; defaults are the case of Figures 4(d)-6(d)):\n"
           "  --mass T      structural mass, t (300)\n"
           "  --K KN_M      spring constant, kN/m (100)\n"
           "  --C KNS_M     viscous damping constant, kN s/m (0)\n"
           "  --h1 M        initial spring length, m (1.0)\n"
           "  --h0 M        unstressed spring length, m (0.8)\n"
           "  --mu0 MU      central friction coefficient (0.005)\n"
           "  --r PER_M     friction increment per metre, constant law (0.01)\n"
           "  --vd PER_M    Vd of eq. 9: selects the variable friction law\n"
           "  --g MPS2      gravity, m/s^2 (9.81)\n";
}
