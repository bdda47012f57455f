/* opt/: sorting, crowding, hypervolume, IGD+, ranking, NSGA-II quality,
 * determinism across threads, checkpoint/resume.
 * Over 600 lines: the optimizer's suite, one group of cases per opt/
 * module sharing the test problems (ZDT, DTLZ) and their reference fronts.
 */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "archive.h"
#include "checkpoint.h"
#include "nsga2.h"
#include "nsga2_impl.h"
#include "pareto.h"
#include "rank.h"
#include "rng.h"
#include "seeding.h"
#include "testprob.h"

static void sort_hand_made(void **state)
{
    (void)state;
    /* front 0: (1,4) (2,2) (4,1); front 1: (3,3) (5,2); front 2: (5,5) */
    const double f[] = {3, 3, 1, 4, 5, 5, 2, 2, 5, 2, 4, 1};
    int rank[6];
    assert_int_equal(pareto_sort(f, NULL, 6, 2, rank, NULL), 3);
    const int want[] = {1, 0, 2, 0, 1, 0};
    assert_memory_equal(rank, want, sizeof want);
    /* constraint-domination: an infeasible point ranks behind every feasible one */
    const double cv[] = {0, 0, 0, 0, 0, 0.5};
    const double g[] = {3, 3, 1, 4, 5, 5, 2, 2, 5, 2, 0, 0};
    assert_int_equal(pareto_sort(g, cv, 6, 2, rank, NULL), 4);
    assert_int_equal(rank[5], 3);
    assert_int_equal(pareto_compare((double[]){9, 9}, 0, (double[]){0, 0}, 1, 2), 1);
    assert_int_equal(pareto_compare((double[]){0, 0}, 2, (double[]){0, 0}, 1, 2), -1);
}

static void crowding_hand_made(void **state)
{
    (void)state;
    const double f[] = {0, 4, 1, 2, 3, 1, 4, 0};
    const int idx[] = {0, 1, 2, 3};
    double d[4];
    assert_int_equal(pareto_crowding(f, 2, idx, 4, d, NULL), SO_OK);
    assert_true(isinf(d[0]) && isinf(d[3]));
    /* point 1: (3-0)/4 + (4-1)/4 = 1.5; point 2: (4-1)/4 + (2-0)/4 = 1.25 */
    assert_close(d[1], 1.5, 1e-14, 0);
    assert_close(d[2], 1.25, 1e-14, 0);
}

/* exact hypervolume by brute force on the grid of all coordinates */
static double hv_brute(const double *f, int n, int m, const double *ref)
{
    double *c[3];
    int nc[3];
    for (int j = 0; j < m; j++) {
        c[j] = malloc(sizeof(double) * (size_t)(n + 1));
        nc[j] = 0;
        for (int i = 0; i < n; i++)
            if (f[i * m + j] < ref[j])
                c[j][nc[j]++] = f[i * m + j];
        c[j][nc[j]++] = ref[j];
        for (int a = 1; a < nc[j]; a++) /* sort */
            for (int b = a; b > 0 && c[j][b] < c[j][b - 1]; b--) {
                double t = c[j][b];
                c[j][b] = c[j][b - 1];
                c[j][b - 1] = t;
            }
    }
    double vol = 0;
    int nz = m == 3 ? nc[2] - 1 : 1;
    for (int a = 0; a + 1 < nc[0]; a++)
        for (int b = 0; b + 1 < nc[1]; b++)
            for (int k = 0; k < nz; k++) {
                double lo[3] = {c[0][a], c[1][b], m == 3 ? c[2][k] : 0};
                int covered = 0;
                for (int i = 0; i < n && !covered; i++) {
                    int in = 1;
                    for (int j = 0; j < m; j++)
                        in &= f[i * m + j] <= lo[j] && f[i * m + j] < ref[j];
                    covered = in;
                }
                if (covered)
                    vol += (c[0][a + 1] - c[0][a]) * (c[1][b + 1] - c[1][b]) *
                           (m == 3 ? c[2][k + 1] - c[2][k] : 1);
            }
    for (int j = 0; j < m; j++)
        free(c[j]);
    return vol;
}

static void hypervolume_closed_forms(void **state)
{
    (void)state;
    const double r2[] = {1, 1}, r3[] = {1, 1, 1};
    assert_close(pareto_hypervolume((double[]){0.5, 0.5}, 1, 2, r2), 0.25, 1e-15, 0);
    /* two points (0.2, 0.6), (0.6, 0.2): 0.8*0.4 + 0.4*0.8 - 0.4*0.4 = 0.48 */
    assert_close(pareto_hypervolume((double[]){0.2, 0.6, 0.6, 0.2}, 2, 2, r2), 0.48, 1e-14, 0);
    /* a point outside the reference adds nothing; a dominated one neither */
    assert_close(pareto_hypervolume((double[]){0.5, 0.5, 1.5, 0.1, 0.7, 0.7}, 3, 2, r2), 0.25,
                 1e-15, 0);
    assert_close(pareto_hypervolume((double[]){0.5, 0.5, 0.5}, 1, 3, r3), 0.125, 1e-15, 0);
    /* three axis points of a 3-D staircase: 3 boxes overlapping */
    const double p[] = {0, 0.5, 0.5, 0.5, 0, 0.5, 0.5, 0.5, 0};
    assert_close(pareto_hypervolume(p, 3, 3, r3), 0.5, 1e-14, 0);
    /* a dense sample of the linear front x + y = 1 approaches 1 - 1/2 */
    double lin[2 * 2001];
    for (int i = 0; i <= 2000; i++) {
        lin[2 * i] = i / 2000.0;
        lin[2 * i + 1] = 1 - i / 2000.0;
    }
    assert_close(pareto_hypervolume(lin, 2001, 2, (double[]){1, 1}), 0.5, 1e-3, 0);
}

