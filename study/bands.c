#include "bands.h"

static const char *const field_keys[BAND_NFIELDS] = {"velocity_m_per_s", "min_N", "nominal_N",
                                                     "max_N", "tolerance_pct"};

const char *bands_field_key(band_field_t f)
{
    return f >= 0 && f < BAND_NFIELDS ? field_keys[f] : "?";
}

static int refuse(band_field_t *at, band_field_t f, int rc)
{
    if (at)
        *at = f;
    return rc;
}

int bands_check_row(const band_t *b, int i, band_field_t *at, err_t *e)
{
    const band_row_t *r = &b->row[i];
    if (!(r->velocity > 0 && r->velocity <= CASE_MAX_VELOCITY))
        return refuse(at, BAND_VELOCITY,
                      err_set(e, SO_ERR_INPUT,
                              "velocity %g m/s out of range (allowed (0, %g] m/s, a magnitude)",
                              r->velocity, CASE_MAX_VELOCITY));
    if (i > 0 && !(r->velocity > b->row[i - 1].velocity))
        return refuse(at, BAND_VELOCITY,
                      err_set(e, SO_ERR_INPUT, "velocities must increase: %g m/s after %g m/s",
                              r->velocity, b->row[i - 1].velocity));
    if (i + 1 < b->n && !(r->velocity < b->row[i + 1].velocity))
        return refuse(at, BAND_VELOCITY,
                      err_set(e, SO_ERR_INPUT, "velocities must increase: %g m/s before %g m/s",
                              r->velocity, b->row[i + 1].velocity));
    if (!(r->fmin > 0))
        return refuse(at, BAND_MIN,
                      err_set(e, SO_ERR_INPUT,
                              "force %g N must be > 0 (forces are magnitudes in both "
                              "directions, D7)",
                              r->fmin));
    if (!(r->fmin < r->fmax))
        return refuse(at, BAND_MAX,
                      err_set(e, SO_ERR_INPUT, "band max %g N must be greater than min %g N",
                              r->fmax, r->fmin));
    if (!(r->fnom >= r->fmin && r->fnom <= r->fmax))
        return refuse(at, BAND_NOMINAL,
                      err_set(e, SO_ERR_INPUT, "nominal %g N outside [min, max] = [%g, %g] N",
                              r->fnom, r->fmin, r->fmax));
    if (!(r->tol_pct >= 0 && r->tol_pct <= 100))
        return refuse(
            at, BAND_TOLERANCE,
            err_set(e, SO_ERR_INPUT, "value %g out of range (allowed [0, 100] %%)", r->tol_pct));
    return SO_OK;
}

int bands_check(const band_t *b, int *row, band_field_t *at, err_t *e)
{
    *row = 0;
    if (b->n < 1 || b->n > CASE_MAX_BAND_ROWS)
        return refuse(
            at, BAND_VELOCITY,
            err_set(e, SO_ERR_INPUT, "needs 1..%d rows, found %d", CASE_MAX_BAND_ROWS, b->n));
    for (int i = 0; i < b->n; i++) {
        int rc = bands_check_row(b, i, at, e);
        if (rc) {
            *row = i;
            return rc;
        }
    }
    return SO_OK;
}

bool bands_tolerance(const band_row_t *r, double *lo_pct, double *hi_pct)
{
    *lo_pct = *hi_pct = 0.0;
    if (!(r->fnom > 0))
        return false;
    *lo_pct = 100.0 * (r->fnom - r->fmin) / r->fnom;
    *hi_pct = 100.0 * (r->fmax - r->fnom) / r->fnom;
    return true;
}

/* The label a row's tolerance gets after an edit: the mean half-width. */
static void relabel(band_row_t *r)
{
    r->tol_pct = r->fnom > 0 ? 100.0 * (r->fmax - r->fmin) / (2.0 * r->fnom) : 0.0;
}

int bands_set_tolerance(band_row_t *r, double lo_pct, double hi_pct, err_t *e)
{
    /* what the row's own rules leave (bands_check_row): min > 0, so below
     * under 100 %; min < max, so not both 0 (found by review: the hint said
     * 0..100 and both ends were refused, for another reason) */
    if (!(lo_pct >= 0 && lo_pct < 100 && hi_pct >= 0 && hi_pct <= 100 && lo_pct + hi_pct > 0))
        return err_set(e, SO_ERR_INPUT,
                       "tolerance -%g/+%g %% out of range (allowed below nominal [0, 100) %%, "
                       "above [0, 100] %%, not both 0)",
                       lo_pct, hi_pct);
    r->fmin = r->fnom * (1.0 - lo_pct / 100.0);
    r->fmax = r->fnom * (1.0 + hi_pct / 100.0);
    relabel(r);
    return SO_OK;
}

int bands_edit_row(band_row_t *r, band_field_t f, double x, err_t *e)
{
    double lo, hi;
    switch (f) {
    case BAND_VELOCITY:
        r->velocity = x;
        return SO_OK;
    case BAND_MIN:
        if (x > r->fnom)
            return err_set(e, SO_ERR_INPUT,
                           "min %g N above the nominal %g N (eps_DF's target, eq. 11, is kept: "
                           "edit the nominal first)",
                           x, r->fnom);
        r->fmin = x;
        relabel(r);
        return SO_OK;
    case BAND_MAX:
        if (x < r->fnom)
            return err_set(e, SO_ERR_INPUT,
                           "max %g N below the nominal %g N (eps_DF's target, eq. 11, is kept: "
                           "edit the nominal first)",
                           x, r->fnom);
        r->fmax = x;
        relabel(r);
        return SO_OK;
    case BAND_NOMINAL:
        if (!bands_tolerance(r, &lo, &hi))
            lo = hi = 10.0; /* no band to keep: a 10 % one */
        r->fnom = x;
        r->fmin = x * (1.0 - lo / 100.0);
        r->fmax = x * (1.0 + hi / 100.0);
        return SO_OK;
    case BAND_TOLERANCE:
        return bands_set_tolerance(r, x, x, e);
    default:
        return err_set(e, SO_ERR_INPUT, "no band field %d", (int)f);
    }
}
