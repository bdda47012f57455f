/* base/: the error type, atomic file replacement, the CSV reader; and the
 * band rules of study/bands (one definition for the loader and the TUI). */
#include "test_util.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "bands.h"
#include "csv.h"
#include <time.h>
#include "err.h"
#include "grid.h"

static char dir[256];

static int setup_dir(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/shockopt_base_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int remove_dir(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void path_in(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

static int write_text(FILE *f, const void *arg, err_t *e)
{
    (void)e;
    return fputs(arg, f) < 0 ? SO_ERR_RUN : SO_OK;
}

static void slurp(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t k = fread(buf, 1, n - 1, f);
    buf[k] = '\0';
    fclose(f);
}

static void put_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int count_temps(const char *name)
{
    char cmd[600], out[32] = "";
    snprintf(cmd, sizeof cmd, "ls -a '%s' | grep -c '^%s\\.tmp\\.' ", dir, name);
    FILE *p = popen(cmd, "r");
    if (!p)
        return -1;
    if (!fgets(out, sizeof out, p))
        out[0] = '\0';
    pclose(p);
    return atoi(out);
}

static void err_set_at_names_place(void **state)
{
    (void)state;
    err_t e = {0};
    assert_int_equal(err_set_at(&e, SO_ERR_INPUT, "a.cfg", 12, "fluid.temperature_K",
                                "value %g is out of range", 900.0),
                     SO_ERR_INPUT);
    assert_string_equal(e.msg, "a.cfg:12: fluid.temperature_K: value 900 is out of range");
    assert_string_equal(e.file, "a.cfg");
    assert_int_equal(e.line, 12);
    assert_string_equal(e.key, "fluid.temperature_K");
    err_set(&e, SO_ERR_RUN, "plain");
    assert_string_equal(e.key, "");
    assert_int_equal(e.line, 0);
}

static void atomic_keeps_mode(void **state)
{
    (void)state;
    char p[512], buf[64];
    path_in(p, sizeof p, "private.cfg");
    put_file(p, "old");
    assert_int_equal(chmod(p, 0600), 0);
    err_t e = {0};
    assert_int_equal(atomic_file_write(p, write_text, "new", NULL, &e), SO_OK);
    struct stat st;
    assert_int_equal(stat(p, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
    slurp(p, buf, sizeof buf);
    assert_string_equal(buf, "new");
    /* a new file is an ordinary document */
    path_in(p, sizeof p, "fresh.cfg");
    assert_int_equal(atomic_file_write(p, write_text, "x", NULL, &e), SO_OK);
    assert_int_equal(stat(p, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0644);
}

static void atomic_follows_symlink(void **state)
{
    (void)state;
    char target[512], link[512], buf[64];
    path_in(target, sizeof target, "real.cfg");
    path_in(link, sizeof link, "link.cfg");
    put_file(target, "old");
    assert_int_equal(symlink("real.cfg", link), 0);
    err_t e = {0};
    assert_int_equal(atomic_file_write(link, write_text, "through", NULL, &e), SO_OK);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode)); /* the link stays a link */
    slurp(target, buf, sizeof buf);
    assert_string_equal(buf, "through");
}

static void atomic_refuses_directory(void **state)
{
    (void)state;
    char p[512];
    path_in(p, sizeof p, "sub");
    assert_int_equal(mkdir(p, 0755), 0);
    err_t e = {0};
    assert_int_equal(atomic_file_write(p, write_text, "x", NULL, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not a regular file"));
}

static void atomic_removes_stale_temps(void **state)
{
    (void)state;
    char p[512], stale[600], live[600];
    path_in(p, sizeof p, "c.cfg");
    /* a pid that cannot run (above pid_max) and this process's own pid */
    snprintf(stale, sizeof stale, "%s.tmp.%d.AbCdEf", p, 99999999);
    snprintf(live, sizeof live, "%s.tmp.%ld.ZyXwVu", p, (long)getppid());
    put_file(stale, "half");
    put_file(live, "in progress");
    assert_int_equal(count_temps("c.cfg"), 2);
    err_t e = {0};
    assert_int_equal(atomic_file_write(p, write_text, "x", NULL, &e), SO_OK);
    assert_int_equal(access(stale, F_OK), -1);
    assert_int_equal(access(live, F_OK), 0); /* its writer may still rename it */
    unlink(live);
}

static int fail_write(FILE *f, const void *arg, err_t *e)
{
    (void)f;
    (void)arg;
    (void)e;
    errno = ENOSPC;
    return SO_ERR_RUN;
}

static void atomic_names_step_and_keeps_errno(void **state)
{
    (void)state;
    char p[512], buf[64];
    path_in(p, sizeof p, "keep.cfg");
    put_file(p, "old");
    err_t e = {0};
    errno = 0;
    assert_int_equal(atomic_file_write(p, fail_write, NULL, NULL, &e), SO_ERR_RUN);
    assert_int_equal(errno, ENOSPC);
    assert_non_null(strstr(e.msg, "writing failed"));
    assert_non_null(strstr(e.msg, "keep.cfg"));
    slurp(p, buf, sizeof buf);
    assert_string_equal(buf, "old");
    assert_int_equal(count_temps("keep.cfg"), 0);
    /* a directory that does not exist: the step and the errno text */
    assert_int_equal(atomic_file_write("/nonexistent-dir/x.cfg", write_text, "x", NULL, &e),
                     SO_ERR_RUN);
    assert_non_null(strstr(e.msg, "creating a temporary file failed"));
    assert_int_equal(errno, ENOENT);
}

/* The stream form (a command printing rows as it computes): nothing is at
 * the path until the commit; an abort leaves the old file and no temporary. */
static void atomic_stream_commit_and_abort(void **state)
{
    (void)state;
    char p[512], buf[64];
    path_in(p, sizeof p, "rows.csv");
    put_file(p, "old");
    err_t e = {0};
    atomic_file_t *a = NULL;
    assert_int_equal(atomic_file_open(p, &a, &e), SO_OK);
    fputs("half", atomic_file_stream(a));
    slurp(p, buf, sizeof buf);
    assert_string_equal(buf, "old");
    assert_int_equal(count_temps("rows.csv"), 1);
    atomic_file_abort(a);
    slurp(p, buf, sizeof buf);
    assert_string_equal(buf, "old");
    assert_int_equal(count_temps("rows.csv"), 0);
    assert_int_equal(atomic_file_open(p, &a, &e), SO_OK);
    fputs("whole", atomic_file_stream(a));
    assert_int_equal(atomic_file_commit(a, NULL, &e), SO_OK);
    slurp(p, buf, sizeof buf);
    assert_string_equal(buf, "whole");
    assert_int_equal(count_temps("rows.csv"), 0);
    /* a stream in error (a write that failed on the way): not committed */
    assert_int_equal(atomic_file_open(p, &a, &e), SO_OK);
    FILE *f = atomic_file_stream(a);
    fputs("torn", f);
    fflush(f);
    int no = fileno(f), fd = dup(no);
    close(no); /* the next flush fails (EBADF) and marks the stream */
    fputs("more", f);
    fflush(f);
    assert_true(ferror(f));
    dup2(fd, no); /* the descriptor back, for the commit's fsync and close */
    close(fd);
    assert_int_equal(atomic_file_commit(a, NULL, &e), SO_ERR_RUN);
    assert_non_null(strstr(e.msg, "writing failed"));
    slurp(p, buf, sizeof buf);
    assert_string_equal(buf, "whole");
    assert_int_equal(count_temps("rows.csv"), 0);
}

static void check_dir_before_work(void **state)
{
    (void)state;
    err_t e = {0};
    assert_int_equal(atomic_file_check_dir(dir, &e), SO_OK);
    assert_int_equal(atomic_file_check_dir("/nonexistent-dir", &e), SO_ERR_INPUT);
    char p[512];
    path_in(p, sizeof p, "file");
    put_file(p, "x");
    assert_int_equal(atomic_file_check_dir(p, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not a directory"));
}

static void csv_by_header_name(void **state)
{
    (void)state;
    char p[512];
    path_in(p, sizeof p, "t.csv");
    put_file(p, "\xEF\xBB\xBF# a comment\nforce_N;velocity_m_per_s\n10;0.5\n\n# more\n20;1.0\n");
    csv_table_t *t;
    err_t e = {0};
    assert_int_equal(csv_table_read(p, &t, &e), SO_OK);
    assert_int_equal(csv_table_rows(t), 2);
    const char *v_names[] = {"v", "velocity_m_per_s", NULL}, *f_names[] = {"force_N", NULL};
    int jv = csv_table_find(t, v_names, &e), jf = csv_table_find(t, f_names, &e);
    assert_int_equal(jv, 1);
    assert_int_equal(jf, 0);
    assert_close(csv_table_value(t, 1, jv), 1.0, 0, 0);
    assert_close(csv_table_value(t, 0, jf), 10.0, 0, 0);
    assert_int_equal(csv_table_line(t, 1), 6);
    const char *missing[] = {"frequency_Hz", NULL};
    assert_int_equal(csv_table_find(t, missing, &e), -1);
    assert_non_null(strstr(e.msg, "force_N, velocity_m_per_s"));
    csv_table_free(t);
}

static void csv_errors_name_line_and_column(void **state)
{
    (void)state;
    char p[512];
    path_in(p, sizeof p, "bad.csv");
    put_file(p, "a,b\n1,2\n# c\n3,nan\n");
    csv_table_t *t;
    err_t e = {0};
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, 4);
    assert_string_equal(e.key, "b");
    /* a first row of numbers with nan is data, not a header: refused */
    put_file(p, "nan,1\n2,3\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, 1);
    /* levels must be whole numbers */
    put_file(p, "x1\n2.9\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_OK);
    double v;
    assert_int_equal(csv_table_number(t, 0, 0, 1, &v, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not a whole number"));
    csv_table_free(t);
    /* not a regular file */
    assert_int_equal(csv_table_read(dir, &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not a regular file"));
}

/* RFC 4180 quoting, as spreadsheets export and csv_put_text writes: quoted
 * headers and numbers read as unquoted ones (a quoted header was "no column
 * 'velocity_m_per_s'"), separators, "" and line breaks inside quotes are the
 * field's text, a row's line is where its record starts; an open quote or
 * text after a closing one refused at its line. */
static void csv_quoted_fields(void **state)
{
    (void)state;
    char p[512];
    path_in(p, sizeof p, "q.csv");
    put_file(p, "\"velocity_m_per_s\", \"force_N\" ,note\n\"0.1\",\"500\",\"a, b; c\"\n"
                "0.5,1200,\"say \"\"hi\"\"\nnext line\"\n1.0, \"1800\",12\" wheel\n");
    csv_table_t *t;
    err_t e = {0};
    assert_int_equal(csv_table_read_text(p, &t, &e), SO_OK);
    assert_int_equal(csv_table_rows(t), 3);
    assert_int_equal(csv_table_cols(t), 3);
    assert_string_equal(csv_table_name(t, 0), "velocity_m_per_s");
    assert_string_equal(csv_table_name(t, 1), "force_N");
    assert_close(csv_table_value(t, 0, 0), 0.1, 0, 0);
    assert_close(csv_table_value(t, 0, 1), 500, 0, 0);
    assert_string_equal(csv_table_text(t, 0, 2), "a, b; c");
    assert_string_equal(csv_table_text(t, 1, 2), "say \"hi\"\nnext line");
    assert_close(csv_table_value(t, 2, 1), 1800, 0, 0);
    assert_string_equal(csv_table_text(t, 2, 2), "12\" wheel"); /* a quote inside: text */
    assert_int_equal(csv_table_line(t, 1), 3);
    assert_int_equal(csv_table_line(t, 2), 5); /* after a record of two lines */
    csv_table_free(t);
    /* what csv_put_text writes reads back */
    const char *texts[] = {"plain",      "a,b", "q\"uote", "semi;colon",
                           "two\nlines", "",    " lead",   "trail\t"};
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    fputs("n,text\n", f);
    for (int i = 0; i < 8; i++) {
        fprintf(f, "%d,", i);
        csv_put_text(f, texts[i], i == 5);
        fputc('\n', f);
    }
    fclose(f);
    assert_int_equal(csv_table_read_text(p, &t, &e), SO_OK);
    assert_int_equal(csv_table_rows(t), 8);
    for (int i = 0; i < 8; i++) {
        const char *got = csv_table_text(t, i, 1);
        if (i == 5) /* empty reads as missing */
            continue;
        assert_non_null(got);
        assert_string_equal(got, texts[i]);
    }
    assert_true(isnan(csv_table_value(t, 5, 1)));
    csv_table_free(t);
    /* refusals name the record's line */
    put_file(p, "v,F\n0.1,2\n0.2,\"3\n0.3,4\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, 3);
    assert_non_null(strstr(e.msg, "not closed"));
    put_file(p, "v,F\n0.1,\"2\" 5\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, 2);
    assert_non_null(strstr(e.msg, "after a quoted field's closing quote"));
    /* the text after a closing quote named at its own line, in a record of two */
    put_file(p, "v,F,n\n0.1,2,\"a\nb\" x\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, 3);
    /* a ';' quoted in the first line's note does not make it a decimal-comma
     * file (found by review: csv_put_text quotes a ';') */
    put_file(p, "velocity_m_per_s,force_N,\"note; x\"\n0.1,500,a\n");
    assert_int_equal(csv_table_read_text(p, &t, &e), SO_OK);
    assert_int_equal(csv_table_cols(t), 3);
    assert_string_equal(csv_table_name(t, 2), "note; x");
    assert_close(csv_table_value(t, 0, 1), 500, 0, 0);
    csv_table_free(t);
    /* a decimal-comma file: quoted numbers read with ',' as '.', a note keeps
     * its commas (it read "a. b") */
    put_file(p, "v;F;note\n0,1;\"500,5\";\"a, b\"\n\"0,5\";1200;x\n");
    assert_int_equal(csv_table_read_text(p, &t, &e), SO_OK);
    assert_close(csv_table_value(t, 0, 0), 0.1, 0, 0);
    assert_close(csv_table_value(t, 0, 1), 500.5, 0, 0);
    assert_string_equal(csv_table_text(t, 0, 2), "a, b");
    assert_close(csv_table_value(t, 1, 0), 0.5, 0, 0);
    csv_table_free(t);
    /* a record over 200 000 lines reads in linear time (each line scanned
     * once: rescanning the record was quadratic, 5 s for 80 000 lines) */
    f = fopen(p, "w");
    assert_non_null(f);
    fputs("v,F,note\n0.1,500,\"start\n", f);
    for (int i = 0; i < 200000; i++)
        fprintf(f, "line %d\n", i);
    fputs("end\"\n0.5,1200,x\n", f);
    fclose(f);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(csv_table_read_text(p, &t, &e), SO_OK);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    assert_int_equal(csv_table_rows(t), 2);
    assert_int_equal(csv_table_line(t, 1), 200004);
    double secs = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    print_message("a record of 200 002 lines read in %.3f s\n", secs);
    assert_true(secs < 5.0);
    csv_table_free(t);
    /* a quoted text in a numeric column is still refused where strict */
    put_file(p, "v,F\n0.1,\"x\"\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "'x' is not a number"));
}

/* A row wider than the header is refused (its values had been taken into
 * the first columns: a decimal comma in a ',' file shifted every column
 * after it); a short row's missing cell said as such; a header naming a
 * column twice, a NUL byte, refused; a cell's text shown escaped and cut. */
static void csv_row_width_and_shown_text(void **state)
{
    (void)state;
    char p[512];
    path_in(p, sizeof p, "w.csv");
    csv_table_t *t;
    err_t e = {0};
    put_file(p, "v,F\n0.1,2\n0,13,200\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, 3);
    assert_non_null(strstr(e.msg, "3 fields, but the header has 2 (decimal commas?"));
    put_file(p, "1,2\n3,4,5\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "3 fields, but the first row has 2"));
    put_file(p, "x1,x2,x3\n1,2\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_OK);
    double v;
    assert_int_equal(csv_table_number(t, 0, 2, 1, &v, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "the row ends after 2 fields (column 3 of 3 is missing)"));
    put_file(p, "x1,x2,\n1,2,\n"); /* an empty last cell is a cell */
    csv_table_free(t);
    assert_int_equal(csv_table_read(p, &t, &e), SO_OK);
    assert_int_equal(csv_table_number(t, 0, 2, 1, &v, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "empty cell"));
    csv_table_free(t);
    /* a column named twice: refused where it is looked up (a repeated
     * channel nothing reads is no error), never the first taken silently */
    put_file(p, "v,F,V,temp,Temp\n1,2,3,4,5\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_OK);
    const char *vn[] = {"v", NULL}, *fn[] = {"F", NULL};
    assert_int_equal(csv_table_find(t, vn, &e), -1);
    assert_non_null(strstr(e.msg, "columns 1 ('v') and 3 ('V') both match 'v': rename one"));
    assert_int_equal(csv_table_find(t, fn, &e), 1);
    csv_table_free(t);
    /* blank fields past the header's (a trailing ',') are no values: read */
    put_file(p, "v,F\n0.5,300,\n0.6,310,,\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_OK);
    assert_int_equal(csv_table_rows(t), 2);
    csv_table_free(t);
    /* a ';' in a comma file's text cell is its text, not a separator */
    put_file(p, "v,F,note\n1,500,c;d\n");
    assert_int_equal(csv_table_read_text(p, &t, &e), SO_OK);
    assert_string_equal(csv_table_text(t, 0, 2), "c;d");
    csv_table_free(t);
    /* a header's name escaped in messages too */
    put_file(p, "v,F\x1b[31m\n1,x\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.key, "F\\x1B[31m"));
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    fwrite("v,F\n1,\0002\n", 1, 10, f);
    fclose(f);
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_int_equal(e.line, 2);
    assert_non_null(strstr(e.msg, "not a text file (a NUL byte)"));
    /* a stray byte and a control byte escaped, a long value cut, the reason kept */
    put_file(p, "v,F\n1,\xff\x1b[2Jx\n");
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "'\\xFF\\x1B[2Jx' is not a number"));
    f = fopen(p, "w");
    assert_non_null(f);
    fputs("v,F\n1,", f);
    for (int i = 0; i < 100000; i++)
        fputc('9', f);
    fputs("x\n", f);
    fclose(f);
    assert_int_equal(csv_table_read(p, &t, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "9999999999...' is not a number"));
}

static void csv_long_line_is_one_row(void **state)
{
    (void)state;
    char p[512];
    path_in(p, sizeof p, "long.csv");
    FILE *f = fopen(p, "w");
    assert_non_null(f);
    for (int j = 0; j < 2000; j++)
        fprintf(f, "%s%d", j ? "," : "", j);
    fputc('\n', f);
    fclose(f);
    csv_table_t *t;
    err_t e = {0};
    assert_int_equal(csv_table_read(p, &t, &e), SO_OK);
    assert_int_equal(csv_table_rows(t), 1); /* > 4095 characters, no phantom row */
    assert_int_equal(csv_table_cols(t), 2000);
    assert_close(csv_table_value(t, 0, 1999), 1999, 0, 0);
    csv_table_free(t);
}

static band_t paper_like_band(void)
{
    band_t b = {0};
    b.n = 3;
    b.row[0] = (band_row_t){.velocity = 0.05, .fmin = 90, .fnom = 100, .fmax = 110, .tol_pct = 10};
    b.row[1] = (band_row_t){.velocity = 0.5, .fmin = 450, .fnom = 500, .fmax = 550, .tol_pct = 10};
    b.row[2] = (band_row_t){.velocity = 2.5, .fmin = 900, .fnom = 1e3, .fmax = 1100, .tol_pct = 10};
    return b;
}

static void band_rules(void **state)
{
    (void)state;
    band_t b = paper_like_band();
    err_t e = {0};
    int row;
    band_field_t at;
    assert_int_equal(bands_check(&b, &row, &at, &e), SO_OK);
    b.row[1].velocity = 3.0; /* above its successor */
    assert_int_equal(bands_check(&b, &row, &at, &e), SO_ERR_INPUT);
    assert_int_equal(row, 1);
    assert_int_equal(at, BAND_VELOCITY);
    b = paper_like_band();
    b.row[2].velocity = CASE_MAX_VELOCITY + 1;
    assert_int_equal(bands_check_row(&b, 2, &at, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "(0, 20] m/s"));
    b = paper_like_band();
    b.row[0].fnom = 200;
    assert_int_equal(bands_check_row(&b, 0, &at, &e), SO_ERR_INPUT);
    assert_int_equal(at, BAND_NOMINAL);
    assert_string_equal(bands_field_key(at), "nominal_N");
    b = paper_like_band();
    b.row[0].fmax = 80;
    assert_int_equal(bands_check_row(&b, 0, &at, &e), SO_ERR_INPUT);
    assert_int_equal(at, BAND_MAX);
    b.n = 0;
    assert_int_equal(bands_check(&b, &row, &at, &e), SO_ERR_INPUT);
}

/* Issue 23 item 2: an edit of min or max keeps the nominal (eps_DF's
 * target, eq. 11) — max 220 -> 230 of a 180/200/220 band is 180/200/230,
 * not a nominal of 205 — and an asymmetric band stays asymmetric through a
 * nominal edit. */
static void band_edits_keep_the_nominal(void **state)
{
    (void)state;
    band_row_t r = {.velocity = 0.13, .fmin = 180, .fnom = 200, .fmax = 220, .tol_pct = 15};
    err_t e = {0};
    double lo, hi;
    assert_int_equal(bands_edit_row(&r, BAND_MAX, 230, &e), SO_OK);
    assert_close(r.fnom, 200, 0, 0);
    assert_close(r.fmin, 180, 0, 0);
    assert_close(r.fmax, 230, 0, 0);
    assert_true(bands_tolerance(&r, &lo, &hi));
    assert_close(lo, 10, 0, 1e-12);
    assert_close(hi, 15, 0, 1e-12);
    assert_close(r.tol_pct, 12.5, 0, 1e-12); /* the label: the mean half-width */
    assert_int_equal(bands_edit_row(&r, BAND_MIN, 190, &e), SO_OK);
    assert_close(r.fnom, 200, 0, 0);
    assert_close(r.fmin, 190, 0, 0);
    /* past the nominal: refused, the row unchanged */
    band_row_t before = r;
    assert_int_equal(bands_edit_row(&r, BAND_MAX, 199, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "below the nominal 200 N"));
    assert_int_equal(bands_edit_row(&r, BAND_MIN, 201, &e), SO_ERR_INPUT);
    assert_non_null(strstr(e.msg, "above the nominal 200 N"));
    assert_memory_equal(&r, &before, sizeof r);
    /* nominal: each side keeps its per cent (-5 / +15 here) */
    assert_int_equal(bands_edit_row(&r, BAND_NOMINAL, 400, &e), SO_OK);
    assert_close(r.fmin, 380, 0, 1e-9);
    assert_close(r.fmax, 460, 0, 1e-9);
    /* tolerance: symmetric, or both sides */
    assert_int_equal(bands_edit_row(&r, BAND_TOLERANCE, 10, &e), SO_OK);
    assert_close(r.fmin, 360, 0, 1e-9);
    assert_close(r.fmax, 440, 0, 1e-9);
    assert_int_equal(bands_set_tolerance(&r, 8, 12, &e), SO_OK);
    assert_close(r.fmin, 368, 0, 1e-9);
    assert_close(r.fmax, 448, 0, 1e-9);
    assert_close(r.tol_pct, 10, 0, 1e-9);
    before = r;
    assert_int_equal(bands_set_tolerance(&r, 8, 120, &e), SO_ERR_INPUT);
    assert_memory_equal(&r, &before, sizeof r);
    /* the ends the row's rules leave: 100 below is a zero min, 0 both sides
     * no band; 0 below with some above is a band (found by review: said
     * 0..100, refused both ends) */
    assert_int_equal(bands_edit_row(&r, BAND_TOLERANCE, 100, &e), SO_ERR_INPUT);
    assert_non_null(
        strstr(e.msg, "allowed below nominal [0, 100) %, above [0, 100] %, not both 0"));
    assert_int_equal(bands_edit_row(&r, BAND_TOLERANCE, 0, &e), SO_ERR_INPUT);
    assert_memory_equal(&r, &before, sizeof r);
    assert_int_equal(bands_set_tolerance(&r, 0, 12, &e), SO_OK);
    assert_close(r.fmin, r.fnom, 0, 0);
    assert_int_equal(bands_check_row(&(band_t){.n = 1, .row = {r}}, 0, NULL, &e), SO_OK);
    assert_int_equal(bands_edit_row(&r, BAND_TOLERANCE, 99.5, &e), SO_OK);
    assert_true(r.fmin > 0);
}

/* A grid's ends are its ends (found by review: sweep 0.1:0.7:7 ran at
 * 0.10000000000000002 and 0.6999999999999998); its middle 0 for lo = -hi. */
static void grid_ends_exact(void **state)
{
    (void)state;
    const double lo[] = {0.1, 0.3, -2.5, 1e-3, 7.77};
    const double hi[] = {0.7, 0.9, 2.5, 0.0123, 19.1};
    for (int k = 0; k < 5; k++)
        for (long n = 2; n <= 50; n++) {
            assert_true(grid_point(lo[k], hi[k], 0, n) == lo[k]);
            assert_true(grid_point(lo[k], hi[k], n - 1, n) == hi[k]);
            for (long i = 1; i < n; i++) /* increasing */
                assert_true(grid_point(lo[k], hi[k], i, n) > grid_point(lo[k], hi[k], i - 1, n));
        }
    assert_true(grid_point(-2.5, 2.5, 25, 51) == 0.0);
    assert_true(grid_point(0.0, 0.1, 1, 3) == 0.05);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(err_set_at_names_place),
        cmocka_unit_test(atomic_keeps_mode),
        cmocka_unit_test(atomic_follows_symlink),
        cmocka_unit_test(atomic_refuses_directory),
        cmocka_unit_test(atomic_removes_stale_temps),
        cmocka_unit_test(atomic_names_step_and_keeps_errno),
        cmocka_unit_test(atomic_stream_commit_and_abort),
        cmocka_unit_test(check_dir_before_work),
        cmocka_unit_test(csv_by_header_name),
        cmocka_unit_test(csv_errors_name_line_and_column),
        cmocka_unit_test(csv_long_line_is_one_row),
        cmocka_unit_test(csv_quoted_fields),
        cmocka_unit_test(csv_row_width_and_shown_text),
        cmocka_unit_test(band_rules),
        cmocka_unit_test(band_edits_keep_the_nominal),
        cmocka_unit_test(grid_ends_exact),
    };
    return cmocka_run_group_tests(tests, setup_dir, remove_dir);
}