static void hypervolume_random_vs_brute(void **state)
{
    (void)state;
    opt_rng_t r;
    opt_rng_seed(&r, 42, 0, 0);
    for (int trial = 0; trial < 40; trial++) {
        int m = 2 + trial % 2, n = 1 + opt_rng_int(&r, 25);
        double f[3 * 25], ref[3] = {1, 1, 1};
        for (int i = 0; i < n * m; i++)
            f[i] = opt_rng_uniform(&r) * 1.1; /* some points beyond the reference */
        if (trial % 5 == 0)                   /* ties */
            for (int i = 0; i < n * m; i++)
                f[i] = floor(f[i] * 4) / 4;
        assert_close(pareto_hypervolume(f, n, m, ref), hv_brute(f, n, m, ref), 1e-12, 1e-15);
    }
}

static void igd_plus_and_filter(void **state)
{
    (void)state;
    const double ref[] = {0, 1, 1, 0};
    assert_close(pareto_igd_plus(ref, 2, ref, 2, 2), 0, 0, 0);
    /* an approximation 0.1 worse in f1 everywhere: IGD+ = 0.1 */
    const double a[] = {0.1, 1, 1.1, 0};
    assert_close(pareto_igd_plus(a, 2, ref, 2, 2), 0.1, 1e-14, 0);
    /* better points do not count against it (the "+") */
    const double b[] = {-1, -1};
    assert_close(pareto_igd_plus(b, 1, ref, 2, 2), 0, 0, 0);
    const double f[] = {1, 1, 0, 2, 2, 2, 1, 1};
    int out[4];
    assert_int_equal(pareto_filter(f, NULL, 4, 2, out, NULL), 2); /* duplicate kept once */
    assert_int_equal(out[0], 0);
    assert_int_equal(out[1], 1);
}

/* the sorted filter against the O(n^2) definition, ties and constraints included */
static void filter_vs_brute(void **state)
{
    (void)state;
    opt_rng_t r;
    opt_rng_seed(&r, 9, 0, 0);
    for (int trial = 0; trial < 30; trial++) {
        int m = 2 + trial % 2, n = 1 + opt_rng_int(&r, 60);
        double f[3 * 60], cv[60];
        for (int i = 0; i < n * m; i++)
            f[i] = floor(opt_rng_uniform(&r) * 5); /* many ties */
        for (int i = 0; i < n; i++)
            cv[i] = opt_rng_uniform(&r) < 0.2 ? 1.0 : 0.0;
        int got[60], ng = pareto_filter(f, cv, n, m, got, NULL), want[60], nw = 0;
        for (int i = 0; i < n; i++) {
            if (cv[i] > 0)
                continue;
            int dom = 0;
            for (int j = 0; j < n && !dom; j++)
                dom = cv[j] <= 0 && j != i &&
                      (pareto_compare(f + j * m, 0, f + i * m, 0, m) > 0 ||
                       (j < i && !memcmp(f + j * m, f + i * m, sizeof(double) * m)));
            if (!dom)
                want[nw++] = i;
        }
        assert_int_equal(ng, nw);
        assert_memory_equal(got, want, sizeof(int) * (size_t)nw);
    }
}

static void minkowski_eq10(void **state)
{
    (void)state;
    const double f[] = {3, 4, 1, 1, 0, 5};
    const double p0[] = {0, 0};
    double d[3];
    rank_minkowski(f, 3, 2, p0, 2, 0, d);
    assert_close(d[0], 5, 1e-14, 0);
    assert_close(d[1], sqrt(2), 1e-14, 0);
    rank_minkowski(f, 3, 2, p0, 1, 0, d);
    assert_close(d[0], 7, 1e-14, 0);
    rank_minkowski(f, 3, 2, p0, INFINITY, 0, d);
    assert_close(d[0], 4, 1e-14, 0);
    assert_close(d[2], 5, 1e-14, 0);
    int order[3];
    rank_minkowski(f, 3, 2, p0, 2, 0, d);
    rank_order(d, 3, order);
    assert_int_equal(order[0], 1);
    /* normalized by the ideal-nadir range: (3,4) -> (1, 0.75) */
    rank_minkowski(f, 3, 2, (double[]){0, 1}, 2, 1, d);
    assert_close(d[0], sqrt(1 + 0.75 * 0.75), 1e-14, 0);
    double s[3];
    rank_weighted_sum(f, 3, 2, (double[]){0.5, 0.5}, 0, s);
    assert_close(s[0], 3.5, 1e-14, 0);
}

static double run_hv(const char *name, int pop, int gens, uint64_t seed, int threads)
{
    opt_problem_t p;
    assert_int_equal(testprob_setup(name, 0, 0, &p, NULL), 0);
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = pop;
    o.generations = gens;
    o.seed = seed;
    o.threads = threads;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    nsga2_run(s);
    const double *x, *f;
    int n = nsga2_front(s, &x, &f, NULL);
    double ref[3] = {1.1, 1.1, 1.1};
    double hv = pareto_hypervolume(f, n, p.nobj, ref);
    nsga2_free(s);
    return hv;
}

static void zdt1_quality(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        double hv = run_hv("zdt1", 100, 200, seed, 1);
        print_message("ZDT1 seed %llu: HV %.6f (front %.6f)\n", (unsigned long long)seed, hv,
                      testprob_front_hv("zdt1", 2));
        assert_true(hv >= 0.865);
        assert_true(hv <= testprob_front_hv("zdt1", 2) + 1e-6);
    }
}

static void dtlz2_quality(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        double hv = run_hv("dtlz2", 100, 300, seed, 2);
        print_message("DTLZ2 seed %llu: HV %.6f (front %.6f)\n", (unsigned long long)seed, hv,
                      testprob_front_hv("dtlz2", 3));
        assert_true(hv >= 0.67);
        assert_true(hv <= testprob_front_hv("dtlz2", 3) + 1e-6);
    }
}

