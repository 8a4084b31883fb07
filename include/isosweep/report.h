/* report.h - the parts of `isosweep report`'s pipeline that are not printing: which cases the
 * page draws, and running the plotting tool (found beside the binary, in its install or in its
 * source tree) and other programs. */
#ifndef ISOSWEEP_REPORT_H
#define ISOSWEEP_REPORT_H

#include <stddef.h>

#include "isosweep/cube.h"
#include "isosweep/fragility.h"

#define ISW_REPORT_MAX_CASES 4 /* cases of the fragility plot */
#define ISW_REPORT_NPRESETS 2  /* the optimisation presets on the page */

/* "museum", "displacement" (optim.h's presets). */
extern const char *const isw_report_presets[ISW_REPORT_NPRESETS];

/* What the page is made of: filled by the command (the presets' tables come from optimize's
 * printing), then drawn and written by isw_report_plots and isw_report_page. */
typedef struct isw_report {
    const char *cube_path, *dir, *py;
    double pga;
    long chosen[ISW_REPORT_MAX_CASES]; /* cases of fragility.png */
    int nchosen;
    char tool[4096];
    /* each preset's best feasible case, else the closest (-1: none) */
    long best[ISW_REPORT_NPRESETS];
    size_t nfeas[ISW_REPORT_NPRESETS];
    char csv[ISW_REPORT_NPRESETS][4096], pcsv[ISW_REPORT_NPRESETS][4096];
    long barcase; /* the bar chart's fixed parameters */
    int have_bars, nforces, have_frag;
    isw_fragility_tally frag;
    char *tables; /* the presets' HTML tables */
    size_t tables_len;
} isw_report;

/* DIR/plots.txt (the plotting commands: fragility curves of chosen, bars at barcase when
 * have_bars, the presets' Pareto scatters, the forces of best[] when nforces, from
 * DIR/forces-PRESET.csv) written and run by py with tool in batch mode. ISW_ERR_IO with the
 * file or the tool's exit status. */
isw_status isw_report_plots(const isw_cube *cu, const isw_report *r, isw_err *err);

/* DIR/index.html: what the cube holds, the tables, the plots. ISW_ERR_IO. */
isw_status isw_report_page(const isw_cube *cu, const isw_report *r, isw_err *err);

/* Run argv (argv[0] a path) with stdout into out_path (NULL: inherited) and stderr into
 * err_path (NULL: inherited); the exit status, or -1 when it could not start. */
int isw_report_spawn(char *const argv[], const char *out_path, const char *err_path);

/* The plotting tool isw_plot.py into out[len], in this order: $ISW_PLOT_TOOL (only that, when
 * set); source_dir when this binary runs from binary_dir (its own build directory); an install
 * next to the binary (EXE_DIR/../share/isosweep, wherever the prefix was moved); install_prefix;
 * EXE_DIR/../tools; source_dir (a binary copied elsewhere, or a build directory outside the
 * source tree). 0, or -1 with the candidates, '; '-separated, in tried[tlen]. */
int isw_report_find_tool(const char *source_dir, const char *binary_dir, const char *install_prefix,
                         char *out, size_t len, char *tried, size_t tlen);

/* 1 when the interpreter py runs and imports matplotlib, h5py and numpy. */
int isw_report_python_ok(const char *py);

/* The cases to draw. chosen[0..*nchosen): as given, or when *nchosen is 0 the presets' cases
 * best[0..nbest) (-1: none) and the paper's reference case (the default case, isw_iso_default,
 * of any mass) when the cube has it, without repeats, else case 0; at most
 * ISW_REPORT_MAX_CASES. *bars: the case whose law and other parameters the bar chart
 * (exceedance versus h0/h1) holds fixed: the reference case, else best[0], else chosen[0];
 * when that case's law is not the default case's, the first case of the default case's law if
 * the cube has one. Returns 1: the chart is drawn for a case of any law. */
int isw_report_cases(const isw_cube *cu, const long *best, int nbest, long *chosen, int *nchosen,
                     long *bars);

#endif
