/* study/records: the per-design vibration records (open addressing, linear
 * probing).  A record packed with hand_over leaves the table (a serving MPI
 * rank keeps nothing it has sent): every other one must still be found,
 * with its own numbers, whatever the clusters the removals cut through, and
 * across the table's growth. */
#include "test_util.h"

#include <stdint.h>
#include <string.h>

#include "records.h"

enum { N = 3000, SEG = 3, PTS = 4 };

/* Design k's levels (six 6-bit fields) and a record that names it. */
static void design_of(int k, double *x)
{
    for (int j = 0; j < CASE_NVARS; j++)
        x[j] = (double)((k >> (2 * j)) & 3) + (j == 0 ? 4 * (k >> 12) : 0);
    x[5] = (double)(k % 64);
    x[4] = (double)((k / 64) % 64);
}

static void record_of(int k, double *band, vib_record_t *rec)
{
    for (int i = 0; i < SEG * PTS; i++)
        band[i] = k + 0.001 * i;
    *rec = (vib_record_t){.segments = SEG, .points = PTS, .var_factor = 1.5, .band = band};
}

static void hand_over_removes_only_that_record(void **state)
{
    (void)state;
    dp_records_t *r = NULL;
    err_t e = {0};
    assert_int_equal(dp_records_create(&r, &e), SO_OK);
    double x[CASE_NVARS], band[SEG * PTS], aux[DP_RECORD_PACK_HEAD + SEG * PTS];
    vib_record_t rec;
    for (int k = 0; k < N; k++) { /* grows from 1 024 slots */
        design_of(k, x);
        record_of(k, band, &rec);
        assert_int_equal(dp_records_put(r, x, &rec, &e), SO_OK);
    }
    assert_int_equal(dp_records_count(r), N);
    /* pack without hand-over: the record stays; with it, it goes */
    design_of(7, x);
    assert_int_equal(dp_records_pack(r, x, NULL, 0, true), DP_RECORD_PACK_HEAD + SEG * PTS);
    assert_int_equal(dp_records_pack(r, x, aux, 2, true), DP_RECORD_PACK_HEAD + SEG * PTS);
    assert_int_equal(dp_records_pack(r, x, aux, (int)(sizeof aux / sizeof *aux), false),
                     DP_RECORD_PACK_HEAD + SEG * PTS);
    assert_int_equal(dp_records_count(r), N);
    /* every third design handed over, in an order unlike the insertion's */
    for (int k = N - 1; k >= 0; k--) {
        if (k % 3)
            continue;
        design_of(k, x);
        int n = dp_records_pack(r, x, aux, (int)(sizeof aux / sizeof *aux), true);
        assert_int_equal(n, DP_RECORD_PACK_HEAD + SEG * PTS);
        assert_true(aux[0] == SEG && aux[1] == PTS && aux[2] == 1.5);
        assert_true(aux[DP_RECORD_PACK_HEAD] == k && aux[n - 1] == k + 0.001 * (SEG * PTS - 1));
    }
    assert_int_equal(dp_records_count(r), N - (N + 2) / 3);
    for (int k = 0; k < N; k++) {
        design_of(k, x);
        vib_record_t got = {0};
        int rc = dp_records_get(r, x, &got, NULL);
        if (k % 3 == 0) {
            assert_int_equal(rc, SO_ERR_INPUT);
            assert_int_equal(dp_records_pack(r, x, aux, (int)(sizeof aux / sizeof *aux), true), 0);
            continue;
        }
        if (rc != SO_OK)
            fail_msg("design %d lost after the removals", k);
        assert_true(got.segments == SEG && got.points == PTS && got.band[0] == k &&
                    got.band[SEG * PTS - 1] == k + 0.001 * (SEG * PTS - 1));
        vib_record_free(&got);
    }
    /* a removed design can be kept again, and found */
    design_of(0, x);
    record_of(0, band, &rec);
    assert_int_equal(dp_records_put(r, x, &rec, &e), SO_OK);
    assert_int_equal(dp_records_pack(r, x, NULL, 0, false), DP_RECORD_PACK_HEAD + SEG * PTS);
    dp_records_free(r);
}