static void constrained_keeps_feasible(void **state)
{
    (void)state;
    opt_problem_t p;
    assert_int_equal(testprob_setup("bnh", 0, 0, &p, NULL), 0);
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 40;
    o.generations = 30;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    int feasible_seen = 0;
    while (nsga2_step(s) == NSGA2_RUNNING || nsga2_generation(s) <= o.generations) {
        const double *x, *f, *g;
        const int *st;
        int n = nsga2_population(s, &x, &f, &g, &st);
        int nfeas = 0;
        for (int i = 0; i < n; i++)
            nfeas += g[2 * i] <= 0 && g[2 * i + 1] <= 0;
        /* once the population holds feasible designs, infeasible ones only fill the
         * places feasible ones cannot: with more than N feasible in parents +
         * offspring, none survives */
        if (feasible_seen >= n)
            assert_int_equal(nfeas, n);
        feasible_seen = nfeas;
        if (nsga2_generation(s) >= o.generations)
            break;
    }
    const double *x, *f, *g;
    int na = nsga2_front(s, &x, &f, &g);
    assert_true(na > 10);
    for (int i = 0; i < na; i++)
        assert_true(g[2 * i] <= 0 && g[2 * i + 1] <= 0);
    nsga2_free(s);
}

/* a discrete problem: levels of a 4-variable toy with 2 objectives */
static int toy_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)worker;
    if (ctx)
        atomic_fetch_add((atomic_long *)ctx, 1); /* calls actually made */
    double a = x[0] / 9, b = x[1] / 9, c = x[2] / 4, d = x[3] / 4;
    f[0] = a + 0.1 * c * c;
    f[1] = (1 - a) * (1 + b) + 0.1 * (d - c) * (d - c);
    g[0] = 0.3 - (a + b);                                    /* a + b >= 0.3 */
    return x[0] == 9 && x[1] == 9 && x[2] == 4 && x[3] == 4; /* one design "fails" */
}

static opt_problem_t toy(void)
{
    opt_problem_t p = {0};
    p.nvar = 4;
    p.nobj = 2;
    p.ncon = 1;
    p.levels[0] = p.levels[1] = 10;
    p.levels[2] = p.levels[3] = 5;
    p.eval = toy_eval;
    return p;
}

static void write_front(nsga2_t *s, char **buf, size_t *len)
{
    FILE *f = open_memstream(buf, len);
    const double *x, *fo;
    int n = nsga2_front(s, &x, &fo, NULL);
    for (int i = 0; i < n; i++)
        fprintf(f, "%a %a %a %a %a %a\n", x[4 * i], x[4 * i + 1], x[4 * i + 2], x[4 * i + 3],
                fo[2 * i], fo[2 * i + 1]);
    const double *px, *pf;
    int np = nsga2_population(s, &px, &pf, NULL, NULL);
    for (int i = 0; i < np; i++)
        fprintf(f, "p %a %a %a %a\n", px[4 * i], px[4 * i + 1], px[4 * i + 2], px[4 * i + 3]);
    fprintf(f, "unique %ld\n", nsga2_progress(s)->unique);
    fclose(f);
}

static void same_seed_any_threads(void **state)
{
    (void)state;
    char *ref = NULL;
    size_t rlen = 0;
    for (int threads = 1; threads <= 4; threads *= 2) {
        opt_problem_t p = toy();
        atomic_long calls = 0;
        p.ctx = &calls;
        nsga2_options_t o;
        nsga2_default_options(&o);
        o.population = 20;
        o.generations = 15;
        o.seed = 7;
        o.threads = threads;
        o.pareto_fraction = 0.35;
        nsga2_t *s = NULL;
        assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
        nsga2_run(s);
        char *buf;
        size_t len;
        write_front(s, &buf, &len);
        /* memo: no design twice */
        const opt_memo_t *m = nsga2_memo(s);
        assert_int_equal(opt_memo_count(m), nsga2_progress(s)->unique);
        assert_int_equal(atomic_load(&calls), nsga2_progress(s)->unique);
        assert_true(nsga2_progress(s)->unique <= nsga2_progress(s)->evaluations);
        for (int i = 0; i < opt_memo_count(m); i++)
            for (int j = 0; j < i; j++)
                assert_true(memcmp(opt_memo_x(m, i), opt_memo_x(m, j), 4 * sizeof(double)));
        if (!ref) {
            ref = buf;
            rlen = len;
        } else {
            assert_int_equal(len, rlen);
            assert_memory_equal(buf, ref, len);
            free(buf);
        }
        nsga2_free(s);
    }
    free(ref);
}

static void checkpoint_resume_identical(void **state)
{
    (void)state;
    opt_problem_t p = toy();
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 20;
    o.generations = 12;
    o.seed = 3;
    o.threads = 2;
    nsga2_t *full = NULL, *part = NULL, *resumed = NULL;
    assert_int_equal(nsga2_create(&p, &o, &full, NULL), 0);
    nsga2_run(full);
    char *a, *b;
    size_t la, lb;
    write_front(full, &a, &la);

    assert_int_equal(nsga2_create(&p, &o, &part, NULL), 0);
    for (int k = 0; k <= 5; k++)
        nsga2_step(part); /* initial population + 5 generations */
    char path[] = "/tmp/shockopt_ckpt_XXXXXX";
    int fd = mkstemp(path);
    FILE *f = fdopen(fd, "w");
    assert_int_equal(nsga2_save(part, f, NULL), 0);
    fclose(f);
    nsga2_free(part);

    assert_int_equal(nsga2_create(&p, &o, &resumed, NULL), 0);
    err_t err = {0};
    if (nsga2_load(resumed, path, &err))
        fail_msg("%s", err.msg);
    assert_int_equal(nsga2_generation(resumed), 5);
    nsga2_run(resumed);
    write_front(resumed, &b, &lb);
    assert_int_equal(lb, la);
    assert_memory_equal(a, b, la);
    assert_int_equal(nsga2_progress(resumed)->unique, nsga2_progress(full)->unique);
    free(a);
    free(b);
    nsga2_free(full);
    nsga2_free(resumed);
    unlink(path);
}

