/* batch_probe — the MPI hand-out of a screened batch (opt/mpi_batch.c),
 * under mpirun -n 2 or more: a synthetic problem whose screen takes
 * SCREEN_MS a design and decides the even ones, and whose evaluation of the
 * odd ones takes EVAL_MS.  Rank 0 checks that every design's numbers come
 * back at its own index (decided by the screen or evaluated, on any rank),
 * and that another rank had started on a design the screen left before the
 * screen of the batch was over: the screen feeds the hand-out as it goes (a
 * batch screened whole first leaves the other ranks idle for the whole
 * screen: issue 22 item 4); and that the side result (problem.h's aux) of
 * every design evaluated on another rank comes back with it, and of no
 * other; and that the second design a serving rank takes, which it returns
 * out of memory (OPT_EVAL_NOMEM: no verdict, that rank's memory), is run on
 * rank 0 instead of stopping the run, and that rank gets no more of the
 * batch.  `batch_probe signalled`: no screen, and rank 1 is signalled alone
 * after its first design (its own cancel set, as its SIGTERM handler does:
 * the rest of its chunk comes back cancelled); rank 0 must keep what that
 * rank evaluated and hand out only the rest (re-run, a design's side result
 * came twice and the counts by rank added up to more than the batch).
 * Prints TAP on rank 0; exit 0 when all pass. */
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "err.h"
#include "mpi_pool.h"
#include "pool.h"
#include "problem.h"

#define DESIGNS   40
#define SCREEN_MS 3
#define EVAL_MS   20

typedef struct {
    int rank;
    _Atomic double screen_end; /* monotonic s: the last screen's end (rank 0) */
    double aux[DESIGNS];       /* rank 0: each design's side result, as it came */
    int aux_n[DESIGNS];        /* how many times one came (-1: a malformed one) */
    atomic_int evaluated;      /* designs this rank has evaluated */
    int signalled;             /* the `signalled` mode */
    atomic_int cancel;         /* this rank's own cancel (its signal handler's) */
} probe_t;

/* One clock for every rank: the test's ranks share a host (mpi_test runs
 * them on one machine), and CLOCK_MONOTONIC is the host's. */
static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void sleep_ms(int ms)
{
    struct timespec t = {0, ms * 1000000L};
    while (nanosleep(&t, &t))
        ;
}

/* f: the design's number, the rank and when its evaluation began */
static int eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)worker;
    (void)g;
    probe_t *p = ctx;
    f[1] = p->rank;
    f[2] = now_s();
    sleep_ms(EVAL_MS);
    f[0] = x[0];
    if (p->signalled) { /* rank 1 is signalled as its first design ends */
        if (p->rank == 1 && atomic_fetch_add(&p->evaluated, 1) == 0)
            atomic_store(&p->cancel, 1);
        return 0;
    }
    /* a serving rank's second design: out of memory there (it then gets no
     * more of the batch: its first stays its own, for checks 3 and 4) */
    return p->rank > 0 && atomic_fetch_add(&p->evaluated, 1) == 1 ? OPT_EVAL_NOMEM : 0;
}

static int screen(void *ctx, int worker, const double *x, double *f, double *g, int *st)
{
    (void)worker;
    (void)g;
    probe_t *p = ctx;
    sleep_ms(SCREEN_MS);
    atomic_store(&p->screen_end, now_s());
    if ((int)x[0] % 2)
        return 0;
    f[0] = x[0];
    f[1] = -1;
    f[2] = 0;
    *st = 0;
    return 1;
}

/* the side result: 10 x the design's number, 1 double (2 for odd tens, so
 * that lengths vary within a chunk) */
static int aux_get(void *ctx, const double *x, double *aux, int cap)
{
    (void)ctx;
    int n = ((int)x[0] / 10) % 2 ? 2 : 1;
    if (aux && cap >= n)
        for (int i = 0; i < n; i++)
            aux[i] = 10 * x[0];
    return n;
}

static int aux_put(void *ctx, const double *x, const double *aux, int n)
{
    probe_t *p = ctx;
    int i = (int)x[0];
    int want = (i / 10) % 2 ? 2 : 1;
    p->aux_n[i] =
        n == want && aux[0] == 10 * x[0] && aux[n - 1] == 10 * x[0] ? p->aux_n[i] + 1 : -1;
    p->aux[i] = aux[0];
    return 0;
}

static int report(int ok, int n, const char *what)
{
    printf("%sok %d - %s\n", ok ? "" : "not ", n, what);
    return ok;
}

/* The `signalled` mode on rank 0: every design evaluated (none is screened)
 * once, where it ran: rank 1's first design its own, the rest of its chunk
 * elsewhere. */
