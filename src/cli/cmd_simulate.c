/* cmd_simulate.c - `isosweep simulate`: one time-history analysis; its measures and flags as
 * JSON, the time history as CSV on request (Figure 13). Scripts rely on these spellings. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <string.h>

#include "cli_iso.h"
#include "isosweep/kernel.h"
#include "isosweep/reclib.h"
#include "isosweep/record.h"
#include "isosweep/schema.h"

#define CMD "simulate"

/* Measure m's word in the output: a signed measure's name, else "peak_KEY" (schema.h). */
static const char *measure_label(int m, char *buf, size_t len)
{
    if (isw_measure_abs(m)) return isw_measure_name(m);
    snprintf(buf, len, "peak_%s", isw_measure_key(m));
    return buf;
}

static void help(FILE *fp)
{
    char keys[256], lab[48];
    size_t n = 0;
    for (int m = 0; m < ISW_NMEASURES; m++)
        n += (size_t)snprintf(keys + n, n < sizeof keys ? sizeof keys - n : 0, "%s (%s%s), ",
                              measure_label(m, lab, sizeof lab), isw_measure_unit(m),
                              isw_measure_abs(m) ? ", signed" : "");
    fprintf(
        fp,
        "usage: isosweep simulate --record SPEC [--format %s] [--dt S]\n"
        "         [--unit U] [--max-pga G] --scale S [ISOLATOR OPTIONS] [--tail S]\n"
        "         [--method M] [--substeps N] [--history FILE.csv] [--json]\n\n"
        "One stick-slip time-history analysis. The record is read (in g unless --unit) and\n"
        "multiplied by --scale (so --scale is the factor on the record in g).\n\n"
        "  --record SPEC     one record: .AT2, two-column 'time acc', one-column (with\n"
        "                    --dt), LIB.h5:NAME, or any string of a cube's /records/source\n"
        "                    (e.g. synth:model=boore03,seed=1,count=20:12, the suite's\n"
        "                    record at 0-based position 12); the cube's /records/scale\n"
        "                    times a level is the --scale of that analysis\n"
        "  --format F        record format (auto)\n"
        "  --dt S            sample step of a one-column file\n"
        "  --unit U          unit of the record's samples: g, m/s2, cm/s2 (or gal), mm/s2\n"
        "                    (g; m/s^2 turned into g with --g)\n"
        "  --max-pga G       refuse a record whose PGA as read exceeds G g (5)\n"
        "  --scale S         factor on the record (1)\n"
        "  --tail S          longest free-vibration tail after the record, s (60)\n"
        "  --method M        event (converged, default), paper (the paper's explicit scheme), or\n"
        "                    abs1..abs4 (the event method with slip steps over 1-4 samples)\n"
        "  --substeps N      integration steps per record sample (1)\n"
        "  --history F       write t_s,ag_mps2,x_m,v_mps,as_mps2,fsh_kn,ff_kn,stuck as CSV\n"
        "  --json            print the result as one JSON object (default: text)\n\n%s\n"
        "JSON keys: %sat_rest (bool),\n"
        "flags (list of names), t_end (s), events, steps, clamped, method, substeps, record.\n",
        isw_record_formats("|", 0).s, isw_cli_iso_help(), keys);
}

static int write_row(const isw_hist_point *p, void *user)
{
    FILE *fp = user;
    fprintf(fp, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", p->t_s, p->ag_mps2, p->x_m, p->v_mps,
            p->as_mps2, p->fsh_kn, p->ff_kn, p->stuck);
    return 0;
}

static void print_flags(FILE *fp, uint32_t f)
{
    const char *sep = "";
    fputc('[', fp);
    for (int i = 0; i < ISW_NFLAGS; i++)
        if (f & (1u << i)) {
            fprintf(fp, "%s\"%s\"", sep, isw_kernel_flag_name(i));
            sep = ", ";
        }
    fputc(']', fp);
}

typedef struct sim_args {
    const char *path, *hist_path;
    isw_iso p;
    isw_kopts ko;
    isw_record_opts ro;
    isw_cli_unit unit;
    double scale;
    long sub;
    isw_cli_iso_seen seen;
    int json;
} sim_args;

