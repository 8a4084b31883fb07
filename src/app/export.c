/* export.c - see export.h. One function per table; rank_cases is the only call into the
 * optimiser. */
#include "isosweep/export.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "isosweep/cube.h"
#include "isosweep/cube_fields.h"
#include "isosweep/optim.h"
#include "isosweep/schema.h"

static const char *const table_name[ISW_EXPORT_NTABLES] = {"counts", "peaks", "fits", "ranking"};

const char *isw_export_name(int what)
{
    return what >= 0 && what < ISW_EXPORT_NTABLES ? table_name[what] : NULL;
}

int isw_export_parse(const char *s)
{
    for (int i = 0; i < ISW_EXPORT_NTABLES; i++)
        if (s && strcmp(s, table_name[i]) == 0) return i;
    return -1;
}

/* ---- CSV fields ---- */

/* The shortest text that reads back to v (integers without an exponent); NaN is an empty
 * field. */
static void num(FILE *fp, double v)
{
    if (isnan(v)) return;
    if (v == floor(v) && fabs(v) < 1e15) {
        fprintf(fp, "%.0f", v == 0 ? 0.0 : v);
        return;
    }
    char buf[40];
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) break;
    }
    fputs(buf, fp);
}

/* Text, quoted (RFC 4180) when it holds a comma, a quote or a line break. */
static void text(FILE *fp, const char *s)
{
    s = s ? s : "";
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"') fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

/* A column name: NAME_UNIT with the unit made an identifier ("kN s/m" -> kN_s_m, "1/m" ->
 * per_m, "m/s^2" -> m_s2); NAME alone for "1" or no unit. */
static void colname(FILE *fp, const char *name, const char *unit)
{
    fputs(name, fp);
    if (!unit || !*unit || strcmp(unit, "1") == 0) return;
    fputc('_', fp);
    if (strncmp(unit, "1/", 2) == 0) {
        fputs("per_", fp);
        unit += 2;
    }
    for (; *unit; unit++)
        if (*unit == ' ' || *unit == '/')
            fputc('_', fp);
        else if (*unit != '^')
            fputc(*unit, fp);
}

/* The case's columns: case, every parameter, law, grid. */
static void case_head(FILE *fp)
{
    fputs("case", fp);
    for (int p = 0; p < ISW_NISO_PARAMS; p++) {
        fputc(',', fp);
        colname(fp, isw_iso_param_key(p), isw_iso_param_unit(p));
    }
    fputs(",law,grid", fp);
}

static void case_cols(FILE *fp, const isw_cube *cu, size_t c)
{
    fprintf(fp, "%zu", c);
    for (int p = 0; p < ISW_NISO_PARAMS; p++) {
        fputc(',', fp);
        num(fp, isw_iso_param_get(&cu->cases[c], p));
    }
    fputc(',', fp);
    text(fp, isw_law_key(cu->cases[c].law));
    fputc(',', fp);
    text(fp, cu->case_grid ? cu->case_grid[c] : "");
}

/* ---- the tables: each writes its header and rows, returns the row count or -1 ---- */

static long t_counts(FILE *fp, const char *path, const isw_cube *cu, isw_err *err)
{
    (void)path;
    (void)err;
    case_head(fp);
    fputs(",pga_g,measure,damage_state,threshold,threshold_unit,count,nrecords,p_exceed,failed,"
          "unsettled\n",
          fp);
    long rows = 0;
    for (size_t c = 0; c < cu->ncases; c++)
        for (size_t l = 0; l < cu->nlevels; l++)
            for (int m = 0; m < ISW_NMEASURES; m++)
                for (int k = 0; k < ISW_NDS; k++, rows++) {
                    uint32_t n = cu->counts[isw_counts_index(cu->nlevels, c, l, m, k)];
                    case_cols(fp, cu, c);
                    fputc(',', fp);
                    num(fp, cu->levels_g[l]);
                    fprintf(fp, ",%s,%s,", isw_measure_name(m), isw_ds_name(k));
                    num(fp, cu->ds[m][k]);
                    fprintf(fp, ",%s,%u,%zu,", isw_measure_unit(m), n, cu->nrecords);
                    num(fp, cu->nrecords ? (double)n / (double)cu->nrecords : NAN);
                    fprintf(fp, ",%u,%u\n", cu->failed[c * cu->nlevels + l],
                            cu->unsettled[c * cu->nlevels + l]);
                }
    return rows;
}

static long t_peaks(FILE *fp, const char *path, const isw_cube *cu, isw_err *err)
{
    size_t per = cu->nrecords * cu->nlevels * ISW_NMEASURES;
    double *pk = isw_alloc((per ? per : 1) * sizeof *pk);
    if (!pk) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path), -1;
    case_head(fp);
    fputs(",record,record_name,pga_g", fp);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        fputc(',', fp);
        colname(fp, isw_measure_key(m), isw_measure_unit(m));
    }
    fputc('\n', fp);
    long rows = 0;
    for (size_t c = 0; c < cu->ncases; c++) {
        if (isw_cube_read_peaks(path, cu, c, pk, err) != ISW_OK) {
            isw_free(pk);
            return -1;
        }
        for (size_t r = 0; r < cu->nrecords; r++)
            for (size_t l = 0; l < cu->nlevels; l++, rows++) {
                case_cols(fp, cu, c);
                fprintf(fp, ",%zu,", r);
                text(fp, cu->record_name[r]);
                fputc(',', fp);
                num(fp, cu->levels_g[l]);
                for (int m = 0; m < ISW_NMEASURES; m++) {
                    fputc(',', fp);
                    num(fp, pk[(r * cu->nlevels + l) * ISW_NMEASURES + (size_t)m]);
                }
                fputc('\n', fp);
            }
    }
    isw_free(pk);
    return rows;
}

