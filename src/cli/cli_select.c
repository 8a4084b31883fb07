/* cli_select.c - --case/--where case selection and measure names for the cube commands. */
#include "cli_select.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"

double isw_case_param(const isw_iso *p, const char *key)
{
    int i = isw_iso_param_find(key);
    if (i >= 0) return isw_iso_param_get(p, i);
    if (!strcmp(key, "law")) return (double)p->law;
    return NAN;
}

char *isw_where_keys(int laws, char *buf, size_t len)
{
    size_t k = 0;
    char names[128] = "";
    if (laws) isw_law_keys("|", names, sizeof names);
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        k += (size_t)snprintf(buf + k, k < len ? len - k : 0, "%s ", isw_iso_param_key(i));
    if (laws)
        snprintf(buf + (k < len ? k : len), k < len ? len - k : 0, "law (%s|0-%d) grid", names,
                 ISW_NLAWS - 1);
    else
        snprintf(buf + (k < len ? k : len), k < len ? len - k : 0, "law grid");
    return buf;
}

int isw_where_parse(const char *cmd, const char *spec, isw_where *w, int *n)
{
    *n = 0;
    char buf[512];
    if (strlen(spec) >= sizeof buf) {
        isw_cli_error(cmd, "--where: list too long");
        return -1;
    }
    strcpy(buf, spec);
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        while (*tok == ' ')
            tok++;
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok || !eq[1]) {
            isw_cli_error(cmd, "--where: '%s' is not KEY=VALUE", tok);
            return -1;
        }
        *eq = '\0';
        if (*n >= ISW_WHERE_MAX) {
            isw_cli_error(cmd, "--where: more than %d conditions", ISW_WHERE_MAX);
            return -1;
        }
        isw_where *c = &w[(*n)++];
        snprintf(c->key, sizeof c->key, "%s", tok);
        snprintf(c->text, sizeof c->text, "%s", eq + 1);
        if (!strcmp(tok, "grid")) continue;
        if (!strcmp(tok, "law")) {
            const char *v = eq + 1;
            int law = isw_law_parse(v);
            if (law < 0 && v[0] >= '0' && v[0] < '0' + ISW_NLAWS && !v[1]) law = v[0] - '0';
            if (law >= 0)
                c->value = law;
            else {
                char laws[128];
                isw_cli_error(cmd, "--where: law '%s' is not one of %s (or 0-%d)", v,
                              isw_law_keys("|", laws, sizeof laws), ISW_NLAWS - 1);
                return -1;
            }
            continue;
        }
        isw_iso probe = {0};
        if (isnan(isw_case_param(&probe, tok))) {
            char keys[256];
            isw_cli_error(cmd, "--where: unknown key '%s' (%s)", tok,
                          isw_where_keys(0, keys, sizeof keys));
            return -1;
        }
        char *end = NULL;
        c->value = strtod(eq + 1, &end);
        if (end == eq + 1 || *end) {
            isw_cli_error(cmd, "--where: %s='%s' is not a number", tok, eq + 1);
            return -1;
        }
    }
    if (*n == 0) {
        isw_cli_error(cmd, "--where: empty list");
        return -1;
    }
    return 0;
}

int isw_where_match(const isw_iso *p, const char *grid, const isw_where *w, int n)
{
    for (int i = 0; i < n; i++) {
        if (!strcmp(w[i].key, "grid")) {
            if (!grid || strcmp(grid, w[i].text) != 0) return 0;
            continue;
        }
        double v = isw_case_param(p, w[i].key);
        double tol = 1e-9 * fmax(1.0, fabs(w[i].value));
        if (!(fabs(v - w[i].value) <= tol)) return 0;
    }
    return 1;
}
