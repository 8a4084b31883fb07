/* spectrum.c - pseudo-spectral acceleration by the Nigam-Jennings recurrence (exact for
 * piecewise-linear excitation), period grids, the GB 50011-2010 target curve and user target
 * tables, and the scaling of records to a target (MODEL.md "Intensity levels and records"). */
#include "isosweep/spectrum.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ISW_PI 3.14159265358979323846

isw_psa_opts isw_psa_opts_default(void)
{
    isw_psa_opts o = {.zeta = 0.05, .min_pts_per_period = 10.0, .peak = ISW_PEAK_SUBSTEPS};
    return o;
}

int isw_peak_mode_parse(const char *name)
{
    if (!name) return -1;
    if (strcmp(name, "sub-steps") == 0) return ISW_PEAK_SUBSTEPS;
    if (strcmp(name, "in-step") == 0) return ISW_PEAK_INSTEP;
    return -1;
}

const char *isw_peak_mode_name(isw_peak_mode mode)
{
    return mode == ISW_PEAK_INSTEP ? "in-step" : "sub-steps";
}

unsigned isw_psa_substeps(double dt_s, double period_s, double min_pts)
{
    double need = min_pts * dt_s / period_s;
    if (!(need > 1.0)) return 1;
    double k = ceil(need * (1.0 - 1e-9));
    if (!(k < 4e9)) /* only for absurd inputs (isw_psa_compute bounds need by 1e6) */
        return 4000000000u;
    return k < 1.0 ? 1u : (unsigned)k;
}

/* One step h of u'' + 2 z w u' + w^2 u = -a(t), a linear over the step:
 * u1 = a11 u0 + a12 v0 + b11 a0 + b12 a1,  v1 = a21 u0 + a22 v0 + b21 a0 + b22 a1
 * (Nigam & Jennings 1969; exact, whatever w h). */
typedef struct nj_coef {
    double a11, a12, a21, a22, b11, b12, b21, b22;
} nj_coef;

static nj_coef nj_coefficients(double w, double z, double h)
{
    double sq = sqrt(1.0 - z * z);
    double wd = w * sq;
    double e = exp(-z * w * h), s = sin(wd * h), c = cos(wd * h);
    double r = z / sq;
    double t1 = (2.0 * z * z - 1.0) / (w * w * h);
    double t2 = 2.0 * z / (w * w * w * h);
    double w2 = 1.0 / (w * w);
    double cr = c - r * s; /* E*(C - r S) is the velocity's free decay shape */
    double ds = wd * s + z * w * c;
    nj_coef k;
    k.a11 = e * (r * s + c);
    k.a12 = e * s / wd;
    k.a21 = -w / sq * e * s;
    k.a22 = e * cr;
    k.b11 = e * ((t1 + z / w) * s / wd + (t2 + w2) * c) - t2;
    k.b12 = -e * (t1 * s / wd + t2 * c) - w2 + t2;
    k.b21 = e * ((t1 + z / w) * cr - (t2 + w2) * ds) + w2 / h;
    k.b22 = -e * (t1 * cr - t2 * ds) - w2 / h;
    return k;
}

/* Peak |u| inside a step of length h from the cubic Hermite interpolant of (u0, v0), (u1, v1),
 * called only where v changes sign (so the interior extremum is the one we miss at nodes). */
static double hermite_peak(double u0, double v0, double u1, double v1, double h)
{
    double c1 = h * v0;
    double c2 = 3.0 * (u1 - u0) - h * (2.0 * v0 + v1);
    double c3 = 2.0 * (u0 - u1) + h * (v0 + v1);
    /* p'(x) = c1 + 2 c2 x + 3 c3 x^2 on x in [0, 1] */
    double qa = 3.0 * c3, qb = 2.0 * c2, qc = c1;
    double best = 0.0;
    double roots[2];
    int nr = 0;
    if (fabs(qa) < 1e-300 || fabs(qa) * 1e12 < fabs(qb)) {
        if (qb != 0.0) roots[nr++] = -qc / qb;
    } else {
        double disc = qb * qb - 4.0 * qa * qc;
        if (disc >= 0.0) {
            /* the numerically stable pair of roots */
            double q = -0.5 * (qb + (qb >= 0.0 ? sqrt(disc) : -sqrt(disc)));
            roots[nr++] = q / qa;
            if (q != 0.0) roots[nr++] = qc / q;
        }
    }
    for (int i = 0; i < nr; i++) {
        double x = roots[i];
        if (x > 0.0 && x < 1.0) {
            double p = fabs(u0 + x * (c1 + x * (c2 + x * c3)));
            best = p > best ? p : best;
        }
    }
    return best;
}

