/* target.h - target spectra: the GB 50011-2010 seismic influence coefficient curve and a
 * user's table of Sa(T) (MODEL.md "Intensity levels and records").
 *
 * Units: periods in s, accelerations in g, damping as a ratio of critical. Every function here
 * is pure and thread-safe; arrays passed in are borrowed. */
#ifndef ISOSWEEP_TARGET_H
#define ISOSWEEP_TARGET_H

#include <stddef.h>

#include "isosweep/status.h"

/* What GB 50011's curve does beyond its 6 s end (the code defines it to 6 s only). The
 * default is ISW_GB_TAIL_SD: constant spectral displacement, Sa(T) = Sa(6 s) (6/T)^2, the form
 * of ASCE 7's T_L and Eurocode 8's T_D branches, started at the code's own end. The values are
 * fixed (they appear in job hashes); ISW_GB_TAIL_DEFAULT names the default. */
typedef enum isw_gb_tail {
    ISW_GB_TAIL_LINEAR = 0, /* continue the last linear branch to 10 s, constant after */
    ISW_GB_TAIL_CLAMP = 1,  /* the 6 s value for every T > 6 s */
    ISW_GB_TAIL_NONE = 2,   /* undefined (NaN) beyond 6 s */
    ISW_GB_TAIL_SD = 3      /* constant spectral displacement: Sa(6 s) (6/T)^2 */
} isw_gb_tail;

#define ISW_GB_TAIL_DEFAULT ISW_GB_TAIL_SD

/* Parse "constant_sd", "linear", "clamp", "none"; -1 when unknown. */
int isw_gb_tail_parse(const char *name);

/* The name isw_gb_tail_parse accepts for a tail ("?" for a value outside the enum). */
const char *isw_gb_tail_name(isw_gb_tail tail);

/* The GB 50011-2010 seismic influence coefficient curve (its Figure 5.1.5). */
typedef struct isw_gb50011 {
    double pga_g;     /* design PGA; alpha_max = 2.25 pga_g */
    double zeta;      /* damping ratio */
    double tg_s;      /* characteristic period (Table 5.1.4-2) */
    double alpha_max; /* 2.25 pga_g */
    double gamma;     /* decay exponent, 0.9 + (0.05-zeta)/(0.3+6 zeta) */
    double eta1;      /* slope of the linear branch, 0.02 + (0.05-zeta)/(4+32 zeta), >= 0 */
    double eta2;      /* damping adjustment, 1 + (0.05-zeta)/(0.08+1.6 zeta), >= 0.55 */
    isw_gb_tail tail;
} isw_gb50011;

/* Tg (s) for site class "I0", "I1", "II", "III", "IV" and design group 1..3; <0 if unknown. */
double isw_gb50011_tg_s(const char *site, int group);

/* Set up the curve. Errors: ISW_ERR_RANGE (unknown site or group, zeta outside (0, 1),
 * pga_g <= 0) with a message naming the bad value. */
isw_status isw_gb50011_init(isw_gb50011 *gb, const char *site, int group, double zeta, double pga_g,
                            isw_gb_tail tail, isw_err *err);

/* Sa(T) in g = alpha(T) (alpha is Sa/g). T < 0 or NaN gives NaN; never negative. */
double isw_gb50011_sa_g(const isw_gb50011 *gb, double period_s);

typedef enum isw_target_kind { ISW_TARGET_GB50011 = 0, ISW_TARGET_TABLE } isw_target_kind;

typedef struct isw_target {
    isw_target_kind kind;
    char *name;       /* e.g. "gb50011 III/1 zeta=0.05 pga=1g" or the file path; owned */
    isw_gb50011 gb;   /* kind GB50011 */
    size_t n;         /* kind TABLE: n >= 2 points, periods strictly increasing, > 0 */
    double *period_s; /* owned */
    double *sa_g;     /* owned, > 0 */
} isw_target;

/* A GB 50011 target (see isw_gb50011_init for the errors). *out NULL on error. */
isw_status isw_target_gb50011(const char *site, int group, double zeta, double pga_g,
                              isw_gb_tail tail, isw_target **out, isw_err *err);

/* A user's target from a text file of two columns "T_s Sa_g" (whitespace or comma separated;
 * '#' comments and blank lines skipped), periods > 0 strictly increasing, Sa > 0, at least
 * two points. Interpolated log-log in between; NaN outside [first, last] period.
 * Errors: ISW_ERR_IO, ISW_ERR_PARSE / ISW_ERR_RANGE as "path:line: what", ISW_ERR_NOMEM. */
isw_status isw_target_load(const char *path, isw_target **out, isw_err *err);

/* The same from memory; name stands for the path in messages. */
isw_status isw_target_parse(const char *text, size_t len, const char *name, isw_target **out,
                            isw_err *err);

/* Sa (g) of the target at period_s; NaN where the target is undefined. */
double isw_target_sa_g(const isw_target *t, double period_s);

void isw_target_free(isw_target *t); /* NULL-safe */

#endif
