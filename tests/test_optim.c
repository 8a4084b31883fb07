/* test_optim.c - objective, constraint and weight parsing (errors name the problem), presets,
 * ranking with ties and constraints, the Pareto front on hand-made sets (checked against brute
 * force too), and probabilities from counts and from fits. */
#include "check.h"
#include "isosweep/optim.h"

/* Probabilities per case: P[measure][DS]. */
enum { PC = ISW_NMEASURES * ISW_NDS };
#define PI(m, k) (ISW_MEASURE_##m * ISW_NDS + (k))

/* The museum preset's three numbers: P(acc>DS1), P(disp>DS4), P(resid>DS2). */
static void set12(double *p, double a1, double d4, double r2)
{
    for (int j = 0; j < PC; j++)
        p[j] = 0.0;
    p[PI(ACC, 0)] = a1;
    p[PI(DISP, 3)] = d4;
    p[PI(RESID, 1)] = r2;
}

static void test_terms(void)
{
    isw_opt_term t;
    isw_err err = {0};
    char buf[32];
    CHECK(isw_opt_parse_term("P(acc>DS1)", &t, &err) == ISW_OK && t.measure == 0 && t.ds == 0);
    CHECK(isw_opt_parse_term(" p( displacement > ds3 ) ", &t, &err) == ISW_OK && t.measure == 1 &&
          t.ds == 2);
    CHECK(isw_opt_parse_term("resid", &t, &err) == ISW_OK && t.measure == 2 &&
          t.ds == ISW_OPT_MEAN);
    CHECK(isw_opt_parse_term("mean(Residual)", &t, &err) == ISW_OK && t.ds == ISW_OPT_MEAN);
    isw_opt_term_str(&t, buf, sizeof buf);
    CHECK(strcmp(buf, "mean(resid)") == 0);
    CHECK(isw_measure_parse("jerk") < 0); /* a measure word the table does not have */
    CHECK(isw_opt_parse_term("jerk>DS1", &t, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "unknown measure 'jerk'");
    CHECK(isw_opt_parse_term("P(acc>DS5)", &t, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "no damage state 'DS5' (DS1..DS4)");
    CHECK(isw_opt_parse_term("P(acc>DS1", &t, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "closing ')'");
    CHECK(isw_opt_parse_term("P(acc)", &t, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "needs a damage state");
    CHECK(isw_opt_parse_term("", &t, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "empty term");
}

static void test_weights(void)
{
    isw_opt_spec s;
    isw_err err = {0};
    isw_opt_spec_init(&s);
    CHECK(isw_opt_parse_weights("acc=1, disp=0.5, resid>DS2=2", &s, &err) == ISW_OK);
    CHECK(s.nterms == 3 && s.term[1].weight == 0.5 && s.term[2].ds == 1 && s.term[2].measure == 2);
    double p[PC];
    for (int j = 0; j < PC; j++)
        p[j] = 0.1 * (j + 1) / 1.3;
    double want = 1.0 * 0.25 * (p[PI(ACC, 0)] + p[PI(ACC, 1)] + p[PI(ACC, 2)] + p[PI(ACC, 3)]) +
                  0.5 * 0.25 * (p[PI(DISP, 0)] + p[PI(DISP, 1)] + p[PI(DISP, 2)] + p[PI(DISP, 3)]) +
                  2.0 * p[PI(RESID, 1)];
    CHECK_NEAR(isw_opt_objective(&s, p), want, 1e-15);
    p[PI(RESID, 1)] = NAN;
    CHECK(isnan(isw_opt_objective(&s, p)));

    CHECK(isw_opt_parse_weights("acc=x", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "weight 'x' is not a number");
    CHECK(isw_opt_parse_weights("acc=-1", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "negative");
    CHECK(isw_opt_parse_weights("acc", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "'acc' is not TERM=WEIGHT");
    CHECK(isw_opt_parse_weights("acc=1,acc=2", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "given twice");
    CHECK(isw_opt_parse_weights("speed=1", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "unknown measure 'speed'");
    CHECK(isw_opt_parse_weights(",", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "no terms");
    CHECK(s.nterms == 3); /* a failed parse leaves the spec alone */
}

static void test_constraints(void)
{
    isw_opt_spec s;
    isw_err err = {0};
    isw_opt_spec_init(&s);
    CHECK(isw_opt_add_constraint("P(resid>DS1)<=0.05", &s, &err) == ISW_OK);
    CHECK(s.ncons == 1 && s.con[0].cmp == ISW_OPT_LE && s.con[0].bound == 0.05 &&
          s.con[0].term.measure == 2 && s.con[0].term.ds == 0);
    CHECK(strcmp(s.con[0].text, "P(resid>DS1)<=0.05") == 0);
    CHECK(isw_opt_add_constraint("disp>DS3 < 10%", &s, &err) == ISW_OK);
    CHECK(s.con[1].cmp == ISW_OPT_LT && fabs(s.con[1].bound - 0.1) < 1e-15 &&
          s.con[1].term.ds == 2);
    CHECK(isw_opt_add_constraint("acc >= 0.2", &s, &err) == ISW_OK);
    CHECK(s.con[2].cmp == ISW_OPT_GE && s.con[2].term.ds == ISW_OPT_MEAN);
    CHECK(isw_opt_add_constraint("mean(acc)>0", &s, &err) == ISW_OK && s.con[3].cmp == ISW_OPT_GT);
    CHECK(s.ncons == 4);

    CHECK(isw_opt_add_constraint("P(resid>DS1)", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "no comparison");
    CHECK(isw_opt_add_constraint("P(resid>DS1)<=", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "no bound");
    CHECK(isw_opt_add_constraint("P(resid>DS1)<=abc", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "bound 'abc' is not a number");
    CHECK(isw_opt_add_constraint("P(resid>DS1)<=1.5", &s, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "not a probability");
    CHECK(isw_opt_add_constraint("P(rsid>DS1)<=0.1", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "unknown measure 'rsid'");
    CHECK(isw_opt_add_constraint("P(resid>DS0)<=0.1", &s, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "no damage state 'DS0'");
    CHECK(s.ncons == 4);

    double p[PC];
    set12(p, 0.3, 0.2, 0.01);
    isw_opt_spec f;
    isw_opt_spec_init(&f);
    CHECK(isw_opt_add_constraint("P(resid>DS2)<=0.01", &f, &err) == ISW_OK);
    CHECK(isw_opt_add_constraint("P(disp>DS4)<0.2", &f, &err) == ISW_OK);
    size_t v = 99;
    CHECK(isw_opt_feasible(&f, p, &v) == 0 && v == 1); /* 0.2 < 0.2 fails: strict */
    p[PI(DISP, 3)] = 0.19;
    CHECK(isw_opt_feasible(&f, p, &v) == 1);
    p[9] = NAN;
    CHECK(isw_opt_feasible(&f, p, &v) == 0 && v == 0);
    for (int i = 0; i < ISW_OPT_MAX_CONS - 2; i++)
        CHECK(isw_opt_add_constraint("acc<=1", &f, &err) == ISW_OK);
    CHECK(isw_opt_add_constraint("acc<=1", &f, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "more than");
}

static void test_presets_rank(void)
{
    isw_opt_spec s;
    isw_err err = {0};
    CHECK(isw_opt_preset("museum", &s, &err) == ISW_OK);
    CHECK(strcmp(s.name, "museum") == 0 && s.nterms == 2 && s.term[0].measure == 0 &&
          s.term[0].ds == 0 && s.term[1].ds == ISW_OPT_MEAN && s.term[1].weight == 0.1 &&
          s.ncons == 2);
    CHECK(isw_opt_preset("office", &s, &err) == ISW_ERR_USAGE);
    CHECK_STR_CONTAINS(err.msg, "no preset 'office'");
    CHECK(isw_opt_preset("museum", &s, &err) == ISW_OK);

    /* Five cases: (acc DS1, disp DS4, resid DS2); bounds disp <= 0.10, resid <= 0.20. */
    double p[5 * PC];
    set12(p + 0, 0.30, 0.05, 0.00);
    set12(p + PC, 0.10, 0.50, 0.00);     /* best acceleration, fails the displacement bound */
    set12(p + 2 * PC, 0.20, 0.10, 0.20); /* on both bounds (<=): feasible */
    set12(p + 3 * PC, 0.20, 0.02, 0.05); /* ties case 2: index decides */
    set12(p + 4 * PC, 0.25, 0.05, 0.21); /* fails the residual bound */
    double obj[5];
    size_t order[5], nf = 0;
    CHECK(isw_opt_rank(&s, p, 5, obj, order, &nf, &err) == ISW_OK);
    CHECK(nf == 3);
    CHECK(order[0] == 2 && order[1] == 3 && order[2] == 0);
    CHECK_NEAR(obj[1], 0.10 + 0.1 * 0.10 / 4, 1e-15);
    CHECK_NEAR(obj[4], 0.25 + 0.1 * 0.25 / 4, 1e-15);

    isw_opt_term crit[ISW_NMEASURES];
    isw_opt_pareto_criteria(&s, crit);
    CHECK(crit[0].ds == 0 && crit[1].ds == 3 && crit[2].ds == 1);
    CHECK(isw_opt_preset("displacement", &s, &err) == ISW_OK);
    isw_opt_pareto_criteria(&s, crit);
    CHECK(crit[0].ds == 2 && crit[1].ds == ISW_OPT_MEAN && crit[2].ds == ISW_OPT_MEAN);

    /* Nobody feasible: ordered by how far they miss, then J. */
    CHECK(isw_opt_preset("museum", &s, &err) == ISW_OK);
    set12(p + 2 * PC, 0.20, 0.15, 0.10); /* misses by 0.05 */
    set12(p + 3 * PC, 0.20, 0.12, 0.22); /* misses by 0.02 + 0.02 */
    set12(p + 0, 0.10, 0.20, 0.00);      /* misses by 0.10 */
    CHECK_NEAR(isw_opt_violation(&s, p + 3 * PC), 0.04, 1e-12);
    CHECK(isw_opt_violation(&s, p + 4 * PC) > 0);
    CHECK(isw_opt_rank(&s, p, 5, obj, order, &nf, &err) == ISW_OK && nf == 0);
    CHECK(isw_opt_rank_violation(&s, p, 5, order, &nf, &err) == ISW_OK && nf == 5);
    CHECK(order[0] == 4 && order[1] == 3 && order[2] == 2 && order[3] == 0 && order[4] == 1);
    p[4 * PC + PI(RESID, 1)] = NAN;
    CHECK(isinf(isw_opt_violation(&s, p + 4 * PC)));

    isw_opt_spec e;
    isw_opt_spec_init(&e);
    CHECK(isw_opt_rank(&e, p, 5, obj, order, &nf, &err) == ISW_ERR_USAGE);
}

static int brute_dominated(const double *pts, size_t n, size_t i)
{
    for (size_t j = 0; j < n; j++) {
        if (j == i) continue;
        int le = 1, lt = 0;
        for (size_t d = 0; d < 3; d++) {
            le &= pts[j * 3 + d] <= pts[i * 3 + d];
            lt |= pts[j * 3 + d] < pts[i * 3 + d];
        }
        if (le && lt) return 1;
    }
    return 0;
}

static void test_pareto(void)
{
    /* Hand-made: front = {0, 1, 2, 5 (duplicate of 2)}; 3 dominated by 0; 4 by 1; 6 NaN. */
    const double pts[] = {0.1, 0.5, 0.3, 0.5, 0.1, 0.3, 0.3, 0.3, 0.1, 0.2, 0.5,
                          0.3, 0.5, 0.2, 0.4, 0.3, 0.3, 0.1, NAN, 0.0, 0.0};
    unsigned char front[7];
    size_t nf = 0;
    isw_err err = {0};
    CHECK(isw_opt_pareto(pts, 7, 3, NULL, front, &nf, &err) == ISW_OK);
    CHECK(nf == 4);
    CHECK(front[0] && front[1] && front[2] && !front[3] && !front[4] && front[5] && !front[6]);
    /* Without case 0, case 3 joins the front. */
    const unsigned char consider[7] = {0, 1, 1, 1, 1, 1, 1};
    CHECK(isw_opt_pareto(pts, 7, 3, consider, front, &nf, &err) == ISW_OK);
    CHECK(nf == 4 && !front[0] && front[3]);

    /* A pseudo-random cloud against brute force. */
    enum { N = 300 };
    static double cloud[N * 3];
    unsigned long x = 12345;
    for (int i = 0; i < N * 3; i++) {
        x = x * 6364136223846793005UL + 1442695040888963407UL;
        cloud[i] = (double)((x >> 33) % 50) / 50.0; /* coarse: many ties */
    }
    static unsigned char fr[N];
    CHECK(isw_opt_pareto(cloud, N, 3, NULL, fr, &nf, &err) == ISW_OK);
    int agree = 1;
    size_t count = 0;
    for (size_t i = 0; i < N; i++) {
        agree &= fr[i] == !brute_dominated(cloud, N, i);
        count += fr[i];
    }
    CHECK(agree && count == nf && nf > 0);
}

static void test_probs(void)
{
    /* 2 cases x 3 levels, 10 records. */
    uint32_t counts[2 * 3 * PC];
    for (int c = 0; c < 2; c++)
        for (int l = 0; l < 3; l++)
            for (int j = 0; j < PC; j++)
                counts[(c * 3 + l) * PC + j] = (uint32_t)((c + 1) * l + (j % ISW_NDS == 0));
    const double lev[3] = {0.2, 0.4, 0.6};
    double p[2 * PC];
    CHECK(isw_opt_probs_counts(counts, 2, lev, 3, 10, 0.4, 0.4, p) == 1);
    CHECK_NEAR(p[0], 0.2, 1e-15);
    CHECK_NEAR(p[PC + 1], 0.2, 1e-15);
    CHECK(isw_opt_probs_counts(counts, 2, lev, 3, 10, 0.3, 1.0, p) == 2);
    CHECK_NEAR(p[PC + 0], (2 + 1 + 4 + 1) / 20.0, 1e-15);
    CHECK(isw_opt_probs_counts(counts, 2, lev, 3, 10, 0.7, 1.0, p) == 0);

    isw_frag fits[PC];
    for (int j = 0; j < PC; j++)
        fits[j] = (isw_frag){0.5, 0.4, -1, 0, 1};
    fits[3].flags = ISW_FRAG_NEVER;
    fits[3].theta_g = fits[3].beta = NAN;
    fits[4].flags = ISW_FRAG_DECREASING;
    fits[4].theta_g = fits[4].beta = NAN;
    double x[2] = {0.5, 0.5};
    double q[PC];
    isw_opt_probs_fitted(fits, 1, x, 2, q);
    CHECK_NEAR(q[0], 0.5, 1e-15);
    CHECK(q[3] == 0.0 && isnan(q[4]));
}

int main(void)
{
    test_terms();
    test_weights();
    test_constraints();
    test_presets_rank();
    test_pareto();
    test_probs();
    return check_report("optim");
}
