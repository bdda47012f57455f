/* Statistical control of eps_PSD (issue 9): standard errors from the record
 * (vibration.c, delete-one-segment jackknife) against the seed-to-seed spread,
 * paired differences, the multisine excitation, the PSD options (one-sided
 * eq. 13, target offset).  A separate suite from test_vibration (which is near
 * 600 lines) so meson runs the two in parallel. */
#include "test_util.h"

#include <string.h>

#include "case_io.h"
#include "excitation.h"
#include "spectrum.h"
#include "vibration.h"

/* The reduced case of the seed study: the paper case with a 4 s record (15
 * Welch segments; at 7 segments the jackknife is conservative by ~1.2, see
 * README/report), rtol 1e-4 as shipped, 30 seeds. */
#define NSEEDS 30
#define RECORD 4.0

typedef struct {
    case_t c;
    double eps[2][NSEEDS], se[2][NSEEDS], diff[NSEEDS], diff_se[NSEEDS];
} study_t;

static design_t levels(const case_t *c, const char *text)
{
    int lv[CASE_NVARS];
    design_t d;
    err_t e = {0};
    if (case_parse_levels(c, text, lv, &e) || case_design_from_levels(c, lv, &d, &e))
        fail_msg("%s: %s", text, e.msg);
    return d;
}

/* issue 9's close pair: the sign of their difference changes between seeds at 2 s */
static int run_study(void **state)
{
    study_t *s = calloc(1, sizeof *s);
    if (!s || case_io_load_default(&s->c, NULL) != SO_OK)
        return -1;
    s->c.excitation.record = RECORD;
    design_t d[2] = {levels(&s->c, "3,7,3,4,1,10"), levels(&s->c, "5,2,3,4,1,10")};
    for (int k = 0; k < NSEEDS; k++) {
        s->c.excitation.seed = 1 + k;
        vibration_t *v = NULL;
        vib_result_t r[2];
        memset(r, 0, sizeof r);
        err_t e = {0};
        int rc = vibration_create(&s->c, true, &v, &e);
        for (int j = 0; !rc && j < 2; j++) {
            rc = vibration_evaluate(v, &s->c, &d[j], &r[j], &e);
            s->eps[j][k] = r[j].eps;
            s->se[j][k] = r[j].eps_se;
        }
        if (!rc)
            rc = vibration_paired_diff(v, &s->c, &r[0], &r[1], &s->diff[k], &s->diff_se[k], &e);
        vib_result_free(&r[0]);
        vib_result_free(&r[1]);
        vibration_free(v);
        if (rc) {
            fprintf(stderr, "seed %d: %s\n", k + 1, e.msg);
            free(s);
            return -1;
        }
    }
    *state = s;
    return 0;
}

static int end_study(void **state)
{
    free(*state);
    return 0;
}

static double sd(const double *x, int n)
{
    double m = 0, ss = 0;
    for (int i = 0; i < n; i++)
        m += x[i] / n;
    for (int i = 0; i < n; i++)
        ss += (x[i] - m) * (x[i] - m);
    return sqrt(ss / (n - 1));
}

static double rms(const double *x, int n)
{
    double ss = 0;
    for (int i = 0; i < n; i++)
        ss += x[i] * x[i];
    return sqrt(ss / n);
}

static void within_factor(const char *what, double est, double spread, double f)
{
    print_message("%s: rms standard error %.5f, seed-to-seed sd %.5f (ratio %.2f)\n", what, est,
                  spread, est / spread);
    if (!(est <= f * spread && spread <= f * est))
        fail_msg("%s: standard error %.5f vs seed spread %.5f: not within a factor %g", what, est,
                 spread, f);
}

static void eps_se_matches_seed_spread(void **state)
{
    const study_t *s = *state;
    within_factor("eps [3 7 3 4 1 10]", rms(s->se[0], NSEEDS), sd(s->eps[0], NSEEDS), 1.5);
    within_factor("eps [5 2 3 4 1 10]", rms(s->se[1], NSEEDS), sd(s->eps[1], NSEEDS), 1.5);
}

static void paired_se_matches_seed_spread(void **state)
{
    const study_t *s = *state;
    within_factor("paired difference", rms(s->diff_se, NSEEDS), sd(s->diff, NSEEDS), 1.5);
    /* common random numbers: the paired error is a fraction of either absolute one */
    assert_true(rms(s->diff_se, NSEEDS) < 0.3 * rms(s->se[0], NSEEDS));
    for (int k = 0; k < NSEEDS; k++)
        assert_close(s->diff[k], s->eps[0][k] - s->eps[1][k], 0, 0);
}