/* --method into a->ko; 0, or -1 after the message. */
static int parse_method(const char *arg, sim_args *a)
{
    int m = isw_method_parse(arg);
    if (m < 0) {
        isw_cli_error(CMD, "--method: unknown method '%s' (event, absN, paper)", arg);
        return -1;
    }
    if (m == ISW_METHOD_EVENT32) { /* (one analysis runs on the scalar path) */
        isw_cli_error(CMD, "--method event32: its single-precision step runs on SIMD "
                           "lanes of many analyses (run, bench, accuracy); one "
                           "analysis here is the event method's");
        return -1;
    }
    a->ko.method = (isw_method)m;
    return 0;
}

/* One option into *a (name: the long option's); -1 to go on, else the exit code. */
static int parse_opt(int c, const char *name, sim_args *a)
{
    int bad = 0;
    switch (c) {
    case 'h':
        help(stdout);
        return ISW_EXIT_OK;
    case 'r':
        a->path = optarg;
        break;
    case 'f': {
        int f = isw_record_format_parse(optarg);
        if (f < 0) {
            isw_cli_error(CMD, "--format: '%s' not %s", optarg, isw_record_formats("|", 0).s);
            return ISW_EXIT_USAGE;
        }
        a->ro.format = (isw_record_format)f;
        break;
    }
    case 'd':
        bad = isw_cli_double(CMD, "dt", optarg, &a->ro.dt_s);
        break;
    case 'u':
    case 'M':
        bad = isw_cli_unit_opt(CMD, c == 'u' ? "unit" : "max-pga", optarg, &a->unit, &a->ro) < 0;
        break;
    case 's':
        bad = isw_cli_double(CMD, "scale", optarg, &a->scale);
        break;
    case 't':
        bad = isw_cli_double(CMD, "tail", optarg, &a->ko.tail_s);
        break;
    case 'm':
        bad = parse_method(optarg, a);
        break;
    case 'n':
        bad = isw_cli_long(CMD, "substeps", optarg, &a->sub);
        if (!bad && (a->sub < 1 || a->sub > 100000)) {
            isw_cli_error(CMD, "--substeps: %ld is not in 1..100000", a->sub);
            bad = 1;
        }
        break;
    case 'H':
        a->hist_path = optarg;
        break;
    case 'j':
        a->json = 1;
        break;
    default:
        if (c >= 1000) {
            bad = isw_cli_iso_opt(CMD, name, optarg, &a->p, &a->seen) < 0;
            break;
        }
        help(stderr);
        return ISW_EXIT_USAGE;
    }
    return bad ? ISW_EXIT_USAGE : -1;
}

