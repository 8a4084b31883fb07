/* cube.h - the fragility cube as an HDF5 file, written once at the end of a run and read back
 * by `isosweep show` and by scripts. The dataset names are a contract (docs/cube-format.md):
 *
 *   /levels                 [level] the intensity levels, g (dimension scale); attributes
 *                           intensity_measure ("target_pga", "pga", "sa"), for "sa" period_s
 *                           and damping
 *   /cases/{mass,C,K,h1,h0,mu0,r,vd,law,grid}  [case] one 1-D dataset per parameter
 *   /records/{name,scale,dt,npts,source,hash}  [record] (scale: factor at PGA 1 g); attribute
 *                           spectrum_peak: the records' spectral peak the factors were fitted with
 *   /damage_states          [measure][DS] thresholds (each in its measure's unit)
 *   /counts                 [case][level][measure][DS] uint32 records exceeding
 *   /failed, /unsettled     [case][level] uint32
 *   /peaks                  [case][record][level][measure] float64, when kept (residual signed)
 *   /measure, /damage_state string labels (dimension scales)
 *   /case, /record          [case], [record] int64 indices (dimension scales)
 *   root soft links         mass..vd, law, grid -> /cases/..., record_name -> /records/name
 *                           (the CF coordinates of the root datasets, for netCDF readers)
 *   /run                    job_text, binding; run metadata as attributes
 *   root attributes         complete (1 only for a finished run), isosweep_version, job_hash
 *
 * The file is written to PATH.tmp, fsync'd, and only then linked to PATH, so PATH is only
 * ever a whole file. Only rank 0 calls these (serial HDF5). */
#ifndef ISOSWEEP_CUBE_H
#define ISOSWEEP_CUBE_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/status.h"
#include "isosweep/sweep.h"

/* What the cube records besides the sweep and its tally. Strings borrowed; NULL = empty. */
typedef struct isw_cube_meta {
    const char *job_text; /* the job file verbatim */
    const char *job_path;
    const char *job_hash;             /* the job's hash as text (job.h's isw_job_hash) */
    const char *const *case_grid;     /* [ncases] name of the grid each case came from */
    const char *const *record_name;   /* [nrecords] */
    const char *const *record_source; /* [nrecords] a path, or LIB.h5:NAME, or synth:... */
    const char *spectrum_peak;        /* "sub-steps" or "in-step" (spectrum.h); NULL: omitted */
    const char *records_generator;    /* built-in suites: model, parameters, scenarios; NULL */
    /* What the levels measure: "target_pga" (NULL: the same), "pga" (each record's own PGA) or
     * "sa" (each record's Sa(level_period_s) at level_damping) */
    const char *level_measure;
    double level_period_s, level_damping;
    const char *start_time; /* ISO 8601 UTC */
    const char *end_time;
    int ranks;
    int threads;          /* per rank (rank 0's) */
    const char *topology; /* "1 package, 2 cores, 2 PUs" */
    const char *binding;  /* "rank 0: ...\nrank 1: ..." */
    double wall_s;
    int complete;          /* 1: every analysis is in the counts */
    struct isw_lock *lock; /* checked (lock.h) just before the final link/rename; NULL: none */
} isw_cube_meta;

/* Refuse early (before any work) when path exists and force is 0 (ISW_ERR_EXISTS), or when
 * its directory is missing or not writable (ISW_ERR_IO). */
isw_status isw_cube_check_output(const char *path, int force, isw_err *err);

/* Write the cube: PATH.tmp, fsync, then link to PATH (force 0: fails with ISW_ERR_EXISTS if
 * PATH appeared meanwhile, leaving it alone) or rename over it (force 1), then fsync the
 * directory. t->peaks is written when not NULL. Record hashes are XXH3-64 of the samples in g.
 * Errors: ISW_ERR_IO (HDF5 or file system, with the path), ISW_ERR_EXISTS, ISW_ERR_NOMEM. */
isw_status isw_cube_write(const char *path, const isw_sweep *sw, const isw_tally *t,
                          const isw_cube_meta *meta, int force, isw_err *err);

/* A cube read back (everything except the peaks). Owned by the caller: isw_cube_free. */
typedef struct isw_cube {
    size_t ncases, nrecords, nlevels;
    double *levels_g;                    /* [nlevels] */
    isw_iso *cases;                      /* [ncases] (g_mps2 from the file) */
    char **case_grid;                    /* [ncases] */
    char **record_name, **record_source; /* [nrecords] */
    double *record_scale, *record_dt_s;  /* [nrecords] */
    uint64_t *record_npts, *record_hash; /* [nrecords] */
    double ds[ISW_NMEASURES][ISW_NDS];
    uint32_t *counts;             /* [case][level][measure][DS] */
    uint32_t *failed, *unsettled; /* [case][level] */
    double *peaks; /* [case][record][level][measure]: NULL from isw_cube_open (read them per case
                    * with isw_cube_read_peaks) */
    int has_peaks;
    int complete;
    double g_mps2, wall_s;
    long ranks, threads;
    char *version, *git_rev, *job_hash, *start_time, *end_time, *topology, *method;
    char *job_text, *binding;
    char *spectrum_peak; /* /records attribute; NULL in cubes without it */
    char *level_measure; /* /levels intensity_measure ("target_pga", "pga", "sa"); NULL: none */
} isw_cube;

/* Open and read a cube. ISW_ERR_IO (not HDF5, cannot open), ISW_ERR_PARSE (a contract name is
 * missing or has the wrong shape: the message names it), ISW_ERR_NOMEM. */
isw_status isw_cube_open(const char *path, isw_cube **out, isw_err *err);
void isw_cube_free(isw_cube *c); /* NULL-safe */

/* What the cube's levels are, for labels: "Sa(T1)" when its /levels intensity_measure is "sa",
 * else "PGA" (a record's own PGA, or the target spectrum's). */
const char *isw_cube_level_name(const isw_cube *cu);

/* The peaks of case c, [record][level][measure] (nrecords * nlevels * 3 doubles into out).
 * ISW_ERR_RANGE when the cube keeps no peaks or c is out of range. */
isw_status isw_cube_read_peaks(const char *path, const isw_cube *cube, size_t c, double *out,
                               isw_err *err);

#endif