/* A field's unit for its column name: "g" when it is the levels' unit (the job's g). */
static const char *field_unit(const isw_cube *cu, const char *units)
{
    char g[64];
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(g, sizeof g, "%.*g", prec, cu->g_mps2);
        if (strtod(g, NULL) == cu->g_mps2) break;
    }
    strncat(g, " m/s^2", sizeof g - strlen(g) - 1);
    return units && strcmp(units, g) == 0 ? "g" : units;
}

static void flag_text(FILE *fp, const isw_cube_field *f, double v)
{
    int first = 1;
    for (size_t i = 0; i < f->nflags; i++)
        if (((uint32_t)v & f->flag_mask[i]) != 0) {
            fprintf(fp, "%s%s", first ? "" : " ", f->flag_meaning[i]);
            first = 0;
        }
}

static long t_fits(FILE *fp, const char *path, const isw_cube *cu, isw_err *err)
{
    isw_cube_field *f = NULL;
    size_t nf = 0;
    int present = 0;
    if (isw_cube_fields_read(path, "fragility", cu->ncases, ISW_NMEASURES * ISW_NDS, &f, &nf,
                             &present, err) != ISW_OK)
        return -1;
    if (!present || nf == 0) {
        isw_cube_fields_free(f, nf);
        isw_err_set(err, ISW_ERR_RANGE, "%s has no fitted curves (run 'isosweep fragility %s')",
                    path, path);
        return -1;
    }
    case_head(fp);
    fputs(",measure,damage_state", fp);
    for (size_t i = 0; i < nf; i++) {
        fputc(',', fp);
        colname(fp, f[i].name, field_unit(cu, f[i].units));
        if (f[i].nflags) fprintf(fp, ",%s_meanings", f[i].name);
    }
    fputc('\n', fp);
    long rows = 0;
    for (size_t c = 0; c < cu->ncases; c++)
        for (int m = 0; m < ISW_NMEASURES; m++)
            for (int k = 0; k < ISW_NDS; k++, rows++) {
                size_t j = (c * ISW_NMEASURES + (size_t)m) * ISW_NDS + (size_t)k;
                case_cols(fp, cu, c);
                fprintf(fp, ",%s,%s", isw_measure_name(m), isw_ds_name(k));
                for (size_t i = 0; i < nf; i++) {
                    fputc(',', fp);
                    num(fp, f[i].v[j]);
                    if (f[i].nflags) fputc(',', fp);
                    if (f[i].nflags) flag_text(fp, &f[i], f[i].v[j]);
                }
                fputc('\n', fp);
            }
    isw_cube_fields_free(f, nf);
    return rows;
}

