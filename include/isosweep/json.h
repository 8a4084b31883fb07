/* json.h - the one JSON string writer of the program's JSON output (bench history, the
 * commands' --json). */
#ifndef ISOSWEEP_JSON_H
#define ISOSWEEP_JSON_H

#include <stdio.h>

/* s as a JSON string literal on fp: quoted, '"' and '\' escaped, control characters as \u00XX;
 * other bytes (UTF-8 included) as they are. */
void isw_json_string(FILE *fp, const char *s);

#endif
