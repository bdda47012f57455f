/* picture — cairo's surfaces, text, tables, pages and the file (picture.h). */
#include "picture_impl.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <fontconfig/fontconfig.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <time.h>

#include "atomic_file.h"
#include "utf8.h"

const char *const picture_format_names[] = {"png", "svg", "pdf", NULL};

int picture_format_of_path(const char *path)
{
    const char *dot = path ? strrchr(path, '.') : NULL;
    for (int i = 0; dot && picture_format_names[i]; i++)
        if (!strcasecmp(dot + 1, picture_format_names[i]))
            return i;
    return -1;
}

int picture_format_require(const char *path, err_t *e)
{
    int fmt = picture_format_of_path(path);
    if (fmt >= 0)
        return fmt;
    char ext[64] = "";
    for (int i = 0; picture_format_names[i]; i++)
        snprintf(ext + strlen(ext), sizeof ext - strlen(ext), "%s.%s",
                 !i                            ? ""
                 : picture_format_names[i + 1] ? ", "
                                               : " or ",
                 picture_format_names[i]);
    const char *dot = path ? strrchr(path, '.') : NULL;
    const char *slash = path ? strrchr(path, '/') : NULL;
    if (!path || !*path)
        err_set(e, SO_ERR_INPUT, "no file name: a picture is %s (the extension picks the format)",
                ext);
    else if (!dot || (slash && dot < slash))
        err_set(e, SO_ERR_INPUT,
                "%s: no extension; a picture is %s (the extension picks the format)", path, ext);
    else
        err_set(e, SO_ERR_INPUT, "%s: %s pictures are not written; %s", path, dot, ext);
    return -1;
}

static cairo_status_t mem_write(void *closure, const unsigned char *data, unsigned int len)
{
    membuf_t *m = closure;
    if (m->n + len > m->cap) {
        size_t cap = m->cap ? m->cap : 65536;
        while (cap < m->n + len)
            cap *= 2;
        unsigned char *b = realloc(m->b, cap);
        if (!b) {
            m->failed = true;
            return CAIRO_STATUS_NO_MEMORY;
        }
        m->b = b;
        m->cap = cap;
    }
    memcpy(m->b + m->n, data, len);
    m->n += len;
    return CAIRO_STATUS_SUCCESS;
}

static void log_text(picture_t *pic, const char *s)
{
    textlog_t *t = &pic->text;
    size_t len = strlen(s);
    if (t->n + len + 2 > t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 4096;
        while (cap < t->n + len + 2)
            cap *= 2;
        char *b = realloc(t->s, cap);
        if (!b)
            return; /* the desc is a copy of the picture's text: it stays shorter */
        t->s = b;
        t->cap = cap;
    }
    memcpy(t->s + t->n, s, len);
    t->n += len;
    t->s[t->n++] = '\n';
    t->s[t->n] = '\0';
}

/* The PDF's creator; its creation date is the time cairo writes it, or
 * SOURCE_DATE_EPOCH's (reproducible-builds.org) when that is set: two runs
 * then give the same bytes, as the PNG and the SVG always do. */
static void pdf_metadata(cairo_surface_t *s)
{
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATOR, "shockopt " SHOCKOPT_VERSION);
    const char *epoch = getenv("SOURCE_DATE_EPOCH");
    char *end, date[32];
    long long t = epoch ? strtoll(epoch, &end, 10) : -1;
    struct tm tm;
    time_t tt = (time_t)t;
    if (!epoch || !*epoch || *end || t < 0 || !gmtime_r(&tt, &tm) ||
        !strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &tm))
        return;
    cairo_pdf_surface_set_metadata(s, CAIRO_PDF_METADATA_CREATE_DATE, date);
}

