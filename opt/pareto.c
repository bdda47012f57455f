#include "pareto.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int pareto_compare(const double *fa, double cva, const double *fb, double cvb, int m)
{
    if (cva <= 0 && cvb > 0)
        return 1;
    if (cvb <= 0 && cva > 0)
        return -1;
    if (cva > 0 && cvb > 0)
        return cva < cvb ? 1 : cvb < cva ? -1 : 0;
    int better = 0, worse = 0;
    for (int j = 0; j < m; j++) {
        if (fa[j] < fb[j])
            better = 1;
        else if (fa[j] > fb[j])
            worse = 1;
    }
    return better && !worse ? 1 : worse && !better ? -1 : 0;
}

int pareto_sort(const double *f, const double *cv, int n, int m, int *rank)
{
    int *count = calloc((size_t)n, sizeof(int)); /* how many dominate i */
    int *dominated = malloc(sizeof(int) * (size_t)n * (size_t)(n > 0 ? n : 1));
    int *ndom = calloc((size_t)n, sizeof(int));
    int *front = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
    int nf = 0;
    if (!count || !dominated || !ndom || !front) {
        /* out of memory: one front, so callers still get defined ranks */
        for (int i = 0; i < n; i++)
            rank[i] = 0;
        nf = n > 0;
        goto cleanup;
    }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            int c = pareto_compare(f + (size_t)i * m, cv ? cv[i] : 0, f + (size_t)j * m,
                                   cv ? cv[j] : 0, m);
            if (c > 0) {
                dominated[(size_t)i * n + ndom[i]++] = j;
                count[j]++;
            } else if (c < 0) {
                dominated[(size_t)j * n + ndom[j]++] = i;
                count[i]++;
            }
        }
    int k = 0;
    for (int i = 0; i < n; i++)
        if (count[i] == 0)
            front[k++] = i;
    while (k > 0) {
        int next = 0;
        for (int a = 0; a < k; a++)
            rank[front[a]] = nf;
        /* in place: collect the next front after this one's members */
        int *cur = malloc(sizeof(int) * (size_t)k);
        memcpy(cur, front, sizeof(int) * (size_t)k);
        for (int a = 0; a < k; a++) {
            int i = cur[a];
            for (int b = 0; b < ndom[i]; b++) {
                int j = dominated[(size_t)i * n + b];
                if (--count[j] == 0)
                    front[next++] = j;
            }
        }
        free(cur);
        k = next;
        nf++;
    }
cleanup:
    free(count);
    free(dominated);
    free(ndom);
    free(front);
    return nf;
}

void pareto_crowding(const double *f, int m, const int *idx, int k, double *dist)
{
    int *ord = malloc(sizeof(int) * (size_t)(k > 0 ? k : 1));
    for (int a = 0; a < k; a++)
        dist[a] = 0.0;
    if (k <= 2) {
        for (int a = 0; a < k; a++)
            dist[a] = INFINITY;
        goto cleanup;
    }
    for (int j = 0; j < m; j++) {
        for (int a = 0; a < k; a++)
            ord[a] = a;
        /* sort positions a by f[idx[a]][j] */
        for (int a = 1; a < k; a++) {
            int v = ord[a], b = a - 1;
            while (b >= 0 && f[(size_t)idx[ord[b]] * m + j] > f[(size_t)idx[v] * m + j]) {
                ord[b + 1] = ord[b];
                b--;
            }
            ord[b + 1] = v;
        }
        double lo = f[(size_t)idx[ord[0]] * m + j], hi = f[(size_t)idx[ord[k - 1]] * m + j];
        dist[ord[0]] = dist[ord[k - 1]] = INFINITY;
        if (hi > lo)
            for (int a = 1; a < k - 1; a++)
                dist[ord[a]] +=
                    (f[(size_t)idx[ord[a + 1]] * m + j] - f[(size_t)idx[ord[a - 1]] * m + j]) /
                    (hi - lo);
    }
cleanup:
    free(ord);
}

typedef struct {
    const double *f;
    int m, idx;
} row_t;

