/* fuzz_record.c - libFuzzer entry for the record readers (isw_record_parse): .AT2, two- and
 * one-column text, and the AUTO detection. Any input must come back as ISW_OK or an error with
 * a message, never a crash, a leak or undefined behaviour (built with ASan + UBSan). */
#include <stddef.h>
#include <stdint.h>

#include "isosweep/record.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const isw_record_format fmts[] = {ISW_FMT_AUTO, ISW_FMT_AT2, ISW_FMT_TXT2, ISW_FMT_TXT1};
    /* The first byte picks the format, so one corpus reaches every reader. */
    isw_record_opts o = isw_record_opts_default();
    o.format = size ? fmts[data[0] & 3] : ISW_FMT_AUTO;
    o.dt_s = 0.01;
    o.max_npts = (size_t)1 << 16; /* keep allocations small */
    isw_record *rec = NULL;
    isw_err err;
    isw_status st = isw_record_parse((const char *)data + (size ? 1 : 0), size ? size - 1 : 0,
                                     "fuzz.AT2", &o, &rec, &err);
    if (st == ISW_OK && (!rec || rec->npts == 0 || !(rec->dt_s > 0)))
        __builtin_trap(); /* a success must be a usable record */
    if (st != ISW_OK && (rec || err.msg[0] == '\0'))
        __builtin_trap(); /* a failure must say why and hand back nothing */
    isw_record_free(rec);
    return 0;
}