int picture_create(picture_format_t fmt, double w, double h, double scale, picture_t **out,
                   err_t *e)
{
    *out = NULL;
    if (!(w >= 16 && h >= 16 && w * scale <= 20000 && h * scale <= 20000 && scale > 0))
        return err_set(e, SO_ERR_INPUT, "picture size %gx%g: must be 16..20000 each", w * scale,
                       h * scale);
    picture_t *pic = calloc(1, sizeof *pic);
    if (!pic)
        return err_set(e, SO_ERR_RUN, "picture: out of memory");
    pic->fmt = fmt;
    pic->w = w;
    pic->h = h;
    if (fmt == PICTURE_PNG)
        pic->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, (int)lround(w * scale),
                                                  (int)lround(h * scale));
    else if (fmt == PICTURE_SVG)
        pic->surface = cairo_svg_surface_create_for_stream(mem_write, &pic->out, w, h);
    else
        pic->surface = cairo_pdf_surface_create_for_stream(mem_write, &pic->out, w, h);
    pic->cr = cairo_create(pic->surface);
    cairo_status_t st = cairo_status(pic->cr);
    if (st != CAIRO_STATUS_SUCCESS) {
        picture_free(pic);
        return err_set(e, SO_ERR_RUN, "picture: %s", cairo_status_to_string(st));
    }
    if (fmt == PICTURE_PDF)
        pdf_metadata(pic->surface);
    cairo_set_source_rgb(pic->cr, 1, 1, 1); /* a white page: a PNG is not transparent */
    cairo_paint(pic->cr);
    if (fmt == PICTURE_PNG)
        cairo_scale(pic->cr, scale, scale);
    *out = pic;
    return SO_OK;
}

void picture_free(picture_t *pic)
{
    if (!pic)
        return;
    if (pic->cr)
        cairo_destroy(pic->cr);
    if (pic->surface)
        cairo_surface_destroy(pic->surface);
    free(pic->out.b);
    free(pic->text.s);
    free(pic);
}

/* ------------------------------------------------------------ text */

/* s as cairo takes it: s itself when it is valid UTF-8, else a copy in
 * *owned (to free) with each byte that begins no character made U+FFFD.
 * Cairo puts its context in an error state on invalid UTF-8 and draws
 * nothing more (a Latin-1 directory in the case's path blanked the page).
 * NULL when out of memory. */
static const char *utf8_clean(const char *s, char **owned)
{
    *owned = NULL;
    const char *q = s;
    for (size_t k; *q && (k = utf8_valid(q)); q += k)
        ;
    if (!*q)
        return s;
    char *o = malloc(3 * strlen(s) + 1), *w = o; /* U+FFFD is three bytes */
    if (!o)
        return NULL;
    while (*s) {
        size_t k = utf8_valid(s);
        if (k) {
            memcpy(w, s, k);
            w += k;
            s += k;
        } else {
            memcpy(w, UTF8_REPLACEMENT, 3);
            w += 3;
            s++;
        }
    }
    *w = '\0';
    return *owned = o;
}

void picture_font(cairo_t *cr, double size, bool bold)
{
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
}

double picture_text_width(cairo_t *cr, const char *s)
{
    char *owned;
    const char *t = utf8_clean(s, &owned);
    cairo_text_extents_t x = {0};
    if (t)
        cairo_text_extents(cr, t, &x);
    free(owned);
    return x.x_advance;
}

/* s at (x, y) (baseline) with the current font, anchored left (0), centred
 * (0.5) or right (1); logged for the SVG's desc. */
void picture_put(picture_t *pic, double x, double y, double anchor, const char *s)
{
    if (!s || !*s)
        return;
    char *owned;
    const char *t = utf8_clean(s, &owned);
    if (!t) { /* the picture would lack a text: finish says so */
        pic->out.failed = true;
        return;
    }
    cairo_move_to(pic->cr, x - anchor * picture_text_width(pic->cr, t), y);
    cairo_show_text(pic->cr, t);
    log_text(pic, t);
    free(owned);
}

double picture_text(picture_t *pic, double x, double y, double size, bool bold, const char *s)
{
    cairo_set_source_rgb(pic->cr, 0, 0, 0);
    picture_font(pic->cr, size, bold);
    double wd = picture_text_width(pic->cr, s);
    picture_put(pic, x, y, 0, s);
    if (!pic->title[0])
        snprintf(pic->title, sizeof pic->title, "%s", s);
    return wd;
}