/* Exact small cases of the estimator and its error paths (2 s record). */
static void se_properties(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    c->excitation.record = 2.0;
    vibration_t *v = NULL;
    err_t e = {0};
    assert_int_equal(vibration_create(c, true, &v, &e), SO_OK);
    design_t d = levels(c, "3,7,3,4,1,10");
    vib_result_t r, r2;
    assert_int_equal(vibration_evaluate(v, c, &d, &r, &e), SO_OK);
    /* the same eps as the plain evaluation, bit for bit */
    double eps;
    assert_int_equal(vibration_eps_psd(v, c, &d, &eps, NULL, NULL, &e), SO_OK);
    assert_true(r.eps == eps);
    assert_int_equal(r.rec.segments, 7); /* 8192 samples, 2048 per segment, 50 % overlap */
    assert_int_equal(r.rec.points, 34);
    assert_true(r.eps_se > 0 && r.eps_se < 0.5 * r.eps);
    /* a design paired with itself: no difference, no error */
    double diff, se;
    assert_int_equal(vibration_paired_diff(v, c, &r, &r, &diff, &se, &e), SO_OK);
    assert_true(diff == 0 && se == 0);
    /* the baseline is the target's own record: its eps (3 dB everywhere) is exact */
    int k = case_find_design(c, c->objectives.baseline);
    design_t db;
    assert_int_equal(case_design_from_levels(c, c->design[k].level, &db, NULL), SO_OK);
    assert_int_equal(vibration_evaluate(v, c, &db, &r2, &e), SO_OK);
    assert_close(r2.eps_se, 0, 0, 1e-12);
    vib_result_free(&r2);
    /* records of another length cannot be paired */
    case_t *c4 = malloc(sizeof *c4);
    *c4 = *c;
    c4->excitation.record = 4.0;
    vibration_t *v4 = NULL;
    assert_int_equal(vibration_create(c4, false, &v4, &e), SO_OK);
    assert_int_equal(vibration_evaluate(v4, c4, &d, &r2, &e), SO_OK);
    assert_true(isnan(r2.eps) && isnan(r2.eps_se) && r2.rec.segments == 15);
    assert_int_equal(vibration_paired_diff(v, c, &r, &r2, &diff, &se, &e), SO_ERR_INPUT);
    assert_int_equal(vibration_eps_se(v4, c4, &r2.rec, &se, &e), SO_ERR_INPUT);
    vib_result_free(&r2);
    vibration_free(v4);
    vib_result_free(&r);
    vibration_free(v);
    free(c4);
    free(c);
}

/* Welch (1967): Hann segments half overlapping share sum w w_h = N/16 against
 * sum w^2 = 3N/8, so one bin's periodograms correlate by (1/6)^2 = 1/36. */
static void overlap_correlation(void **state)
{
    (void)state;
    double rho[4];
    assert_int_equal(spectrum_overlap_rho(2048, 0.5, 1, rho, 4), 1);
    assert_close(rho[0], 1.0 / 36.0, 1e-12, 0);
    /* a band of 5 bins correlates more (leakage between neighbours), still weakly */
    assert_int_equal(spectrum_overlap_rho(2048, 0.5, 5, rho, 4), 1);
    assert_true(rho[0] > 1.0 / 36.0 && rho[0] < 0.1);
    assert_int_equal(spectrum_overlap_rho(2048, 0.0, 5, rho, 4), 0);
    assert_int_equal(spectrum_overlap_rho(2048, 0.75, 1, rho, 4), 3);
    /* factor = (1 + 2 s1) / (1 - 2 s1/(M-1)), s1 = rho (M-1)/M */
    double r1 = 0.1, s1 = 0.1 * 6 / 7;
    assert_close(spectrum_jackknife_factor(&r1, 1, 7), (1 + 2 * s1) / (1 - 2 * s1 / 6), 1e-14, 0);
    assert_close(spectrum_jackknife_factor(rho, 0, 7), 1.0, 0, 0);
    /* the per-segment periodograms average to the Welch estimate */
    const int n = 16384;
    double *x = malloc(sizeof(double) * n);
    excitation_gaussian(3, x, n);
    spectrum_t s;
    assert_int_equal(spectrum_welch_segments(x, n, 4096, 2048, 0.5, &s, NULL), SO_OK);
    assert_int_equal(s.segments, 15);
    for (int k = 0; k < s.nbins; k += 97) {
        double m = 0;
        for (int j = 0; j < s.segments; j++)
            m += s.seg_psd[(size_t)j * s.nbins + k] / s.segments;
        assert_close(m, s.psd[k], 1e-12, 0);
    }
    spectrum_free(&s);
    free(x);
}

/* Random-phase multisine: one period per record, flat lines up to the cutoff,
 * rms sigma exactly, periodic, the seed moves the phases only. */
