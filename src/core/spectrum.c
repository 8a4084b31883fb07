/* spectrum.c - pseudo-spectral acceleration by the Nigam-Jennings recurrence (exact for
 * piecewise-linear excitation) and period grids (spectrum.h); the targets are in target.c, the
 * scaling in scale.c. */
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
