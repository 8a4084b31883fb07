/* test_record_fema.c - the 44 FEMA P695 far-field records of the shared folder (two-column
 * "time acc" in g): each loads by AUTO detection with a uniform step, its PGA matches the PGAX /
 * PGAY column of MetaData.txt, and the whole folder loads as a directory with MetaData.txt
 * skipped. Skipped (77) when the folder is absent. */
#include <stdlib.h>
#include <sys/stat.h>

#include "check.h"
#include "isosweep/reclib.h"

int main(void)
{
    const char *shared = getenv("ISW_SHARED_DIR");
    char dir[2048], meta[2200], path[2400], line[1024];
    snprintf(dir, sizeof dir, "%s/ground-motions/fema-p695-far-field", shared ? shared : "");
    snprintf(meta, sizeof meta, "%s/MetaData.txt", dir);
    struct stat sb;
    if (!shared || stat(meta, &sb) != 0) {
        printf("skipped: %s not found (set ISW_SHARED_DIR to the shared folder)\n", meta);
        return CHECK_SKIP;
    }
    FILE *fp = fopen(meta, "r");
    CHECK(fp != NULL);
    if (!fp) return check_report("record_fema");
    int nrec = 0;
    double worst = 0.0;
    /* MetaData.txt: RSN,AccelXfile,AccelYfile,PGAX,PGAY,pSaXfile,pSaYfile (PGA in g, 5 digits) */
    CHECK(fgets(line, sizeof line, fp) != NULL);
    CHECK_STR_CONTAINS(line, "AccelXfile");
    while (fgets(line, sizeof line, fp)) {
        char *f[7] = {0};
        int nf = 0;
        for (char *tok = strtok(line, ",\r\n"); tok && nf < 7; tok = strtok(NULL, ",\r\n"))
            f[nf++] = tok;
        if (nf < 5) continue;
        for (int c = 0; c < 2; c++) {
            double want = atof(f[3 + c]);
            snprintf(path, sizeof path, "%s/%s", dir, f[1 + c]);
            isw_record *r = NULL;
            isw_err err = {0};
            isw_status st = isw_record_load(path, NULL, &r, &err);
            CHECK(st == ISW_OK);
            if (st != ISW_OK) {
                fprintf(stderr, "  %s\n", err.msg);
                continue;
            }
            nrec++;
            double pga = isw_record_pga_g(r);
            CHECK_NEAR(pga, want, 5.01e-6);
            double rel = fabs(pga - want) / want;
            worst = rel > worst ? rel : worst;
            CHECK(r->npts > 1000);
            CHECK(r->dt_s > 0.0 && r->dt_s <= 0.02);
            isw_record_free(r);
        }
    }
    fclose(fp);
    CHECK(nrec == 44);
    isw_record **recs = NULL;
    size_t n = 0;
    isw_err err = {0};
    CHECK(isw_records_load(dir, NULL, &recs, &n, &err) == ISW_OK);
    CHECK(n == 44);
    if (n == 44) {
        for (size_t i = 1; i < n; i++)
            CHECK(strcmp(recs[i - 1]->name, recs[i]->name) < 0);
    } else
        fprintf(stderr, "  directory: %s\n", err.msg);
    isw_records_free(recs, n);
    printf("record_fema: %d records, worst PGA deviation from MetaData.txt %.2g (relative)\n", nrec,
           worst);
    return check_report("record_fema");
}
