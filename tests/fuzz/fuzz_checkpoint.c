/* libFuzzer target: the checkpoint reader (nsga2_read_run, nsga2_load) on a
 * discrete toy problem (4 variables of 10, 10, 5, 5 levels, 2 objectives, 1
 * constraint).  A refusal has a message and leaves the solver fresh; a
 * record read has key=value items within the limits; a state loaded holds
 * designs inside the space and steps on without a sanitizer report.
 * Built with -DCKPT_SEED_MAIN it writes seed checkpoints instead:
 *   cc -DCKPT_SEED_MAIN ... fuzz_checkpoint.c && ./a.out corpus/checkpoint */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "checkpoint.h"
#include "nsga2.h"

static int toy_eval(void *ctx, int worker, const double *x, double *f, double *g)
{
    (void)ctx;
    (void)worker;
    double a = x[0] / 9, b = x[1] / 9, c = x[2] / 4, d = x[3] / 4;
    f[0] = a + 0.1 * c * c;
    f[1] = (1 - a) * (1 + b) + 0.1 * (d - c) * (d - c);
    g[0] = 0.3 - (a + b);
    return x[0] == 9 && x[1] == 9 && x[2] == 4 && x[3] == 4; /* one design fails */
}

static void toy(opt_problem_t *p, nsga2_options_t *o)
{
    memset(p, 0, sizeof *p);
    p->nvar = 4;
    p->nobj = 2;
    p->ncon = 1;
    p->levels[0] = p->levels[1] = 10;
    p->levels[2] = p->levels[3] = 5;
    p->eval = toy_eval;
    nsga2_default_options(o);
    o->population = 8;
    o->generations = 6;
    o->seed = 5;
    o->threads = 1;
}

#ifdef CKPT_SEED_MAIN
int main(int argc, char **argv)
{
    opt_problem_t p;
    nsga2_options_t o;
    toy(&p, &o);
    nsga2_run_t *r = calloc(1, sizeof *r);
    strcpy(r->digest, "0123456789abcdef");
    nsga2_run_add(r, "case", NULL, "/tmp/a \"b\".cfg");
    nsga2_run_add(r, "set", NULL, "optimizer.seed=5");
    nsga2_run_add(r, "population", NULL, "8");
    for (int k = 0; k <= 3; k += 3) {
        nsga2_t *s = NULL;
        if (argc < 2 || !r || nsga2_create(&p, &o, &s, NULL))
            return 1;
        for (int i = 0; i <= k; i++)
            nsga2_step(s);
        char path[512];
        snprintf(path, sizeof path, "%s/gen%d.cfg", argv[1], k);
        FILE *f = fopen(path, "w");
        if (!f || nsga2_save_run(s, r, f, NULL) || fclose(f))
            return 1;
        nsga2_free(s);
    }
    free(r);
    return 0;
}
#else
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[] = "/tmp/fuzz_ckpt_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0)
        return 0;
    if (write(fd, data, size) != (ssize_t)size) {
        close(fd);
        unlink(path);
        return 0;
    }
    close(fd);
    static nsga2_run_t run;
    err_t e = {0};
    if (nsga2_read_run(path, &run, &e) == SO_OK) {
        if (run.n < 0 || run.n > NSGA2_RUN_MAX_ITEMS || strlen(run.digest) >= NSGA2_RUN_TEXT)
            abort();
        for (int i = 0; i < run.n; i++)
            if (!strchr(run.item[i], '=') || run.item[i][0] == '=')
                abort();
    } else if (!e.msg[0]) {
        abort();
    }
    opt_problem_t p;
    nsga2_options_t o;
    toy(&p, &o);
    nsga2_t *s = NULL;
    if (nsga2_create(&p, &o, &s, NULL))
        abort();
    e = (err_t){0};
    if (nsga2_load(s, path, &e) == SO_OK) {
        int g = nsga2_generation(s);
        if (g < 0 || g > o.generations)
            abort();
        const double *x, *f;
        int n = nsga2_front(s, &x, &f, NULL);
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < 4; j++) {
                double v = x[(size_t)i * 4 + j];
                if (!(v >= 0 && v < p.levels[j]) || v != floor(v))
                    abort();
            }
            if (!isfinite(f[(size_t)i * 2]) || !isfinite(f[(size_t)i * 2 + 1]))
                abort();
        }
        nsga2_run(s); /* resumes to the end without a sanitizer report */
    } else if (!e.msg[0] || nsga2_generation(s) != -1) {
        abort();
    }
    nsga2_free(s);
    unlink(path);
    return 0;
}
#endif
