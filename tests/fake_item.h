/* fake_item.h - a work item's values without the kernel, for the scheduler and engine tests:
 * each analysis's values depend only on (case, record, level), as the kernel's would. */
#ifndef ISOSWEEP_TESTS_FAKE_ITEM_H
#define ISOSWEEP_TESTS_FAKE_ITEM_H

#include "isosweep/sweep.h"

/* A deterministic stand-in for measure m of analysis (case c, record r, level l): the
 * acceleration and displacement patterns are peaks (>= 0), the residual's is signed, and any
 * further measure gets a pattern of its own. */
static inline double fake_value(int m, size_t c, size_t r, size_t l)
{
    if (m == ISW_MEASURE_ACC) return 0.01 * (double)((c * 7 + r * 3 + l) % 150);
    if (m == ISW_MEASURE_DISP) return 0.02 * (double)((c + r * l) % 100);
    if (m == ISW_MEASURE_RESID) return 0.001 * ((double)((c * r + l) % 200) - 100.0);
    return 0.01 * (double)((c + r + l * (size_t)m) % 100);
}

/* Item `item`'s ISW_SWEEP_NVALS values per analysis into vals (every measure, flags 0);
 * returns vals past them. */
static inline double *fake_item(const isw_sweep *sw, size_t item, double *vals)
{
    size_t r, c0, c1;
    isw_sweep_item_span(sw, item, &r, &c0, &c1);
    size_t na = isw_sweep_item_analyses(sw, item);
    for (size_t a = 0; a < na; a++, vals += ISW_SWEEP_NVALS) {
        size_t c = c0 + a / sw->def.nlevels, l = a % sw->def.nlevels;
        for (int m = 0; m < ISW_NMEASURES; m++)
            vals[m] = fake_value(m, c, r, l);
        vals[ISW_V_FLAGS] = 0;
    }
    return vals;
}

#endif
