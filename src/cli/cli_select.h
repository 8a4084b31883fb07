/* cli_select.h - choosing cases of a cube by index or by parameter values (--case, --where)
 * and naming measures and damage states on the command line; shared by fragility, optimize
 * and report. The --where syntax is that of `isosweep show`. */
#ifndef ISOSWEEP_CLI_SELECT_H
#define ISOSWEEP_CLI_SELECT_H

#include <stddef.h>

#include "isosweep/model.h"

typedef struct isw_where {
    char key[16];
    double value;
    char text[64]; /* the value as written (grid names) */
} isw_where;

#define ISW_WHERE_MAX 16

/* Parse "K=100,C=0,law=const" (keys: isw_where_keys). On error prints
 * "isosweep: CMD: --where: ..." and returns -1. */
int isw_where_parse(const char *cmd, const char *spec, isw_where *w, int *n);

/* The --where keys into buf[len] ("mass C K ... law grid": the case parameters of schema.h,
 * then law and grid); with laws, law's values follow it ("law (const|variable|0|1)"); buf. */
char *isw_where_keys(int laws, char *buf, size_t len);

/* 1 when case parameters p (grid name, may be NULL) satisfy every condition. */
int isw_where_match(const isw_iso *p, const char *grid, const isw_where *w, int n);

/* The value of a case parameter by its /cases name; NaN for unknown names. */
double isw_case_param(const isw_iso *p, const char *key);

/* isw_measure_parse (a measure's key or name -> its index) is in schema.h. */

#endif