static isw_status check_args(size_t npts, double dt_s, double zeta, isw_err *err)
{
    if (npts == 0) return isw_err_set(err, ISW_ERR_RANGE, "response spectrum: empty record");
    if (!(dt_s > 0.0) || !isfinite(dt_s))
        return isw_err_set(err, ISW_ERR_RANGE, "response spectrum: time step %g must be > 0", dt_s);
    if (!(zeta >= 0.0 && zeta < 1.0))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "response spectrum: damping ratio %g must be in [0, 1)", zeta);
    return ISW_OK;
}

static double peak_abs(const double *a, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; i < n; i++) {
        double x = fabs(a[i]);
        m = x > m ? x : m;
    }
    return m;
}

/* One exact Nigam-Jennings step from (u, v) under excitation s0 -> s1, raising *umax by |u| at
 * the step end and, in in-step mode, by the Hermite peak where v changes sign. */
static inline void nj_step(const nj_coef *k, double h, int hermite, double s0, double s1, double *u,
                           double *v, double *umax)
{
    double un = k->a11 * *u + k->a12 * *v + k->b11 * s0 + k->b12 * s1;
    double vn = k->a21 * *u + k->a22 * *v + k->b21 * s0 + k->b22 * s1;
    double au = fabs(un);
    *umax = au > *umax ? au : *umax;
    if (hermite && *v * vn < 0.0) {
        double p = hermite_peak(*u, *v, un, vn, h);
        *umax = p > *umax ? p : *umax;
    }
    *u = un;
    *v = vn;
}

/* max |u| over the record for one period; m sub-steps of each sample step. */
static double max_abs_u(const double *acc_g, size_t npts, double dt_s, double w, double zeta,
                        unsigned m, isw_peak_mode mode)
{
    double h = dt_s / (double)m;
    nj_coef k = nj_coefficients(w, zeta, h);
    double u = 0.0, v = 0.0, umax = 0.0;
    int hermite = mode == ISW_PEAK_INSTEP;
    if (m == 1) { /* the samples themselves, not a0 + (a1 - a0), which may round */
        for (size_t i = 0; i + 1 < npts; i++)
            nj_step(&k, h, hermite, acc_g[i], acc_g[i + 1], &u, &v, &umax);
        return umax;
    }
    double inv_m = 1.0 / (double)m;
    for (size_t i = 0; i + 1 < npts; i++) {
        double a0 = acc_g[i], da = (acc_g[i + 1] - a0) * inv_m;
        for (unsigned j = 0; j < m; j++)
            nj_step(&k, h, hermite, a0 + da * (double)j, a0 + da * (double)(j + 1), &u, &v, &umax);
    }
    return umax;
}

/* max |u| for up to PSA_LANES periods without sub-division, advanced together: the
 * recurrence is latency-bound for one oscillator, independent oscillators interleave. */
#define PSA_LANES 8
static void max_abs_u_lanes(const double *acc_g, size_t npts, double dt_s, const double *w,
                            double zeta, int nl, isw_peak_mode mode, double *umax_out)
{
    double a11[PSA_LANES], a12[PSA_LANES], a21[PSA_LANES], a22[PSA_LANES];
    double b11[PSA_LANES], b12[PSA_LANES], b21[PSA_LANES], b22[PSA_LANES];
    double u[PSA_LANES], v[PSA_LANES], umax[PSA_LANES];
    for (int l = 0; l < PSA_LANES; l++) {
        /* unused lanes repeat the first period; their results are ignored */
        nj_coef k = nj_coefficients(w[l < nl ? l : 0], zeta, dt_s);
        a11[l] = k.a11, a12[l] = k.a12, a21[l] = k.a21, a22[l] = k.a22;
        b11[l] = k.b11, b12[l] = k.b12, b21[l] = k.b21, b22[l] = k.b22;
        u[l] = v[l] = umax[l] = 0.0;
    }
    int hermite = mode == ISW_PEAK_INSTEP;
    for (size_t i = 0; i + 1 < npts; i++) {
        double a0 = acc_g[i], a1 = acc_g[i + 1];
        int flip = 0;
        double un[PSA_LANES], vn[PSA_LANES];
        for (int l = 0; l < PSA_LANES; l++) {
            un[l] = a11[l] * u[l] + a12[l] * v[l] + b11[l] * a0 + b12[l] * a1;
            vn[l] = a21[l] * u[l] + a22[l] * v[l] + b21[l] * a0 + b22[l] * a1;
            double au = fabs(un[l]);
            umax[l] = au > umax[l] ? au : umax[l];
            flip |= v[l] * vn[l] < 0.0;
        }
        if (hermite && flip) {
            for (int l = 0; l < PSA_LANES; l++)
                if (v[l] * vn[l] < 0.0) {
                    double p = hermite_peak(u[l], v[l], un[l], vn[l], dt_s);
                    umax[l] = p > umax[l] ? p : umax[l];
                }
        }
        for (int l = 0; l < PSA_LANES; l++) {
            u[l] = un[l];
            v[l] = vn[l];
        }
    }
    for (int l = 0; l < nl; l++)
        umax_out[l] = umax[l];
}