/* records.c's slot of a key in a table of cap slots (a copy: the test
 * needs keys whose clusters wrap from the table's end to its start) */
static long home_of(const double *x, long cap)
{
    uint64_t k = 0;
    for (int j = 0; j < CASE_NVARS; j++)
        k = (k << 6) | (uint64_t)((int)x[j] & 63);
    k += 1;
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return (long)(k & (uint64_t)(cap - 1));
}

/* A cluster across the end of the (first, 1 024-slot) table: a at home
 * 1 022, b at 1 023, c at 0 (slot 0), d at 1 023 (wrapped to slot 1).  a
 * removed: b and c stay (each at or after its home), d moves back; all found.
 * (c staying is the case a shift that forgot the wrap gets wrong.) */
static void removal_across_the_wrap(void **state)
{
    (void)state;
    enum { M = 4 };
    double x[M][CASE_NVARS], band[SEG * PTS];
    int found = 0;
    const long want[M] = {1022, 1023, 0, 1023};
    for (int k = 0; k < 1 << 22 && found < M; k++) {
        double y[CASE_NVARS];
        for (int j = 0; j < CASE_NVARS; j++)
            y[j] = (double)((k >> (4 * j)) & 15);
        if (home_of(y, 1024) == want[found])
            memcpy(x[found++], y, sizeof y);
    }
    assert_int_equal(found, M);
    dp_records_t *r = NULL;
    err_t e = {0};
    vib_record_t rec, got = {0};
    assert_int_equal(dp_records_create(&r, &e), SO_OK);
    for (int i = 0; i < M; i++) {
        record_of(100 + i, band, &rec);
        assert_int_equal(dp_records_put(r, x[i], &rec, &e), SO_OK);
    }
    assert_int_equal(dp_records_take(r, x[0], &got), SO_OK);
    assert_true(got.band[0] == 100);
    vib_record_free(&got);
    for (int i = 1; i < M; i++) {
        if (dp_records_get(r, x[i], &got, NULL) != SO_OK)
            fail_msg("record %d lost after a removal across the wrap", i);
        assert_true(got.band[0] == 100 + i);
        vib_record_free(&got);
    }
    assert_int_equal(dp_records_take(r, x[0], &got), SO_ERR_INPUT);
    assert_int_equal(dp_records_count(r), M - 1);
    dp_records_free(r);
}

static void put_packed_round_trip(void **state)
{
    (void)state;
    dp_records_t *a = NULL, *b = NULL;
    err_t e = {0};
    assert_int_equal(dp_records_create(&a, &e), SO_OK);
    assert_int_equal(dp_records_create(&b, &e), SO_OK);
    double x[CASE_NVARS], band[SEG * PTS], aux[DP_RECORD_PACK_HEAD + SEG * PTS];
    vib_record_t rec, got = {0};
    design_of(42, x);
    record_of(42, band, &rec);
    assert_int_equal(dp_records_put(a, x, &rec, &e), SO_OK);
    int n = dp_records_pack(a, x, aux, (int)(sizeof aux / sizeof *aux), true);
    assert_int_equal(dp_records_count(a), 0);
    assert_int_equal(dp_records_put_packed(b, x, aux, n), 0);
    assert_int_equal(dp_records_get(b, x, &got, &e), SO_OK);
    assert_memory_equal(got.band, band, sizeof band);
    assert_true(got.var_factor == 1.5);
    vib_record_free(&got);
    aux[0] = SEG + 1; /* does not add up */
    assert_int_not_equal(dp_records_put_packed(a, x, aux, n), 0);
    dp_records_free(a);
    dp_records_free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hand_over_removes_only_that_record),
        cmocka_unit_test(removal_across_the_wrap),
        cmocka_unit_test(put_packed_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