static void cancel_stops(void **state)
{
    (void)state;
    opt_problem_t p = toy();
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 20;
    o.generations = 50;
    atomic_int cancel = 0;
    o.cancel = &cancel;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    nsga2_step(s);
    nsga2_step(s);
    atomic_store(&cancel, 1);
    assert_int_equal(nsga2_step(s), NSGA2_CANCELLED);
    assert_int_equal(nsga2_generation(s), 1); /* the last complete population stays */
    const double *x, *f;
    assert_true(nsga2_front(s, &x, &f, NULL) > 0);
    nsga2_free(s);
}

static void weighted_sum_seeding(void **state)
{
    (void)state;
    opt_problem_t p = toy();
    atomic_long calls = 0;
    p.ctx = &calls;
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 20;
    o.generations = 10;
    o.seed = 11;
    o.threads = 2;
    opt_memo_t *cache = NULL;
    assert_int_equal(opt_memo_create(4, 2, 1, &cache, NULL), 0);
    double seeds[3 * 4];
    int ns = opt_weighted_sum_seeds(&p, &o, 12, 6, seeds, cache, NULL);
    assert_true(ns >= 2);
    /* the f0-alone seed is the best feasible f0 among everything evaluated: f0 = 0 needs
     * a = 0 and c = 0 (b >= 0.3 keeps it feasible), which such a run finds */
    double f[2], g[1];
    toy_eval(NULL, 0, seeds, f, g);
    assert_true(g[0] <= 0);
    assert_close(f[0], 0.0, 0, 1e-12);
    assert_int_equal(atomic_load(&calls), opt_memo_count(cache));
    /* the main run imports the cache: no design is evaluated twice */
    long before = atomic_load(&calls);
    o.n_initial = ns;
    o.initial = seeds;
    o.warm = cache;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    nsga2_run(s);
    assert_int_equal(nsga2_progress(s)->unique, atomic_load(&calls));
    assert_int_equal(opt_memo_count(nsga2_memo(s)), atomic_load(&calls));
    assert_true(atomic_load(&calls) >= before);
    /* the seed is on the final front or dominated by it: the run never loses it */
    const double *ax, *af;
    int na = nsga2_front(s, &ax, &af, NULL);
    double best0 = INFINITY;
    for (int i = 0; i < na; i++)
        best0 = fmin(best0, af[2 * i]);
    assert_close(best0, 0.0, 0, 1e-12);
    nsga2_free(s);
    opt_memo_free(cache);
}

/* ---- issue 10: sort, archive, progress HV, ranking, seeding ties ---- */

/* Deb's definition: front k = the points dominated only by points of fronts < k */
static void sort_brute(const double *f, const double *cv, int n, int m, int *rank)
{
    int *done = calloc((size_t)n, sizeof(int));
    for (int k = 0, left = n; left > 0; k++) {
        int *now = calloc((size_t)n, sizeof(int));
        for (int i = 0; i < n; i++) {
            if (done[i])
                continue;
            int dom = 0;
            for (int j = 0; j < n && !dom; j++)
                dom = !done[j] && pareto_compare(f + j * m, cv[j], f + i * m, cv[i], m) > 0;
            now[i] = !dom;
        }
        for (int i = 0; i < n; i++)
            if (now[i]) {
                rank[i] = k;
                done[i] = 1;
                left--;
            }
        free(now);
    }
    free(done);
}

static void sort_vs_brute(void **state)
{
    (void)state;
    opt_rng_t r;
    opt_rng_seed(&r, 17, 0, 0);
    pareto_ws_t *ws = NULL;
    assert_int_equal(pareto_ws_create(80, &ws, NULL), 0);
    for (int trial = 0; trial < 60; trial++) {
        int m = 2 + trial % 3, n = 1 + opt_rng_int(&r, 80);
        double f[4 * 80], cv[80];
        for (int i = 0; i < n * m; i++)
            f[i] = trial % 4 ? opt_rng_uniform(&r) : floor(opt_rng_uniform(&r) * 4); /* ties */
        for (int i = 0; i < n; i++)
            cv[i] = opt_rng_uniform(&r) < 0.2 ? floor(opt_rng_uniform(&r) * 3) + 0.5 : 0.0;
        int got[80], want[80];
        sort_brute(f, cv, n, m, want);
        int nf = pareto_sort_ws(ws, f, cv, n, m, got), maxr = 0;
        assert_memory_equal(got, want, sizeof(int) * (size_t)n);
        for (int i = 0; i < n; i++)
            maxr = want[i] > maxr ? want[i] : maxr;
        assert_int_equal(nf, maxr + 1);
    }
    assert_int_equal(pareto_sort_ws(ws, (double[4 * 81]){0}, NULL, 81, 2, (int[81]){0}), -1);
    pareto_ws_free(ws);
}

/* the archive against the O(n^2) definition: every point offered, the
 * non-dominated ones kept (of equal ones the first), in the order offered */
