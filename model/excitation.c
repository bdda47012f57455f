#include "excitation.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SECTIONS 4

/* One interval of the natural cubic spline, r(t_i + h) = r_i + h (b + h (c + h d))
 * (r_i read from the samples: a fourth field would cost a megabyte of page
 * faults per 32 s of record). */
typedef struct {
    double b, c, d;
} cubic_t;

struct excitation {
    int n;
    double fs, fade;
    double *t, *r;
    cubic_t *cub; /* n - 1 intervals */
};

uint64_t excitation_splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ULL); /* Steele, Lea, Flood 2014 */
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double uniform_pm1(uint64_t *s)
{
    return (double)(excitation_splitmix64(s) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

void excitation_gaussian(uint64_t seed, double *out, int n)
{
    uint64_t s = seed;
    for (int i = 0; i < n; i += 2) {
        double u, v, q;
        do { /* Marsaglia's polar method */
            u = uniform_pm1(&s);
            v = uniform_pm1(&s);
            q = u * u + v * v;
        } while (q >= 1.0 || q == 0.0);
        double m = sqrt(-2.0 * log(q) / q);
        out[i] = u * m;
        if (i + 1 < n)
            out[i + 1] = v * m;
    }
}

int excitation_butterworth(int order, double cutoff, double fs, double (*sos)[5], err_t *e)
{
    if (order < 2 || order > 2 * MAX_SECTIONS || order % 2)
        return err_set(e, SO_ERR_INPUT, "Butterworth order %d: need an even order 2..%d", order,
                       2 * MAX_SECTIONS);
    if (!(cutoff > 0 && cutoff < 0.5 * fs))
        return err_set(e, SO_ERR_INPUT, "cutoff %g Hz must be below Nyquist %g Hz", cutoff,
                       0.5 * fs);
    double k = tan(M_PI * cutoff / fs); /* prewarped analog corner */
    for (int j = 0; j < order / 2; j++) {
        /* analog pole pair s^2 + 2 cos(theta) s + 1, theta = pi (2j + 1) / (2 order) */
        double c = 2.0 * cos(M_PI * (2.0 * j + 1.0) / (2.0 * order));
        double a0 = 1.0 + c * k + k * k;
        sos[j][0] = k * k / a0;
        sos[j][1] = 2.0 * k * k / a0;
        sos[j][2] = k * k / a0;
        sos[j][3] = 2.0 * (k * k - 1.0) / a0;
        sos[j][4] = (1.0 - c * k + k * k) / a0;
    }
    return SO_OK;
}

void excitation_filter(const double (*sos)[5], int nsec, double *x, int n)
{
    for (int j = 0; j < nsec; j++) {
        double z1 = 0, z2 = 0;
        const double *s = sos[j];
        for (int i = 0; i < n; i++) {
            double in = x[i], y = s[0] * in + z1;
            z1 = s[1] * in - s[3] * y + z2;
            z2 = s[2] * in - s[4] * y;
            x[i] = y;
        }
    }
}

/* The Gaussian command's pre-roll: samples filtered and discarded so the
 * filter has settled (D10). */
static int gaussian_preroll(const excitation_params_t *p)
{
    return p->kind == EXC_MULTISINE ? 0 : (int)lround(p->preroll * p->sample_rate);
}

double excitation_filter_decay(const excitation_params_t *p)
{
    return 2.0 * M_PI * p->cutoff * sin(M_PI / (2.0 * p->filter_order));
}

double excitation_preroll_needed(const excitation_params_t *p)
{
    return -log(EXCITATION_SETTLED) / excitation_filter_decay(p);
}

/* Samples of the filter's impulse response that its noise gain sums: until
 * its energy has fallen below 1e-18 of the first sample's (ulps of the sum),
 * at least 8192.  A fixed 8192 (2 s at 4096 Hz) cut the response off for low
 * cutoffs: sigma 14.6 mm instead of 1.67 at 0.1 Hz (found by review); at the
 * paper's 30 Hz the response is e^-144 down by then, so the sum is that of
 * before, bit for bit. */
static long gain_samples(const excitation_params_t *p)
{
    double t = log(1e18) / (2.0 * excitation_filter_decay(p));
    double n = ceil(t * p->sample_rate);
    return n > 8192 ? (long)n : 8192;
}

/* sqrt(sum h^2) of the cascade's impulse response (below). */
static int noise_gain(const excitation_params_t *p, const double (*sos)[5], double *gain, err_t *e);

/* Filtered Gaussian noise (D10), n samples into r (no fade); r holds n + the
 * pre-roll: the noise is generated and filtered in place and shifted down
 * (no second record-sized buffer: its page faults cost more than its
 * instructions). */
static int gaussian_command(const excitation_params_t *p, int n, double *r, err_t *e)
{
    double sos[MAX_SECTIONS][5];
    int rc = excitation_butterworth(p->filter_order, p->cutoff, p->sample_rate, sos, e);
    if (rc)
        return rc;
    int nsec = p->filter_order / 2;
    int npre = gaussian_preroll(p);
    double gain;
    if ((rc = noise_gain(p, (const double(*)[5])sos, &gain, e)))
        return rc;
    double scale = p->sigma / gain;
    excitation_gaussian((uint64_t)p->seed, r, n + npre);
    excitation_filter((const double(*)[5])sos, nsec, r, n + npre);
    for (int i = 0; i < n; i++)
        r[i] = scale * r[npre + i]; /* reads ahead of the writes */
    return rc;
}

int excitation_noise_gain(const excitation_params_t *p, double *gain, err_t *e)
{
    double sos[MAX_SECTIONS][5];
    int rc = excitation_butterworth(p->filter_order, p->cutoff, p->sample_rate, sos, e);
    return rc ? rc : noise_gain(p, (const double(*)[5])sos, gain, e);
}

static int noise_gain(const excitation_params_t *p, const double (*sos)[5], double *gain, err_t *e)
{
    long nh = gain_samples(p);
    double *h = calloc((size_t)nh, sizeof(double));
    if (!h)
        return err_set(e, SO_ERR_RUN, "out of memory for the filter's impulse response");
    /* noise gain of the filter: sqrt(sum h^2) of its impulse response */
    h[0] = 1.0;
    excitation_filter(sos, p->filter_order / 2, h, (int)nh);
    double g2 = 0;
    for (long i = 0; i < nh; i++)
        g2 += h[i] * h[i];
    free(h);
    *gain = sqrt(g2);
    return SO_OK;
}

int excitation_multisine_period(const excitation_params_t *p, double *out, err_t *e)
{
    double np = p->record * p->sample_rate;
    if (fabs(np - lround(np)) > 1e-6 * np) /* a whole number of samples, to rounding (not a unit) */
        return err_set(e, SO_ERR_INPUT,
                       "multisine: the record (%g s) must be a whole number of samples at %g Hz",
                       p->record, p->sample_rate);
    if (p->cutoff * p->record < 1.0)
        return err_set(e, SO_ERR_INPUT, "multisine: no line below %g Hz in a %g s period",
                       p->cutoff, p->record);
    *out = p->record;
    return SO_OK;
}

/* Random-phase multisine (issue 9): lines k / T, k = 1..K (K / T <= cutoff,
 * T = the analysed record), equal amplitude a = sigma sqrt(2 / K) so the rms
 * is sigma exactly (sum of K sines of amplitude a), phases uniform from the
 * seeded generator.  One period is synthesized by FFTW's inverse real FFT
 * and repeated: the record holds exactly one period, its spectrum is leakage
 * free. */
static int multisine_command(const excitation_params_t *p, int n, double *r, err_t *e)
{
    double period;
    int rc = excitation_multisine_period(p, &period, e);
    if (rc)
        return rc;
    int np = (int)lround(period * p->sample_rate), nb = np / 2 + 1;
    int k_max = (int)floor(p->cutoff * period + 1e-9);
    if (k_max >= nb - 1)
        k_max = nb - 2; /* below Nyquist */
    double *x = fftw_malloc(sizeof(double) * (size_t)np);
    fftw_complex *X = fftw_malloc(sizeof(fftw_complex) * (size_t)nb);
    fftw_plan plan = NULL;
    if (!x || !X) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    plan = fftw_plan_dft_c2r_1d(np, X, x, FFTW_ESTIMATE);
    if (!plan) {
        rc = err_set(e, SO_ERR_RUN, "FFTW could not plan a %d-point transform", np);
        goto cleanup;
    }
    double a = p->sigma * sqrt(2.0 / k_max);
    uint64_t st = (uint64_t)p->seed;
    memset(X, 0, sizeof(fftw_complex) * (size_t)nb);
    for (int k = 1; k <= k_max; k++) {
        double phi = 2.0 * M_PI * (double)(excitation_splitmix64(&st) >> 11) / 9007199254740992.0;
        X[k][0] = 0.5 * a * cos(phi); /* c2r: x[i] = sum_k a cos(2 pi k i / np + phi) */
        X[k][1] = 0.5 * a * sin(phi);
    }
    fftw_execute(plan);
    for (int i = 0; i < n; i++)
        r[i] = x[i % np];
cleanup:
    if (plan)
        fftw_destroy_plan(plan);
    fftw_free(x);
    fftw_free(X);
    return rc;
}

/* The command spline: the natural cubic spline (C2) through the samples,
 * tabulated per interval for excitation_eval.  Why not gsl_spline_eval: the
 * integrator asks for r(t), r'(t) at about 9 k new times per simulated second
 * (steps and output samples); two binary searches over the record plus GSL's
 * per-call coefficients took 160 ns a pair, about 15 % of a 32 s rig run of #19
 * (perf).  The uniform grid gives the interval in O(1).
 *
 * The coefficients c_i = r''(t_i) / 2 solve the spline's symmetric
 * tridiagonal system (natural ends c_0 = c_n-1 = 0; row k for c_k+1:
 * h_k c_k + 2 (h_k + h_k+1) c_k+1 + h_k+1 c_k+2 = 3 (dy_k+1 / h_k+1 -
 * dy_k / h_k), the slopes formed with 1 / h), by the L D L^T elimination
 * (forward: alpha_k = diag_k - off_k-1 gamma_k-1, gamma_k = off_k / alpha_k,
 * z_k = g_k - gamma_k-1 z_k-1; back: x_k = z_k / alpha_k - gamma_k x_k+1):
 * the same system and operations as gsl_spline_init's cspline and
 * gsl_linalg_solve_symm_tridiag, so the values are bit-identical to
 * gsl_spline_eval_e / _deriv_e (test_vibration checks every bit).  Written
 * out rather than calling GSL because it runs in place in the table's own
 * memory (gamma, z and alpha in the b, d, c fields, then c): GSL's
 * spline copies t and r and keeps four more arrays, its tridiagonal solver
 * four more, and reading c back cost a deriv2 evaluation per knot.
 * `shockopt psd` of the paper case at a 32 s record: excitation_create
 * 62.5 -> 28.1 million instructions (callgrind; with the in-place pre-roll
 * of gaussian_command), the process's page faults 6 260 -> 4 210 (perf
 * stat; 4 470 before r_i left the table), which on this virtual machine cost ~10 us each: more than
 * the instructions. */
static int spline_table(excitation_t *x, err_t *e)
{
    const int n = x->n, m = n - 2; /* unknowns c_1 .. c_n-2 */
    const double *t = x->t, *r = x->r;
    cubic_t *q = x->cub;
    if (n < 3)
        return err_set(e, SO_ERR_RUN, "the command spline needs 3 samples, not %d", n);
    /* forward, the system's row k formed on the fly: .b = gamma_k, .d = z_k,
     * alpha_k parked in q[k + 1].c until the back substitution puts c_k+1 there */
    double off_prev = 0.0, gamma_prev = 0.0, z_prev = 0.0;
    for (int k = 0; k < m; k++) {
        double h0 = t[k + 1] - t[k], h1 = t[k + 2] - t[k + 1];
        double g0 = h0 != 0.0 ? 1.0 / h0 : 0.0, g1 = h1 != 0.0 ? 1.0 / h1 : 0.0;
        double off = h1, diag = 2.0 * (h1 + h0);
        double g = 3.0 * ((r[k + 2] - r[k + 1]) * g1 - (r[k + 1] - r[k]) * g0);
        double alpha = k == 0 ? diag : diag - off_prev * gamma_prev;
        double z = k == 0 ? g : g - gamma_prev * z_prev;
        if (alpha == 0.0)
            return err_set(e, SO_ERR_RUN, "cannot build the command spline (singular)");
        double gamma = k + 1 < m ? off / alpha : 0.0;
        q[k].b = gamma;
        q[k].d = z;
        q[k + 1].c = alpha;
        off_prev = off;
        gamma_prev = gamma;
        z_prev = z;
    }
    q[0].c = 0.0;                      /* natural end */
    for (int k = m - 1; k >= 0; k--) { /* back: c_k+1 */
        double alpha = q[k + 1].c;
        q[k + 1].c = k == m - 1 ? q[k].d / alpha : q[k].d / alpha - q[k].b * q[k + 2].c;
    }
    for (int i = 0; i + 1 < n; i++) {
        double c_lo = q[i].c, c_hi = i + 1 < n - 1 ? q[i + 1].c : 0.0;
        double dx = t[i + 1] - t[i], dy = r[i + 1] - r[i];
        q[i].b = dy / dx - dx * (c_hi + 2.0 * c_lo) / 3.0;
        q[i].d = (c_hi - c_lo) / (3.0 * dx);
    }
    return SO_OK;
}

int excitation_create(const excitation_params_t *p, double duration, excitation_t **out, err_t *e)
{
    int rc = SO_OK;
    int n = (int)ceil(duration * p->sample_rate) + 2;
    excitation_t *x = calloc(1, sizeof *x);
    if (!x)
        return err_set(e, SO_ERR_RUN, "out of memory");
    x->n = n;
    x->fs = p->sample_rate;
    x->fade = p->fade_in;
    x->t = malloc(sizeof(double) * (size_t)n);
    x->r = malloc(sizeof(double) * (size_t)(n + gaussian_preroll(p)));
    if (!x->t || !x->r) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    rc = p->kind == EXC_MULTISINE ? multisine_command(p, n, x->r, e)
                                  : gaussian_command(p, n, x->r, e);
    if (rc)
        goto cleanup;
    for (int i = 0; i < n; i++) {
        double t = i / p->sample_rate;
        double fade = t >= p->fade_in ? 1.0 : 0.5 * (1.0 - cos(M_PI * t / p->fade_in));
        x->t[i] = t;
        x->r[i] *= fade;
    }
    x->cub = malloc(sizeof(cubic_t) * (size_t)(n - 1));
    if (!x->cub) {
        rc = err_set(e, SO_ERR_RUN, "out of memory");
        goto cleanup;
    }
    if ((rc = spline_table(x, e)))
        goto cleanup;
    *out = x;
    x = NULL;
cleanup:
    excitation_free(x);
    return rc;
}

void excitation_free(excitation_t *x)
{
    if (!x)
        return;
    free(x->cub);
    free(x->t);
    free(x->r);
    free(x);
}

void excitation_eval(const excitation_t *x, double t, double *r, double *rdot)
{
    const double *ta = x->t;
    double tmax = ta[x->n - 1];
    if (t < 0)
        t = 0;
    if (t > tmax)
        t = tmax;
    /* the interval gsl_interp_bsearch finds: t_i <= t < t_i+1, the last one
     * for t = t_max; the uniform grid gives it to within one step */
    int i = (int)(t * x->fs);
    if (i > x->n - 2)
        i = x->n - 2;
    while (i > 0 && ta[i] > t)
        i--;
    while (i < x->n - 2 && ta[i + 1] <= t)
        i++;
    const cubic_t *q = &x->cub[i];
    double h = t - ta[i]; /* cspline_eval and cspline_eval_deriv of GSL 2.7 */
    *r = x->r[i] + h * (q->b + h * (q->c + h * q->d));
    *rdot = q->b + h * (2.0 * q->c + 3.0 * q->d * h);
}

const double *excitation_samples(const excitation_t *x, int *n)
{
    *n = x->n;
    return x->r;
}
