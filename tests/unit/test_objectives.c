/* eq. 10-14 by hand examples, with each option of MODEL.md §0 (D3, D4, D5, D7). */
#include "test_util.h"

#include "objectives.h"

static band_t two_rows(void)
{
    band_t b = {0};
    b.n = 2;
    b.row[0] = (band_row_t){0.1, 90, 100, 110, 10};
    b.row[1] = (band_row_t){0.2, 180, 200, 220, 10};
    return b;
}

static void df_signed_mean(void **state)
{
    (void)state;
    band_t b = two_rows();
    const double f[] = {105, 170};
    /* row 1: (105-110)/20 + (105-90)/20 = 0.5; row 2: (170-220)/40 + (170-180)/40 = -1.5
     * eq. 11: (0.5 - 1.5)/(2*2) = -0.25, D3 outer |.| -> 0.25 */
    assert_close(objectives_df_direction(&b, f, DF_SIGNED_MEAN, 1.0), 0.25, 1e-14, 0);
    /* alpha 2: (0.0625 + 0.5625 + 1.5625 + 0.0625)/4 = 0.5625 */
    assert_close(objectives_df_direction(&b, f, DF_SIGNED_MEAN, 2.0), 0.5625, 1e-14, 0);
    /* on nominal: zero */
    const double nom[] = {100, 200};
    assert_close(objectives_df_direction(&b, nom, DF_SIGNED_MEAN, 1.0), 0.0, 0, 1e-15);
}

static void df_mean_abs(void **state)
{
    (void)state;
    band_t b = two_rows();
    const double f[] = {105, 170};
    /* |105-100|/20 = 0.25, |170-200|/40 = 0.75 -> 0.5; alpha 2: (0.0625+0.5625)/2 */
    assert_close(objectives_df_direction(&b, f, DF_MEAN_ABS, 1.0), 0.5, 1e-14, 0);
    assert_close(objectives_df_direction(&b, f, DF_MEAN_ABS, 2.0), 0.3125, 1e-14, 0);
    /* no cancellation: +-equal deviations do not sum to zero */
    const double g[] = {110, 180};
    assert_close(objectives_df_direction(&b, g, DF_SIGNED_MEAN, 1.0), 0.0, 0, 1e-15);
    assert_close(objectives_df_direction(&b, g, DF_MEAN_ABS, 1.0), 0.5, 1e-14, 0);
}

static void df_compression_signs(void **state)
{
    (void)state;
    /* Table 5 row 1 as printed: min -320.4, nominal -356, max -391.6 (F_max < F_min).
     * D7: magnitudes, beta = |F_max - F_min| = 71.2 > 0. A force of -360 N: */
    const double printed_min = -320.4, printed_nom = -356, printed_max = -391.6;
    band_t b = {0};
    b.n = 1;
    b.row[0] = (band_row_t){0.13, fabs(printed_min), fabs(printed_nom), fabs(printed_max), 15};
    const double f[] = {fabs(-360.0)};
    double expect = fabs(((360 - 391.6) / 71.2 + (360 - 320.4) / 71.2) / 2.0);
    assert_close(objectives_df_direction(&b, f, DF_SIGNED_MEAN, 1.0), expect, 1e-12, 0);
    assert_close(expect, 0.0561797752808989, 1e-12, 0);
    /* as printed, eq. 12 gives a negative tolerance range */
    assert_true(printed_max - printed_min < 0);
    /* a compression force too large in magnitude errs the same way as a rebound one */
    const double big[] = {fabs(-420.0)};
    assert_true(objectives_df_direction(&b, big, DF_SIGNED_MEAN, 1.0) > 0.5);
}

static void combine(void **state)
{
    (void)state;
    assert_close(objectives_combine(0.2, 0.4, COMBINE_MEAN), 0.3, 1e-14, 0);
    assert_close(objectives_combine(0.2, 0.4, COMBINE_MAX), 0.4, 1e-14, 0);
}

