/* fema_gmstats.h - the suite figures (gmstats.h) of the 44 FEMA P695 far-field records, each
 * scaled by its log least-squares factor over 0.1-6 s to GB 50011 site III group 1 at PGA 1 g
 * (5 %), as `isosweep records info` measures them on the shared folder. They are the reference a
 * built-in suite must fall inside (test_stoch); test_gmstats recomputes them when the records are
 * present. Each row: median, 16 %, 84 %. */
#ifndef ISW_TEST_FEMA_GMSTATS_H
#define ISW_TEST_FEMA_GMSTATS_H

#define FEMA_NREC 44
static const double fema_pgv_pga[3] = {0.997982, 0.81114, 1.53821};   /* (m/s)/g */
static const double fema_pgd_pga[3] = {0.447869, 0.191495, 0.832146}; /* m/g */
static const double fema_d5_95[3] = {11.291, 8.22867, 26.661};        /* s */
/* Sd(T)/Sd(1 s) for T = 4, 6, 10, 15 s */
static const double fema_sd_ratio[4][3] = {{2.52337, 1.25779, 5.01906},
                                           {3.44471, 1.26825, 8.84427},
                                           {3.15135, 1.12187, 7.64303},
                                           {2.45275, 0.905497, 5.31941}};
/* Sd (m) at 1, 4, 6, 10, 15 s of the scaled records */
static const double fema_sd_m[5][3] = {{0.329626, 0.246893, 0.433016},
                                       {0.780247, 0.493898, 1.30396},
                                       {1.16766, 0.495116, 2.48704},
                                       {1.04512, 0.458297, 2.63481},
                                       {0.803947, 0.392629, 1.6967}};
/* suite-mean log misfit to the target over 0.1-6 s */
static const double fema_misfit_log = 0.542093;

#endif
