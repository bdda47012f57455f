#include "records.h"

#include <pthread.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdint.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "case_io.h"

typedef struct {
    uint64_t key; /* 0: empty */
    vib_record_t rec;
} slot_t;

struct dp_records {
    pthread_mutex_t lock;
    slot_t *slot;
    long cap, n; /* cap a power of two, n <= cap / 2 */
};

/* Levels are < CASE_MAX_LEVELS = 64: six 6-bit fields, +1 so 0 means empty. */
static uint64_t key_of(const double *x)
{
    uint64_t k = 0;
    for (int j = 0; j < CASE_NVARS; j++)
        k = (k << 6) | (uint64_t)((int)x[j] & 63);
    return k + 1;
}

static long home(uint64_t k, long cap)
{
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL; /* murmur3 finalizer: keys differ in few bits */
    k ^= k >> 33;
    return (long)(k & (uint64_t)(cap - 1));
}

int dp_records_create(dp_records_t **out, err_t *e)
{
    dp_records_t *r = calloc(1, sizeof *r);
    if (r) {
        r->cap = 1024;
        r->slot = calloc((size_t)r->cap, sizeof *r->slot);
    }
    if (!r || !r->slot || pthread_mutex_init(&r->lock, NULL) != 0) {
        if (r)
            free(r->slot);
        free(r);
        return err_set(e, SO_ERR_RUN, "out of memory for the vibration records");
    }
    *out = r;
    return SO_OK;
}

void dp_records_free(dp_records_t *r)
{
    if (!r)
        return;
    for (long i = 0; i < r->cap; i++)
        if (r->slot[i].key)
            vib_record_free(&r->slot[i].rec);
    free(r->slot);
    pthread_mutex_destroy(&r->lock);
    free(r);
}

static slot_t *find(const dp_records_t *r, uint64_t k)
{
    for (long i = home(k, r->cap);; i = (i + 1) & (r->cap - 1))
        if (r->slot[i].key == k || r->slot[i].key == 0)
            return &r->slot[i];
}

static int grow(dp_records_t *r)
{
    long cap = r->cap * 2;
    slot_t *old = r->slot, *s = calloc((size_t)cap, sizeof *s);
    if (!s)
        return -1;
    long oc = r->cap;
    r->slot = s;
    r->cap = cap;
    for (long i = 0; i < oc; i++)
        if (old[i].key)
            *find(r, old[i].key) = old[i];
    free(old);
    return 0;
}

static int copy_record(vib_record_t *dst, const vib_record_t *src)
{
    *dst = *src;
    size_t n = (size_t)src->segments * (size_t)src->points;
    dst->band = malloc(sizeof(double) * (n ? n : 1));
    if (!dst->band)
        return -1;
    memcpy(dst->band, src->band, sizeof(double) * n);
    return 0;
}

int dp_records_put(dp_records_t *r, const double *x, const vib_record_t *rec, err_t *e)
{
    uint64_t k = key_of(x);
    int rc = SO_OK;
    pthread_mutex_lock(&r->lock);
    slot_t *s = find(r, k);
    if (s->key == 0) {
        if (copy_record(&s->rec, rec)) {
            rc = err_set(e, SO_ERR_RUN, "out of memory for a vibration record");
        } else {
            s->key = k;
            if (++r->n * 2 > r->cap && grow(r))
                rc = err_set(e, SO_ERR_RUN, "out of memory for the vibration records");
        }
    }
    pthread_mutex_unlock(&r->lock);
    return rc;
}

int dp_records_get(dp_records_t *r, const double *x, vib_record_t *out, err_t *e)
{
    int rc = SO_OK;
    pthread_mutex_lock(&r->lock);
    slot_t *s = find(r, key_of(x));
    if (s->key == 0)
        rc = err_set(e, SO_ERR_INPUT, "no vibration record of this design");
    else if (copy_record(out, &s->rec))
        rc = err_set(e, SO_ERR_RUN, "out of memory for a vibration record");
    pthread_mutex_unlock(&r->lock);
    return rc;
}

/* Empty slot i (its record freed) and close the gap (linear probing's
 * backward shift, no tombstones): each later entry of the cluster whose home
 * is not cyclically within (i, j] moves into the hole, which moves on. */
static void remove_slot(dp_records_t *r, long i, vib_record_t *out)
{
    if (out) /* its record moves out */
        *out = r->slot[i].rec;
    else
        vib_record_free(&r->slot[i].rec);
    r->slot[i].rec = (vib_record_t){0};
    r->slot[i].key = 0;
    r->n--;
    for (long j = (i + 1) & (r->cap - 1); r->slot[j].key; j = (j + 1) & (r->cap - 1)) {
        long h = home(r->slot[j].key, r->cap);
        int stays = i <= j ? h > i && h <= j : h > i || h <= j;
        if (stays)
            continue;
        r->slot[i] = r->slot[j];
        r->slot[j].key = 0;
        r->slot[j].rec = (vib_record_t){0};
        i = j;
    }
}

