/* schema.c - the name tables and parsers of schema.h, built from its lists. */
#include "isosweep/schema.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

#include <math.h>
#include <stddef.h>

#include "isosweep/kernel.h"
#include "isosweep/model.h"

typedef struct measure_row {
    const char *key, *name, *unit;
    size_t off; /* of its isw_result field */
    int abs;
    double floor, tol[2];
    double ds[ISW_NDS];
} measure_row;

static const measure_row measures[ISW_NMEASURES] = {
#define ISW_X_(id, key, name, unit, field, abs, floor, tol, tol_ind, ...)                          \
    {key, name, unit, offsetof(isw_result, field), abs, floor, {tol, tol_ind}, {__VA_ARGS__}},
    ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
};

/* Every row names an existing isw_result field and gives exactly ISW_NDS thresholds. */
#define ISW_X_(id, key, name, unit, field, abs, floor, tol, tol_ind, ...)                          \
    _Static_assert(sizeof(((isw_result *)0)->field) == sizeof(double), key " field");              \
    _Static_assert(sizeof((double[]){__VA_ARGS__}) == ISW_NDS * sizeof(double),                    \
                   key " needs ISW_NDS thresholds");
ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_

/* The cube stores these values (/cases/law, the measure axis): rows are appended, never
 * reordered. */
_Static_assert(ISW_LAW_CONST == 0 && ISW_LAW_VAR == 1, "friction law values changed");
_Static_assert(ISW_MEASURE_ACC == 0 && ISW_MEASURE_DISP == 1 && ISW_MEASURE_RESID == 2,
               "measure axis order changed");

typedef struct iso_row {
    const char *key, *unit, *desc;
    size_t off;
    int positive;
} iso_row;

static const iso_row iso_params[ISW_NISO_PARAMS] = {
#define ISW_X_(key, field, unit, desc, pos) {key, unit, desc, offsetof(isw_iso, field), pos},
    ISW_ISO_PARAM_LIST(ISW_X_)
#undef ISW_X_
};

#define ISW_X_(key, field, ...)                                                                    \
    _Static_assert(sizeof(((isw_iso *)0)->field) == sizeof(double), key " is a double");
ISW_ISO_PARAM_LIST(ISW_X_)
#undef ISW_X_

typedef struct law_row {
    const char *key, *alias, *name;
    int param; /* index into iso_params */
    int mu0;
} law_row;

static const law_row laws[ISW_NLAWS] = {
#define ISW_X_(id, key, alias, name, field, mu0) {key, alias, name, ISW_ISO_##field, mu0},
    ISW_LAW_LIST(ISW_X_)
#undef ISW_X_
};

static const char *const ds_names[ISW_NDS] = {"DS1", "DS2", "DS3", "DS4"};

const char *isw_measure_key(int m)
{
    return m >= 0 && m < ISW_NMEASURES ? measures[m].key : NULL;
}

const char *isw_measure_name(int m)
{
    return m >= 0 && m < ISW_NMEASURES ? measures[m].name : NULL;
}

const char *isw_measure_unit(int m)
{
    return m >= 0 && m < ISW_NMEASURES ? measures[m].unit : NULL;
}

int isw_measure_abs(int m)
{
    return m >= 0 && m < ISW_NMEASURES && measures[m].abs;
}

double isw_measure_value(const isw_result *r, int m)
{
    return *(const double *)((const char *)r + measures[m].off);
}

double *isw_measure_ptr(isw_result *r, int m)
{
    return (double *)((char *)r + measures[m].off);
}

double isw_measure_acc_floor(int m)
{
    return m >= 0 && m < ISW_NMEASURES ? measures[m].floor : 0.0;
}

double isw_measure_acc_tol(int m, int independent)
{
    return m >= 0 && m < ISW_NMEASURES ? measures[m].tol[independent != 0] : 0.0;
}

static int word_is(const char *s, size_t n, const char *w)
{
    return w && strlen(w) == n && strncasecmp(s, w, n) == 0;
}

