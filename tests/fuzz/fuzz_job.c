/* fuzz_job.c - libFuzzer entry for the job parser (isw_job_parse): any text must come back as
 * ISW_OK with a consistent job, or an error with a message; never a crash, a leak or UB. */
#include <stddef.h>
#include <stdint.h>

#include "isosweep/job.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    isw_job *job = NULL;
    isw_err err;
    isw_status st = isw_job_parse((const char *)data, size, "fuzz.job", &job, &err);
    if (st == ISW_OK) {
        if (!job || job->ncases == 0 || job->nlevels == 0) __builtin_trap();
        (void)isw_job_hash(job);
    } else if (job || err.msg[0] == '\0') {
        __builtin_trap();
    }
    isw_job_free(job);
    return 0;
}
