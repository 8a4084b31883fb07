/* model.h - the isolator: a rigid mass on a friction surface, tied to the ground by a vertical
 * spring, with a viscous damper (paper eqs. 1-9, MODEL.md). Pure, inline force laws named after
 * their equations, so the kernel reads like Section 2 of the paper.
 *
 * Units: t, kN, m, s. x is the relative displacement d_r = d_s - d_e (m). */
#ifndef ISOSWEEP_MODEL_H
#define ISOSWEEP_MODEL_H

#include <math.h>

#include "isosweep/schema.h"
#include "isosweep/status.h"

/* isw_law (ISW_LAW_CONST: mu = mu0 + r |x|, eq. 6; ISW_LAW_VAR: mu = F_sh(|x|)/N(|x|) - Vd |x|,
 * >= 0, eqs. 8-9, closed form) comes from schema.h's ISW_LAW_LIST. */

/* One parameter case of the isolator. */
typedef struct isw_iso {
    double mass_t;   /* m */
    double k_kn_m;   /* K, spring constant */
    double c_kns_m;  /* C, viscous damping constant */
    double h1_m;     /* initial (vertical) spring length */
    double h0_m;     /* unstressed spring length */
    double mu0;      /* central friction coefficient (unused by ISW_LAW_VAR: it cancels) */
    double r_per_m;  /* friction increment per metre (ISW_LAW_CONST) */
    double vd_per_m; /* Vd of eq. 9 (ISW_LAW_VAR) */
    double g_mps2;   /* gravity */
    isw_law law;
} isw_iso;

/* The paper's reference case of Figures 4(d)-6(d): m 300 t, K 100, C 0, h1 1.0, h0 0.8,
 * mu0 0.005, r 0.01, g 9.81. */
isw_iso isw_iso_default(void);

/* Reject physically impossible parameters (m <= 0, K < 0, C < 0, h1 <= 0, h0 < 0, mu0 < 0,
 * r < 0, Vd < 0, g <= 0, non-finite values) with ISW_ERR_RANGE naming the parameter. */
isw_status isw_iso_check(const isw_iso *p, isw_err *err);

/* Eq. 1: spring tension F_s = K (L - h0), L = sqrt(h1^2 + x^2). kN. */
static inline double isw_spring_fs_kn(double k, double h1, double h0, double x)
{
    return k * (sqrt(h1 * h1 + x * x) - h0);
}

/* Eq. 2: horizontal spring component, signed like x (restoring). kN. */
static inline double isw_spring_fsh_kn(double k, double h1, double h0, double x)
{
    double l = sqrt(h1 * h1 + x * x);
    return k * (l - h0) * x / l;
}

/* Eq. 3: vertical spring component, pulling the mass onto the surface. kN. */
static inline double isw_spring_fsv_kn(double k, double h1, double h0, double x)
{
    double l = sqrt(h1 * h1 + x * x);
    return k * (l - h0) * h1 / l;
}

/* Normal force on the sliding surface N = m g + F_sv (eq. 7's bracket). kN; must stay > 0. */
static inline double isw_normal_kn(const isw_iso *p, double x)
{
    return p->mass_t * p->g_mps2 + isw_spring_fsv_kn(p->k_kn_m, p->h1_m, p->h0_m, x);
}

/* Friction coefficient mu(x) (eq. 6, or eqs. 8-9 in closed form). *clamped is set to 1 when
 * the variable law went negative and was clamped to 0 (may be NULL). */
static inline double isw_friction_mu(const isw_iso *p, double x, int *clamped)
{
    double ax = fabs(x);
    if (p->law == ISW_LAW_CONST) return p->mu0 + p->r_per_m * ax;
    /* Eq. 9's r substituted into mu0 + r|x|: mu0 cancels, leaving F_sh/N - Vd|x|. */
    double mu = isw_spring_fsh_kn(p->k_kn_m, p->h1_m, p->h0_m, ax) / isw_normal_kn(p, ax) -
                p->vd_per_m * ax;
    if (mu < 0.0) {
        if (clamped) *clamped = 1;
        return 0.0;
    }
    return mu;
}

/* Eq. 7: friction capacity F_f = mu(x) N(x). kN, >= 0. Static and kinetic are the same. */
static inline double isw_friction_ffh_kn(const isw_iso *p, double x)
{
    return isw_friction_mu(p, x, NULL) * isw_normal_kn(p, x);
}

/* d F_sh / dx: the horizontal tangent stiffness of the spring (derivative of eq. 2). kN/m. */
static inline double isw_spring_dfsh_dx(double k, double h1, double h0, double x)
{
    double l = sqrt(h1 * h1 + x * x);
    return k * (1.0 - h0 * h1 * h1 / (l * l * l));
}

/* d N / dx = d F_sv / dx (derivative of eq. 3). kN/m. */
static inline double isw_normal_dn_dx(double k, double h1, double h0, double x)
{
    double l = sqrt(h1 * h1 + x * x);
    return k * h0 * h1 * x / (l * l * l);
}

#endif
