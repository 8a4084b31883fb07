/* schema.h - the program's vocabulary: every domain list (response measures and damage states,
 * friction laws) written once, as an X-macro table that everything else iterates over. Adding
 * a row here adds the entry to the job format, the cube, the tally and the CLI's names; the
 * kernel still has to compute a new measure or law.
 *
 * Each list is a macro taking a macro X, called once per row. The enums, the name tables and
 * the parsers below are built from the lists, never written out again. */
#ifndef ISOSWEEP_SCHEMA_H
#define ISOSWEEP_SCHEMA_H

#include <stddef.h>

/* Response measures, in the order of the cube's measure axis and of ds[measure][DS]:
 * X(ID, key, name, unit, isw_result field, compared as |x|, accuracy floor, accuracy
 * tolerances (finer run, independent reference), Table 2 thresholds DS1..DS4).
 * key is the word of the job's [damage_states] and of the CLI; name the cube's label; a
 * response exceeds a damage state when it (or its |x|) is strictly greater. A measure compared
 * as |x| is signed (reported by its name); the others are peaks (reported as "peak_KEY").
 * `isosweep accuracy` (accuracy.h) compares a measure with floor > 0 relatively, as
 * |new - ref| / max(|ref|, floor), against accuracy.h's tolerance for peaks (the tolerance
 * columns are 0); with floor 0 absolutely, in the unit, against the row's tolerances. */
#define ISW_MEASURE_LIST(X)                                                                        \
    X(ACC, "acc", "acceleration", "m/s^2", peak_acc_mps2, 0, 0.01, 0, 0, 0.25, 0.50, 0.75, 1.00)   \
    X(DISP, "disp", "displacement", "m", peak_disp_m, 0, 0.001, 0, 0, 0.20, 0.40, 0.80, 1.60)      \
    X(RESID, "resid", "residual", "m", residual_m, 1, 0, 0.001, 0.002, 0.02, 0.04, 0.08, 0.16)

enum {
#define ISW_X_(id, ...) ISW_MEASURE_##id,
    ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
        ISW_NMEASURES
};

/* Damage states per measure (DS1..DS4): the thresholds of ISW_MEASURE_LIST's rows. */
#define ISW_NDS 4

/* Case parameters, in the order of the cube's /cases datasets: X(key, isw_iso field, unit,
 * description, 1 when it must be > 0 (else >= 0)). key is the job's [grid] key, the /cases
 * dataset, the CLI option and the --where key. */
#define ISW_ISO_PARAM_LIST(X)                                                                      \
    X("mass", mass_t, "t", "mass m", 1)                                                            \
    X("C", c_kns_m, "kN s/m", "viscous damping constant C", 0)                                     \
    X("K", k_kn_m, "kN/m", "spring constant K", 0)                                                 \
    X("h1", h1_m, "m", "initial (vertical) spring length h1", 1)                                   \
    X("h0", h0_m, "m", "unstressed spring length h0", 0)                                           \
    X("mu0", mu0, "1", "central friction coefficient mu0 (eq. 6)", 0)                              \
    X("r", r_per_m, "1/m", "friction increment r (eq. 6)", 0)                                      \
    X("vd", vd_per_m, "1/m", "Vd of the variable law (eq. 9)", 0)

enum {
#define ISW_X_(key, field, ...) ISW_ISO_##field,
    ISW_ISO_PARAM_LIST(ISW_X_)
#undef ISW_X_
        ISW_NISO_PARAMS
};

struct isw_iso;
/* Parameter i's key, unit, description, 1 when it must be > 0; NULL/0 outside the list. */
const char *isw_iso_param_key(int i);
const char *isw_iso_param_unit(int i);
const char *isw_iso_param_desc(int i);
int isw_iso_param_positive(int i);
/* The parameter of case p, by index; a pointer into p for writing. */
double isw_iso_param_get(const struct isw_iso *p, int i);
double *isw_iso_param_ptr(struct isw_iso *p, int i);
/* Exact key -> index; -1 when key names no parameter. */
int isw_iso_param_find(const char *key);

/* Friction laws: X(ID, key, alias, name, its parameter's isw_iso field (a row of
 * ISW_ISO_PARAM_LIST, whose key is the law's job key), whether mu0 enters the law). The value of
 * ISW_LAW_<ID> is the row's position (the cube's /cases/law). */
#define ISW_LAW_LIST(X)                                                                            \
    X(CONST, "const", "constant", "constant increment, eq. 6", r_per_m, 1)                         \
    X(VAR, "variable", "var", "variable increment, eqs. 8-9", vd_per_m, 0)

typedef enum isw_law {
#define ISW_X_(id, ...) ISW_LAW_##id,
    ISW_LAW_LIST(ISW_X_)
#undef ISW_X_
        ISW_NLAWS
} isw_law;

/* Measure m's key ("acc"), name ("acceleration"), unit ("m/s^2"); NULL outside the axis. */
const char *isw_measure_key(int m);
const char *isw_measure_name(int m);
const char *isw_measure_unit(int m);
/* 1 when measure m is compared as |x| (the residual is signed). */
int isw_measure_abs(int m);
/* Measure m of result r (its isw_result field); a pointer into r for writing. m in the axis. */
struct isw_result;
double isw_measure_value(const struct isw_result *r, int m);
double *isw_measure_ptr(struct isw_result *r, int m);
/* Measure m's accuracy floor (> 0: compared relatively, as a peak; 0: absolutely) and, for an
 * absolute comparison, its tolerance in the unit against a finer-step run (independent 0) or
 * an independent reference (1); 0 for a relative one and outside the axis. */
double isw_measure_acc_floor(int m);
double isw_measure_acc_tol(int m, int independent);
/* Key or name, case-insensitive, of the first n characters of s (n = 0: all of s) -> the
 * measure; -1 when s names none. */
int isw_measure_parse_n(const char *s, size_t n);
int isw_measure_parse(const char *s);
/* The measures' keys joined by sep ("acc, disp, resid") into buf[len], for messages; buf. */
char *isw_measure_keys(const char *sep, char *buf, size_t len);
/* The Table 2 thresholds of every measure: ds[m][k] (units of isw_measure_unit(m)). */
void isw_measure_default_ds(double ds[ISW_NMEASURES][ISW_NDS]);
/* "DS1".."DS4"; NULL outside. */
const char *isw_ds_name(int k);

/* Law l's key ("const"), its description, its parameter's job key ("r"); NULL outside. */
const char *isw_law_key(int l);
const char *isw_law_name(int l);
const char *isw_law_param(int l);
/* 1 when mu0 enters law l (it cancels out of the variable law). */
int isw_law_uses_mu0(int l);
/* Law l's own parameter as an index of ISW_ISO_PARAM_LIST; -1 outside. */
int isw_law_param_index(int l);
/* Law l's parameter list as a predicate: 1 when case parameter i enters law l (mu0 when
 * isw_law_uses_mu0(l), and the law's own parameter). */
int isw_law_uses(int l, int i);
/* 1 when case parameter i is the own parameter of some law (r, vd): a case of a law that does
 * not use it must not be given it. mu0 is not one (a law may ignore it, see job-format). */
int isw_law_owns(int i);
/* The laws' keys joined by sep ("const|variable") into buf[len], for messages; buf. */
char *isw_law_keys(const char *sep, char *buf, size_t len);
/* The value of case p's law parameter (r or Vd, 1/m); NaN for an unknown law. */
double isw_law_param_value(const struct isw_iso *p);
/* Key or alias, case-insensitive -> the law; -1 when s names none. */
int isw_law_parse(const char *s);

#endif
