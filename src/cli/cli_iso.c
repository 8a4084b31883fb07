/* cli_iso.c - the isolator options shared by simulate and forces:
 * --mass --K --C --h1 --h0 (--mu0 --r | --vd) --g */
#include <getopt.h>
#include <string.h>

#include "cli_iso.h"

int isw_cli_iso_opt(const char *cmd, const char *name, const char *value, isw_iso *p,
                    int *law_seen)
{
    static const struct {
        const char *name;
        size_t off;
    } fields[] = {
        {"mass", offsetof(isw_iso, mass_t)}, {"K", offsetof(isw_iso, k_kn_m)},
        {"C", offsetof(isw_iso, c_kns_m)},   {"h1", offsetof(isw_iso, h1_m)},
        {"h0", offsetof(isw_iso, h0_m)},     {"mu0", offsetof(isw_iso, mu0)},
        {"r", offsetof(isw_iso, r_per_m)},   {"vd", offsetof(isw_iso, vd_per_m)},
        {"g", offsetof(isw_iso, g_mps2)},
    };
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        if (strcmp(fields[i].name, name) != 0)
            continue;
        double v;
        if (isw_cli_double(cmd, name, value, &v) != 0)
            return -1;
        memcpy((char *)p + fields[i].off, &v, sizeof v);
        if (strcmp(name, "vd") == 0) {
            if (*law_seen & 1) {
                isw_cli_error(cmd, "--vd (variable law) and --r (constant increment) exclude "
                                   "each other");
                return -1;
            }
            p->law = ISW_LAW_VAR;
            *law_seen |= 2;
        } else if (strcmp(name, "r") == 0) {
            if (*law_seen & 2) {
                isw_cli_error(cmd, "--vd (variable law) and --r (constant increment) exclude "
                                   "each other");
                return -1;
            }
            p->law = ISW_LAW_CONST;
            *law_seen |= 1;
        }
        return 1;
    }
    return 0;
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