isw_status isw_psa_compute(const double *acc_g, size_t npts, double dt_s, const double *periods_s,
                           size_t nper, const isw_psa_opts *opts, double *psa_g, isw_err *err)
{
    isw_psa_opts d = isw_psa_opts_default();
    const isw_psa_opts *o = opts ? opts : &d;
    isw_status st = check_args(npts, dt_s, o->zeta, err);
    if (st != ISW_OK) return st;
    if (!(o->min_pts_per_period >= 1.0 && o->min_pts_per_period <= 1000.0))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "response spectrum: points per period %g must be in [1, 1000]",
                           o->min_pts_per_period);
    if (o->peak != ISW_PEAK_SUBSTEPS && o->peak != ISW_PEAK_INSTEP)
        return isw_err_set(err, ISW_ERR_RANGE, "response spectrum: unknown peak mode %d",
                           (int)o->peak);
    for (size_t j = 0; j < nper; j++)
        if (!(periods_s[j] >= 0.0) || !isfinite(periods_s[j]))
            return isw_err_set(err, ISW_ERR_RANGE,
                               "response spectrum: period %g s must be finite and >= 0",
                               periods_s[j]);
    double pga = peak_abs(acc_g, npts);
    double lane_w[PSA_LANES], lane_u[PSA_LANES];
    size_t lane_j[PSA_LANES];
    int nl = 0;
    for (size_t j = 0; j < nper; j++) {
        double t = periods_s[j];
        if (t < 1e-3 * dt_s) {
            psa_g[j] = pga; /* rigid oscillator: u = -a / w^2 */
            continue;
        }
        double w = 2.0 * ISW_PI / t;
        unsigned m = isw_psa_substeps(dt_s, t, o->min_pts_per_period);
        if (m > 1) {
            psa_g[j] = w * w * max_abs_u(acc_g, npts, dt_s, w, o->zeta, m, o->peak);
            continue;
        }
        lane_w[nl] = w;
        lane_j[nl++] = j;
        if (nl == PSA_LANES || j + 1 == nper) {
            max_abs_u_lanes(acc_g, npts, dt_s, lane_w, o->zeta, nl, o->peak, lane_u);
            for (int l = 0; l < nl; l++)
                psa_g[lane_j[l]] = lane_w[l] * lane_w[l] * lane_u[l];
            nl = 0;
        }
    }
    if (nl > 0) {
        max_abs_u_lanes(acc_g, npts, dt_s, lane_w, o->zeta, nl, o->peak, lane_u);
        for (int l = 0; l < nl; l++)
            psa_g[lane_j[l]] = lane_w[l] * lane_w[l] * lane_u[l];
    }
    return ISW_OK;
}

isw_status isw_psa_record(const isw_record *rec, const double *periods_s, size_t nper,
                          const isw_psa_opts *opts, double *psa_g, isw_err *err)
{
    ISW_ASSERT(rec != NULL);
    isw_status st =
        isw_psa_compute(rec->acc_g, rec->npts, rec->dt_s, periods_s, nper, opts, psa_g, err);
    if (st != ISW_OK && err) {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s", err->msg);
        isw_err_set(err, st, "%s: %s", rec->name ? rec->name : "record", msg);
    }
    return st;
}

