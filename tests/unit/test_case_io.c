/* Case files: malformed inputs, round trip, atomic save.
 * Over 600 lines: the table of malformed inputs (one row a refusal with
 * file:line:key) is most of it; the table reads best whole.
 */
#include "test_util.h"

#include <dirent.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "case_io.h"
#include "evaluate.h"

static char tmpdir[256];

static int setup_dir(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/shockopt_caseio_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int remove_dir(void **state)
{
    (void)state;
    DIR *d = opendir(tmpdir);
    if (d) {
        struct dirent *de;
        while ((de = readdir(d))) {
            if (de->d_name[0] == '.')
                continue;
            char p[600];
            snprintf(p, sizeof p, "%s/%s", tmpdir, de->d_name);
            unlink(p);
        }
        closedir(d);
    }
    rmdir(tmpdir);
    return 0;
}

static int count_files(void)
{
    int n = 0;
    DIR *d = opendir(tmpdir);
    struct dirent *de;
    while (d && (de = readdir(d)))
        if (de->d_name[0] != '.')
            n++;
    if (d)
        closedir(d);
    return n;
}

static int line_at(const char *text, const char *pos)
{
    int l = 1;
    for (const char *p = text; p < pos; p++)
        l += *p == '\n';
    return l;
}

/* ---- malformed case files ---- */

typedef struct {
    const char *name;
    const char *find;    /* first occurrence in the default case ... */
    const char *replace; /* ... replaced by this */
    const char *at_line; /* expected line: that of this text in the new file (NULL: of find) */
    int line_slack;      /* syntax errors may be reported a line later */
    const char *key;     /* expected in the message */
    const char *message; /* expected in the message */
} bad_case_t;

/* paper.cfg's block of the oil's viscosity data (issue 21), for rows that set two of its keys */
#define VISCOSITY_DATA                                                                             \
    "viscosity_40C_cSt = 0.0;            # not given (an oil's data sheet: its 40 C value "        \
    "replaces the\n                                      # point above; with "                     \
    "viscosity_100C_cSt, B too; model.md §2)\n  viscosity_100C_cSt = 0.0;           # not "       \
    "given (a data sheet's 100 C value: B from both points)\n  iso_vg = 0;"
/* The rebound valve's stack list in share/cases/paper.cfg. */
#define STACK_BLOCK                                                                                \
    "stack = (\n      { design = true; }              # diameter_mm absent: the seat's, 2 x "      \
    "outer_radius_mm\n    );"

static const bad_case_t bad_cases[] = {
    {"syntax_error", "temperature_K = 309.0;", "temperature_K = 309.0 ;;", NULL, 1, "",
     "syntax error"},
    {"unknown_key", "bulk_modulus_Pa = 1.6e9;", "bulk_modulu_Pa = 1.6e9;", NULL, 0,
     "fluid.bulk_modulu_Pa", "did you mean 'bulk_modulus_Pa'"},
    {"unknown_group", "top_mount = {", "top_mont = {", NULL, 0, "top_mont", "unknown key"},
    {"wrong_type", "temperature_K = 309.0;", "temperature_K = \"hot\";", NULL, 0,
     "fluid.temperature_K", "expected a number"},
    {"float_for_int", "seed = 1;", "seed = 1.5;", NULL, 0, "excitation.seed",
     "expected an integer"},
    {"out_of_range", "poisson_ratio = 0.3;", "poisson_ratio = 0.7;", NULL, 0, "disc.poisson_ratio",
     "allowed [0.01, 0.5)"},
    {"zero_geometry", "clamp_radius_mm = 6.0;", "clamp_radius_mm = 0.0;", NULL, 0,
     "valves.rebound.clamp_radius_mm", "allowed [0.1, 100] mm"},
    {"negative_area", "rod_area_m2 = 9.5033e-5;", "rod_area_m2 = -9.5033e-5;", NULL, 0,
     "damper.rod_area_m2", "out of range"},
    {"radii_order", "load_radius_mm = 8.0;", "load_radius_mm = 14.0;", NULL, 0,
     "valves.rebound.load_radius_mm", "outer radius a"},
    {"min_above_max", "min_N = 180.0;", "min_N = 230.0;", NULL, 0, "bands.rebound[0].max_N",
     "must be greater than min"},
    {"nominal_outside", "nominal_N = 293.0;", "nominal_N = 393.0;", NULL, 0,
     "bands.rebound[1].nominal_N", "outside [min, max]"},
    {"velocity_not_increasing", "velocity_m_per_s = 0.39; min_N = 336.6",
     "velocity_m_per_s = 0.2; min_N = 336.6", NULL, 0, "bands.rebound[2].velocity_m_per_s",
     "velocities must increase"},
    {"missing_row_field", "max_N = 220.0;  tolerance_pct = 15.0;", "max_N = 220.0;",
     "{ velocity_m_per_s = 0.13; min_N = 180.0", 0, "bands.rebound[0]",
     "missing key 'tolerance_pct'"},
    {"row_not_a_group",
     "    { velocity_m_per_s = 0.13; min_N = 180.0;  nominal_N = 200.0;  max_N = 220.0;  "
     "tolerance_pct = 15.0; },",
     "    0.13,", NULL, 0, "bands.rebound[0]", "expected a row"},
    {"missing_key", "  seal_length_mm = 6.0;", "  # seal_length_mm removed", "restrictions = {", 0,
     "restrictions", "missing key 'seal_length_mm'"},
    {"empty_levels", "rebound_discs = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10];", "rebound_discs = [];",
     NULL, 0, "design_space.rebound_discs", "needs 1..64 levels"},
    {"bad_design_index", "levels = [3, 7, 3, 4, 1, 8];", "levels = [3, 7, 3, 4, 1, 11];", NULL, 0,
     "designs[0].levels[5]", "allowed 1..10"},
    {"short_design", "levels = [3, 7, 3, 4, 1, 8];", "levels = [3, 7, 3, 4, 1];", NULL, 0,
     "designs[0].levels", "needs 6 level indices"},
    {"bad_enum", "df_mode = \"signed_mean\";", "df_mode = \"signed\";", NULL, 0,
     "objectives.df_mode", "allowed: \"signed_mean\", \"mean_abs\""},
    {"unknown_baseline", "baseline = \"14\";", "baseline = \"99\";", NULL, 0, "objectives.baseline",
     "not a design"},
    {"check_ramp_order", "check_full_pressure_bar = 0.4;", "check_full_pressure_bar = 0.1;", NULL,
     0, "restrictions.check_full_pressure_bar", "must exceed check_open_pressure_bar"},
    /* issue 21: operating temperature, viscosity data, bleed passage, cavitation floor */
    {"viscosity_reference_range", "viscosity_reference_K = 309.0;", "viscosity_reference_K = 150;",
     NULL, 0, "fluid.viscosity_reference_K", "allowed [200, 500] K"},
    {"density_reference_range", "density_reference_K = 309.0;", "density_reference_K = 600;", NULL,
     0, "fluid.density_reference_K", "allowed [200, 500] K"},
    {"expansion_range", "thermal_expansion_per_K = 7.0e-4;", "thermal_expansion_per_K = 0.01;",
     NULL, 0, "fluid.thermal_expansion_per_K", "allowed [0, 0.002] 1/K"},
    {"cavitation_floor_range", "cavitation_pressure_bar = 0.0;", "cavitation_pressure_bar = 2;",
     NULL, 0, "fluid.cavitation_pressure_bar", "allowed [0, 1] bar"},
    {"viscosity_100C_range", "viscosity_100C_cSt = 0.0;", "viscosity_100C_cSt = -1;", NULL, 0,
     "fluid.viscosity_100C_cSt", "allowed [0, 10000] cSt"},
    {"iso_vg_not_a_grade", "iso_vg = 0;", "iso_vg = 11;", NULL, 0, "fluid.iso_vg",
     "not an ISO 3448 grade"},
    {"iso_vg_and_40C", VISCOSITY_DATA,
     "viscosity_40C_cSt = 10.5;\n  viscosity_100C_cSt = 0.0;\n  iso_vg = 10;", "iso_vg = 10;", 0,
     "fluid.iso_vg", "give the 40 C viscosity once"},
    {"viscosity_100C_alone", "viscosity_100C_cSt = 0.0;", "viscosity_100C_cSt = 2.8;", NULL, 0,
     "fluid.viscosity_100C_cSt", "needs the 40 C value too"},
    {"viscosity_100C_above_40C", VISCOSITY_DATA,
     "viscosity_40C_cSt = 10;\n  viscosity_100C_cSt = 12;\n  iso_vg = 0;",
     "viscosity_100C_cSt = 12;", 0, "fluid.viscosity_100C_cSt", "must be below the 40 C value"},
    {"viscosity_40C_below_d341", "viscosity_40C_cSt = 0.0;", "viscosity_40C_cSt = 1.5;", NULL, 0,
     "fluid.viscosity_40C_cSt", "holds for nu >= 2 cSt"},
    {"too_hot_for_d341", "temperature_K = 309.0;", "temperature_K = 480.0;", NULL, 0,
     "fluid.temperature_K", "below 2 cSt where ASTM D341's law holds"},
    {"too_cold_to_flow", "temperature_K = 309.0;", "temperature_K = 210.0;", NULL, 0,
     "fluid.temperature_K", "above 20000 cSt: past the oil's pour point"},
    {"bands_too_cold_to_flow", "band_temperature_K = 0.0;", "band_temperature_K = 205;", NULL, 0,
     "constraints.band_temperature_K", "above 20000 cSt: past the oil's pour point"},
    {"oil_fills_gas", "gas_charge_temperature_K = 309.0;", "gas_charge_temperature_K = 200;",
     "temperature_K = 309.0;", 0, "fluid.temperature_K", "fills the gas volume"},
    {"gas_charge_temperature_range", "gas_charge_temperature_K = 309.0;",
     "gas_charge_temperature_K = 100;", NULL, 0, "damper.gas_charge_temperature_K",
     "allowed [200, 500] K"},
    {"band_temperature_below_200", "band_temperature_K = 0.0;", "band_temperature_K = 150;", NULL,
     0, "constraints.band_temperature_K", "0 (the operating temperature) or 200..500 K"},
    {"band_temperature_range", "band_temperature_K = 0.0;", "band_temperature_K = 600;", NULL, 0,
     "constraints.band_temperature_K", "allowed [0, 500] K"},
    {"notch_without_length", "bleed_slot_height_mm = 0.0;", "bleed_slot_height_mm = 0.1;", NULL, 0,
     "valves.rebound.bleed_slot_height_mm", "needs bleed_length_mm > 0"},
    {"bleed_length_range", "bleed_length_mm = 0.0;", "bleed_length_mm = -1;", NULL, 0,
     "valves.rebound.bleed_length_mm", "allowed [0, 100] mm"},
    {"seat_land_range", "seat_land_mm = 0.0;", "seat_land_mm = 30;", NULL, 0,
     "valves.rebound.seat_land_mm", "allowed [0, 20] mm"},
    /* valves.*.stack (model.md §5.2) */
    {"disc_wider_than_the_bore", "{ design = true; }              #",
     "{ design = true; diameter_mm = 99.0; } #", NULL, 0, "valves.rebound.stack[0].diameter_mm",
     "wider than the piston's 35.68 mm bore"},
    {"seat_wider_than_the_bore", "outer_radius_mm = 13.32933;", "outer_radius_mm = 20.0;", NULL, 0,
     "valves.rebound.outer_radius_mm", "wider than the piston's 35.68 mm bore"},
    {"stack_unknown_key", "{ design = true; }              #",
     "{ design = true; diameter_m = 20.0; } #", NULL, 0, "valves.rebound.stack[0].diameter_m",
     "did you mean 'diameter_mm'"},
    {"stack_design_sets_thickness", "{ design = true; }              #",
     "{ design = true; thickness_mm = 0.2; } #", NULL, 0, "valves.rebound.stack[0].thickness_mm",
     "the design sets it"},
    {"stack_thickness_range", "{ design = true; }              #",
     "{ design = true; }, { diameter_mm = 20.0; thickness_mm = 5.0; count = 1; } #", NULL, 0,
     "valves.rebound.stack[1].thickness_mm", "allowed [0.01, 2] mm"},
    {"stack_missing_count", "{ design = true; }              #",
     "{ design = true; }, { diameter_mm = 20.0; thickness_mm = 0.2; } #", NULL, 0,
     "valves.rebound.stack[1]", "missing key 'count'"},
    {"stack_count_not_int", "{ design = true; }              #",
     "{ design = true; }, { diameter_mm = 20.0; thickness_mm = 0.2; count = 1.5; } #", NULL, 0,
     "valves.rebound.stack[1].count", "expected an integer"},
    {"stack_no_design", "{ design = true; }              #",
     "{ diameter_mm = 26.7; thickness_mm = 0.2; count = 2; } #", "stack = (", 0,
     "valves.rebound.stack", "needs one entry with design = true"},
    {"stack_two_designs", "{ design = true; }              #",
     "{ design = true; }, { diameter_mm = 20.0; design = true; } #", "stack = (", 0,
     "valves.rebound.stack", "found 2"},
    {"stack_face_inside_seat", "{ design = true; }              #",
     "{ diameter_mm = 20.0; design = true; } #", NULL, 0, "valves.rebound.stack[0].diameter_mm",
     "must cover the seat"},
    {"stack_inside_clamp", "{ design = true; }              #",
     "{ design = true; }, { diameter_mm = 11.0; thickness_mm = 0.2; count = 1; } #", NULL, 0,
     "valves.rebound.stack[1].diameter_mm", "must exceed the clamp diameter 12 mm"},
    {"stack_too_many_discs", "{ design = true; }              #",
     "{ design = true; }, { diameter_mm = 20.0; thickness_mm = 0.1; count = 60; } #", "stack = (",
     0, "valves.rebound.stack", "at most 64"},
    {"stack_not_a_list", STACK_BLOCK, "stack = 4;", NULL, 0, "valves.rebound.stack",
     "expected a list"},
    {"stack_empty", STACK_BLOCK, "stack = ();", NULL, 0, "valves.rebound.stack",
     "needs 1..50 entries"},
};

static char *default_with(const bad_case_t *b, int *expect_line)
{
    const char *text = case_io_default_text();
    const char *pos = strstr(text, b->find);
    if (!pos)
        fail_msg("'%s' not in the default case", b->find);
    size_t pre = (size_t)(pos - text), lf = strlen(b->find), lr = strlen(b->replace);
    char *out = malloc(strlen(text) - lf + lr + 1);
    memcpy(out, text, pre);
    memcpy(out + pre, b->replace, lr);
    strcpy(out + pre + lr, pos + lf);
    const char *anchor = b->at_line ? strstr(out, b->at_line) : out + pre;
    if (!anchor)
        fail_msg("anchor '%s' not found", b->at_line);
    *expect_line = line_at(out, anchor);
    return out;
}

static void malformed(void **state)
{
    const bad_case_t *b = *state;
    int line;
    char *text = default_with(b, &line);
    char path[400];
    snprintf(path, sizeof path, "%s/%s.cfg", tmpdir, b->name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    free(text);

    case_t *c = malloc(sizeof *c), *before = malloc(sizeof *before);
    memset(c, 0xA5, sizeof *c);
    memcpy(before, c, sizeof *c);
    err_t e = {0};
    assert_int_equal(case_io_load_file(path, c, &e), SO_ERR_INPUT);
    assert_memory_equal(c, before, sizeof *c); /* nothing half-loaded */
    free(c);
    free(before);
    int ok_line = 0;
    for (int l = line; l <= line + b->line_slack; l++) {
        char want[512];
        snprintf(want, sizeof want, "%s:%d:", path, l);
        if (strncmp(e.msg, want, strlen(want)) == 0)
            ok_line = 1;
    }
    if (!ok_line)
        fail_msg("%s: expected '%s:%d:' in: %s", b->name, path, line, e.msg);
    if (!strstr(e.msg, b->key))
        fail_msg("%s: key '%s' missing in: %s", b->name, b->key, e.msg);
    if (!strstr(e.msg, b->message))
        fail_msg("%s: '%s' missing in: %s", b->name, b->message, e.msg);
    /* one message, one line */
    assert_null(strchr(e.msg, '\n'));
}

static void missing_file(void **state)
{
    (void)state;
    case_t c;
    err_t e = {0};
    assert_int_equal(case_io_load_file("/nonexistent/x.cfg", &c, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "/nonexistent/x.cfg"));
}

static void ints_accepted_for_numbers(void **state)
{
    (void)state;
    bad_case_t ok = {"int", "temperature_K = 309.0;", "temperature_K = 309;", NULL, 0, "", ""};
    int line;
    char *text = default_with(&ok, &line);
    case_t c;
    err_t e = {0};
    assert_int_equal(case_io_load_string(text, "int", &c, &e), SO_OK);
    assert_close(c.fluid.temperature, 309.0, 0, 0);
    free(text);
}

/* ---- round trip ---- */

static case_t *save_load(const case_t *c)
{
    char path[400];
    snprintf(path, sizeof path, "%s/rt.cfg", tmpdir);
    err_t e = {0};
    assert_int_equal(case_io_save(path, c, &e), SO_OK);
    case_t *back = calloc(1, sizeof *back);
    if (case_io_load_file(path, back, &e) != SO_OK)
        fail_msg("reload: %s", e.msg);
    unlink(path);
    return back;
}

/* load -> save -> load is exact.  (The structs come from the same calloc'd
 * load path, so padding and unused array tails are zero in both.) */
static void round_trip(const case_t *loaded)
{
    case_t *back = save_load(loaded);
    assert_memory_equal(back, loaded, sizeof *loaded);
    free(back);
}

static void round_trip_default(void **state)
{
    (void)state;
    case_t *c = calloc(1, sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    round_trip(c);
    free(c);
}

/* A listed stack (model.md §5.2) saves and loads exactly, and its text is
 * the same after a second round. */
static void round_trip_listed_stack(void **state)
{
    (void)state;
    case_t *c = calloc(1, sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    shim_stack_t *st = &c->valve[DIR_COMPRESSION].stack;
    st->n = 4;
    st->entry[0] = (shim_entry_t){25.1e-3, 0.0, 0, true};
    st->entry[1] = (shim_entry_t){14.3e-3, 0.1e-3, 1, false};
    st->entry[2] = (shim_entry_t){23.7e-3, 0.15e-3, 3, false};
    st->entry[3] = (shim_entry_t){0.0, 0.25e-3, 1, false};
    round_trip(c);
    char *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    FILE *f = open_memstream(&a, &na);
    assert_int_equal(case_io_write(f, c, NULL), SO_OK);
    fclose(f);
    case_t *back = calloc(1, sizeof *back);
    assert_int_equal(case_io_load_string(a, "saved", back, NULL), SO_OK);
    f = open_memstream(&b, &nb);
    assert_int_equal(case_io_write(f, back, NULL), SO_OK);
    fclose(f);
    assert_string_equal(a, b);
    assert_non_null(strstr(a, "{ diameter_mm = 14.3; thickness_mm = 0.1; count = 1; }"));
    assert_non_null(strstr(a, "{ diameter_mm = 25.1; design = true; }"));
    free(a);
    free(b);
    free(back);
    free(c);
}

static void round_trip_awkward_values(void **state)
{
    (void)state;
    case_t *c = calloc(1, sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    /* values whose unit conversion is inexact in binary */
    unsigned long long s = 12345;
    for (int i = 0; i < 200; i++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        double u = (double)(s >> 11) / 9007199254740992.0;
        c->valve[0].outer_radius = 9e-3 + 8e-3 * u; /* a disc inside the 35.7 mm bore */
        c->valve[1].preload = 1e-5 * u;
        c->valve[0].port_area = 1e-5 + 1e-4 * u;
        c->damper.gas_pressure = 2e5 + 4e6 * u;
        c->disc.youngs_modulus = 2.06e11 * (0.9 + 0.2 * u);
        c->objectives.stress_tol = 1e8 * (0.5 + u);
        c->levels[VAR_HR].value[2] = 0.2e-3 * (0.5 + u);
        c->fluid.kinematic_viscosity = 1.2e-5 * (0.5 + u);
        c->sn.n_points = 2;
        c->sn.point_stress[0] = 9e8 * (0.5 + 0.1 * u);
        c->sn.point_stress[1] = 1.2e9;
        c->sn.point_cycles[0] = 1e7;
        c->sn.point_cycles[1] = 1e5 * (1 + u);
        /* an arbitrary SI value may have no exact file representation (x 1e-3 is
         * not onto the doubles): it comes back within an ulp, and from then on
         * the round trip is exact */
        case_t *once = save_load(c);
        assert_close(once->valve[0].outer_radius, c->valve[0].outer_radius, 3e-16, 0);
        assert_close(once->valve[1].preload, c->valve[1].preload, 3e-16, 0);
        assert_close(once->valve[0].port_area, c->valve[0].port_area, 3e-16, 0);
        assert_close(once->levels[VAR_HR].value[2], c->levels[VAR_HR].value[2], 3e-16, 0);
        assert_close(once->sn.point_stress[0], c->sn.point_stress[0], 3e-16, 0);
        round_trip(once);
        free(once);
    }
    free(c);
}

/* ---- every key at the ends of its range ---- */

/* The quasi-static objectives of the reference design are finite. */
static void expect_finite_objectives(const case_t *c, const char *what)
{
    design_t d;
    err_t e = {0};
    int ref = case_find_design(c, c->reference_design);
    assert_true(ref >= 0);
    if (case_design_from_levels(c, c->design[ref].level, &d, &e) != SO_OK)
        fail_msg("%s: design: %s", what, e.msg);
    eval_qs_t *q = calloc(1, sizeof *q);
    if (evaluate_quasi_static(c, &d, q, &e) != SO_OK)
        fail_msg("%s: evaluate: %s", what, e.msg);
    if (!isfinite(q->eps_df) || !isfinite(q->eps_s) || !isfinite(q->critical_stress) ||
        !isfinite(q->band_violation) || !isfinite(q->stress_excess))
        fail_msg("%s: eps_df %g eps_s %g sigma %g violation %g excess %g", what, q->eps_df,
                 q->eps_s, q->critical_stress, q->band_violation, q->stress_excess);
    free(q);
}

/* Load the default case, set one key to lo or hi (file units, via the
 * editors' parser), save, reload: the reload gives the same case back, or a
 * cross-field refusal (never a range refusal of a value the range allowed),
 * and the objectives are finite. */
static void one_extreme(const case_t *base, int i, const case_field_info_t *fi, int top)
{
    double v = top ? fi->hi : fi->lo;
    if (top ? fi->hi_open : fi->lo_open)
        v = nextafter(v, top ? -INFINITY : INFINITY);
    char text[64], what[160];
    snprintf(text, sizeof text, "%.17g", v);
    snprintf(what, sizeof what, "%s.%s = %s", fi->group, fi->key, text);
    case_t *c = malloc(sizeof *c);
    memcpy(c, base, sizeof *c);
    err_t e = {0};
    if (case_io_field_parse(c, i, text, &e) != SO_OK)
        fail_msg("%s: the editor refuses the end of its own range: %s", what, e.msg);
    char path[400];
    snprintf(path, sizeof path, "%s/ext.cfg", tmpdir);
    assert_int_equal(case_io_save(path, c, &e), SO_OK);
    case_t *back = calloc(1, sizeof *back);
    int rc = case_io_load_file(path, back, &e);
    if (rc != SO_OK) {
        /* another key's rule (radii order, Nyquist, ...) may refuse the pair */
        if (strstr(e.msg, "out of range") || strstr(e.msg, "syntax"))
            fail_msg("%s: saved and refused: %s", what, e.msg);
    } else {
        case_t *again = calloc(1, sizeof *again);
        if (case_io_save(path, back, &e) != SO_OK || case_io_load_file(path, again, &e) != SO_OK)
            fail_msg("%s: second round: %s", what, e.msg);
        assert_memory_equal(again, back, sizeof *back);
        free(again);
        expect_finite_objectives(back, what);
    }
    unlink(path);
    free(back);
    free(c);
}

static void every_key_at_its_extremes(void **state)
{
    (void)state;
    case_t *base = calloc(1, sizeof *base);
    assert_int_equal(case_io_load_default(base, NULL), SO_OK);
    int n = case_io_field_count(), tried = 0;
    for (int i = 0; i < n; i++) {
        case_field_info_t fi;
        assert_int_equal(case_io_field_info(i, &fi), 0);
        if (!fi.numeric)
            continue;
        one_extreme(base, i, &fi, 0);
        one_extreme(base, i, &fi, 1);
        tried++;
    }
    assert_true(tried > 100);
    free(base);
}

/* The two keys of issue 15 whose top value came back as 1000.0000000000001. */
static void top_of_range_saves_exactly(void **state)
{
    (void)state;
    case_t *c = calloc(1, sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    err_t e = {0};
    assert_int_equal(
        case_io_field_parse(c, case_io_field_find("restrictions", "seal_clearance_um"), "1000", &e),
        SO_OK);
    assert_int_equal(
        case_io_field_parse(c, case_io_field_find("valves.rebound", "bleed_area_mm2"), "1000", &e),
        SO_OK);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    assert_int_equal(case_io_write(m, c, &e), SO_OK);
    fclose(m);
    assert_non_null(strstr(buf, "seal_clearance_um = 1000.0;"));
    assert_non_null(strstr(buf, "bleed_area_mm2 = 1000.0;"));
    free(buf);
    assert_int_equal(case_io_validate(c, &e), SO_OK);
    free(c);
}

/* Values the arithmetic cannot carry are refused by the loader. */
static void subnormal_and_overflowing_values_refused(void **state)
{
    (void)state;
    static const bad_case_t refused[] = {
        {"denormal", "seal_clearance_um = ", "seal_clearance_um = 5e-324; #", NULL, 0,
         "restrictions.seal_clearance_um", "out of range"},
        {"denormal_tol", "psd_tol_dB = ", "psd_tol_dB = 1e-320; #", NULL, 0,
         "objectives.psd_tol_dB", "out of range"},
        {"denormal_stress_tol", "stress_tol_MPa = ", "stress_tol_MPa = 1e-320; #", NULL, 0,
         "objectives.stress_tol_MPa", "out of range"},
        {"denormal_max_stress", "max_stress_MPa = ", "max_stress_MPa = 1e-320; #", NULL, 0,
         "constraints.max_stress_MPa", "out of range"},
        {"minkowski_overflow", "minkowski_c = ", "minkowski_c = 1000.0; #", NULL, 0,
         "preferences.minkowski_c", "out of range"},
        {"denormal_thickness", "rebound_thickness_mm = [", "rebound_thickness_mm = [5e-324, ", NULL,
         0, "design_space.rebound_thickness_mm", "out of range"},
    };
    for (size_t k = 0; k < sizeof refused / sizeof refused[0]; k++) {
        int line;
        char *text = default_with(&refused[k], &line);
        case_t *c = calloc(1, sizeof *c);
        err_t e = {0};
        if (case_io_load_string(text, "x.cfg", c, &e) != SO_ERR_INPUT)
            fail_msg("%s: accepted", refused[k].name);
        if (!strstr(e.msg, refused[k].key) || !strstr(e.msg, refused[k].message))
            fail_msg("%s: %s", refused[k].name, e.msg);
        free(c);
        free(text);
    }
}

/* ---- atomic save ---- */

static int interrupt(const char *tmp, void *arg)
{
    (void)arg;
    struct stat st;
    assert_int_equal(stat(tmp, &st), 0); /* the complete temp file exists */
    assert_true(st.st_size > 1000);
    return 1; /* simulate a crash before rename */
}

static void interrupted_save_keeps_old_file(void **state)
{
    (void)state;
    char path[400];
    snprintf(path, sizeof path, "%s/keep.cfg", tmpdir);
    case_t *c = calloc(1, sizeof *c);
    assert_int_equal(case_io_load_default(c, NULL), SO_OK);
    err_t e = {0};
    assert_int_equal(case_io_save(path, c, &e), SO_OK);
    int files = count_files();
    FILE *f = fopen(path, "rb");
    char old[65536];
    size_t n_old = fread(old, 1, sizeof old, f);
    fclose(f);

    c->fluid.temperature = 350.0;
    assert_int_equal(case_io_save_ex(path, c, interrupt, NULL, &e), SO_ERR_RUN);
    assert_non_null(strstr(e.msg, "unchanged"));
    f = fopen(path, "rb");
    char now[65536];
    size_t n_now = fread(now, 1, sizeof now, f);
    fclose(f);
    assert_int_equal(n_now, n_old);
    assert_memory_equal(now, old, n_old);
    assert_int_equal(count_files(), files); /* no temp file left behind */

    /* an unwritable target also leaves nothing behind and says why */
    assert_int_equal(case_io_save("/nonexistent-dir/x.cfg", c, &e), SO_ERR_RUN);
    assert_non_null(strstr(e.msg, "/nonexistent-dir/x.cfg"));
    /* and a completed save does replace it */
    assert_int_equal(case_io_save(path, c, &e), SO_OK);
    case_t *back = calloc(1, sizeof *back);
    assert_int_equal(case_io_load_file(path, back, &e), SO_OK);
    assert_close(back->fluid.temperature, 350.0, 0, 0);
    free(back);
    free(c);
}

/* Same case, other spelling -> same digest; any value changed -> another. */
static void digest_follows_content_not_spelling(void **state)
{
    (void)state;
    err_t e = {0};
    case_t *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
    assert_int_equal(case_io_load_default(a, &e), SO_OK);
    /* the default text with comments and spacing changed loads to the same case */
    const char *text = case_io_default_text();
    size_t n = strlen(text);
    char *alt = malloc(n + 64);
    snprintf(alt, n + 64, "# another comment\n\n%s\n# end\n", text);
    assert_int_equal(case_io_load_string(alt, "alt", b, &e), SO_OK);
    char da[CASE_DIGEST_LEN + 1], db[CASE_DIGEST_LEN + 1];
    assert_int_equal(case_io_digest(a, da, &e), SO_OK);
    assert_int_equal(case_io_digest(b, db, &e), SO_OK);
    assert_int_equal(strlen(da), CASE_DIGEST_LEN);
    assert_string_equal(da, db);
    b->fluid.temperature += 1.0;
    assert_int_equal(case_io_digest(b, db, &e), SO_OK);
    assert_string_not_equal(da, db);
    /* the writer's comments (a key's documentation, which a new build may
     * reword) are no part of the digest; a '#' inside a string is */
    assert_true(case_io_text_hash("a = 1;  # one\nb = \"x # y\";\n") ==
                case_io_text_hash("a = 1; # the first, reworded\nb = \"x # y\";\n"));
    assert_true(case_io_text_hash("a = 1;\nb = \"x # y\";\n") ==
                case_io_text_hash("a = 1;  # one\nb = \"x # y\";  # \"quoted\"\n"));
    assert_true(case_io_text_hash("b = \"x # y\";\n") != case_io_text_hash("b = \"x # z\";\n"));
    assert_true(case_io_text_hash("b = \"a\\\" # y\";\n") !=
                case_io_text_hash("b = \"a\\\" # z\";\n"));
    assert_true(case_io_text_hash("a = 1;\n") != case_io_text_hash("a = 2;\n"));
    free(alt);
    free(a);
    free(b);
}

/* --design with one word that names no design: the message lists the
 * case's names as well as the level form (it said only "expected 6
 * comma-separated level numbers"); a case without names says so. */
static void design_word_refused_with_the_names(void **state)
{
    (void)state;
    case_t *c = malloc(sizeof *c);
    assert_non_null(c);
    err_t e = {0};
    assert_int_equal(case_io_load_default(c, &e), SO_OK);
    int lv[CASE_NVARS];
    assert_int_equal(case_parse_levels(c, "99", lv, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "'99'"));
    assert_non_null(strstr(e.msg, "named: 19, 3, 14"));
    assert_non_null(strstr(e.msg, "3,7,3,4,1,8"));
    c->n_designs = 0;
    assert_int_equal(case_parse_levels(c, "19", lv, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "names no designs"));
    /* the level forms still parse, and still say what is wrong */
    assert_int_equal(case_parse_levels(c, "3,7,3,4,1,8", lv, &e), SO_OK);
    assert_int_equal(lv[5], 8);
    assert_int_equal(case_parse_levels(c, "3,7,3", lv, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "expected 6 comma-separated level numbers"));
    /* a level past int is no level (found by review: 4294967299 wrapped to 3) */
    assert_int_equal(case_parse_levels(c, "4294967299,7,3,4,1,8", lv, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "x1's level 4294967299 is outside 1..5"));
    assert_int_equal(case_parse_levels(c, "3,7,3,4,1,-1", lv, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "x6's level -1 is outside 1..10"));
    /* --values takes what a case's levels take (case.h), no narrower, no wider */
    design_t d;
    assert_int_equal(case_design_from_levels(c, lv, &d, NULL), SO_OK);
    assert_int_equal(case_parse_values("n_r=64,h_c=2,s_x=0.001,s_F=100", &d, &e), SO_OK);
    assert_int_equal(d.discs[DIR_REBOUND], CASE_MAX_DISCS);
    assert_true(d.force_factor == 100.0 && d.displacement_factor == 0.001);
    assert_int_equal(case_parse_values("n_r=65", &d, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "integer in 1..64"));
    assert_int_equal(case_parse_values("s_F=1e-300", &d, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "s_F = 1e-300 outside [0.001, 100]"));
    assert_int_equal(case_parse_values("h_r=0.005", &d, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "outside [0.01, 2] mm"));
    free(c);
}

int main(void)
{
    enum { NB = sizeof bad_cases / sizeof bad_cases[0] };
    struct CMUnitTest tests[NB + 11];
    for (int i = 0; i < NB; i++)
        tests[i] =
            (struct CMUnitTest){bad_cases[i].name, malformed, NULL, NULL, (void *)&bad_cases[i]};
    tests[NB] = (struct CMUnitTest)cmocka_unit_test(missing_file);
    tests[NB + 1] = (struct CMUnitTest)cmocka_unit_test(ints_accepted_for_numbers);
    tests[NB + 2] = (struct CMUnitTest)cmocka_unit_test(round_trip_default);
    tests[NB + 3] = (struct CMUnitTest)cmocka_unit_test(round_trip_awkward_values);
    tests[NB + 4] = (struct CMUnitTest)cmocka_unit_test(interrupted_save_keeps_old_file);
    tests[NB + 5] = (struct CMUnitTest)cmocka_unit_test(every_key_at_its_extremes);
    tests[NB + 6] = (struct CMUnitTest)cmocka_unit_test(top_of_range_saves_exactly);
    tests[NB + 7] = (struct CMUnitTest)cmocka_unit_test(subnormal_and_overflowing_values_refused);
    tests[NB + 8] = (struct CMUnitTest)cmocka_unit_test(digest_follows_content_not_spelling);
    tests[NB + 9] = (struct CMUnitTest)cmocka_unit_test(round_trip_listed_stack);
    tests[NB + 10] = (struct CMUnitTest)cmocka_unit_test(design_word_refused_with_the_names);
    return _cmocka_run_group_tests("case_io", tests, NB + 11, setup_dir, remove_dir);
}
