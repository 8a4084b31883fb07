/* cmd_simulate.c - `isosweep simulate`: one time-history analysis from the command line; the
 * three measures and flags as JSON, and on request the time history as CSV (for the hysteresis
 * of the paper's Figure 13). Scripts rely on these option spellings and JSON keys. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <string.h>

#include "cli_iso.h"
#include "isosweep/kernel.h"
#include "isosweep/reclib.h"
#include "isosweep/record.h"

static void help(FILE *fp)
{
    fprintf(
        fp,
        "usage: isosweep simulate --record SPEC [--format auto|at2|txt2|txt1] [--dt S]\n"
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
        "JSON keys: peak_acc (m/s^2), peak_disp (m), residual (m, signed), at_rest (bool),\n"
        "flags (list of names), t_end (s), events, steps, clamped, method, substeps, record.\n",
        isw_cli_iso_help());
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
    static const struct {
        uint32_t bit;
        const char *name;
    } names[] = {{ISW_FLAG_UNSETTLED, "unsettled"},
                 {ISW_FLAG_UPLIFT, "uplift"},
                 {ISW_FLAG_CLAMPED, "clamped"},
                 {ISW_FLAG_NONFINITE, "nonfinite"},
                 {ISW_FLAG_EVENTCAP, "eventcap"}};
    int first = 1;
    fputc('[', fp);
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        if (f & names[i].bit) {
            fprintf(fp, "%s\"%s\"", first ? "" : ", ", names[i].name);
            first = 0;
        }
    }
    fputc(']', fp);
}

int isw_cmd_simulate(int argc, char **argv)
{
    enum {
        O_RECORD = 1,
        O_FORMAT,
        O_DT,
        O_SCALE,
        O_TAIL,
        O_METHOD,
        O_SUB,
        O_HIST,
        O_JSON,
        O_UNIT,
        O_MAXPGA
    };
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"record", required_argument, NULL, O_RECORD},
                                         {"format", required_argument, NULL, O_FORMAT},
                                         {"dt", required_argument, NULL, O_DT},
                                         {"scale", required_argument, NULL, O_SCALE},
                                         {"tail", required_argument, NULL, O_TAIL},
                                         {"method", required_argument, NULL, O_METHOD},
                                         {"substeps", required_argument, NULL, O_SUB},
                                         {"history", required_argument, NULL, O_HIST},
                                         {"json", no_argument, NULL, O_JSON},
                                         {"unit", required_argument, NULL, O_UNIT},
                                         {"max-pga", required_argument, NULL, O_MAXPGA},
                                         ISW_CLI_ISO_LONGOPTS,
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "simulate", *path = NULL, *hist_path = NULL;
    isw_iso p = isw_iso_default();
    isw_kopts ko = isw_kopts_default();
    isw_record_opts ro = isw_record_opts_default();
    isw_cli_unit unit = {0};
    double scale = 1.0;
    long sub = 1;
    int law_seen = 0, json = 0, c, idx = 0;
    while ((c = getopt_long(argc, argv, "h", opts, &idx)) != -1) {
        int bad = 0;
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case O_RECORD:
            path = optarg;
            break;
        case O_FORMAT: {
            int f = isw_record_format_parse(optarg);
            if (f < 0) {
                isw_cli_error(cmd, "--format: unknown format '%s' (auto, at2, txt2, txt1)", optarg);
                return ISW_EXIT_USAGE;
            }
            ro.format = (isw_record_format)f;
            break;
        }
        case O_DT:
            bad = isw_cli_double(cmd, "dt", optarg, &ro.dt_s);
            break;
        case O_UNIT:
        case O_MAXPGA:
            bad = isw_cli_unit_opt(cmd, c == O_UNIT ? "unit" : "max-pga", optarg, &unit, &ro) < 0;
            break;
        case O_SCALE:
            bad = isw_cli_double(cmd, "scale", optarg, &scale);
            break;
        case O_TAIL:
            bad = isw_cli_double(cmd, "tail", optarg, &ko.tail_s);
            break;
        case O_METHOD: {
            int m = isw_method_parse(optarg);
            if (m < 0) {
                isw_cli_error(cmd, "--method: unknown method '%s' (event, absN, paper)", optarg);
                return ISW_EXIT_USAGE;
            }
            if (m == ISW_METHOD_EVENT32) { /* (one analysis runs on the scalar path) */
                isw_cli_error(cmd, "--method event32: its single-precision step runs on SIMD "
                                   "lanes of many analyses (run, bench, accuracy); one "
                                   "analysis here is the event method's");
                return ISW_EXIT_USAGE;
            }
            ko.method = (isw_method)m;
            break;
        }
        case O_SUB:
            bad = isw_cli_long(cmd, "substeps", optarg, &sub);
            if (!bad && (sub < 1 || sub > 100000)) {
                isw_cli_error(cmd, "--substeps: %ld is not in 1..100000", sub);
                bad = 1;
            }
            break;
        case O_HIST:
            hist_path = optarg;
            break;
        case O_JSON:
            json = 1;
            break;
        default:
            if (c >= 1000) {
                bad = isw_cli_iso_opt(cmd, opts[idx].name, optarg, &p, &law_seen) < 0;
                break;
            }
            help(stderr);
            return ISW_EXIT_USAGE;
        }
        if (bad) return ISW_EXIT_USAGE;
    }
    if (optind < argc) {
        isw_cli_error(cmd, "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (!path) {
        isw_cli_error(cmd, "--record FILE is required (see --help)");
        return ISW_EXIT_USAGE;
    }
    if (p.law == ISW_LAW_VAR && !(law_seen & 1)) p.r_per_m = 0.0;
    if (ko.tail_s < 0.0) {
        isw_cli_error(cmd, "--tail: %g must be >= 0", ko.tail_s);
        return ISW_EXIT_USAGE;
    }
    ko.substeps = (int)sub;
    isw_err err = {0};
    if (isw_iso_check(&p, &err) != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        return ISW_EXIT_USAGE;
    }
    if (isw_cli_unit_apply(cmd, &unit, p.g_mps2, &ro)) return ISW_EXIT_USAGE;
    isw_record *rec = NULL;
    isw_status st = isw_record_open(path, &ro, &rec, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        return isw_cli_exit_for(st);
    }
    FILE *hf = NULL;
    if (hist_path) {
        hf = fopen(hist_path, "w");
        if (!hf) {
            isw_cli_error(cmd, "%s: %s", hist_path, strerror(errno));
            isw_record_free(rec);
            return ISW_EXIT_FAIL;
        }
        fprintf(hf, "t_s,ag_mps2,x_m,v_mps,as_mps2,fsh_kn,ff_kn,stuck\n");
    }
    isw_result r;
    st = isw_kernel_simulate(&ko, &p, scale * p.g_mps2, rec->acc_g, rec->npts, rec->dt_s,
                             hf ? write_row : NULL, hf, &r, &err);
    int rc = ISW_EXIT_OK;
    if (hf && fclose(hf) != 0) {
        isw_cli_error(cmd, "%s: write failed", hist_path);
        rc = ISW_EXIT_FAIL;
    }
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        isw_record_free(rec);
        return isw_cli_exit_for(st);
    }
    if (json) {
        printf("{\"peak_acc\": %.17g, \"peak_disp\": %.17g, \"residual\": %.17g, ", r.peak_acc_mps2,
               r.peak_disp_m, r.residual_m);
        printf("\"at_rest\": %s, \"flags\": ", (r.flags & ISW_FLAG_UNSETTLED) ? "false" : "true");
        print_flags(stdout, r.flags);
        printf(", \"t_end\": %.9g, \"events\": %u, \"steps\": %u, \"clamped\": %u, ", r.t_end_s,
               r.events, r.steps, r.clamped);
        printf("\"method\": \"%s\", \"substeps\": %d, \"record\": ", isw_method_name(ko.method),
               ko.substeps);
        isw_cli_json_string(stdout, rec->source);
        printf(", \"npts\": %zu, \"dt\": %.9g, \"scale\": %.17g}\n", rec->npts, rec->dt_s, scale);
    } else {
        printf("record      %s (%zu samples, dt %g s) x %g\n", rec->source, rec->npts, rec->dt_s,
               scale);
        printf("peak_acc    %.6f m/s^2\npeak_disp   %.6f m\nresidual    %+.6f m\n", r.peak_acc_mps2,
               r.peak_disp_m, r.residual_m);
        printf("at rest     %s at t = %.3f s\nflags       ",
               (r.flags & ISW_FLAG_UNSETTLED) ? "no (residual extrapolated)" : "yes", r.t_end_s);
        print_flags(stdout, r.flags);
        printf("\nevents      %u stick/slip transitions, %u steps\n", r.events, r.steps);
    }
    if (r.flags & ISW_FLAG_FAILED) {
        isw_cli_error(cmd, "analysis failed: %s",
                      (r.flags & ISW_FLAG_UPLIFT) ? "normal force reached zero (uplift)"
                                                  : "non-finite input or response");
        rc = ISW_EXIT_FAIL;
    }
    isw_record_free(rec);
    return rc;
}