static void stress_eq14(void **state)
{
    (void)state;
    const double s[] = {800e6, 900e6, 1000e6};
    /* ref 0, tol 100 MPa: alpha 1 -> (8+9+10)/3 = 9 (D5); alpha 2 -> (64+81+100)/3 */
    assert_close(objectives_stress_valve(s, 3, 0, 100e6, 1.0), 9.0, 1e-14, 0);
    assert_close(objectives_stress_valve(s, 3, 0, 100e6, 2.0), 245.0 / 3.0, 1e-14, 0);
    /* ref 950 MPa: d = -150, -50, +50 MPa.  alpha 1: sgn(d) d/tol = |d|/tol -> 2.5/3;
     * alpha 2: sgn(d) (d/tol)^2 = -2.25 - 0.25 + 0.25 -> |-2.25/3| = 0.75 */
    assert_close(objectives_stress_valve(s, 3, 950e6, 100e6, 1.0), 2.5 / 3.0, 1e-14, 0);
    assert_close(objectives_stress_valve(s, 3, 950e6, 100e6, 2.0), 0.75, 1e-14, 0);
}

static void psd_eq13(void **state)
{
    (void)state;
    const double a[] = {11, 8, 13}, ref[] = {10, 10, 10};
    /* d = 1, -2, 3 dB, tol 2, alpha 1: sum |d|/tol = 3; span 330 Hz (as printed) or 3 points */
    assert_close(objectives_psd(a, ref, 3, 330, 2, 1, PSD_NORM_SPAN), 3.0 / 330.0, 1e-14, 0);
    assert_close(objectives_psd(a, ref, 3, 330, 2, 1, PSD_NORM_POINTS), 1.0, 1e-14, 0);
    /* alpha 2: 0.25 - 1 + 2.25 = 1.5 */
    assert_close(objectives_psd(a, ref, 3, 330, 2, 2, PSD_NORM_POINTS), 0.5, 1e-14, 0);
}

/* One-sided eq. 13 (issue 9): only bands louder than the target count. */
static void psd_one_sided(void **state)
{
    (void)state;
    const double a[] = {11, 8, 13}, ref[] = {10, 10, 10};
    /* d = 1, -2, 3 dB: louder bands 1 and 3 -> (1 + 3)/2 = 2 over 3 points */
    assert_close(objectives_psd_sided(a, ref, 3, 330, 2, 1, PSD_NORM_POINTS, PSD_LOUDER), 2.0 / 3.0,
                 1e-14, 0);
    assert_close(objectives_psd_sided(a, ref, 3, 330, 2, 1, PSD_NORM_SPAN, PSD_LOUDER), 2.0 / 330.0,
                 1e-14, 0);
    /* alpha 2: 0.25 + 2.25 = 2.5, no signed cancellation */
    assert_close(objectives_psd_sided(a, ref, 3, 330, 2, 2, PSD_NORM_POINTS, PSD_LOUDER), 2.5 / 3.0,
                 1e-14, 0);
    /* quieter everywhere: no error (two-sided: 2) */
    const double q[] = {8, 8, 8};
    assert_close(objectives_psd_sided(q, ref, 3, 330, 2, 1, PSD_NORM_POINTS, PSD_LOUDER), 0.0, 0,
                 0);
    assert_close(objectives_psd_sided(q, ref, 3, 330, 2, 1, PSD_NORM_POINTS, PSD_TWO_SIDED), 1.0,
                 1e-14, 0);
    /* two-sided is eq. 13 exactly */
    assert_close(objectives_psd_sided(a, ref, 3, 330, 2, 2, PSD_NORM_POINTS, PSD_TWO_SIDED),
                 objectives_psd(a, ref, 3, 330, 2, 2, PSD_NORM_POINTS), 0, 0);
}

static void power_rule(void **state)
{
    (void)state;
    assert_close(objectives_pow(-2, 2), 4, 0, 0);
    assert_close(objectives_pow(-2, 3), -8, 0, 0);
    assert_close(objectives_pow(-4, 0.5), -2, 1e-15, 0);
    assert_close(objectives_pow(4, 1.5), 8, 1e-15, 0);
}

static void band_violation(void **state)
{
    (void)state;
    band_t b = two_rows();
    const double f[] = {105, 170};
    int n = -1;
    /* row 2 is 10 N below min: excess 10/40 */
    assert_close(objectives_band_violation(&b, f, &n), 0.25, 1e-14, 0);
    assert_int_equal(n, 1);
    const double in[] = {90, 220}; /* edges are inside */
    assert_close(objectives_band_violation(&b, in, &n), 0.0, 0, 0);
    assert_int_equal(n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(psd_one_sided),  cmocka_unit_test(df_signed_mean),
        cmocka_unit_test(df_mean_abs),    cmocka_unit_test(df_compression_signs),
        cmocka_unit_test(combine),        cmocka_unit_test(stress_eq14),
        cmocka_unit_test(psd_eq13),       cmocka_unit_test(power_rule),
        cmocka_unit_test(band_violation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
