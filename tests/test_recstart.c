/* test_recstart.c - the start-large variants of a record (recstart.h): names, lengths, samples
 * and errors. */
#include "check.h"
#include "isosweep/recstart.h"

int main(void)
{
    enum { N = 1000 };
    double a[N];
    for (int i = 0; i < N; i++)
        a[i] = 0.001 * (double)(i % 37) * (i % 2 ? 1.0 : -1.0);
    a[0] = 0.0;
    a[400] = -0.9; /* the PGA, negative; a tie of |value| later does not move it */
    a[700] = 0.9;
    isw_record *rec = NULL, *v = NULL;
    isw_err err = {0};
    CHECK(isw_record_create("r1", "dir/r1.txt", 0.005, a, N, &rec, &err) == ISW_OK);
    if (!rec) return check_report("recstart");

    CHECK(isw_recstart_make(rec, ISW_RECSTART_PEAK, &v, &err) == ISW_OK);
    CHECK(v && strcmp(v->name, "r1@peak") == 0 && v->npts == N - 400 && v->dt_s == 0.005);
    CHECK(v && v->acc_g[0] == -0.9 && v->acc_g[300] == 0.9 && v->acc_g[1] == a[401]);
    CHECK_STR_CONTAINS(v ? v->source : NULL, "dir/r1.txt (peak variant)");
    isw_record_free(v);

    CHECK(isw_recstart_make(rec, ISW_RECSTART_STEP, &v, &err) == ISW_OK);
    CHECK(v && strcmp(v->name, "r1+step") == 0 && v->npts == N);
    if (v) {
        CHECK(v->acc_g[0] == 0.25 * 0.9); /* a_g(0) = acc(0) + 0.25 PGA */
        CHECK_NEAR(v->acc_g[200], a[200] + 0.225 * exp(-1.0), 1e-15); /* t = 1 s */
        CHECK_NEAR(v->acc_g[N - 1], a[N - 1] + 0.225 * exp(-(N - 1) * 0.005), 1e-15);
    }
    isw_record_free(v);

    CHECK(isw_recstart_make(rec, ISW_RECSTART_SHORT, &v, &err) == ISW_OK);
    /* 2 s at 0.005 s: 401 samples from the peak on */
    CHECK(v && strcmp(v->name, "r1@peak-2s") == 0 && v->npts == 401 && v->acc_g[0] == -0.9);
    isw_record_free(v);

    /* a peak near the end: the short variant keeps what there is, at least the one sample */
    a[999] = 5.0;
    isw_record *late = NULL;
    CHECK(isw_record_create("late", "x", 0.01, a, N, &late, &err) == ISW_OK);
    CHECK(isw_recstart_make(late, ISW_RECSTART_SHORT, &v, &err) == ISW_OK);
    CHECK(v && v->npts == 1 && v->acc_g[0] == 5.0);
    isw_record_free(v);
    isw_record_free(late);

    CHECK(isw_recstart_make(rec, (isw_recstart_kind)7, &v, &err) == ISW_ERR_RANGE && !v);
    CHECK_STR_CONTAINS(err.msg, "r1: unknown start variant");
    isw_record *zero = NULL;
    CHECK(isw_record_create("z", "x", 0.01, NULL, 10, &zero, &err) == ISW_OK);
    CHECK(isw_recstart_make(zero, ISW_RECSTART_PEAK, &v, &err) == ISW_ERR_RANGE && !v);
    CHECK_STR_CONTAINS(err.msg, "z: no start variant");
    CHECK(strcmp(isw_recstart_kind_name(ISW_RECSTART_STEP), "step") == 0);
    CHECK(isw_recstart_kind_name((isw_recstart_kind)9) == NULL);
    isw_record_free(zero);
    isw_record_free(rec);
    return check_report("recstart");
}