isw_status isw_sdof_response(const double *acc_g, size_t npts, double dt_s, double period_s,
                             double zeta, double *u_out, double *v_out, isw_err *err)
{
    isw_status st = check_args(npts, dt_s, zeta, err);
    if (st != ISW_OK) return st;
    if (!(period_s > 0.0) || !isfinite(period_s))
        return isw_err_set(err, ISW_ERR_RANGE, "oscillator: period %g s must be > 0", period_s);
    nj_coef k = nj_coefficients(2.0 * ISW_PI / period_s, zeta, dt_s);
    double u = 0.0, v = 0.0;
    u_out[0] = 0.0;
    v_out[0] = 0.0;
    for (size_t i = 0; i + 1 < npts; i++) {
        double un = k.a11 * u + k.a12 * v + k.b11 * acc_g[i] + k.b12 * acc_g[i + 1];
        double vn = k.a21 * u + k.a22 * v + k.b21 * acc_g[i] + k.b22 * acc_g[i + 1];
        u = un;
        v = vn;
        u_out[i + 1] = u;
        v_out[i + 1] = v;
    }
    return ISW_OK;
}

/* ---- Period grids ---------------------------------------------------------------------- */

void isw_periods_fill(double lo_s, double hi_s, size_t n, int log_spaced, double *out_s)
{
    if (n == 0) return;
    out_s[0] = lo_s;
    if (n == 1) return;
    double llo = log_spaced ? log(lo_s) : lo_s, lhi = log_spaced ? log(hi_s) : hi_s;
    for (size_t i = 1; i + 1 < n; i++) {
        double x = llo + (lhi - llo) * (double)i / (double)(n - 1);
        out_s[i] = log_spaced ? exp(x) : x;
    }
    out_s[n - 1] = hi_s;
}

