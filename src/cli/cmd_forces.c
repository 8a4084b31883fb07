/* cmd_forces.c - `isosweep forces`: F_sh(x) (eq. 2) and F_f(x) (eq. 7) over a range of x, the
 * force-displacement curves of the paper's Figure 13, as CSV on stdout. */
#include <getopt.h>
#include <math.h>
#include <string.h>

#include "cli_iso.h"

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep forces [ISOLATOR OPTIONS] [--xmax M] [--n N] [--secant D]\n\n"
            "Prints CSV columns x_m, fsh_kn, ff_kn, mu, n_kn for x in [-xmax, xmax]\n"
            "(Figure 13 of the paper). On stderr, the smallest F_sh - F_f off-centre:\n"
            "positive for the variable law means the spring always beats friction.\n\n"
            "  --xmax M      half range of x, m (1.0)\n"
            "  --n N         number of points, >= 2 (201)\n"
            "  --secant D    instead: CSV d_m, f_kn, ksec_kn_m, tsec_s: the force\n"
            "                |F_sh(D)| + F_f(D) at displacement D > 0 (m), the secant stiffness\n"
            "                F/D and the period 2 pi sqrt(mass/ksec), e.g. a job's T1\n\n%s",
            isw_cli_iso_help());
}

/* The isolator's secant at displacement d: at a peak the velocity is zero (no damper force)
 * and friction acts with the spring, towards the centre. */
static int secant(const isw_iso *p, double d)
{
    double f = fabs(isw_spring_fsh_kn(p->k_kn_m, p->h1_m, p->h0_m, d)) +
               isw_friction_mu(p, d, NULL) * isw_normal_kn(p, d);
    double k = f / d;
    printf("d_m,f_kn,ksec_kn_m,tsec_s\n%.9g,%.9g,%.9g,%.9g\n", d, f, k,
           2.0 * 3.14159265358979323846 * sqrt(p->mass_t / k));
    return ISW_EXIT_OK;
}

int isw_cmd_forces(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"xmax", required_argument, NULL, 'x'},
                                         {"n", required_argument, NULL, 'n'},
                                         {"secant", required_argument, NULL, 's'},
                                         ISW_CLI_ISO_LONGOPTS,
                                         {NULL, 0, NULL, 0}};
    isw_iso p = isw_iso_default();
    double xmax = 1.0, d = 0.0;
    long n = 201;
    isw_cli_iso_seen seen = {0};
    int c, idx = 0;
    while ((c = getopt_long(argc, argv, "h", opts, &idx)) != -1) {
        if (c == 'h') {
            help(stdout);
            return ISW_EXIT_OK;
        } else if (c == 'x') {
            if (isw_cli_double("forces", "xmax", optarg, &xmax) != 0) return ISW_EXIT_USAGE;
        } else if (c == 's') {
            if (isw_cli_double("forces", "secant", optarg, &d) != 0) return ISW_EXIT_USAGE;
            if (!(d > 0.0)) {
                isw_cli_error("forces", "--secant %g: the displacement must be > 0 m", d);
                return ISW_EXIT_USAGE;
            }
        } else if (c == 'n') {
            if (isw_cli_long("forces", "n", optarg, &n) != 0) return ISW_EXIT_USAGE;
        } else if (c >= 1000) {
            if (isw_cli_iso_opt("forces", opts[idx].name, optarg, &p, &seen) < 0)
                return ISW_EXIT_USAGE;
        } else {
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind < argc) {
        isw_cli_error("forces", "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (n < 2 || !(xmax > 0.0)) {
        isw_cli_error("forces", "need --n >= 2 and --xmax > 0");
        return ISW_EXIT_USAGE;
    }
    if (isw_cli_iso_finish("forces", &p, &seen) != 0) return ISW_EXIT_USAGE;
    isw_err err = {0};
    if (isw_iso_check(&p, &err) != ISW_OK) {
        isw_cli_error("forces", "%s", err.msg);
        return ISW_EXIT_USAGE;
    }
    if (d > 0.0) return secant(&p, d);
    double margin = INFINITY, at = 0.0;
    printf("x_m,fsh_kn,ff_kn,mu,n_kn\n");
    for (long i = 0; i < n; i++) {
        double x = -xmax + 2.0 * xmax * (double)i / (double)(n - 1);
        double fsh = isw_spring_fsh_kn(p.k_kn_m, p.h1_m, p.h0_m, x);
        double mu = isw_friction_mu(&p, x, NULL);
        double nn = isw_normal_kn(&p, x);
        double ff = mu * nn;
        printf("%.6f,%.9g,%.9g,%.9g,%.9g\n", x, fsh, ff, mu, nn);
        if (x != 0.0 && fabs(fsh) - ff < margin) {
            margin = fabs(fsh) - ff;
            at = x;
        }
    }
    fprintf(stderr, "isosweep: forces: min |F_sh| - F_f off-centre = %.6g kN at x = %.4f m (%s)\n",
            margin, at,
            margin > 0 ? "spring beats friction everywhere: no residual"
                       : "friction can hold the mass off-centre");
    return ISW_EXIT_OK;
}