int dp_records_take(dp_records_t *r, const double *x, vib_record_t *out)
{
    int rc = SO_ERR_INPUT;
    pthread_mutex_lock(&r->lock);
    slot_t *s = find(r, key_of(x));
    if (s->key) {
        remove_slot(r, s - r->slot, out);
        rc = SO_OK;
    }
    pthread_mutex_unlock(&r->lock);
    return rc;
}

int dp_records_pack(dp_records_t *r, const double *x, double *aux, int cap, bool hand_over)
{
    if (!r)
        return 0;
    int n = 0;
    pthread_mutex_lock(&r->lock);
    slot_t *s = find(r, key_of(x));
    if (s->key) { /* none: the run failed */
        const vib_record_t *rec = &s->rec;
        long len = DP_RECORD_PACK_HEAD + (long)rec->segments * rec->points;
        n = len > INT_MAX / 2 ? -1 : (int)len;
        if (n > 0 && aux && n <= cap) { /* read in place: the lock keeps it */
            aux[0] = rec->segments;
            aux[1] = rec->points;
            aux[2] = rec->var_factor;
            memcpy(aux + DP_RECORD_PACK_HEAD, rec->band,
                   sizeof(double) * (size_t)(n - DP_RECORD_PACK_HEAD));
            if (hand_over)
                remove_slot(r, s - r->slot, NULL);
        }
    }
    pthread_mutex_unlock(&r->lock);
    return n;
}

int dp_records_put_packed(dp_records_t *r, const double *x, const double *aux, int n)
{
    if (n == 0)
        return 0;
    if (n < DP_RECORD_PACK_HEAD || !(aux[0] >= 1 && aux[1] >= 1) ||
        aux[0] * aux[1] != (double)(n - DP_RECORD_PACK_HEAD))
        return -1;
    vib_record_t rec = {.segments = (int)aux[0], .points = (int)aux[1], .var_factor = aux[2]};
    rec.band = malloc(sizeof(double) * (size_t)(n - DP_RECORD_PACK_HEAD));
    if (!rec.band)
        return -1;
    memcpy(rec.band, aux + DP_RECORD_PACK_HEAD, sizeof(double) * (size_t)(n - DP_RECORD_PACK_HEAD));
    int rc = dp_records_put(r, x, &rec, NULL);
    vib_record_free(&rec);
    return rc != SO_OK;
}

long dp_records_count(dp_records_t *r)
{
    pthread_mutex_lock(&r->lock);
    long n = r->n;
    pthread_mutex_unlock(&r->lock);
    return n;
}

/* "# key: text\n" with every control character of text (a newline in a
 * path or an option) shown as '?', so the line stays one comment line. */
static void about_line(FILE *f, const char *key, const char *text, const char *tail)
{
    fprintf(f, "# %s: ", key);
    for (const char *s = text; *s; s++)
        fputc((unsigned char)*s < 0x20 || *s == 0x7f ? '?' : *s, f);
    fprintf(f, "%s\n", tail);
}

int dp_records_about_write(FILE *f, const dp_records_about_t *a, err_t *e)
{
    char digest[CASE_DIGEST_LEN + 1] = "unknown", tail[64];
    int rc = a->c ? case_io_digest(a->c, digest, e) : SO_OK;
    if (rc)
        return rc;
    fprintf(f, "# shockopt %s %s\n", SHOCKOPT_VERSION, a->sub);
    const char *path = a->case_path && *a->case_path ? a->case_path : NULL;
    snprintf(tail, sizeof tail, ", digest %s", digest);
    about_line(f, "case",
               !path                ? "built-in (share/cases/paper.cfg)"
               : !strcmp(path, "-") ? "<stdin>"
                                    : path,
               tail);
    if (a->design && *a->design)
        about_line(f, "design", a->design, "");
    if (a->seed >= 0)
        fprintf(f, "# seed: %lld\n", a->seed);
    if (a->settings && *a->settings)
        about_line(f, "settings", a->settings, "");
    for (int i = 0; a->sets && i < a->nsets; i++) /* what makes the digest the named case's */
        about_line(f, "set", a->sets[i], "");
    return SO_OK;
}

int dp_records_about_text(const dp_records_about_t *a, char *buf, size_t len, err_t *e)
{
    FILE *f = fmemopen(buf, len, "w");
    if (!f)
        return err_set(e, SO_ERR_RUN, "header lines: out of memory");
    int rc = dp_records_about_write(f, a, e);
    if (!rc && (ferror(f) || ftell(f) >= (long)len))
        rc = err_set(e, SO_ERR_RUN, "header lines: longer than %zu bytes", len - 1);
    fclose(f);
    return rc;
}

void dp_design_label(const char *name, const int level[CASE_NVARS], char *buf, size_t len)
{
    if (level)
        snprintf(buf, len, "%s%s[%d %d %d %d %d %d]", name && *name != '[' ? name : "",
                 name && *name != '[' ? " " : "", level[0], level[1], level[2], level[3], level[4],
                 level[5]);
    else
        snprintf(buf, len, "%s", name ? name : "");
}