static int parse_num(const char *s, const char *end, double *out)
{
    char buf[64];
    size_t len = (size_t)(end - s);
    if (len == 0 || len >= sizeof buf) return -1;
    memcpy(buf, s, len);
    buf[len] = '\0';
    char *e = NULL;
    errno = 0;
    double v = strtod(buf, &e);
    if (e == buf || *e != '\0' || errno == ERANGE || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

#define ISW_MAX_PERIODS 100000

isw_status isw_periods_parse(const char *spec, double **out_s, size_t *n, isw_err *err)
{
    *out_s = NULL;
    *n = 0;
    const char *c1 = strchr(spec, ':');
    if (c1) {
        const char *c2 = strchr(c1 + 1, ':');
        if (!c2 || strchr(c2 + 1, ':'))
            return isw_err_set(err, ISW_ERR_PARSE,
                               "periods '%s': expected A:B:N or A:B:Nlog or a comma list", spec);
        double lo, hi;
        const char *ntext = c2 + 1, *nend = ntext + strlen(ntext);
        int log_spaced = 0;
        if (nend - ntext > 3 && strcmp(nend - 3, "log") == 0) {
            log_spaced = 1;
            nend -= 3;
        }
        double nd;
        if (parse_num(spec, c1, &lo) || parse_num(c1 + 1, c2, &hi) || parse_num(ntext, nend, &nd))
            return isw_err_set(err, ISW_ERR_PARSE, "periods '%s': not a number", spec);
        if (nd != floor(nd) || nd < 2 || nd > ISW_MAX_PERIODS)
            return isw_err_set(err, ISW_ERR_RANGE,
                               "periods '%s': count must be an integer in [2, %d]", spec,
                               ISW_MAX_PERIODS);
        if (!(hi > lo) || lo < 0.0 || (log_spaced && !(lo > 0.0)))
            return isw_err_set(err, ISW_ERR_RANGE, "periods '%s': need 0 %s A < B", spec,
                               log_spaced ? "<" : "<=");
        size_t cnt = (size_t)nd;
        double *p = isw_alloc(cnt * sizeof *p);
        if (!p) return isw_err_set(err, ISW_ERR_NOMEM, "periods '%s': out of memory", spec);
        isw_periods_fill(lo, hi, cnt, log_spaced, p);
        *out_s = p;
        *n = cnt;
        return ISW_OK;
    }
    size_t cnt = 1;
    for (const char *s = spec; *s; s++)
        cnt += *s == ',';
    if (cnt > ISW_MAX_PERIODS)
        return isw_err_set(err, ISW_ERR_RANGE, "periods: more than %d values", ISW_MAX_PERIODS);
    double *p = isw_alloc(cnt * sizeof *p);
    if (!p) return isw_err_set(err, ISW_ERR_NOMEM, "periods '%s': out of memory", spec);
    const char *s = spec;
    for (size_t i = 0; i < cnt; i++) {
        const char *e = strchr(s, ',');
        if (!e) e = s + strlen(s);
        while (s < e && (*s == ' ' || *s == '\t'))
            s++;
        if (parse_num(s, e, &p[i]) != 0) {
            isw_free(p);
            return isw_err_set(err, ISW_ERR_PARSE, "periods '%s': value %zu is not a number", spec,
                               i + 1);
        }
        if (p[i] < 0.0) {
            double bad = p[i];
            isw_free(p);
            return isw_err_set(err, ISW_ERR_RANGE, "periods '%s': period %g s is negative", spec,
                               bad);
        }
        s = *e ? e + 1 : e;
    }
    *out_s = p;
    *n = cnt;
    return ISW_OK;
}

/* ---- GB 50011-2010 --------------------------------------------------------------------- */

int isw_gb_tail_parse(const char *name)
{
    if (strcmp(name, "constant_sd") == 0) return ISW_GB_TAIL_SD;
    if (strcmp(name, "linear") == 0) return ISW_GB_TAIL_LINEAR;
    if (strcmp(name, "clamp") == 0) return ISW_GB_TAIL_CLAMP;
    if (strcmp(name, "none") == 0) return ISW_GB_TAIL_NONE;
    return -1;
}

const char *isw_gb_tail_name(isw_gb_tail tail)
{
    static const char *names[] = {"linear", "clamp", "none", "constant_sd"};
    return (unsigned)tail < sizeof names / sizeof names[0] ? names[tail] : "?";
}

double isw_gb50011_tg_s(const char *site, int group)
{
    /* GB 50011-2010 Table 5.1.4-2: characteristic period Tg (s) */
    static const char *sites[5] = {"I0", "I1", "II", "III", "IV"};
    static const double tg[3][5] = {{0.20, 0.25, 0.35, 0.45, 0.65},
                                    {0.25, 0.30, 0.40, 0.55, 0.75},
                                    {0.30, 0.35, 0.45, 0.65, 0.90}};
    if (group < 1 || group > 3 || !site) return -1.0;
    for (int i = 0; i < 5; i++)
        if (strcmp(site, sites[i]) == 0) return tg[group - 1][i];
    return -1.0;
}

isw_status isw_gb50011_init(isw_gb50011 *gb, const char *site, int group, double zeta, double pga_g,
                            isw_gb_tail tail, isw_err *err)
{
    double tg = isw_gb50011_tg_s(site, group);
    if (tg < 0.0)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "GB 50011: unknown site class '%s' or design group %d (site I0, I1, "
                           "II, III, IV; group 1, 2, 3)",
                           site ? site : "(null)", group);
    if (!(zeta > 0.0 && zeta < 1.0))
        return isw_err_set(err, ISW_ERR_RANGE, "GB 50011: damping ratio %g must be in (0, 1)",
                           zeta);
    if (!(pga_g > 0.0) || !isfinite(pga_g))
        return isw_err_set(err, ISW_ERR_RANGE, "GB 50011: PGA %g g must be > 0", pga_g);
    gb->pga_g = pga_g;
    gb->zeta = zeta;
    gb->tg_s = tg;
    gb->alpha_max = 2.25 * pga_g;
    /* GB 50011-2010 eqs. 5.1.5-1 to 5.1.5-3 */
    gb->gamma = 0.9 + (0.05 - zeta) / (0.3 + 6.0 * zeta);
    double eta1 = 0.02 + (0.05 - zeta) / (4.0 + 32.0 * zeta);
    gb->eta1 = eta1 < 0.0 ? 0.0 : eta1;
    double eta2 = 1.0 + (0.05 - zeta) / (0.08 + 1.6 * zeta);
    gb->eta2 = eta2 < 0.55 ? 0.55 : eta2;
    gb->tail = tail;
    return ISW_OK;
}

double isw_gb50011_sa_g(const isw_gb50011 *gb, double t)
{
    double am = gb->alpha_max, tg = gb->tg_s, e2 = gb->eta2;
    if (!(t >= 0.0)) return NAN;
    if (t > 6.0) {
        if (gb->tail == ISW_GB_TAIL_NONE) return NAN;
        if (gb->tail == ISW_GB_TAIL_SD) /* Sd(T) = Sd(6 s): Sa scales as T^-2 */
            return isw_gb50011_sa_g(gb, 6.0) * (6.0 / t) * (6.0 / t);
        if (gb->tail == ISW_GB_TAIL_CLAMP)
            t = 6.0;
        else if (t > 10.0)
            t = 10.0; /* the linear extension stops at 10 s; constant after */
    }
    double a;
    if (t < 0.1)
        a = (0.45 + (e2 - 0.45) * t / 0.1) * am;
    else if (t <= tg)
        a = e2 * am;
    else if (t <= 5.0 * tg)
        a = pow(tg / t, gb->gamma) * e2 * am;
    else
        a = (e2 * pow(0.2, gb->gamma) - gb->eta1 * (t - 5.0 * tg)) * am;
    return a > 0.0 ? a : 0.0;
}

/* ---- Targets --------------------------------------------------------------------------- */

void isw_target_free(isw_target *t)
{
    if (!t) return;
    isw_free(t->name);
    isw_free(t->period_s);
    isw_free(t->sa_g);
    isw_free(t);
}

isw_status isw_target_gb50011(const char *site, int group, double zeta, double pga_g,
                              isw_gb_tail tail, isw_target **out, isw_err *err)
{
    *out = NULL;
    isw_gb50011 gb;
    isw_status st = isw_gb50011_init(&gb, site, group, zeta, pga_g, tail, err);
    if (st != ISW_OK) return st;
    isw_target *t = isw_calloc(1, sizeof *t);
    char name[128];
    snprintf(name, sizeof name, "GB 50011-2010 site %s group %d zeta %g PGA %g g tail %s", site,
             group, zeta, pga_g, isw_gb_tail_name(tail));
    if (t) t->name = isw_strdup(name);
    if (!t || !t->name) {
        isw_target_free(t);
        return isw_err_set(err, ISW_ERR_NOMEM, "target: out of memory");
    }
    t->kind = ISW_TARGET_GB50011;
    t->gb = gb;
    *out = t;
    return ISW_OK;
}

/* Next line of text[pos..len): sets *line and *llen (without the newline); 0 at the end. */
static int next_line(const char *text, size_t len, size_t *pos, const char **line, size_t *llen)
{
    if (*pos >= len) return 0;
    const char *s = text + *pos;
    const char *nl = memchr(s, '\n', len - *pos);
    size_t n = nl ? (size_t)(nl - s) : len - *pos;
    *line = s;
    *llen = n;
    *pos += n + (nl ? 1 : 0);
    return 1;
}

isw_status isw_target_parse(const char *text, size_t len, const char *name, isw_target **out,
                            isw_err *err)
{
    *out = NULL;
    isw_status st = ISW_OK;
    isw_target *t = isw_calloc(1, sizeof *t);
    size_t cap = 0;
    if (!t || !(t->name = isw_strdup(name))) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", name);
        goto done;
    }
    t->kind = ISW_TARGET_TABLE;
    size_t pos = 0, lineno = 0, llen;
    const char *line;
    while (next_line(text, len, &pos, &line, &llen)) {
        char buf[256];
        lineno++;
        if (llen >= sizeof buf) {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: line too long", name, lineno);
            goto done;
        }
        memcpy(buf, line, llen);
        buf[llen] = '\0';
        char *hash = strchr(buf, '#');
        if (hash) *hash = '\0';
        for (char *c = buf; *c; c++)
            if (*c == ',' || *c == '\t' || *c == '\r') *c = ' ';
        char *p = buf;
        while (*p == ' ')
            p++;
        if (*p == '\0') continue;
        char *e1 = NULL, *e2 = NULL;
        errno = 0;
        double tp = strtod(p, &e1);
        double sa = e1 != p ? strtod(e1, &e2) : 0.0;
        if (e1 == p || e2 == e1 || errno == ERANGE) {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: expected two numbers 'T_s Sa_g'", name,
                             lineno);
            goto done;
        }
        while (*e2 == ' ')
            e2++;
        if (*e2 != '\0') {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: unexpected text '%s' after two numbers",
                             name, lineno, e2);
            goto done;
        }
        if (!(tp > 0.0) || !isfinite(tp) || !(sa > 0.0) || !isfinite(sa)) {
            st = isw_err_set(err, ISW_ERR_RANGE,
                             "%s:%zu: period %g s and Sa %g g must be > 0 (log-log "
                             "interpolation)",
                             name, lineno, tp, sa);
            goto done;
        }
        if (t->n > 0 && !(tp > t->period_s[t->n - 1])) {
            st = isw_err_set(err, ISW_ERR_RANGE,
                             "%s:%zu: period %g s is not greater than the previous %g s", name,
                             lineno, tp, t->period_s[t->n - 1]);
            goto done;
        }
        if (t->n == cap) {
            size_t nc = cap ? 2 * cap : 64;
            double *np = isw_realloc(t->period_s, nc * sizeof *np);
            if (np) t->period_s = np;
            double *ns = np ? isw_realloc(t->sa_g, nc * sizeof *ns) : NULL;
            if (ns) t->sa_g = ns;
            if (!np || !ns) {
                st = isw_err_set(err, ISW_ERR_NOMEM, "%s:%zu: out of memory", name, lineno);
                goto done;
            }
            cap = nc;
        }
        t->period_s[t->n] = tp;
        t->sa_g[t->n] = sa;
        t->n++;
    }
    if (t->n < 2) {
        st = isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: need at least two 'T_s Sa_g' lines, got %zu",
                         name, lineno, t->n);
        goto done;
    }