int isw_measure_parse_n(const char *s, size_t n)
{
    size_t len = n ? n : strlen(s);
    for (int m = 0; m < ISW_NMEASURES; m++)
        if (word_is(s, len, measures[m].key) || word_is(s, len, measures[m].name)) return m;
    return -1;
}

int isw_measure_parse(const char *s)
{
    return isw_measure_parse_n(s, 0);
}

/* The keys key(0..count) joined by sep into buf[len]. */
static char *join_keys(const char *(*key)(int), int count, const char *sep, char *buf, size_t len)
{
    size_t n = 0;
    if (len) buf[0] = '\0';
    for (int i = 0; i < count && n < len; i++) {
        int w = snprintf(buf + n, len - n, "%s%s", i ? sep : "", key(i));
        if (w < 0) break;
        n += (size_t)w;
    }
    return buf;
}

char *isw_measure_keys(const char *sep, char *buf, size_t len)
{
    return join_keys(isw_measure_key, ISW_NMEASURES, sep, buf, len);
}

void isw_measure_default_ds(double ds[ISW_NMEASURES][ISW_NDS])
{
    for (int m = 0; m < ISW_NMEASURES; m++)
        memcpy(ds[m], measures[m].ds, sizeof measures[m].ds);
}

const char *isw_ds_name(int k)
{
    return k >= 0 && k < ISW_NDS ? ds_names[k] : NULL;
}

const char *isw_law_key(int l)
{
    return l >= 0 && l < ISW_NLAWS ? laws[l].key : NULL;
}

const char *isw_law_name(int l)
{
    return l >= 0 && l < ISW_NLAWS ? laws[l].name : NULL;
}

const char *isw_law_param(int l)
{
    return l >= 0 && l < ISW_NLAWS ? iso_params[laws[l].param].key : NULL;
}

int isw_law_parse(const char *s)
{
    size_t len = strlen(s);
    for (int l = 0; l < ISW_NLAWS; l++)
        if (word_is(s, len, laws[l].key) || word_is(s, len, laws[l].alias)) return l;
    return -1;
}

char *isw_law_keys(const char *sep, char *buf, size_t len)
{
    return join_keys(isw_law_key, ISW_NLAWS, sep, buf, len);
}

int isw_law_uses_mu0(int l)
{
    return l >= 0 && l < ISW_NLAWS && laws[l].mu0;
}

int isw_law_param_index(int l)
{
    return l >= 0 && l < ISW_NLAWS ? laws[l].param : -1;
}

int isw_law_uses(int l, int i)
{
    if (l < 0 || l >= ISW_NLAWS || i < 0) return 0;
    return i == laws[l].param || (i == ISW_ISO_mu0 && laws[l].mu0);
}

int isw_law_owns(int i)
{
    for (int l = 0; l < ISW_NLAWS; l++)
        if (i >= 0 && i == laws[l].param) return 1;
    return 0;
}

double isw_law_param_value(const isw_iso *p)
{
#define ISW_X_(id, key, alias, name, field, ...)                                                   \
    if (p->law == ISW_LAW_##id) return p->field;
    ISW_LAW_LIST(ISW_X_)
#undef ISW_X_
    return NAN;
}

const char *isw_iso_param_key(int i)
{
    return i >= 0 && i < ISW_NISO_PARAMS ? iso_params[i].key : NULL;
}

const char *isw_iso_param_unit(int i)
{
    return i >= 0 && i < ISW_NISO_PARAMS ? iso_params[i].unit : NULL;
}

const char *isw_iso_param_desc(int i)
{
    return i >= 0 && i < ISW_NISO_PARAMS ? iso_params[i].desc : NULL;
}

int isw_iso_param_positive(int i)
{
    return i >= 0 && i < ISW_NISO_PARAMS && iso_params[i].positive;
}

double isw_iso_param_get(const isw_iso *p, int i)
{
    return *(const double *)((const char *)p + iso_params[i].off);
}

double *isw_iso_param_ptr(isw_iso *p, int i)
{
    return (double *)((char *)p + iso_params[i].off);
}

int isw_iso_param_find(const char *key)
{
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        if (strcmp(key, iso_params[i].key) == 0) return i;
    return -1;
}