/* The options into *a, checked; -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, sim_args *a)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"record", required_argument, NULL, 'r'},
                                         {"format", required_argument, NULL, 'f'},
                                         {"dt", required_argument, NULL, 'd'},
                                         {"scale", required_argument, NULL, 's'},
                                         {"tail", required_argument, NULL, 't'},
                                         {"method", required_argument, NULL, 'm'},
                                         {"substeps", required_argument, NULL, 'n'},
                                         {"history", required_argument, NULL, 'H'},
                                         {"json", no_argument, NULL, 'j'},
                                         {"unit", required_argument, NULL, 'u'},
                                         {"max-pga", required_argument, NULL, 'M'},
                                         ISW_CLI_ISO_LONGOPTS,
                                         {NULL, 0, NULL, 0}};
    int c, idx = 0, rc;
    while ((c = getopt_long(argc, argv, "h", opts, &idx)) != -1)
        if ((rc = parse_opt(c, opts[idx].name, a)) >= 0) return rc;
    if (optind < argc) {
        isw_cli_error(CMD, "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (!a->path) {
        isw_cli_error(CMD, "--record FILE is required (see --help)");
        return ISW_EXIT_USAGE;
    }
    if (isw_cli_iso_finish(CMD, &a->p, &a->seen) != 0) return ISW_EXIT_USAGE;
    if (a->ko.tail_s < 0.0) {
        isw_cli_error(CMD, "--tail: %g must be >= 0", a->ko.tail_s);
        return ISW_EXIT_USAGE;
    }
    a->ko.substeps = (int)a->sub;
    isw_err err = {0};
    if (isw_iso_check(&a->p, &err) != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return ISW_EXIT_USAGE;
    }
    if (isw_cli_unit_apply(CMD, &a->unit, a->p.g_mps2, &a->ro)) return ISW_EXIT_USAGE;
    return -1;
}

static void print_result(const sim_args *a, const isw_record *rec, const isw_result *r)
{
    char lab[48];
    if (a->json) {
        for (int m = 0; m < ISW_NMEASURES; m++)
            printf("%s\"%s\": %.17g, ", m ? "" : "{", measure_label(m, lab, sizeof lab),
                   isw_measure_value(r, m));
        printf("\"at_rest\": %s, \"flags\": ", (r->flags & ISW_FLAG_UNSETTLED) ? "false" : "true");
        print_flags(stdout, r->flags);
        printf(", \"t_end\": %.9g, \"events\": %u, \"steps\": %u, \"clamped\": %u, ", r->t_end_s,
               r->events, r->steps, r->clamped);
        printf("\"method\": \"%s\", \"substeps\": %d, \"record\": ", isw_method_name(a->ko.method),
               a->ko.substeps);
        isw_json_string(stdout, rec->source);
        printf(", \"npts\": %zu, \"dt\": %.9g, \"scale\": %.17g}\n", rec->npts, rec->dt_s,
               a->scale);
        return;
    }
    printf("record      %s (%zu samples, dt %g s) x %g\n", rec->source, rec->npts, rec->dt_s,
           a->scale);
    for (int m = 0; m < ISW_NMEASURES; m++)
        printf(isw_measure_abs(m) ? "%-11s %+.6f %s\n" : "%-11s %.6f %s\n",
               measure_label(m, lab, sizeof lab), isw_measure_value(r, m), isw_measure_unit(m));
    printf("at rest     %s at t = %.3f s\nflags       ",
           (r->flags & ISW_FLAG_UNSETTLED) ? "no (residual extrapolated)" : "yes", r->t_end_s);
    print_flags(stdout, r->flags);
    printf("\nevents      %u stick/slip transitions, %u steps\n", r->events, r->steps);
}

/* The analysis of record rec, with the history written when asked, printed; the exit code. */
static int simulate(const sim_args *a, const isw_record *rec)
{
    FILE *hf = NULL;
    if (a->hist_path) {
        hf = fopen(a->hist_path, "w");
        if (!hf) {
            isw_cli_error(CMD, "%s: %s", a->hist_path, strerror(errno));
            return ISW_EXIT_FAIL;
        }
        fprintf(hf, "t_s,ag_mps2,x_m,v_mps,as_mps2,fsh_kn,ff_kn,stuck\n");
    }
    isw_result r;
    isw_err err = {0};
    isw_status st = isw_kernel_simulate(&a->ko, &a->p, a->scale * a->p.g_mps2, rec->acc_g,
                                        rec->npts, rec->dt_s, hf ? write_row : NULL, hf, &r, &err);
    int rc = ISW_EXIT_OK;
    if (hf && fclose(hf) != 0) {
        isw_cli_error(CMD, "%s: write failed", a->hist_path);
        rc = ISW_EXIT_FAIL;
    }
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return isw_cli_exit_for(st);
    }
    print_result(a, rec, &r);
    if (r.flags & ISW_FLAG_FAILED) {
        isw_cli_error(CMD, "analysis failed: %s",
                      (r.flags & ISW_FLAG_UPLIFT) ? "normal force reached zero (uplift)"
                                                  : "non-finite input or response");
        rc = ISW_EXIT_FAIL;
    }
    return rc;
}

int isw_cmd_simulate(int argc, char **argv)
{
    sim_args a = {.p = isw_iso_default(),
                  .ko = isw_kopts_default(),
                  .ro = isw_record_opts_default(),
                  .scale = 1.0,
                  .sub = 1};
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    isw_record *rec = NULL;
    isw_err err = {0};
    isw_status st = isw_record_open(a.path, &a.ro, &rec, &err);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return isw_cli_exit_for(st);
    }
    rc = simulate(&a, rec);
    isw_record_free(rec);
    return rc;
}
