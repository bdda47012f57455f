/* The stack editor's study API (case_io.h: case_stack_view, _edit, _insert,
 * _remove), used by the TUI's Stacks screen: the paper's unlisted stack
 * viewed as its design entry with Table 9's stress, edits that make a list,
 * the design entry's variables refused, and the loader's rules applied to
 * the edited case (case_io_validate). */
#include "test_util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"
#include "units.h"

static case_t *paper_19(design_t *d)
{
    case_t *c = malloc(sizeof *c);
    err_t e = {0};
    assert_non_null(c);
    assert_int_equal(case_io_load_default(c, &e), SO_OK);
    int k = case_find_design(c, "19");
    assert_true(k >= 0);
    assert_int_equal(case_design_from_levels(c, c->design[k].level, d, &e), SO_OK);
    return c;
}

/* The paper's stack, { design = true; } (and the same unlisted): one row,
 * the design's discs at the seat, its stress Table 9's (1007 MPa rebound,
 * 875 MPa compression, 2 %). */
static void paper_stack_is_the_design_entry(void **state)
{
    (void)state;
    design_t d;
    case_t *c = paper_19(&d);
    case_stack_view_t v;
    err_t e = {0};
    static const double table9[DIR_COUNT] = {1007e6, 875e6};
    for (int k = 0; k < DIR_COUNT; k++) {
        if (case_stack_view(c, &d, (direction_t)k, &v, &e))
            fail_msg("view: %s", e.msg);
        assert_true(v.listed);
        assert_int_equal(v.n, 1);
        assert_true(v.row[0].design);
        assert_int_equal(v.row[0].count, d.discs[k]);
        assert_float_equal(v.row[0].thickness, d.thickness[k], 1e-15);
        assert_float_equal(v.row[0].diameter, 2 * c->valve[k].outer_radius, 1e-15);
        assert_int_equal(v.critical, 0);
        assert_float_equal(v.velocity, 2.5, 1e-12);
        if (fabs(v.row[0].sigma - table9[k]) > 0.02 * table9[k])
            fail_msg("%s: %g MPa against Table 9's %g", direction_name((direction_t)k),
                     v.row[0].sigma / MPA, table9[k] / MPA);
        case_stack_view_t u; /* not listed: the same stack */
        c->valve[k].stack.n = 0;
        assert_int_equal(case_stack_view(c, &d, (direction_t)k, &u, &e), SO_OK);
        assert_false(u.listed);
        assert_int_equal(u.n, 1);
        assert_float_equal(u.row[0].sigma, v.row[0].sigma, 1e-12 * v.row[0].sigma);
    }
    /* an edit of an unlisted stack lists it as { design = true; } first */
    assert_int_equal(case_stack_insert(c, DIR_REBOUND, 0, &e), SO_OK);
    assert_int_equal(c->valve[DIR_REBOUND].stack.n, 2);
    assert_true(c->valve[DIR_REBOUND].stack.entry[0].design);
    free(c);
}

/* Insert after the design entry: a list { design }, { 2 mm narrower, 0.2 mm,
 * 1 }; the edited case passes the loader's rules; the new disc carries
 * stress and stiffens the stack (the design entry's stress drops). */
static void insert_edit_remove(void **state)
{
    (void)state;
    design_t d;
    case_t *c = paper_19(&d);
    err_t e = {0};
    case_stack_view_t before, after;
    assert_int_equal(case_stack_view(c, &d, DIR_REBOUND, &before, &e), SO_OK);
    assert_int_equal(case_stack_insert(c, DIR_REBOUND, 0, &e), SO_OK);
    const shim_stack_t *st = &c->valve[DIR_REBOUND].stack;
    assert_int_equal(st->n, 2);
    assert_true(st->entry[0].design);
    assert_float_equal(st->entry[1].diameter, 2 * c->valve[DIR_REBOUND].outer_radius - 2 * MM,
                       1e-15);
    assert_float_equal(st->entry[1].thickness, 0.2 * MM, 1e-15);
    assert_int_equal(st->entry[1].count, 1);
    assert_int_equal(case_io_validate(c, &e), SO_OK);
    assert_int_equal(case_stack_view(c, &d, DIR_REBOUND, &after, &e), SO_OK);
    assert_true(after.listed);
    assert_int_equal(after.n, 2);
    assert_true(isfinite(after.row[1].sigma) && after.row[1].sigma > 0);
    assert_true(after.row[0].sigma < before.row[0].sigma);
    /* a thinner second disc: its stress falls */
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 1, CASE_STACK_THICKNESS, 0.1 * MM, &e), SO_OK);
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 1, CASE_STACK_COUNT, 3, &e), SO_OK);
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 1, CASE_STACK_DIAMETER, 20 * MM, &e), SO_OK);
    assert_int_equal(case_io_validate(c, &e), SO_OK);
    assert_int_equal(st->entry[1].count, 3);
    /* the loader's range applies to the edited case */
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 1, CASE_STACK_THICKNESS, 5 * MM, &e), SO_OK);
    assert_int_equal(case_io_validate(c, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "thickness_mm"));
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 1, CASE_STACK_THICKNESS, 0.1 * MM, &e), SO_OK);
    /* the design entry's thickness and count are the design's; it stays */
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 0, CASE_STACK_COUNT, 2, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "the design sets its thickness and count (x3, x4"));
    assert_int_equal(case_stack_remove(c, DIR_REBOUND, 0, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not removed"));
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 1, CASE_STACK_COUNT, 2.5, &e), SO_ERR_INPUT);
    assert_int_equal(case_stack_edit(c, DIR_REBOUND, 5, CASE_STACK_COUNT, 2, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "no entry 6 (1..2)"));
    assert_int_equal(case_stack_remove(c, DIR_REBOUND, 1, &e), SO_OK);
    assert_int_equal(st->n, 1);
    assert_int_equal(case_stack_view(c, &d, DIR_REBOUND, &after, &e), SO_OK);
    assert_float_equal(after.row[0].sigma, before.row[0].sigma, 1e-9 * before.row[0].sigma);
    free(c);
}

/* At most CASE_MAX_SHIMS entries. */
static void at_most_the_listed_maximum(void **state)
{
    (void)state;
    design_t d;
    case_t *c = paper_19(&d);
    err_t e = {0};
    int n = 1;
    while (case_stack_insert(c, DIR_COMPRESSION, n - 1, &e) == SO_OK)
        n++;
    assert_int_equal(n, CASE_MAX_SHIMS);
    assert_non_null(strstr(e.msg, "at most"));
    free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_stack_is_the_design_entry),
        cmocka_unit_test(insert_edit_remove),
        cmocka_unit_test(at_most_the_listed_maximum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
