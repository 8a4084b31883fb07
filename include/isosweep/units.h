/* units.h - the coherent unit system: t, kN, m, s (1 kN = 1 t m/s^2); accelerations in m/s^2. */
#ifndef ISOSWEEP_UNITS_H
#define ISOSWEEP_UNITS_H

#define ISW_G_MPS2 9.81 /* default standard gravity (MODEL.md; a job parameter) */

#endif