static void multisine_command(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    excitation_params_t p = c->excitation;
    assert_int_equal(p.kind, EXC_GAUSSIAN); /* the shipped case keeps D10 */
    p.kind = EXC_MULTISINE;
    p.record = 2.0;
    excitation_t *x = NULL;
    assert_int_equal(excitation_create(&p, 5.0, &x, NULL), SO_OK);
    int n, np = (int)lround(p.record * p.sample_rate);
    const double *r = excitation_samples(x, &n);
    int i0 = (int)lround(1.0 * p.sample_rate); /* after the fade-in */
    double m2 = 0;
    for (int i = i0; i < i0 + np; i++) {
        m2 += r[i] * r[i];
        assert_close(r[i + np], r[i], 1e-12, 1e-18); /* periodic */
    }
    assert_close(sqrt(m2 / np), p.sigma, 1e-9, 0);
    /* DFT of one period: K = 60 equal lines at k/T, k = 1..60, nothing else */
    double *seg = malloc(sizeof(double) * (size_t)np);
    memcpy(seg, r + i0, sizeof(double) * (size_t)np);
    double line = 0, off = 0, lmin = INFINITY, lmax = 0;
    for (int k = 0; k <= 80; k++) {
        double re = 0, im = 0;
        for (int i = 0; i < np; i++) {
            re += seg[i] * cos(2 * M_PI * k * i / np);
            im -= seg[i] * sin(2 * M_PI * k * i / np);
        }
        double a = 2 * sqrt(re * re + im * im) / np;
        if (k >= 1 && k <= 60) {
            line += a * a / 2;
            lmin = fmin(lmin, a);
            lmax = fmax(lmax, a);
        } else {
            off += a * a / 2;
        }
    }
    assert_close(line, p.sigma * p.sigma, 1e-9, 0);
    assert_true(off < 1e-18 * line);
    assert_close(lmin, lmax, 1e-9, 0);
    free(seg);
    /* another seed: other phases, same amplitudes */
    excitation_params_t q = p;
    q.seed = p.seed + 1;
    excitation_t *y = NULL;
    assert_int_equal(excitation_create(&q, 5.0, &y, NULL), SO_OK);
    int m;
    const double *ry = excitation_samples(y, &m);
    assert_true(fabs(ry[i0] - r[i0]) > 1e-6 * p.sigma);
    excitation_free(y);
    excitation_free(x);
    /* a record that is not a whole number of samples has no period */
    p.record = 2.0 + 0.3 / p.sample_rate;
    err_t e = {0};
    assert_int_equal(excitation_create(&p, 5.0, &x, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "whole number of samples"));
    free(c);
}

/* PSD options (issue 9): the target offset (Table 3: -3 dB, Table 6: -10 dB)
 * and the one-sided eq. 13, on the baseline design whose levels sit exactly
 * -offset above the target at every point. */
static void psd_target_options(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    c->excitation.record = 1.0;
    int k = case_find_design(c, c->objectives.baseline);
    design_t d;
    assert_int_equal(case_design_from_levels(c, c->design[k].level, &d, NULL), SO_OK);
    const objective_params_t *o = &c->objectives;
    double per_db = 34.0 / o->psd_tol / (o->psd_f_hi - o->psd_f_lo); /* eq. 13, N = b - a */
    const double offsets[] = {-10.0, 10.0};
    for (int sided = 0; sided < 2; sided++)
        for (int j = 0; j < 2; j++) {
            c->objectives.psd_target_offset = offsets[j];
            c->objectives.psd_sided = sided ? PSD_LOUDER : PSD_TWO_SIDED;
            vibration_t *v = NULL;
            double eps;
            assert_int_equal(vibration_create(c, true, &v, NULL), SO_OK);
            assert_int_equal(vibration_eps_psd(v, c, &d, &eps, NULL, NULL, NULL), SO_OK);
            /* louder than the target by 10 dB counts both ways; 10 dB quieter only two-sided */
            double want = (sided && offsets[j] > 0) ? 0.0 : 10.0 * per_db;
            assert_close(eps, want, 1e-9, 1e-12);
            vibration_free(v);
        }
    free(c);
}

int main(void)
{
    const struct CMUnitTest seed_study[] = {
        cmocka_unit_test(eps_se_matches_seed_spread),
        cmocka_unit_test(paired_se_matches_seed_spread),
    };
    const struct CMUnitTest unit[] = {
        cmocka_unit_test(se_properties),
        cmocka_unit_test(overlap_correlation),
        cmocka_unit_test(multisine_command),
        cmocka_unit_test(psd_target_options),
    };
    int failed = cmocka_run_group_tests(unit, NULL, NULL);
    return failed + cmocka_run_group_tests(seed_study, run_study, end_study);
}