double picture_text_wrap(picture_t *pic, double x, double y, double w, double size, bool bold,
                         const char *s)
{
    char line[1024], try[1024];
    size_t n = 0;
    double dy = 0;
    /* split: the word is wider than a line, so it breaks after its '/'s (a
     * long path); glued: this piece goes on from the last without a blank */
    bool split = false, glued = false;
    cairo_set_source_rgb(pic->cr, 0, 0, 0);
    picture_font(pic->cr, size, bold);
    if (!pic->title[0])
        snprintf(pic->title, sizeof pic->title, "%s", s);
    while (*s) {
        const char *end = s + strcspn(s, " ");
        size_t len = (size_t)(end - s);
        if (!glued) {
            snprintf(try, sizeof try, "%.*s", (int)len, s);
            split = picture_text_width(pic->cr, try) > w;
        }
        /* after a '/' past the piece's first character: "/home/" goes whole */
        const char *slash = split && len > 1 ? memchr(s + 1, '/', len - 1) : NULL;
        bool more = slash && slash + 1 < end;
        if (more)
            len = (size_t)(slash + 1 - s);
        if (n + 2 >= sizeof line) { /* a full buffer: its line as it is */
            picture_put(pic, x, y + dy, 0, line);
            dy += 1.25 * size;
            n = 0;
        }
        if (n + len + 2 > sizeof line)
            len = sizeof line - n - 2;
        snprintf(try, sizeof try, "%.*s%s%.*s", (int)n, line, n && !glued ? " " : "", (int)len, s);
        if (n && picture_text_width(pic->cr, try) > w) { /* the word goes on the next line */
            line[n] = '\0';
            picture_put(pic, x, y + dy, 0, line);
            dy += 1.25 * size;
            snprintf(try, sizeof try, "%.*s", (int)len, s);
        }
        n = (size_t)snprintf(line, sizeof line, "%s", try);
        s += len;
        glued = more;
        if (!glued && *s == ' ')
            s++;
    }
    if (n)
        picture_put(pic, x, y + dy, 0, line);
    return dy;
}

/* ------------------------------------------------------------ a table */

enum { TABLE_MAX_COLS = 16 };

/* The columns' widths at font size fs (the first row bold); returns their sum. */
static double table_widths(cairo_t *cr, int rows, int cols, const char *const *cell, double fs,
                           double *cw)
{
    double tot = 0;
    for (int c = 0; c < cols; c++) {
        cw[c] = 0;
        for (int r = 0; r < rows; r++) {
            picture_font(cr, fs, r == 0);
            const char *s = cell[r * cols + c];
            if (s)
                cw[c] = fmax(cw[c], picture_text_width(cr, s));
        }
        tot += cw[c];
    }
    return tot;
}

double picture_table(picture_t *pic, double x, double y, double w, int rows, int cols,
                     const char *const *cell, double size)
{
    cairo_t *cr = pic->cr;
    if (cols < 1 || cols > TABLE_MAX_COLS || rows < 1)
        return 0;
    double cw[TABLE_MAX_COLS], fs = size, gap;
    for (;;) { /* the font shrinks until the columns and their gaps fit */
        gap = 1.2 * fs;
        if (table_widths(cr, rows, cols, cell, fs, cw) + gap * (cols - 1) <= w || fs < 3)
            break;
        fs *= 0.92;
    }
    double row = 1.3 * fs, cy = y;
    cairo_save(cr);
    for (int r = 0; r < rows; r++) {
        cy += row;
        if (r % 2 == 1) { /* banded rows, for reading across */
            cairo_set_source_rgb(cr, 0.94, 0.95, 0.97);
            cairo_rectangle(cr, x, cy - row + 0.3 * fs, w, row);
            cairo_fill(cr);
        }
        cairo_set_source_rgb(cr, 0, 0, 0);
        picture_font(cr, fs, r == 0);
        double cx = x;
        for (int c = 0; c < cols; c++) {
            const char *s = cell[r * cols + c];
            if (s)
                picture_put(pic, c ? cx + cw[c] : cx, cy, c ? 1 : 0, s);
            cx += cw[c] + gap;
        }
        if (r == 0) {
            cairo_set_line_width(cr, 0.6);
            cairo_move_to(cr, x, cy + 0.35 * fs);
            cairo_line_to(cr, x + w, cy + 0.35 * fs);
            cairo_stroke(cr);
        }
    }
    cairo_restore(cr);
    return cy - y + 0.4 * fs;
}

