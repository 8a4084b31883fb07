/* study.h - the integrators' accuracy and cost, measured (`isosweep accuracy`): a deterministic,
 * stratified sample of analyses (the paper's Table 3 cases, intensity levels over 0.05-1.0 g,
 * records scaled to GB 50011 as in bench.h) run once with a reference (the event method at many
 * sub-steps, or the independent integrator of reference.h) and once per candidate method on one
 * thread; each candidate's cost (CPU time and steps) and its errors against the reference
 * (accuracy.h). Results in structs: printing is the caller's. */
#ifndef ISOSWEEP_STUDY_H
#define ISOSWEEP_STUDY_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/accuracy.h"
#include "isosweep/kernel.h"
#include "isosweep/record.h"

#define ISW_STUDY_MAX_CANDIDATES 32
#define ISW_STUDY_LEVEL_LO_G 0.05
#define ISW_STUDY_LEVEL_HI_G 1.0

typedef struct isw_study_candidate {
    char name[48];
    isw_kopts o;
    int independent; /* the reference.h integrator instead of the kernel (reference only) */
    /* filled by the run */
    double seconds, steps; /* this thread's CPU time, integration steps */
    isw_result *res;       /* [analyses] */
    isw_acc_summary sum;   /* against the reference (not for the reference itself) */
} isw_study_candidate;

/* The candidates of a comma-separated list of METHOD:SUBSTEPS[:PATH] (NULL: the default table,
 * one row per method and sub-step count worth comparing) into c[ISW_STUDY_MAX_CANDIDATES], *n.
 * ISW_ERR_USAGE with a message starting "--candidates: ". */
isw_status isw_study_candidates(const char *list, isw_study_candidate *c, size_t *n, isw_err *err);

/* The reference: the default method at `substeps` sub-steps, or with independent the GSL
 * integrator of reference.h. */
void isw_study_reference(int independent, int substeps, isw_study_candidate *ref);

/* The kernel path a candidate runs on ("gsl-rk8pd" for the independent reference). */
const char *isw_study_path_name(const isw_study_candidate *c);

typedef struct isw_study_opts {
    const char *spec; /* records (file, folder, LIB.h5, @LIST); NULL: the synthetic suite */
    size_t count;     /* synthetic records */
    size_t maxrec;    /* use at most this many records, spread over the set (0: all) */
    int start_large;  /* add the recstart.h variants of every used record */
    size_t ncases, nlevels;
    uint64_t seed;
    int law; /* the cases' friction law (isw_law) */
} isw_study_opts;

/* One analysis of the sample. */
typedef struct isw_study_analysis {
    size_t rec; /* index into the used records */
    isw_iso iso;
    double level_g;
    double scale_mps2;
} isw_study_analysis;

typedef struct isw_study {
    isw_record **recs;
    size_t nloaded; /* records loaded (all freed) */
    size_t *use;    /* [nrec] indices of the used records */
    size_t nrec;
    double *factor;         /* [nrec] spectrum-matching factor at PGA 1 g */
    isw_study_analysis *an; /* [nan], grouped by record */
    size_t nan;
    int synthetic, start_large; /* as run */
    int law;
    const char *spec;  /* borrowed */
    isw_acc_opts ao;   /* the comparison's floors and tolerances (the reference's) */
    double mean_npts;  /* samples per used record */
    size_t never_slip; /* analyses whose reference never moves */
    char law_text[64]; /* a law other than Table 3's: " (LAW law, PARAM LO-HI)", else "" */
} isw_study;

/* Load the records, draw the sample, run the reference and the candidates c[0..nc) record by
 * record (a change in the machine's load shifts every row alike), and compare each with the
 * reference. c[k].res and ref->res are allocated here: isw_study_free frees them with s. */
isw_status isw_study_run(const isw_study_opts *o, isw_study_candidate *ref, isw_study_candidate *c,
                         size_t nc, isw_study *s, isw_err *err);
void isw_study_free(isw_study *s, isw_study_candidate *ref, isw_study_candidate *c, size_t nc);

/* The record of analysis i (after --start-large, a variant's name says which). */
const isw_record *isw_study_record(const isw_study *s, size_t i);

#endif