static void archive_vs_brute(void **state)
{
    (void)state;
    opt_rng_t r;
    opt_rng_seed(&r, 23, 0, 0);
    enum { NMAX = 1500 };
    double *f = malloc(sizeof(double) * 4 * NMAX), *x = malloc(sizeof(double) * NMAX);
    for (int trial = 0; trial < 12; trial++) {
        int m = 2 + trial % 3, n = trial < 6 ? 1 + opt_rng_int(&r, 200) : NMAX;
        for (int i = 0; i < n; i++) {
            x[i] = i;
            double s = 0;
            for (int j = 0; j < m; j++) {
                double v = opt_rng_uniform(&r);
                f[i * m + j] = trial % 2 ? floor(v * 6) : v; /* ties, copies */
                s += f[i * m + j];
            }
            if (trial >= 6) /* near a front: many points survive a while */
                for (int j = 0; j < m; j++)
                    f[i * m + j] /= s > 0 ? 0.5 * s + 0.5 : 1;
        }
        opt_archive_t *a = NULL;
        assert_int_equal(opt_archive_create(1, m, 0, &a, NULL), 0);
        const double *ax, *af;
        for (int i = 0; i < n; i++) {
            assert_int_equal(opt_archive_add(a, x + i, f + i * m, NULL, NULL), 0);
            if (i == n / 2) /* a read in the middle changes nothing */
                opt_archive_get(a, &ax, &af, NULL, NULL);
        }
        int na = opt_archive_get(a, &ax, &af, NULL, NULL), nw = 0;
        for (int i = 0; i < n; i++) {
            int dom = 0;
            for (int j = 0; j < n && !dom; j++)
                dom = j != i && (pareto_compare(f + j * m, 0, f + i * m, 0, m) > 0 ||
                                 (j < i && !memcmp(f + j * m, f + i * m, sizeof(double) * m)));
            if (dom)
                continue;
            assert_true(nw < na);
            assert_close(ax[nw], (double)i, 0, 0);
            assert_memory_equal(af + nw * m, f + i * m, sizeof(double) * m);
            nw++;
        }
        assert_int_equal(na, nw);
        opt_archive_free(a);
    }
    free(f);
    free(x);
}

/* a population above the old limit of 5000 runs (no 2N x 2N table) */
static void large_population(void **state)
{
    (void)state;
    opt_problem_t p;
    assert_int_equal(testprob_setup("zdt1", 0, 0, &p, NULL), 0);
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 6000;
    o.generations = 2;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    assert_int_equal(nsga2_run(s), NSGA2_GENERATIONS);
    assert_int_equal(nsga2_progress(s)->unique, 3 * 6000);
    nsga2_free(s);
    err_t e = {0};
    o.population = NSGA2_MAX_POPULATION + 1;
    assert_int_equal(nsga2_create(&p, &o, &s, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "population"));
}

typedef struct {
    double last;
    int calls, bad;
} hv_watch_t;

static void watch_hv(const opt_progress_t *p, void *arg)
{
    hv_watch_t *w = arg;
    w->bad |= !(p->hv > 0 && p->hv <= 1) || p->hv < w->last;
    w->last = p->hv;
    w->calls++;
}

/* the progress HV lies in (0, 1] and never falls; the box comes from the
 * named (first) designs when asked, and is kept in the checkpoint */
static void progress_hv_normalized(void **state)
{
    (void)state;
    opt_problem_t p;
    assert_int_equal(testprob_setup("zdt1", 0, 0, &p, NULL), 0);
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 40;
    o.generations = 30;
    hv_watch_t w = {0, 0, 0};
    o.progress = watch_hv;
    o.progress_arg = &w;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    nsga2_run(s);
    assert_int_equal(w.calls, 31);
    assert_false(w.bad);
    assert_true(w.last > 0.1); /* a real fraction of the box, not 1e-20 */
    nsga2_free(s);
    /* reference from two "named" designs: worst x 1.1 */
    double named[2 * 30];
    for (int i = 0; i < 60; i++)
        named[i] = 0.5;
    named[30] = 0.0; /* f1 = 0, f2 = 1 + 9 * 0.5 = 5.5 - ... */
    o.initial = named;
    o.n_initial = 2;
    o.hv_ref_designs = 2;
    o.have_hv_ideal = 1;
    o.hv_ideal[0] = o.hv_ideal[1] = 0;
    w = (hv_watch_t){0, 0, 0};
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    nsga2_step(s);
    double ref[2], ideal[2], f0[2], f1[2];
    int since = -2;
    assert_int_equal(nsga2_hv_box(s, ref, ideal, &since), 1);
    assert_int_equal(since, 0);
    p.eval(p.ctx, 0, named, f0, NULL);
    p.eval(p.ctx, 0, named + 30, f1, NULL);
    assert_close(ref[0], 1.1 * fmax(f0[0], f1[0]), 1e-15, 0);
    assert_close(ref[1], 1.1 * fmax(f0[1], f1[1]), 1e-15, 0);
    assert_close(ideal[0], 0, 0, 0);
    for (int k = 0; k < 3; k++)
        nsga2_step(s);
    assert_int_equal(nsga2_hv_box(s, ref, ideal, &since), 1); /* as saved */
    char path[] = "/tmp/shockopt_box_XXXXXX";
    FILE *fp = fdopen(mkstemp(path), "w");
    assert_int_equal(nsga2_save(s, fp, NULL), 0);
    fclose(fp);
    nsga2_options_t o2 = o; /* resumed without the named designs: the box is the saved one */
    o2.n_initial = 0;
    o2.hv_ref_designs = 0;
    nsga2_t *r2 = NULL;
    err_t e = {0};
    assert_int_equal(nsga2_create(&p, &o2, &r2, NULL), 0);
    if (nsga2_load(r2, path, &e))
        fail_msg("%s", e.msg);
    double ref2[2], ideal2[2];
    int since2 = -2;
    nsga2_hv_box(r2, ref2, ideal2, &since2);
    assert_memory_equal(ref2, ref, sizeof ref);
    assert_memory_equal(ideal2, ideal, sizeof ideal);
    assert_int_equal(since2, since);
    assert_close(nsga2_progress(r2)->hv, nsga2_progress(s)->hv, 0, 0);
    nsga2_free(s);
    nsga2_free(r2);
    unlink(path);
}

/* f = (x0, 1 - x0 + x1): the front is the line f1 + f2 = 1 (x1 = 0). */
static int line_front(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)worker;
    (void)g;
    f[0] = x[0];
    f[1] = 1 - x[0] + x[1];
    return 0;
}

/* A first generation in a cluster (f near (0.5, 0.5)) fixes a small box; the
 * front then spreads along its line beyond both ends: the box widens (found
 * by review: a member beyond the box adds nothing to the HV, which stood
 * still and stopped the run by stall while the front grew), the stall
 * window starts again there, and a checkpoint keeps both: the resumed run
 * stops where the uninterrupted one does, in the same box. */