/* ------------------------------------------------------------ pages and files */

int picture_next_page(picture_t *pic, err_t *e)
{
    if (pic->fmt != PICTURE_PDF)
        return err_set(e, SO_ERR_INPUT,
                       "a %s picture has one page: a report of several pages "
                       "is a PDF",
                       picture_format_names[pic->fmt]);
    cairo_show_page(pic->cr);
    cairo_set_source_rgb(pic->cr, 1, 1, 1);
    cairo_paint(pic->cr);
    return SO_OK;
}

/* XML text of s (the SVG's title and desc): the file says it is UTF-8, so
 * a byte that begins no character is U+FFFD (the title is a cut copy and
 * may end inside one). */
static void xml_text(FILE *f, const char *s)
{
    while (*s) {
        size_t k = utf8_valid(s);
        if (!k)
            fputs(UTF8_REPLACEMENT, f);
        else if (*s == '<')
            fputs("&lt;", f);
        else if (*s == '>')
            fputs("&gt;", f);
        else if (*s == '&')
            fputs("&amp;", f);
        else
            fwrite(s, 1, k, f);
        s += k ? k : 1;
    }
}

/* An SVG's <title> (the first text drawn) and <desc> (every text). */
static void title_desc(FILE *f, const picture_t *pic)
{
    fputs("\n<title>", f);
    xml_text(f, pic->title);
    fputs("</title>\n<desc>", f);
    xml_text(f, pic->text.s ? pic->text.s : "");
    fputs("</desc>", f);
}

/* The surface's bytes; an SVG with its <title> and <desc> after the <svg> tag. */
static int write_bytes(FILE *f, const void *arg, err_t *e)
{
    (void)e;
    const picture_t *pic = arg;
    const unsigned char *b = pic->out.b;
    size_t n = pic->out.n, head = 0;
    if (pic->fmt == PICTURE_SVG) {
        const char *svg = b ? strstr((const char *)b, "<svg") : NULL;
        const char *end = svg ? strchr(svg, '>') : NULL;
        head = end ? (size_t)(end + 1 - (const char *)b) : 0;
    }
    if (head) {
        fwrite(b, 1, head, f);
        title_desc(f, pic);
    }
    fwrite(b + head, 1, n - head, f);
    return ferror(f) ? SO_ERR_RUN : SO_OK;
}

/* Ends the drawing: the surface's bytes in pic->out (an SVG's
 * NUL-terminated for strstr, the NUL not counted).  what names the output
 * in a message. */
static int finish(picture_t *pic, const char *what, err_t *e)
{
    /* a context in an error state ignored every call since: the picture
     * would be written blank or half drawn */
    cairo_status_t st = pic->cr ? cairo_status(pic->cr) : CAIRO_STATUS_SUCCESS;
    if (st != CAIRO_STATUS_SUCCESS)
        return err_set(e, SO_ERR_RUN, "%s: drawing the picture failed: %s", what,
                       cairo_status_to_string(st));
    if (pic->fmt == PICTURE_PNG) {
        cairo_surface_flush(pic->surface);
        st = cairo_surface_write_to_png_stream(pic->surface, mem_write, &pic->out);
    } else {
        cairo_destroy(pic->cr); /* a vector surface writes its file when finished */
        pic->cr = NULL;
        cairo_surface_finish(pic->surface);
        st = cairo_surface_status(pic->surface);
    }
    if (st == CAIRO_STATUS_SUCCESS && pic->out.failed)
        st = CAIRO_STATUS_NO_MEMORY;
    if (st != CAIRO_STATUS_SUCCESS)
        return err_set(e, SO_ERR_RUN, "%s: %s", what, cairo_status_to_string(st));
    if (pic->fmt == PICTURE_SVG) {
        if (mem_write(&pic->out, (const unsigned char *)"", 1) != CAIRO_STATUS_SUCCESS)
            return err_set(e, SO_ERR_RUN, "%s: out of memory", what);
        pic->out.n--;
    }
    return SO_OK;
}