/* The optimiser on the counts at level l: J and the rank (0: infeasible) of every case. */
static isw_status rank_cases(const isw_cube *cu, const char *preset, size_t l, double *p,
                             double *obj, size_t *rank, isw_err *err)
{
    isw_opt_spec spec;
    isw_status st = isw_opt_preset(preset ? preset : "museum", &spec, err);
    size_t *order = isw_alloc((cu->ncases ? cu->ncases : 1) * sizeof *order), nfeas = 0;
    if (st == ISW_OK && !order) st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) {
        isw_opt_probs_counts(cu->counts, cu->ncases, cu->levels_g, cu->nlevels, cu->nrecords,
                             cu->levels_g[l], cu->levels_g[l], p);
        st = isw_opt_rank(&spec, p, cu->ncases, obj, order, &nfeas, err);
    }
    for (size_t c = 0; c < cu->ncases; c++)
        rank[c] = 0;
    for (size_t i = 0; st == ISW_OK && i < nfeas; i++)
        rank[order[i]] = i + 1;
    isw_free(order);
    return st;
}

static long t_ranking(FILE *fp, const char *path, const isw_cube *cu, const isw_export_opts *o,
                      isw_export_result *res, isw_err *err)
{
    size_t nc = cu->ncases, l = 0;
    double want = isnan(o->pga_g) ? 0.8 : o->pga_g;
    for (size_t i = 1; i < cu->nlevels; i++)
        if (fabs(cu->levels_g[i] - want) < fabs(cu->levels_g[l] - want)) l = i;
    double *p = isw_alloc((nc ? nc : 1) * ISW_OPT_NP * sizeof *p);
    double *obj = isw_alloc((nc ? nc : 1) * sizeof *obj);
    size_t *rank = isw_alloc((nc ? nc : 1) * sizeof *rank), *row = isw_alloc((nc ? nc : 1) * 8);
    long rows = -1;
    if (!p || !obj || !rank || !row || !cu->nlevels) {
        isw_err_set(err, cu->nlevels ? ISW_ERR_NOMEM : ISW_ERR_PARSE, "%s: %s", path,
                    cu->nlevels ? "out of memory" : "no levels");
    } else if (rank_cases(cu, o->preset, l, p, obj, rank, err) == ISW_OK) {
        res->pga_g = cu->levels_g[l];
        size_t n = 0; /* the feasible cases by rank, then the others by index */
        for (size_t c = 0; c < nc; c++)
            if (rank[c]) row[rank[c] - 1] = c, n++;
        for (size_t c = 0; c < nc; c++)
            if (!rank[c]) row[n++] = c;
        fputs("rank,", fp);
        case_head(fp);
        fputs(",pga_g,objective,feasible", fp);
        for (int m = 0; m < ISW_NMEASURES; m++)
            for (int k = 0; k < ISW_NDS; k++)
                fprintf(fp, ",P_%s_%s", isw_measure_key(m), isw_ds_name(k));
        fputc('\n', fp);
        for (size_t i = 0; i < nc; i++) {
            size_t c = row[i];
            if (rank[c]) fprintf(fp, "%zu", rank[c]);
            fputc(',', fp);
            case_cols(fp, cu, c);
            fputc(',', fp);
            num(fp, cu->levels_g[l]);
            fputc(',', fp);
            num(fp, obj[c]);
            fprintf(fp, ",%d", rank[c] != 0);
            for (int j = 0; j < ISW_OPT_NP; j++) {
                fputc(',', fp);
                num(fp, p[c * ISW_OPT_NP + (size_t)j]);
            }
            fputc('\n', fp);
        }
        rows = (long)nc;
    }
    isw_free(p);
    isw_free(obj);
    isw_free(rank);
    isw_free(row);
    return rows;
}