done:
    if (st == ISW_OK) {
        *out = t;
        t = NULL;
    }
    isw_target_free(t);
    return st;
}

isw_status isw_target_load(const char *path, isw_target **out, isw_err *err)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) return isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
    char *text = NULL;
    size_t len = 0, cap = 0;
    isw_status st = ISW_OK;
    for (;;) {
        if (len + 4096 > cap) {
            size_t nc = cap ? 2 * cap : 65536;
            if (nc > ((size_t)1 << 30)) {
                st = isw_err_set(err, ISW_ERR_RANGE, "%s: file too large for a target", path);
                break;
            }
            char *nt = isw_realloc(text, nc);
            if (!nt) {
                st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            text = nt;
            cap = nc;
        }
        size_t got = fread(text + len, 1, cap - len, fp);
        len += got;
        if (got == 0) {
            if (ferror(fp)) st = isw_err_set(err, ISW_ERR_IO, "%s: read error", path);
            break;
        }
    }
    fclose(fp);
    if (st == ISW_OK) st = isw_target_parse(text, len, path, out, err);
    isw_free(text);
    return st;
}

double isw_target_sa_g(const isw_target *t, double period_s)
{
    if (t->kind == ISW_TARGET_GB50011) return isw_gb50011_sa_g(&t->gb, period_s);
    if (!(period_s >= t->period_s[0] && period_s <= t->period_s[t->n - 1])) return NAN;
    size_t lo = 0, hi = t->n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (t->period_s[mid] <= period_s)
            lo = mid;
        else
            hi = mid;
    }
    if (period_s == t->period_s[lo]) return t->sa_g[lo];
    if (period_s == t->period_s[hi]) return t->sa_g[hi];
    double x = log(period_s / t->period_s[lo]) / log(t->period_s[hi] / t->period_s[lo]);
    return t->sa_g[lo] * exp(x * log(t->sa_g[hi] / t->sa_g[lo]));
}

