/* fema_gmstats.h - the suite figures (gmstats.h) of the 44 FEMA P695 far-field records, each
 * scaled by its log least-squares factor over 0.1-6 s to GB 50011 site III group 1 at PGA 1 g
 * (5 %; spectra with the sub-step peak), as `isosweep records info` measures them on the shared
 * folder. They are the reference a built-in suite must fall inside (test_stoch); test_gmstats
 * recomputes them when the records are present. Each row: median, 16 %, 84 %. */
#ifndef ISW_TEST_FEMA_GMSTATS_H
#define ISW_TEST_FEMA_GMSTATS_H

#define FEMA_NREC 44
static const double fema_pgv_pga[3] = {0.997982, 0.81114, 1.53821};   /* (m/s)/g */
static const double fema_pgd_pga[3] = {0.447869, 0.191495, 0.832146}; /* m/g */
static const double fema_d5_95[3] = {11.291, 8.22867, 26.661};        /* s */
/* Sd(T)/Sd(1 s) for T = 4, 6, 10, 15 s */
static const double fema_sd_ratio[4][3] = {{2.52364, 1.25644, 5.01941},
                                           {3.44576, 1.2682, 8.84443},
                                           {3.15611, 1.12229, 7.64399},
                                           {2.45383, 0.905497, 5.32035}};
/* Sd (m) at 1, 4, 6, 10, 15 s of the scaled records */
static const double fema_sd_m[5][3] = {{0.32991, 0.247179, 0.433571},
                                       {0.781611, 0.494335, 1.30458},
                                       {1.17065, 0.495602, 2.49409},
                                       {1.04616, 0.458834, 2.6357},
                                       {0.804624, 0.392987, 1.69738}};
/* suite-mean log misfit to the target over 0.1-6 s */
static const double fema_misfit_log = 0.541752;

#endif