static int check_signalled(opt_mpi_t *mpi, const probe_t *p, const double *f, const int *st)
{
    int placed = 1, aux_ok = 1, on1 = 0;
    for (int i = 0; i < DESIGNS; i++) {
        placed &= st[i] == 0 && f[3 * i] == i;
        aux_ok &= p->aux_n[i] == (f[3 * i + 1] > 0); /* once from another rank, else never */
        on1 += f[3 * i + 1] == 1;
    }
    long sum = 0;
    for (int r = 0; r < opt_mpi_size(mpi); r++)
        sum += opt_mpi_designs(mpi, r);
    int pass =
        report(placed, 1, "signalled rank: every design's numbers at its own index, status 0");
    pass &= report(aux_ok, 2,
                   "signalled rank: each design evaluated on another rank brought its side "
                   "result once (what the signalled rank evaluated was not run again)");
    pass &= report(on1 == 1 && opt_mpi_designs(mpi, 1) == 1 && sum == DESIGNS &&
                       !opt_mpi_rank_alive(mpi, 1),
                   3, "signalled rank: dropped after its one design; the counts by rank add up");
    if (on1 != 1 || opt_mpi_designs(mpi, 1) != 1 || sum != DESIGNS)
        printf("# designs from rank 1 %d, its count %ld, all ranks' %ld of %d\n", on1,
               opt_mpi_designs(mpi, 1), sum, DESIGNS);
    printf("1..3\n");
    return pass;
}

int main(int argc, char **argv)
{
    err_t e = {0};
    opt_mpi_t *mpi = NULL;
    opt_pool_t *pool = NULL;
    probe_t p = {0};
    if (opt_mpi_create(&mpi, &e) || !mpi || opt_pool_create(1, &pool, &e)) {
        fprintf(stderr, "batch_probe: %s\n", mpi ? e.msg : "not launched by mpirun");
        opt_mpi_free(mpi);
        return 1;
    }
    p.rank = opt_mpi_rank(mpi);
    p.signalled = argc > 1 && !strcmp(argv[1], "signalled");
    opt_problem_t prob = {.nvar = 1,
                          .nobj = 3,
                          .eval = eval,
                          .screen = p.signalled ? NULL : screen,
                          .aux_get = aux_get,
                          .aux_put = aux_put,
                          .ctx = &p};
    prob.lower[0] = 0;
    prob.upper[0] = DESIGNS;
    int rc = 0;
    if (p.rank > 0) {
        rc = opt_mpi_serve(mpi, pool, &prob, &p.cancel, &e) != SO_OK;
        if (rc)
            fprintf(stderr, "batch_probe: %s\n", e.msg);
    } else if (opt_mpi_attach(mpi, pool, &prob, &e)) {
        fprintf(stderr, "batch_probe: %s\n", e.msg);
        rc = 1;
    } else {
        double x[DESIGNS], f[3 * DESIGNS];
        int st[DESIGNS];
        for (int i = 0; i < DESIGNS; i++)
            x[i] = i;
        opt_pool_evaluate(pool, &prob, DESIGNS, x, f, NULL, st, NULL);
        if (p.signalled) {
            rc = !check_signalled(mpi, &p, f, st);
            goto out;
        }
        int placed = 1, screened = 1, away = 0, aux_ok = 1;
        double first_away = 1e300;
        for (int i = 0; i < DESIGNS; i++) {
            placed &= st[i] == 0 && f[3 * i] == i;
            screened &= (i % 2 == 0) == (f[3 * i + 1] < 0);
            aux_ok &= p.aux_n[i] == (f[3 * i + 1] > 0); /* once from another rank, else never */
            if (f[3 * i + 1] > 0) {
                away++;
                first_away = f[3 * i + 2] < first_away ? f[3 * i + 2] : first_away;
            }
        }
        double end = atomic_load(&p.screen_end);
        int pass = report(placed, 1, "every design's numbers at its own index, status 0");
        pass &=
            report(screened, 2, "the even designs decided by the screen, the odd ones evaluated");
        pass &= report(away > 0 && first_away < end, 3,
                       "another rank began a design before the screen of the batch was over");
        if (away == 0 || first_away >= end)
            printf("# designs on other ranks %d, the first began %.3f s after the screen ended\n",
                   away, away ? first_away - end : 0.0);
        pass &= report(aux_ok, 4,
                       "each design evaluated on another rank brought its side result, once");
        /* each serving rank: its first design, then the one out of memory */
        int served_ok = 1;
        for (int r = 1; r < opt_mpi_size(mpi); r++)
            served_ok &= opt_mpi_designs(mpi, r) == 1;
        pass &= report(opt_mpi_retried(mpi) == opt_mpi_size(mpi) - 1 && served_ok, 5,
                       "a serving rank's out-of-memory design ran on rank 0 (status 0 above), "
                       "that rank got no more");
        if (!served_ok || opt_mpi_retried(mpi) != opt_mpi_size(mpi) - 1)
            printf("# retried %ld, rank 1 evaluated %ld\n", opt_mpi_retried(mpi),
                   opt_mpi_designs(mpi, 1));
        printf("1..5\n");
        rc = !pass;
    }
out:
    opt_pool_free(pool);
    opt_mpi_free(mpi);
    return rc;
}