/* ---- Scaling --------------------------------------------------------------------------- */

int isw_scale_method_parse(const char *name)
{
    if (strcmp(name, "logls") == 0) return ISW_SCALE_LOGLS;
    if (strcmp(name, "pga") == 0) return ISW_SCALE_PGA;
    if (strcmp(name, "sat1") == 0) return ISW_SCALE_SAT1;
    return -1;
}

isw_scale_opts isw_scale_opts_default(void)
{
    isw_scale_opts o = {.method = ISW_SCALE_LOGLS,
                        .band_lo_s = 0.1,
                        .band_hi_s = 6.0,
                        .nper = 100,
                        .log_grid = 1,
                        .t1_s = 1.0,
                        .target_pga_g = 1.0,
                        .psa = isw_psa_opts_default()};
    return o;
}

double isw_scale_logls(const double *psa_g, const double *target_g, size_t n)
{
    if (n == 0) return NAN;
    double s = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!(psa_g[i] > 0.0) || !(target_g[i] > 0.0)) return NAN;
        s += log(target_g[i] / psa_g[i]);
    }
    return exp(s / (double)n);
}

void isw_scale_result_free(isw_scale_result *r)
{
    if (!r) return;
    isw_free(r->period_s);
    isw_free(r->target_g);
    isw_free(r->psa_g);
    isw_free(r->factor);
    isw_free(r->pga_g);
    isw_free(r->scaled_pga_g);
    isw_free(r->mean_scaled_g);
    isw_free(r);
}