static void progress_box_widens(void **state)
{
    (void)state;
    opt_problem_t p = {.nvar = 2, .nobj = 2, .eval = line_front};
    p.upper[0] = p.upper[1] = 1;
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 8;
    o.generations = 400;
    o.stall_generations = 10;
    o.threads = 1;
    double cluster[8 * 2];
    for (int i = 0; i < 8; i++) {
        cluster[2 * i] = 0.5 + 0.001 * i;
        cluster[2 * i + 1] = 0.001 * (i % 3);
    }
    o.initial = cluster;
    o.n_initial = 8;
    nsga2_t *s = NULL, *r2 = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    double ref0[2], ideal0[2], ref[2], ideal[2];
    int since0 = -2, since = -2;
    nsga2_step(s);
    assert_int_equal(nsga2_hv_box(s, ref0, ideal0, &since0), 1);
    assert_int_equal(since0, 0);
    assert_true(ref0[0] < 0.6 && ref0[1] < 0.6); /* the cluster's box */
    int saved_at = -1;
    char path[] = "/tmp/shockopt_widen_XXXXXX";
    nsga2_stop_t stop;
    while ((stop = nsga2_step(s)) == NSGA2_RUNNING) {
        nsga2_hv_box(s, ref, ideal, &since);
        if (saved_at < 0 && since > 0) { /* just widened: resumed from here */
            FILE *fp = fdopen(mkstemp(path), "w");
            assert_int_equal(nsga2_save(s, fp, NULL), 0);
            fclose(fp);
            saved_at = nsga2_generation(s);
        }
    }
    nsga2_hv_box(s, ref, ideal, &since);
    if (!(saved_at > 0 && since > 0 && ref[0] > ref0[0] && ref[1] > ref0[1] &&
          ideal[0] < ideal0[0] && ideal[1] < ideal0[1]))
        fail_msg("box from generation %d: [%g %g] .. [%g %g] (first [%g %g] .. [%g %g])", since,
                 ideal[0], ideal[1], ref[0], ref[1], ideal0[0], ideal0[1], ref0[0], ref0[1]);
    /* every archive member inside the final box; the stall counted from it */
    const double *ax, *af;
    int na = opt_archive_get(s->archive, &ax, &af, NULL, NULL);
    for (int i = 0; i < na; i++)
        for (int j = 0; j < 2; j++)
            assert_true(af[2 * i + j] >= ideal[j] && af[2 * i + j] <= ref[j]);
    assert_int_equal(stop, NSGA2_STALL);
    assert_true(nsga2_generation(s) >= since + o.stall_generations);
    /* resumed at the widening: the same stop, generation and box */
    assert_int_equal(nsga2_create(&p, &o, &r2, NULL), 0);
    err_t e = {0};
    if (nsga2_load(r2, path, &e))
        fail_msg("%s", e.msg);
    nsga2_stop_t stop2;
    while ((stop2 = nsga2_step(r2)) == NSGA2_RUNNING)
        ;
    double ref2[2], ideal2[2];
    int since2 = -2;
    nsga2_hv_box(r2, ref2, ideal2, &since2);
    assert_int_equal(stop2, stop);
    assert_int_equal(nsga2_generation(r2), nsga2_generation(s));
    assert_int_equal(since2, since);
    assert_memory_equal(ref2, ref, sizeof ref);
    assert_memory_equal(ideal2, ideal, sizeof ideal);
    nsga2_free(s);
    nsga2_free(r2);
    unlink(path);
}

/* Four objectives in NSGA-II: the progress HV is computed (in (0, 1], never
 * falling), the stall rule stops on it, and the archive's volume stays below
 * the true front's (1.1^4 - pi^2 / 32) while reaching most of it. */
static void four_objective_progress_hv(void **state)
{
    (void)state;
    opt_problem_t p;
    assert_int_equal(testprob_setup("dtlz2", 0, 4, &p, NULL), 0);
    assert_int_equal(p.nobj, 4);
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 60;
    o.generations = 60;
    hv_watch_t w = {0, 0, 0};
    o.progress = watch_hv;
    o.progress_arg = &w;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    assert_int_equal(nsga2_run(s), NSGA2_GENERATIONS);
    assert_int_equal(w.calls, 61);
    assert_false(w.bad);
    const double *x, *f;
    int n = nsga2_front(s, &x, &f, NULL);
    double hv = pareto_hypervolume(f, n, 4, (double[]){1.1, 1.1, 1.1, 1.1});
    double whole = testprob_front_hv("dtlz2", 4);
    print_message("DTLZ2, 4 objectives, pop 60 x 60 generations: archive of %d, HV %.6f of the "
                  "front's %.6f; progress HV %.4f\n",
                  n, hv, whole, w.last);
    assert_true(hv > 0.6 * whole && hv <= whole + 1e-9);
    assert_true(w.last > 0.02); /* of a box twice the first population's range: 1/16 */
    nsga2_free(s);
    o.progress = NULL;
    o.stall_generations = 5;
    o.hv_tolerance = 1; /* a rise of less than 100 % over 5 generations */
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    assert_int_equal(nsga2_run(s), NSGA2_STALL);
    assert_true(nsga2_generation(s) < o.generations);
    nsga2_free(s);
}

/* A batch's rows by hash (children, new designs; found by review: the scan
 * of the batch for each row was O(N^2), 82 % of a 30 000 population's CPU):
 * a repeat is found as its first row, a new row is not, with rows that
 * collide in the table and after a clear. */
