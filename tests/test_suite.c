/* test_suite.c - scaled record suites (suite.h): records from several specs come in the given
 * order with their names and sources, and each keeps the factor it has in the whole suite (the
 * log least-squares factor depends on its record alone); the studies' standard suite is the
 * requested count of records with plausible factors; a bad spec fails with the file named and
 * leaves the suite empty. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "isosweep/suite.h"

#define SPEC "synth:model=boore03,count=3,seed=5"

static isw_target *gb_target(void)
{
    isw_target *t = NULL;
    isw_err err = {ISW_OK, ""};
    if (isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &t, &err) != ISW_OK)
        fprintf(stderr, "target: %s\n", err.msg);
    return t;
}

/* Records 1 and 3 of the suite, given as two specs, against the whole suite. */
static void test_specs_in_order(void)
{
    const char *whole[] = {SPEC};
    const char *parts[] = {SPEC ":2", SPEC ":0"};
    isw_scale_opts o = isw_scale_opts_default();
    isw_suite all, two;
    isw_err err = {ISW_OK, ""};
    CHECK(isw_suite_from_specs(whole, 1, gb_target(), &o, &all, &err) == ISW_OK);
    CHECK(isw_suite_from_specs(parts, 2, gb_target(), &o, &two, &err) == ISW_OK);
    CHECK(all.nrec == 3 && two.nrec == 2);
    if (all.nrec == 3 && two.nrec == 2) {
        CHECK(strcmp(two.recs[0]->name, "synth-03") == 0);
        CHECK(strcmp(two.recs[1]->name, "synth-01") == 0);
        CHECK(strcmp(two.recs[0]->source, all.recs[2]->source) == 0);
        CHECK(memcmp(&two.factor[0], &all.factor[2], sizeof(double)) == 0);
        CHECK(memcmp(&two.factor[1], &all.factor[0], sizeof(double)) == 0);
        CHECK(two.factor == two.scale->factor && two.target != NULL);
        CHECK(all.misfit_max_pct == all.scale->misfit_max_pct);
        for (size_t i = 0; i < all.nrec; i++) /* a far-field record of 0.1-0.5 g to 1 g */
            CHECK(isfinite(all.factor[i]) && all.factor[i] > 1.0 && all.factor[i] < 20.0);
    }
    isw_suite_free(&all);
    isw_suite_free(&two);
    CHECK(all.recs == NULL && all.nrec == 0 && all.scale == NULL && all.target == NULL);
}

static void test_bad_spec(void)
{
    const char *specs[] = {SPEC, "/nonexistent/record.AT2"};
    isw_scale_opts o = isw_scale_opts_default();
    isw_suite s;
    isw_err err = {ISW_OK, ""};
    CHECK(isw_suite_from_specs(specs, 2, gb_target(), &o, &s, &err) == ISW_ERR_IO);
    CHECK(strstr(err.msg, "/nonexistent/record.AT2") != NULL);
    CHECK(s.recs == NULL && s.nrec == 0 && s.target == NULL);
    isw_suite_free(&s);
}

static void test_standard(void)
{
    isw_suite s;
    isw_err err = {ISW_OK, ""};
    isw_status st = isw_suite_standard(NULL, 3, &s, &err);
    CHECK(st == ISW_OK);
    if (st != ISW_OK) fprintf(stderr, "standard: %s\n", err.msg);
    CHECK(s.nrec == 3);
    for (size_t i = 0; st == ISW_OK && i < s.nrec; i++) /* matched records: close to 1 */
        CHECK(isfinite(s.factor[i]) && s.factor[i] > 0.5 && s.factor[i] < 2.0);
    CHECK(st != ISW_OK || strstr(s.target->name, "site III group 1") != NULL);
    isw_suite_free(&s);
}

int main(void)
{
    test_specs_in_order();
    test_bad_spec();
    test_standard();
    return check_report("suite");
}
