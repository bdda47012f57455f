/* cli_compare_loops — a raw record's loops against the model's dyno loops
 * (cli_compare_loops.h). */
#include "cli_compare_loops.h"

#include <math.h>
#include <stdlib.h>

#include "cli.h"
#include "dyno_loop.h"
#include "units.h"

/* The cycles the model runs before the loop it reports (as `dyno` does). */
enum { LOOP_CYCLES = 3 };

/* The rows of one test point: the record's samples of its cycle, the
 * model's force at the same displacement from the centre on the branch of
 * the same direction.  Fills the rms difference (outside the turning
 * points) and the record's peak force. */
static void rows(FILE *out, int k, const cvp_cycle_t *y, const cli_record_t *r,
                 const dyno_loop_t *l, double hz, double *rms, double *peak)
{
    double se = 0;
    int m = 0;
    *peak = 0;
    for (int i = y->start; i < y->end; i++) {
        double v = cvp_velocity_at(r->t, r->x, r->n, i), dx = r->x[i] - y->centre;
        double fm = dyno_loop_force_at(l->x, l->v, l->f, l->n, dx, v > 0 ? 1 : -1);
        const double row[] = {k + 1, y->velocity, y->amplitude / MM, hz, dx / MM, v, r->f[i], fm};
        for (int j = 0; j < 8; j++) {
            if (j)
                fputc(',', out);
            if (!isnan(row[j]))
                cli_put_num(out, row[j]);
        }
        fputc('\n', out);
        *peak = fmax(*peak, fabs(r->f[i]));
        /* the turning points left out of the rms: there the force reverses
         * within a sample, and its value depends on the instant sampled */
        if (!isnan(fm) && fabs(v) > CVP_REVERSAL_SHARE * y->velocity) {
            se += (fm - r->f[i]) * (fm - r->f[i]);
            m++;
        }
    }
    *rms = m ? sqrt(se / m) : NAN;
}

int cli_compare_loops(const char *measured, const case_t *c, const design_t *d, const char *label,
                      const cli_record_t *r, FILE *loops, FILE *summary)
{
    cvp_cycle_t *cyc = NULL;
    int ncyc = 0;
    err_t e = {0};
    if (cvp_cycles(r->x, r->n, r->pts, r->npts, &cyc, &ncyc, &e)) {
        cli_error("compare", "%s: --loops: %s", measured, e.msg);
        return e.code == SO_ERR_RUN ? EXIT_RUN : EXIT_USAGE;
    }
    fprintf(loops, "point,velocity_point_m_per_s,amplitude_mm,frequency_Hz,displacement_mm,"
                   "velocity_m_per_s,record_force_N,model_force_N\n");
    int rc = EXIT_OK;
    for (int k = 0; k < ncyc && !rc; k++) {
        const cvp_cycle_t *y = &cyc[k];
        /* a dyno's sine test: peak velocity 2 pi f A */
        double hz = y->velocity / (2 * M_PI * y->amplitude);
        dyno_loop_t l;
        if (dyno_loop_run(c, d, y->amplitude, hz, LOOP_CYCLES, &l, &e)) {
            cli_error("compare", "%s: the model's dyno loop at %g m/s, %g mm: %s", label,
                      y->velocity, y->amplitude / MM, e.msg);
            rc = EXIT_RUN;
            break;
        }
        double rms, peak;
        rows(loops, k, y, r, &l, hz, &rms, &peak);
        double wr = dyno_loop_energy(r->x + y->start, r->f + y->start, y->end - y->start);
        double wm = dyno_loop_energy(l.x, l.f, l.n);
        fprintf(summary,
                "loop %d at %.4g m/s (stroke +-%.4g mm, %.4g Hz, the last of %d cycles): energy "
                "per cycle record %.5g J, model %.5g J (%+.2f %%), rms difference %.4g N (%.2f %% "
                "of the peak force)\n",
                k + 1, y->velocity, y->amplitude / MM, hz, y->cycles, wr, wm,
                wr != 0 ? 100 * (wm - wr) / fabs(wr) : NAN, rms, peak > 0 ? 100 * rms / peak : NAN);
        dyno_loop_free(&l);
    }
    free(cyc);
    return rc;
}