isw_status isw_scale_suite(const isw_record *const *recs, size_t nrec, const isw_target *tgt,
                           const isw_scale_opts *o, isw_scale_result **out, isw_err *err)
{
    *out = NULL;
    if (nrec == 0) return isw_err_set(err, ISW_ERR_RANGE, "scaling: no records");
    if (o->nper < 1 || o->nper > ISW_MAX_PERIODS || !(o->band_lo_s > 0.0) ||
        !(o->band_hi_s >= o->band_lo_s) || (o->nper > 1 && !(o->band_hi_s > o->band_lo_s)))
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: bad band %g-%g s with %zu periods",
                           o->band_lo_s, o->band_hi_s, o->nper);
    if (nrec > ((size_t)1 << 24) / o->nper)
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: %zu records x %zu periods is too many",
                           nrec, o->nper);
    isw_status st = ISW_OK;
    size_t np = o->nper;
    isw_scale_result *r = isw_calloc(1, sizeof *r);
    if (r) {
        r->period_s = isw_alloc(np * sizeof(double));
        r->target_g = isw_alloc(np * sizeof(double));
        r->psa_g = isw_alloc(nrec * np * sizeof(double));
        r->factor = isw_alloc(nrec * sizeof(double));
        r->pga_g = isw_alloc(nrec * sizeof(double));
        r->scaled_pga_g = isw_alloc(nrec * sizeof(double));
        r->mean_scaled_g = isw_calloc(np, sizeof(double));
    }
    if (!r || !r->period_s || !r->target_g || !r->psa_g || !r->factor || !r->pga_g ||
        !r->scaled_pga_g || !r->mean_scaled_g) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "scaling: out of memory");
        goto done;
    }
    r->nrec = nrec;
    r->nper = np;
    isw_periods_fill(o->band_lo_s, o->band_hi_s, np, o->log_grid, r->period_s);
    for (size_t j = 0; j < np; j++) {
        r->target_g[j] = isw_target_sa_g(tgt, r->period_s[j]);
        if (!(r->target_g[j] > 0.0)) {
            st = isw_err_set(err, ISW_ERR_RANGE,
                             "scaling: target %s is undefined or zero at T = %g s", tgt->name,
                             r->period_s[j]);
            goto done;
        }
    }
    double sa_t1_target = NAN;
    if (o->method == ISW_SCALE_SAT1) {
        sa_t1_target = isw_target_sa_g(tgt, o->t1_s);
        if (!(o->t1_s > 0.0) || !(sa_t1_target > 0.0)) {
            st = isw_err_set(err, ISW_ERR_RANGE,
                             "scaling: target %s is undefined or zero at T1 = %g s", tgt->name,
                             o->t1_s);
            goto done;
        }
    }
    if (o->method == ISW_SCALE_PGA && !(o->target_pga_g > 0.0)) {
        st = isw_err_set(err, ISW_ERR_RANGE, "scaling: target PGA %g g must be > 0",
                         o->target_pga_g);
        goto done;
    }
    for (size_t i = 0; i < nrec; i++) {
        const isw_record *rec = recs[i];
        double *row = r->psa_g + i * np;
        st = isw_psa_record(rec, r->period_s, np, &o->psa, row, err);
        if (st != ISW_OK) goto done;
        r->pga_g[i] = isw_record_pga_g(rec);
        double f = NAN;
        if (o->method == ISW_SCALE_LOGLS) {
            f = isw_scale_logls(row, r->target_g, np);
        } else if (o->method == ISW_SCALE_PGA) {
            f = r->pga_g[i] > 0.0 ? o->target_pga_g / r->pga_g[i] : NAN;
        } else {
            double p1;
            st = isw_psa_record(rec, &o->t1_s, 1, &o->psa, &p1, err);
            if (st != ISW_OK) goto done;
            f = p1 > 0.0 ? sa_t1_target / p1 : NAN;
        }
        if (!(f > 0.0) || !isfinite(f)) {
            st = isw_err_set(err, ISW_ERR_RANGE,
                             "scaling: %s has zero response in the band (a silent record?)",
                             rec->name);
            goto done;
        }
        r->factor[i] = f;
        r->scaled_pga_g[i] = f * r->pga_g[i];
        for (size_t j = 0; j < np; j++)
            r->mean_scaled_g[j] += f * row[j];
    }
    double sum = 0.0;
    r->misfit_max_pct = -1.0;
    for (size_t j = 0; j < np; j++) {
        r->mean_scaled_g[j] /= (double)nrec;
        double dev = 100.0 * fabs(r->mean_scaled_g[j] / r->target_g[j] - 1.0);
        sum += dev;
        if (dev > r->misfit_max_pct) {
            r->misfit_max_pct = dev;
            r->worst_period_s = r->period_s[j];
        }
    }
    r->misfit_mean_pct = sum / (double)np;
done:
    if (st == ISW_OK) {
        *out = r;
        r = NULL;
    }
    isw_scale_result_free(r);
    return st;
}