static void batch_rows_without_a_scan(void **state)
{
    (void)state;
    opt_problem_t p;
    assert_int_equal(testprob_setup("zdt1", 0, 0, &p, NULL), 0);
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 40;
    o.generations = 1;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    int nv = p.nvar, n = 40;
    double *rows = calloc((size_t)n * nv, sizeof(double));
    for (int k = 0; k < n; k++)
        rows[(size_t)k * nv] = k % 25; /* rows 25..39 repeat rows 0..14 */
    nsga2_rows_clear(s);
    for (int k = 0; k < n; k++) {
        int at = nsga2_rows_find(s, rows, rows + (size_t)k * nv);
        if (k < 25)
            assert_int_equal(at, -1);
        else
            assert_int_equal(at, k - 25);
        if (at < 0)
            nsga2_rows_add(s, rows, k);
    }
    double other[64] = {0};
    other[0] = 0.5;
    assert_int_equal(nsga2_rows_find(s, rows, other), -1);
    nsga2_rows_clear(s);
    assert_int_equal(nsga2_rows_find(s, rows, rows), -1);
    free(rows);
    nsga2_free(s);
}

/* A continuous variable whose bounds are equal is fixed: every design holds
 * its value, none NaN (found by review: the mutation's 0/0); bounds the wrong
 * way round are refused. */
static void fixed_continuous_variable(void **state)
{
    (void)state;
    opt_problem_t p;
    assert_int_equal(testprob_setup("zdt1", 0, 0, &p, NULL), 0);
    p.lower[0] = p.upper[0] = 0.5;
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 20;
    o.generations = 10;
    o.mutation_rate = 1.0; /* every variable, every child */
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    assert_int_equal(nsga2_run(s), NSGA2_GENERATIONS);
    const double *x, *f;
    int n = nsga2_front(s, &x, &f, NULL);
    assert_true(n > 0);
    for (int i = 0; i < n; i++) {
        assert_true(x[(size_t)i * p.nvar] == 0.5);
        for (int j = 0; j < p.nobj; j++)
            assert_true(isfinite(f[(size_t)i * p.nobj + j]));
    }
    nsga2_free(s);
    p.lower[0] = 0.6;
    err_t e = {0};
    assert_int_equal(nsga2_create(&p, &o, &s, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "variable 1's bounds [0.6, 0.5]"));
}

static void minkowski_normalized_unit_free(void **state)
{
    (void)state;
    /* a hand-made front far from the origin (utopia): f2 in its own units */
    double f[] = {0.1, 13.0, 0.4, 12.6, 0.7, 12.5, 1.0, 12.4};
    const double p0[] = {0, 0};
    double d[4], d2[4];
    int o1[4], o2[4];
    rank_minkowski_normalized(f, 4, 2, p0, 2, d);
    rank_order(d, 4, o1);
    /* each term in [0, 1]: D in [0, sqrt 2]; f1 matters (the old rule gave
     * f2's far origin the whole distance) */
    for (int i = 0; i < 4; i++)
        assert_true(d[i] >= 0 && d[i] <= sqrt(2) + 1e-15);
    assert_close(d[3], sqrt(1 + pow(12.4 / 13.0, 2)), 1e-14, 0);
    assert_int_equal(o1[0], 0);
    for (int i = 0; i < 4; i++)
        f[2 * i + 1] *= 1000; /* another unit for f2 */
    rank_minkowski_normalized(f, 4, 2, p0, 2, d2);
    rank_order(d2, 4, o2);
    assert_memory_equal(o1, o2, sizeof o1);
    for (int i = 0; i < 4; i++)
        assert_close(d2[i], d[i], 1e-14, 0);
    for (int i = 0; i < 4; i++)
        f[2 * i] *= 1000; /* and for f1, with Chebyshev */
    rank_minkowski_normalized(f, 4, 2, p0, INFINITY, d2);
    for (int i = 0; i < 4; i++)
        assert_true(d2[i] <= 1 + 1e-15);
}

/* the toy with a dummy variable x[4] (3 levels) that changes no objective */
static int dummy_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)worker;
    double a = x[0] / 9, b = x[1] / 9;
    f[0] = a;
    f[1] = (1 - a) * (1 + b);
    g[0] = 0.3 - (a + b);
    return 0;
}

static void seeding_ties_any_threads(void **state)
{
    (void)state;
    opt_problem_t p = {0};
    p.nvar = 3;
    p.nobj = 2;
    p.ncon = 1;
    p.levels[0] = p.levels[1] = 10;
    p.levels[2] = 3;
    p.eval = dummy_eval;
    double ref[3 * 3];
    int nref = -1;
    for (int threads = 1; threads <= 4; threads *= 2) {
        nsga2_options_t o;
        nsga2_default_options(&o);
        o.seed = 5;
        o.threads = threads;
        opt_memo_t *cache = NULL;
        assert_int_equal(opt_memo_create(3, 2, 1, &cache, NULL), 0);
        double seeds[3 * 3];
        int ns = opt_weighted_sum_seeds(&p, &o, 12, 6, seeds, cache, NULL);
        assert_true(ns >= 1);
        if (nref < 0) {
            nref = ns;
            memcpy(ref, seeds, sizeof(double) * 3 * (size_t)ns);
        } else {
            assert_int_equal(ns, nref);
            assert_memory_equal(seeds, ref, sizeof(double) * 3 * (size_t)ns);
        }
        opt_memo_free(cache);
    }
    /* tied designs in either order: the smallest x wins */
    for (int order = 0; order < 2; order++) {
        opt_memo_t *m = NULL;
        assert_int_equal(opt_memo_create(3, 2, 1, &m, NULL), 0);
        double xa[] = {0, 5, 2}, xb[] = {0, 5, 1}, f[] = {0, 1.5}, g[] = {-1};
        opt_memo_add(m, order ? xa : xb, f, g, 0, NULL);
        opt_memo_add(m, order ? xb : xa, f, g, 0, NULL);
        int k = opt_weighted_sum_best(m, 3, 2, 1, (double[]){1, 0}, (double[]){1, 1});
        assert_memory_equal(opt_memo_x(m, k), xb, sizeof xb);
        opt_memo_free(m);
    }
}

/* issue 15: a cancel in the middle of a generation, a checkpoint, a resume:
 * the same run as one never interrupted (the partial generation is dropped) */
typedef struct {
    atomic_long calls;
    long cancel_at;
    atomic_int *cancel;
} cancel_ctx_t;

