/* ui/text_wrap: lines of at most a width, broken at spaces, UTF-8 characters
 * one column each; every character of the text is on some line (nothing cut)
 * and no line is wider than the width. */
#include "test_util.h"

#include <string.h>

#include "text_wrap.h"

/* the lines of s at width w joined by '|' */
static void lines(const char *s, int w, char *out, size_t n)
{
    size_t off, len, at = 0;
    out[0] = '\0';
    for (int k = 0; text_wrap_line(s, w, k, &off, &len); k++) {
        assert_true(text_wrap_cols(s + off, len) <= w);
        at += (size_t)snprintf(out + at, n - at, "%s%.*s", k ? "|" : "", (int)len, s + off);
    }
}

static void breaks_at_spaces(void **state)
{
    (void)state;
    char b[256];
    lines("the last 50 messages wrap", 10, b, sizeof b);
    assert_string_equal(b, "the last|50|messages|wrap");
    assert_int_equal(text_wrap_count("the last 50 messages wrap", 10), 4);
    lines("fits", 10, b, sizeof b);
    assert_string_equal(b, "fits");
    lines("", 10, b, sizeof b);
    assert_string_equal(b, "");
    assert_int_equal(text_wrap_count("", 10), 1);
    /* exactly the width: one line, no empty one after it */
    lines("0123456789", 10, b, sizeof b);
    assert_string_equal(b, "0123456789");
}

static void long_word_is_broken_inside(void **state)
{
    (void)state;
    char b[256];
    lines("/a/very/long/path.cfg: cannot open", 8, b, sizeof b);
    assert_string_equal(b, "/a/very/|long/pat|h.cfg:|cannot|open");
}

static void utf8_counts_one_column(void **state)
{
    (void)state;
    char b[256];
    /* "± 0.0157" is 8 columns, 9 bytes */
    assert_int_equal(text_wrap_cols("\u00b1 0.0157", strlen("\u00b1 0.0157")), 8);
    lines("0.1206 \u00b1 0.0157 (2 s record)", 15, b, sizeof b);
    assert_string_equal(b, "0.1206 \u00b1 0.0157|(2 s record)");
    assert_int_equal((int)text_wrap_bytes("\u03c3\u03c3x", 2), 4);
}

static const char *item(const void *ctx, int i, int *width)
{
    *width -= i; /* entry i is indented by i columns */
    return ((const char *const *)ctx)[i];
}

static void list_rows(void **state)
{
    (void)state;
    const char *t[] = {"one two three", "four", "five six"};
    /* width 9: "one two|three", "four", "five|six" (width 7 for entry 2) */
    assert_int_equal(text_wrap_rows(3, item, t, 9), 5);
    int it, line;
    assert_true(text_wrap_row(3, item, t, 9, 1, &it, &line));
    assert_int_equal(it, 0);
    assert_int_equal(line, 1);
    assert_true(text_wrap_row(3, item, t, 9, 4, &it, &line));
    assert_int_equal(it, 2);
    assert_int_equal(line, 1);
    assert_false(text_wrap_row(3, item, t, 9, 5, &it, &line));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(breaks_at_spaces),
        cmocka_unit_test(long_word_is_broken_inside),
        cmocka_unit_test(utf8_counts_one_column),
        cmocka_unit_test(list_rows),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
