/* unit_names — measured files' units and their factors to SI (unit_names.h). */
#include "unit_names.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "units.h"

typedef struct {
    unit_quantity_t q;
    const char *name;
    double to_si;
} unit_t;

static const unit_t units[] = {
    {UNIT_VELOCITY, "m/s", 1.0},   {UNIT_VELOCITY, "mm/s", MM},  {UNIT_VELOCITY, "cm/s", CM},
    {UNIT_VELOCITY, "in/s", INCH}, {UNIT_VELOCITY, "ips", INCH}, {UNIT_VELOCITY, "ft/s", FOOT},
    {UNIT_FORCE, "N", 1.0},        {UNIT_FORCE, "kN", KN},       {UNIT_FORCE, "daN", DAN},
    {UNIT_FORCE, "kgf", KGF},      {UNIT_FORCE, "kp", KGF},      {UNIT_FORCE, "lbf", LBF},
    {UNIT_FORCE, "lb", LBF},       {UNIT_TIME, "s", 1.0},        {UNIT_TIME, "ms", MS},
    {UNIT_POSITION, "m", 1.0},     {UNIT_POSITION, "mm", MM},    {UNIT_POSITION, "cm", CM},
    {UNIT_POSITION, "in", INCH},   {UNIT_FREQUENCY, "Hz", 1.0},  {UNIT_LEVEL, "dB", 1.0},
};
enum { NUNITS = (int)(sizeof units / sizeof units[0]) };

const char *units_quantity_name(unit_quantity_t q)
{
    static const char *const names[] = {"velocity", "force",     "time",
                                        "position", "frequency", "level"};
    return (unsigned)q < sizeof names / sizeof names[0] ? names[q] : "?";
}

const char *units_si_name(unit_quantity_t q)
{
    for (int k = 0; k < NUNITS; k++)
        if (units[k].q == q && units[k].to_si == 1.0)
            return units[k].name;
    return "?";
}

void units_list(unit_quantity_t q, char *buf, size_t n)
{
    size_t l = 0;
    buf[0] = '\0';
    for (int k = 0; k < NUNITS && l < n; k++)
        if (units[k].q == q)
            l += (size_t)snprintf(buf + l, n - l, "%s%s", l ? ", " : "", units[k].name);
}

int units_to_si(unit_quantity_t q, const char *text, double *factor, err_t *e)
{
    for (int k = 0; k < NUNITS; k++)
        if (units[k].q == q && !strcasecmp(units[k].name, text)) {
            *factor = units[k].to_si;
            return SO_OK;
        }
    char known[160];
    units_list(q, known, sizeof known);
    return err_set(e, SO_ERR_INPUT, "unit '%s' is not a unit of %s (known: %s)", text,
                   units_quantity_name(q), known);
}

/* s[0..n) without the blanks at either end, into out */
static void trimmed(const char *s, size_t n, char *out, size_t len)
{
    while (n && (*s == ' ' || *s == '\t'))
        s++, n--;
    while (n && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        n--;
    snprintf(out, len, "%.*s", (int)(n < len ? n : len - 1), s);
}

int units_split_header(const char *header, char *name, size_t name_len, char *unit, size_t unit_len)
{
    size_t n = strlen(header);
    while (n && (header[n - 1] == ' ' || header[n - 1] == '\t'))
        n--;
    char close = n ? header[n - 1] : '\0';
    const char *open = close == ']'   ? memchr(header, '[', n)
                       : close == ')' ? memchr(header, '(', n)
                                      : NULL;
    if (!open) {
        trimmed(header, n, name, name_len);
        unit[0] = '\0';
        return 0;
    }
    trimmed(header, (size_t)(open - header), name, name_len);
    trimmed(open + 1, (size_t)(header + n - 1 - (open + 1)), unit, unit_len);
    return 1;
}

int units_split_suffix(unit_quantity_t q, const char *header, char *name, size_t name_len,
                       char *unit, size_t unit_len)
{
    for (const char *us = strchr(header, '_'); us; us = strchr(us + 1, '_')) {
        char u[64];
        size_t k = 0;
        for (const char *c = us + 1; *c && k + 1 < sizeof u; k++) {
            if (!strncasecmp(c, "_per_", 5)) {
                u[k] = '/';
                c += 5;
            } else {
                u[k] = *c++;
            }
        }
        u[k] = '\0';
        double f;
        if (us > header && k && units_to_si(q, u, &f, NULL) == SO_OK) {
            trimmed(header, (size_t)(us - header), name, name_len);
            snprintf(unit, unit_len, "%s", u);
            return 1;
        }
    }
    return 0;
}