/* ---- files ---- */

/* One table into out (NULL: stdout), through out.tmp and a rename. */
static isw_status write_table(int what, const char *path, const isw_cube *cu,
                              const isw_export_opts *o, const char *out, isw_export_result *res,
                              isw_err *err)
{
    char tmp[4096 + 8];
    FILE *fp = stdout;
    if (out) {
        snprintf(tmp, sizeof tmp, "%s.tmp", out);
        if (!(fp = fopen(tmp, "w")))
            return isw_err_set(err, ISW_ERR_IO, "%s: %s", tmp, strerror(errno));
    }
    long rows = what == ISW_EXPORT_COUNTS  ? t_counts(fp, path, cu, err)
                : what == ISW_EXPORT_PEAKS ? t_peaks(fp, path, cu, err)
                : what == ISW_EXPORT_FITS  ? t_fits(fp, path, cu, err)
                                           : t_ranking(fp, path, cu, o, res, err);
    isw_status st = rows >= 0 ? ISW_OK : err && err->code != ISW_OK ? err->code : ISW_ERR_IO;
    if (fflush(fp) != 0 || ferror(fp))
        st = st != ISW_OK
                 ? st
                 : isw_err_set(err, ISW_ERR_IO, "%s: %s", out ? tmp : "stdout", strerror(errno));
    if (out) {
        if (fclose(fp) != 0 && st == ISW_OK)
            st = isw_err_set(err, ISW_ERR_IO, "%s: %s", tmp, strerror(errno));
        if (st == ISW_OK && rename(tmp, out) != 0)
            st = isw_err_set(err, ISW_ERR_IO, "%s: %s", out, strerror(errno));
        if (st != ISW_OK) remove(tmp);
    }
    if (st == ISW_OK) {
        snprintf(res->path[what], sizeof res->path[what], "%s", out ? out : "-");
        res->rows[what] = (size_t)rows;
    }
    return st;
}

isw_status isw_export(const char *path, const isw_export_opts *o, isw_export_result *res,
                      isw_err *err)
{
    memset(res, 0, sizeof *res);
    res->pga_g = NAN;
    if (o->what < 0 && !o->out)
        return isw_err_set(err, ISW_ERR_USAGE, "every table needs a folder (-o DIR)");
    isw_cube *cu = NULL;
    isw_status st = isw_cube_open(path, &cu, err);
    if (st != ISW_OK) return st;
    res->incomplete = !cu->complete;
    if (o->what == ISW_EXPORT_PEAKS && !cu->has_peaks)
        st = isw_err_set(err, ISW_ERR_RANGE,
                         "%s keeps no per-analysis peaks (the job's [output] peaks = yes)", path);
    else if (o->what >= 0)
        st = write_table(o->what, path, cu, o, o->out, res, err);
    else if (mkdir(o->out, 0777) != 0 && errno != EEXIST)
        st = isw_err_set(err, ISW_ERR_IO, "%s: %s", o->out, strerror(errno));
    for (int w = 0; o->what < 0 && st == ISW_OK && w < ISW_EXPORT_NTABLES; w++) {
        if (w == ISW_EXPORT_PEAKS && !cu->has_peaks) continue;
        if (w == ISW_EXPORT_FITS) {
            isw_cube_field *f = NULL;
            size_t nf = 0;
            int present = 0;
            st = isw_cube_fields_read(path, "fragility", cu->ncases, ISW_NMEASURES * ISW_NDS, &f,
                                      &nf, &present, err);
            isw_cube_fields_free(f, nf);
            if (st != ISW_OK || !present) continue;
        }
        char file[4096];
        if ((size_t)snprintf(file, sizeof file, "%s/%s.csv", o->out, table_name[w]) >= sizeof file)
            st = isw_err_set(err, ISW_ERR_RANGE, "%s: path too long", o->out);
        else
            st = write_table(w, path, cu, o, file, res, err);
    }
    isw_cube_free(cu);
    return st;
}