static int cancel_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    cancel_ctx_t *c = ctx;
    if (c && atomic_fetch_add(&c->calls, 1) + 1 == c->cancel_at)
        atomic_store(c->cancel, 1);
    return toy_eval(NULL, worker, x, f, g);
}

static void cancel_resume_identical(void **state)
{
    (void)state;
    opt_problem_t p = toy();
    p.eval = cancel_eval;
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 20;
    o.generations = 12;
    o.seed = 4;
    o.threads = 2;
    nsga2_t *full = NULL;
    assert_int_equal(nsga2_create(&p, &o, &full, NULL), 0);
    nsga2_run(full);
    char *a, *b;
    size_t la, lb;
    write_front(full, &a, &la);
    for (long at = 25; at <= 85; at += 30) {
        atomic_int cancel = 0;
        cancel_ctx_t c = {0, at, &cancel};
        opt_problem_t pc = p;
        pc.ctx = &c;
        nsga2_options_t oc = o;
        oc.cancel = &cancel;
        nsga2_t *part = NULL, *resumed = NULL;
        assert_int_equal(nsga2_create(&pc, &oc, &part, NULL), 0);
        assert_int_equal(nsga2_run(part), NSGA2_CANCELLED);
        assert_true(nsga2_generation(part) >= 0);
        char path[] = "/tmp/shockopt_cancel_XXXXXX";
        FILE *f = fdopen(mkstemp(path), "w");
        assert_int_equal(nsga2_save(part, f, NULL), 0);
        fclose(f);
        nsga2_free(part);
        assert_int_equal(nsga2_create(&p, &o, &resumed, NULL), 0);
        err_t e = {0};
        if (nsga2_load(resumed, path, &e))
            fail_msg("%s", e.msg);
        nsga2_run(resumed);
        write_front(resumed, &b, &lb);
        assert_int_equal(lb, la);
        assert_memory_equal(a, b, la);
        free(b);
        nsga2_free(resumed);
        unlink(path);
    }
    free(a);
    nsga2_free(full);
}

/* issue 15: a checkpoint of another seed or problem is refused, and so is a
 * value out of range */
static void checkpoint_validated(void **state)
{
    (void)state;
    opt_problem_t p = toy();
    nsga2_options_t o;
    nsga2_default_options(&o);
    o.population = 20;
    o.generations = 6;
    o.seed = 3;
    nsga2_t *s = NULL;
    assert_int_equal(nsga2_create(&p, &o, &s, NULL), 0);
    for (int k = 0; k < 3; k++)
        nsga2_step(s);
    char *buf = NULL;
    size_t len = 0;
    FILE *mf = open_memstream(&buf, &len);
    assert_int_equal(nsga2_save(s, mf, NULL), 0);
    fclose(mf);
    nsga2_free(s);
    struct {
        const char *from, *to, *names;
        int seed;
    } cases[] = {
        {NULL, NULL, "seed", 4},                         /* another seed */
        {"nvar = 4;", "nvar = 5;", "nvar", 3},           /* another problem */
        {"levels = [10,", "levels = [11,", "levels", 3}, /* another design space */
        {"generation = 2;", "generation = -1;", "generation", 3},
        {"generation = 2;", "generation = 99;", "generation", 3},
        {"unique = ", "unique = 9", "unique", 3},
        {"pop_x = (\n    [", "pop_x = (\n    [99", "pop_x", 3}, /* a level out of range */
        {"memo_status = [", "memo_status = [-999, ", "memo_status", 3},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char path[] = "/tmp/shockopt_bad_XXXXXX";
        FILE *f = fdopen(mkstemp(path), "w");
        const char *at = cases[k].from ? strstr(buf, cases[k].from) : NULL;
        if (cases[k].from) {
            assert_non_null(at);
            fwrite(buf, 1, (size_t)(at - buf), f);
            fputs(cases[k].to, f);
            fputs(at + strlen(cases[k].from), f);
        } else {
            fputs(buf, f);
        }
        fclose(f);
        nsga2_options_t o2 = o;
        o2.seed = (uint64_t)cases[k].seed;
        assert_int_equal(nsga2_create(&p, &o2, &s, NULL), 0);
        err_t e = {0};
        assert_int_equal(nsga2_load(s, path, &e), SO_ERR_INPUT);
        if (!strstr(e.msg, cases[k].names))
            fail_msg("case %zu: '%s' does not name %s", k, e.msg, cases[k].names);
        assert_int_equal(nsga2_generation(s), -1);
        nsga2_free(s);
        unlink(path);
    }
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sort_hand_made),
        cmocka_unit_test(crowding_hand_made),
        cmocka_unit_test(hypervolume_closed_forms),
        cmocka_unit_test(hypervolume_random_vs_brute),
        cmocka_unit_test(igd_plus_and_filter),
        cmocka_unit_test(filter_vs_brute),
        cmocka_unit_test(minkowski_eq10),
        cmocka_unit_test(zdt1_quality),
        cmocka_unit_test(dtlz2_quality),
        cmocka_unit_test(constrained_keeps_feasible),
        cmocka_unit_test(same_seed_any_threads),
        cmocka_unit_test(checkpoint_resume_identical),
        cmocka_unit_test(cancel_stops),
        cmocka_unit_test(weighted_sum_seeding),
        cmocka_unit_test(sort_vs_brute),
        cmocka_unit_test(archive_vs_brute),
        cmocka_unit_test(large_population),
        cmocka_unit_test(progress_hv_normalized),
        cmocka_unit_test(progress_box_widens),
        cmocka_unit_test(four_objective_progress_hv),
        cmocka_unit_test(batch_rows_without_a_scan),
        cmocka_unit_test(fixed_continuous_variable),
        cmocka_unit_test(minkowski_normalized_unit_free),
        cmocka_unit_test(seeding_ties_any_threads),
        cmocka_unit_test(cancel_resume_identical),
        cmocka_unit_test(checkpoint_validated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
