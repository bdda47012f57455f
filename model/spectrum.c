#include "spectrum.h"

#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* FFTW's planner is not thread-safe; fftw_make_planner_thread_safe() (3.3.5+)
 * installs FFTW's own lock once.  The once-flag is the only static state. */
static pthread_once_t planner_once = PTHREAD_ONCE_INIT;

static void make_planner_thread_safe(void)
{
    fftw_make_planner_thread_safe();
}

int spectrum_welch(const double *x, int n, double fs, int seg, double overlap, spectrum_t *out,
                   err_t *e)
{
    memset(out, 0, sizeof *out);
    if (seg < 8 || seg > n)
        return err_set(e, SO_ERR_INPUT, "Welch segment %d samples needs 8 <= segment <= %d", seg,
                       n);
    int hop = (int)lround(seg * (1.0 - overlap));
    if (hop < 1)
        hop = 1;
    pthread_once(&planner_once, make_planner_thread_safe);
    int rc = SO_OK, nb = seg / 2 + 1;
    double *buf = fftw_malloc(sizeof(double) * (size_t)seg);
    fftw_complex *spec = fftw_malloc(sizeof(fftw_complex) * (size_t)nb);
    double *win = malloc(sizeof(double) * (size_t)seg);
    out->freq = calloc((size_t)nb, sizeof(double));
    out->psd = calloc((size_t)nb, sizeof(double));
    fftw_plan plan = NULL;
    if (!buf || !spec || !win || !out->freq || !out->psd) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    plan = fftw_plan_dft_r2c_1d(seg, buf, spec, FFTW_ESTIMATE); /* deterministic plan */
    if (!plan) {
        rc = err_set(e, SO_ERR_RUN, "FFTW could not plan a %d-point transform", seg);
        goto cleanup;
    }
    double w2 = 0;
    for (int i = 0; i < seg; i++) {
        win[i] = 0.5 * (1.0 - cos(2.0 * M_PI * i / seg)); /* periodic Hann */
        w2 += win[i] * win[i];
    }
    int m = 0;
    for (int start = 0; start + seg <= n; start += hop, m++) {
        double mean = 0;
        for (int i = 0; i < seg; i++)
            mean += x[start + i];
        mean /= seg;
        for (int i = 0; i < seg; i++)
            buf[i] = (x[start + i] - mean) * win[i];
        fftw_execute(plan);
        for (int k = 0; k < nb; k++)
            out->psd[k] += spec[k][0] * spec[k][0] + spec[k][1] * spec[k][1];
    }
    /* one-sided density: |X|^2 / (fs sum w^2), doubled except at DC and Nyquist */
    for (int k = 0; k < nb; k++) {
        double one_sided = (k == 0 || (seg % 2 == 0 && k == nb - 1)) ? 1.0 : 2.0;
        out->psd[k] *= one_sided / (fs * w2 * m);
        out->freq[k] = k * fs / seg;
    }
    out->nbins = nb;
    out->df = fs / seg;
    out->segments = m;
cleanup:
    if (plan)
        fftw_destroy_plan(plan);
    fftw_free(buf);
    fftw_free(spec);
    free(win);
    if (rc)
        spectrum_free(out);
    return rc;
}

void spectrum_free(spectrum_t *s)
{
    free(s->freq);
    free(s->psd);
    s->freq = s->psd = NULL;
    s->nbins = 0;
}

int spectrum_band_levels(const spectrum_t *s, double f_lo, double f_hi, double step,
                         double halfwidth, double *freq, double *db, int max)
{
    int n = 0;
    for (int j = 0; n < max; j++) {
        double f = f_lo + j * step;
        if (f > f_hi + 1e-9 * step)
            break;
        double sum = 0;
        int cnt = 0;
        for (int k = 0; k < s->nbins; k++)
            if (fabs(s->freq[k] - f) <= halfwidth + 1e-9) {
                sum += s->psd[k];
                cnt++;
            }
        freq[n] = f;
        db[n] = cnt ? 10.0 * log10(fmax(sum / cnt, 1e-300)) : NAN; /* A_f, MODEL.md §8 */
        n++;
    }
    return n;
}

double spectrum_peak(const spectrum_t *s, double f_lo, double f_hi)
{
    double best = -1, fb = NAN;
    for (int k = 0; k < s->nbins; k++)
        if (s->freq[k] >= f_lo && s->freq[k] <= f_hi && s->psd[k] > best) {
            best = s->psd[k];
            fb = s->freq[k];
        }
    return fb;
}