/* lexicographic on the objectives, then index: deterministic, stable for ties */
static int cmp_row(const void *a, const void *b)
{
    const row_t *p = a, *q = b;
    for (int j = 0; j < p->m; j++)
        if (p->f[j] != q->f[j])
            return p->f[j] < q->f[j] ? -1 : 1;
    return (p->idx > q->idx) - (p->idx < q->idx);
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Sorted lexicographically, a point can only be dominated by one before it,
 * and then by a member of the front kept so far: O(n log n + n |front|),
 * not O(n^2), so a whole enumerated space filters quickly. */
int pareto_filter(const double *f, const double *cv, int n, int m, int *out)
{
    row_t *r = malloc(sizeof(row_t) * (size_t)(n > 0 ? n : 1));
    if (!r)
        return 0;
    int nr = 0, k = 0;
    for (int i = 0; i < n; i++)
        if (!cv || cv[i] <= 0)
            r[nr++] = (row_t){f + (size_t)i * m, m, i};
    qsort(r, (size_t)nr, sizeof *r, cmp_row);
    for (int a = 0; a < nr; a++) {
        int dominated = 0;
        for (int b = 0; b < k && !dominated; b++) {
            const double *fb = f + (size_t)out[b] * m;
            /* of identical points the first (lowest index) is kept */
            dominated = pareto_compare(fb, 0, r[a].f, 0, m) > 0 ||
                        !memcmp(fb, r[a].f, sizeof(double) * (size_t)m);
        }
        if (!dominated)
            out[k++] = r[a].idx;
    }
    free(r);
    qsort(out, (size_t)k, sizeof(int), cmp_int); /* in index order, as given */
    return k;
}

/* ---- hypervolume ---- */

typedef struct {
    double x, y;
} pt2_t;

static int cmp_pt2(const void *a, const void *b)
{
    const pt2_t *p = a, *q = b;
    if (p->x != q->x)
        return p->x < q->x ? -1 : 1;
    return (p->y > q->y) - (p->y < q->y);
}

static double hv2(const double *f, int n, const double *ref)
{
    pt2_t *p = malloc(sizeof(pt2_t) * (size_t)(n > 0 ? n : 1));
    int k = 0;
    for (int i = 0; i < n; i++)
        if (f[2 * i] < ref[0] && f[2 * i + 1] < ref[1])
            p[k++] = (pt2_t){f[2 * i], f[2 * i + 1]};
    qsort(p, (size_t)k, sizeof *p, cmp_pt2);
    double area = 0, prev_y = ref[1];
    for (int i = 0; i < k; i++)
        if (p[i].y < prev_y) {
            area += (ref[0] - p[i].x) * (prev_y - p[i].y);
            prev_y = p[i].y;
        }
    free(p);
    return area;
}

/* Treap of the 2-D staircase, ordered by x (y then decreases with x). */
typedef struct {
    double x, y;
    uint64_t prio;
    int l, r;
} tnode_t;

/* treap priorities: splitmix64 of a local counter (deterministic) */
static uint64_t opt_hash_prio(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static int merge(tnode_t *t, int a, int b)
{
    if (a < 0)
        return b;
    if (b < 0)
        return a;
    if (t[a].prio > t[b].prio) {
        t[a].r = merge(t, t[a].r, b);
        return a;
    }
    t[b].l = merge(t, a, t[b].l);
    return b;
}

/* split into keys < x (left) and >= x (right) */
static void split(tnode_t *t, int root, double x, int *left, int *right)
{
    if (root < 0) {
        *left = *right = -1;
        return;
    }
    if (t[root].x < x) {
        split(t, t[root].r, x, &t[root].r, right);
        *left = root;
    } else {
        split(t, t[root].l, x, left, &t[root].l);
        *right = root;
    }
}

static int tmin(const tnode_t *t, int root)
{
    while (root >= 0 && t[root].l >= 0)
        root = t[root].l;
    return root;
}

static int tmax(const tnode_t *t, int root)
{
    while (root >= 0 && t[root].r >= 0)
        root = t[root].r;
    return root;
}

static int pop_min(tnode_t *t, int root)
{
    if (t[root].l < 0)
        return t[root].r;
    t[root].l = pop_min(t, t[root].l);
    return root;
}

typedef struct {
    double x, y, z;
} pt3_t;

static int cmp_pt3(const void *a, const void *b)
{
    const pt3_t *p = a, *q = b;
    return (p->z > q->z) - (p->z < q->z);
}

static double hv3(const double *f, int n, const double *ref)
{
    pt3_t *p = malloc(sizeof(pt3_t) * (size_t)(n > 0 ? n : 1));
    tnode_t *t = malloc(sizeof(tnode_t) * (size_t)(n > 0 ? n : 1));
    int k = 0;
    for (int i = 0; i < n; i++)
        if (f[3 * i] < ref[0] && f[3 * i + 1] < ref[1] && f[3 * i + 2] < ref[2])
            p[k++] = (pt3_t){f[3 * i], f[3 * i + 1], f[3 * i + 2]};
    qsort(p, (size_t)k, sizeof *p, cmp_pt3);
    double vol = 0, area = 0;
    int root = -1;
    uint64_t seed = 0x853c49e6748fea9bULL;
    for (int i = 0; i < k; i++) {
        int left, right;
        split(t, root, p[i].x, &left, &right);
        int lmax = tmax(t, left), rmin = tmin(t, right);
        int dominated = (lmax >= 0 && t[lmax].y <= p[i].y) ||
                        (rmin >= 0 && t[rmin].x == p[i].x && t[rmin].y <= p[i].y);
        if (!dominated) {
            double cur_x = p[i].x, bottom = lmax >= 0 ? t[lmax].y : ref[1];
            while (rmin >= 0 && t[rmin].y >= p[i].y) { /* points p dominates in 2-D */
                area += (bottom - p[i].y) * (t[rmin].x - cur_x);
                cur_x = t[rmin].x;
                bottom = t[rmin].y;
                right = pop_min(t, right);
                rmin = tmin(t, right);
            }
            double next_x = rmin >= 0 ? t[rmin].x : ref[0];
            area += (bottom - p[i].y) * (next_x - cur_x);
            t[i] = (tnode_t){p[i].x, p[i].y, opt_hash_prio(&seed), -1, -1};
            left = merge(t, left, i);
        }
        root = merge(t, left, right);
        double z_next = i + 1 < k ? p[i + 1].z : ref[2];
        vol += area * (z_next - p[i].z);
    }
    free(p);
    free(t);
    return vol;
}

double pareto_hypervolume(const double *f, int n, int m, const double *ref)
{
    if (m == 2)
        return hv2(f, n, ref);
    if (m == 3)
        return hv3(f, n, ref);
    if (m == 1) {
        double best = ref[0];
        for (int i = 0; i < n; i++)
            best = fmin(best, f[i]);
        return ref[0] - best;
    }
    return -1.0;
}

double pareto_igd_plus(const double *a, int na, const double *r, int nr, int m)
{
    if (nr == 0)
        return 0.0;
    double sum = 0;
    for (int i = 0; i < nr; i++) {
        double best = INFINITY;
        for (int j = 0; j < na; j++) {
            double d2 = 0;
            for (int c = 0; c < m; c++) {
                double d = a[(size_t)j * m + c] - r[(size_t)i * m + c];
                if (d > 0)
                    d2 += d * d;
            }
            best = fmin(best, d2);
        }
        sum += sqrt(best);
    }
    return sum / nr;
}