int picture_write(picture_t *pic, const char *path, err_t *e)
{
    if (finish(pic, path, e))
        return e->code;
    return atomic_file_write(path, write_bytes, pic, NULL, e);
}

int picture_plots_write(const plot_t *const *p, int n, picture_format_t fmt, double w, double h,
                        const char *caption, const char *path, long long *bytes, err_t *e)
{
    if (n < 1)
        return err_set(e, SO_ERR_INPUT, "%s: no plot to draw", path);
    picture_t *pic = NULL;
    int rc = picture_create(fmt, n * w, h, 1, &pic, e);
    if (!rc && caption)
        snprintf(pic->caption, sizeof pic->caption, "%s", caption);
    for (int i = 0; !rc && i < n; i++)
        picture_plot(pic, p[i], i * w, 0, w, h);
    if (!rc)
        rc = picture_write(pic, path, e);
    picture_free(pic);
    struct stat st;
    if (!rc && bytes)
        *bytes = stat(path, &st) == 0 ? (long long)st.st_size : -1;
    return rc;
}

/* Copies s[0..n) to f with every id="X" made id="<prefix>X" and every
 * reference to one (href="#X", url(#X)) made to match: cairo names its
 * glyphs, clips and patterns glyph0-1, clip1 ... the same in every SVG it
 * writes, and in one HTML document an id must be unique (a second SVG's
 * href="#glyph0-1" would draw the first one's glyph). */
static void prefixed_ids(FILE *f, const char *s, size_t n, const char *prefix)
{
    static const char *const marks[] = {"id=\"", "href=\"#", "url(#"};
    const char *end = s + n;
    while (s < end) {
        const char *next = end, *mark = NULL;
        for (size_t k = 0; k < sizeof marks / sizeof *marks; k++) {
            const char *q = strstr(s, marks[k]);
            if (q && q < next)
                next = q, mark = marks[k];
        }
        if (!mark) {
            fwrite(s, 1, (size_t)(end - s), f);
            break;
        }
        size_t len = strlen(mark);
        fwrite(s, 1, (size_t)(next - s) + len, f);
        fputs(prefix, f);
        s = next + len;
    }
}

int picture_svg_inline(picture_t *pic, FILE *f, const char *prefix, err_t *e)
{
    if (pic->fmt != PICTURE_SVG)
        return err_set(e, SO_ERR_INPUT, "an inline picture is an SVG, not a %s",
                       picture_format_names[pic->fmt]);
    if (finish(pic, "inline SVG", e))
        return e->code;
    const char *b = (const char *)pic->out.b;
    const char *svg = b ? strstr(b, "<svg") : NULL; /* the XML declaration left out */
    const char *tag = svg ? strchr(svg, '>') : NULL;
    if (!tag)
        return err_set(e, SO_ERR_RUN, "inline SVG: cairo wrote no <svg> element");
    prefixed_ids(f, svg, (size_t)(tag + 1 - svg), prefix);
    title_desc(f, pic);
    prefixed_ids(f, tag + 1, pic->out.n - (size_t)(tag + 1 - b), prefix);
    return ferror(f) ? err_set(e, SO_ERR_RUN, "inline SVG: write failed") : SO_OK;
}

void picture_release_fonts(void)
{
    cairo_debug_reset_static_data();
    FcFini();
}
