#include "pareto.h"
#include "pareto_impl.h"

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

/* ---- non-dominated sorting ---- */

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

typedef struct {
    double v;
    int idx;
} vkey_t;

/* by value, then index (stable, as the insertion sorts this replaced) */
static int cmp_key(const void *a, const void *b)
{
    const vkey_t *p = a, *q = b;
    if (p->v != q->v)
        return p->v < q->v ? -1 : 1;
    return (p->idx > q->idx) - (p->idx < q->idx);
}

/* Stable sort of keys by (v, idx): a merge sort with insertion-sorted runs,
 * the comparison inlined.  Hand-written because the crowding distance sorts
 * every front on every objective each generation: with qsort (a call per
 * comparison, glibc's msort copying through memcpy and allocating its
 * buffer) these sorts were ~35 % of bench_opt dtlz2's CPU (perf). */
static int key_less(const vkey_t *a, const vkey_t *b)
{
    return a->v < b->v || (a->v == b->v && a->idx < b->idx);
}

static void sort_keys(vkey_t *a, int n, vkey_t *tmp)
{
    enum { RUN = 16 };
    for (int s = 0; s < n; s += RUN) {
        int e = s + RUN < n ? s + RUN : n;
        for (int i = s + 1; i < e; i++) {
            vkey_t v = a[i];
            int j = i - 1;
            while (j >= s && key_less(&v, &a[j])) {
                a[j + 1] = a[j];
                j--;
            }
            a[j + 1] = v;
        }
    }
    vkey_t *src = a, *dst = tmp;
    for (int w = RUN; w < n; w *= 2) {
        for (int s = 0; s < n; s += 2 * w) {
            int m = s + w < n ? s + w : n, e = s + 2 * w < n ? s + 2 * w : n, i = s, j = m, k = s;
            while (i < m && j < e)
                dst[k++] = key_less(&src[j], &src[i]) ? src[j++] : src[i++];
            while (i < m)
                dst[k++] = src[i++];
            while (j < e)
                dst[k++] = src[j++];
        }
        vkey_t *t = src;
        src = dst;
        dst = t;
    }
    if (src != a)
        memcpy(a, src, sizeof(vkey_t) * (size_t)n);
}

struct pareto_ws {
    int nmax;
    row_t *rows;
    vkey_t *keys, *ktmp;
    int *head, *prev, *idx; /* per front: last member; per point: the member before it */
    double *lastf;          /* per front: the last member's objectives (m = 2) */
    double *dist;
};

int pareto_ws_create(int nmax, pareto_ws_t **out, err_t *e)
{
    *out = NULL;
    if (nmax < 1)
        nmax = 1;
    pareto_ws_t *w = calloc(1, sizeof *w);
    if (!w)
        return err_set(e, SO_ERR_RUN, "sorting: out of memory for %d points", nmax);
    size_t n = (size_t)nmax;
    w->nmax = nmax;
    w->rows = malloc(sizeof(row_t) * n);
    w->keys = malloc(sizeof(vkey_t) * n);
    w->ktmp = malloc(sizeof(vkey_t) * n);
    w->head = malloc(sizeof(int) * n);
    w->prev = malloc(sizeof(int) * n);
    w->idx = malloc(sizeof(int) * n);
    w->lastf = malloc(sizeof(double) * 2 * n);
    w->dist = malloc(sizeof(double) * n);
    if (!w->rows || !w->keys || !w->ktmp || !w->head || !w->prev || !w->idx || !w->lastf ||
        !w->dist) {
        pareto_ws_free(w);
        return err_set(e, SO_ERR_RUN, "sorting: out of memory for %d points", nmax);
    }
    *out = w;
    return SO_OK;
}

void pareto_ws_free(pareto_ws_t *w)
{
    if (!w)
        return;
    free(w->rows);
    free(w->keys);
    free(w->ktmp);
    free(w->head);
    free(w->prev);
    free(w->idx);
    free(w->lastf);
    free(w->dist);
    free(w);
}

/* Does a member of front k dominate f?  Members are scanned from the last
 * added, which is the likeliest to (Zhang et al. 2015). */
static int front_dominates(const pareto_ws_t *w, int k, const double *f, int m)
{
    if (m == 3) { /* f1 is no smaller than any member's (sorted): f2 and f3 decide */
        for (int q = w->head[k]; q >= 0; q = w->prev[q]) {
            const double *fq = w->rows[q].f;
            if (fq[1] <= f[1] && fq[2] <= f[2] && (fq[0] < f[0] || fq[1] < f[1] || fq[2] < f[2]))
                return 1;
        }
        return 0;
    }
    for (int q = w->head[k]; q >= 0; q = w->prev[q]) {
        const double *fq = w->rows[q].f;
        int le = 1, lt = 0;
        for (int j = 0; j < m && le; j++) {
            le = fq[j] <= f[j];
            lt |= fq[j] < f[j];
        }
        if (le && lt)
            return 1;
    }
    return 0;
}

/* Efficient non-dominated sort with binary search (ENS-BS, Zhang, Tian, Cheng
 * & Jin 2015) on the feasible points rows[0..n): sorted lexicographically, a
 * point can only be dominated by points before it, and if front k does not
 * dominate it no later front does, so its front is found by bisection.  For
 * m = 2 a front dominates a later point iff its last member does (that member
 * has the front's smallest f2), so the sort is O(n log n); for m >= 3 it is
 * O(m n^2) at worst, O(m n sqrt n) typically, with O(n) memory.  prev[] and
 * head[] index rows[]. */
static int ens_sort(pareto_ws_t *w, int n, int m, int *rank, int base)
{
    qsort(w->rows, (size_t)n, sizeof(row_t), cmp_row);
    int nf = 0;
    for (int a = 0; a < n; a++) {
        const double *f = w->rows[a].f;
        int lo = 0, hi = nf; /* fronts [0, lo) dominate f, [hi, nf) do not */
        while (lo < hi) {
            int k = lo + (hi - lo) / 2, dom;
            if (m == 2) {
                const double *l = w->lastf + 2 * (size_t)k;
                dom = l[1] < f[1] || (l[1] == f[1] && l[0] < f[0]);
            } else {
                dom = front_dominates(w, k, f, m);
            }
            if (dom)
                lo = k + 1;
            else
                hi = k;
        }
        if (lo == nf)
            w->head[nf++] = -1;
        w->prev[a] = w->head[lo];
        w->head[lo] = a;
        if (m == 2) {
            w->lastf[2 * (size_t)lo] = f[0];
            w->lastf[2 * (size_t)lo + 1] = f[1];
        }
        rank[w->rows[a].idx] = base + lo;
    }
    return nf;
}

int pareto_sort_ws(pareto_ws_t *w, const double *f, const double *cv, int n, int m, int *rank)
{
    if (n > w->nmax)
        return -1;
    int nfeas = 0, ninf = 0;
    for (int i = 0; i < n; i++) {
        if (!cv || cv[i] <= 0)
            w->rows[nfeas++] = (row_t){f + (size_t)i * m, m, i};
        else
            w->keys[ninf++] = (vkey_t){cv[i], i};
    }
    int nf = ens_sort(w, nfeas, m, rank, 0);
    /* infeasible points compare by total violation alone: a front per value */
    qsort(w->keys, (size_t)ninf, sizeof(vkey_t), cmp_key);
    for (int a = 0; a < ninf; a++) {
        if (a == 0 || w->keys[a].v != w->keys[a - 1].v)
            nf++;
        rank[w->keys[a].idx] = nf - 1;
    }
    return nf;
}

int pareto_sort(const double *f, const double *cv, int n, int m, int *rank, err_t *e)
{
    pareto_ws_t *w = NULL;
    if (pareto_ws_create(n, &w, e))
        return -1;
    int nf = pareto_sort_ws(w, f, cv, n, m, rank);
    pareto_ws_free(w);
    return nf;
}

/* Crowding of idx[0..k) into dist[0..k), with keys[] as scratch. */
static void crowding(const double *f, int m, const int *idx, int k, double *dist, vkey_t *keys,
                     vkey_t *tmp)
{
    for (int a = 0; a < k; a++)
        dist[a] = k <= 2 ? INFINITY : 0.0;
    if (k <= 2)
        return;
    for (int j = 0; j < m; j++) {
        for (int a = 0; a < k; a++)
            keys[a] = (vkey_t){f[(size_t)idx[a] * m + j], a};
        sort_keys(keys, k, tmp);
        double lo = keys[0].v, hi = keys[k - 1].v;
        dist[keys[0].idx] = dist[keys[k - 1].idx] = INFINITY;
        if (hi > lo)
            for (int a = 1; a < k - 1; a++)
                dist[keys[a].idx] += (keys[a + 1].v - keys[a - 1].v) / (hi - lo);
    }
}

int pareto_crowding(const double *f, int m, const int *idx, int k, double *dist, err_t *e)
{
    vkey_t *keys = malloc(sizeof(vkey_t) * 2 * (size_t)(k > 0 ? k : 1));
    if (!keys)
        return err_set(e, SO_ERR_RUN, "crowding distance: out of memory for %d points", k);
    crowding(f, m, idx, k, dist, keys, keys + (k > 0 ? k : 1));
    free(keys);
    return SO_OK;
}

int pareto_rank_crowd(pareto_ws_t *w, const double *f, const double *cv, int n, int m, int *rank,
                      double *crowd)
{
    int nf = pareto_sort_ws(w, f, cv, n, m, rank);
    if (nf < 0)
        return -1;
    /* the members of each front, in index order: a counting sort by rank */
    int *start = w->head; /* free again: nf <= n <= nmax */
    for (int k = 0; k < nf; k++)
        start[k] = 0;
    for (int i = 0; i < n; i++)
        if (rank[i] + 1 < nf)
            start[rank[i] + 1]++;
    for (int k = 1; k < nf; k++)
        start[k] += start[k - 1];
    for (int i = 0; i < n; i++)
        w->idx[start[rank[i]]++] = i;
    for (int k = 0, a = 0; k < nf; k++) {
        int b = a;
        while (b < n && rank[w->idx[b]] == k)
            b++;
        crowding(f, m, w->idx + a, b - a, w->dist, w->keys, w->ktmp);
        for (int c = a; c < b; c++)
            crowd[w->idx[c]] = w->dist[c - a];
        a = b;
    }
    return nf;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

static int filter_3d(const row_t *r, int nr, int *out);

/* Sorted lexicographically, a point can only be dominated by one before it
 * (or is a later copy of it, dropped: the first is kept).  m = 2: kept iff its
 * f2 is below every earlier f2, O(n log n).  m = 3: the earlier points'
 * (f2, f3) staircase in a balanced tree (Kung, Luccio & Preparata 1975),
 * O(n log n).  Otherwise against the front kept so far, O(n log n + n |front|). */
int pareto_filter(const double *f, const double *cv, int n, int m, int *out, err_t *e)
{
    row_t *r = malloc(sizeof(row_t) * (size_t)(n > 0 ? n : 1));
    if (!r) {
        err_set(e, SO_ERR_RUN, "non-dominated filter: out of memory for %d points", n);
        return -1;
    }
    int nr = 0, k = 0;
    for (int i = 0; i < n; i++)
        if (!cv || cv[i] <= 0)
            r[nr++] = (row_t){f + (size_t)i * m, m, i};
    qsort(r, (size_t)nr, sizeof *r, cmp_row);
    if (m == 2) {
        double best = INFINITY;
        for (int a = 0; a < nr; a++)
            if (r[a].f[1] < best || (a == 0 && isinf(best))) {
                best = r[a].f[1];
                out[k++] = r[a].idx;
            }
    } else if (m == 3) {
        k = filter_3d(r, nr, out);
        if (k < 0) {
            free(r);
            err_set(e, SO_ERR_RUN, "non-dominated filter: out of memory for %d points", n);
            return -1;
        }
    } else {
        for (int a = 0; a < nr; a++) {
            int dominated = 0;
            for (int b = 0; b < k && !dominated; b++) {
                const double *fb = f + (size_t)out[b] * m;
                dominated = pareto_compare(fb, 0, r[a].f, 0, m) > 0 ||
                            !memcmp(fb, r[a].f, sizeof(double) * (size_t)m);
            }
            if (!dominated)
                out[k++] = r[a].idx;
        }
    }
    free(r);
    qsort(out, (size_t)k, sizeof(int), cmp_int); /* in index order, as given */
    return k;
}

/* ---- the 2-D staircase treap: the 3-objective filter and hypervolume ---- */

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

/* z, then y, then x: a total order, so the sweep's sums come in the same
 * order whatever the C library's qsort does with ties (found by review) */
static int cmp_pt3(const void *a, const void *b)
{
    const pt3_t *p = a, *q = b;
    if (p->z != q->z)
        return p->z < q->z ? -1 : 1;
    if (p->y != q->y)
        return p->y < q->y ? -1 : 1;
    return (p->x > q->x) - (p->x < q->x);
}

size_t pareto_hv3_scratch(int n)
{
    return (sizeof(pt3_t) + sizeof(tnode_t)) * (size_t)(n > 0 ? n : 1);
}

double pareto_hv3(const double *f, int n, const double *ref, void *scratch)
{
    pt3_t *p = scratch;
    tnode_t *t = (tnode_t *)(p + (n > 0 ? n : 1));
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
    return vol;
}

/* Kung's sweep for m = 3 on rows sorted lexicographically: a point is
 * dominated by (or a copy of) an earlier one iff an earlier point has f2 and
 * f3 no larger; the earlier survivors' (f2, f3) staircase is a treap ordered
 * by f2 (f3 then decreases), so each point costs O(log n) amortized. */
static int filter_3d(const row_t *r, int nr, int *out)
{
    tnode_t *t = malloc(sizeof(tnode_t) * (size_t)(nr > 0 ? nr : 1));
    if (!t)
        return -1;
    int root = -1, k = 0;
    uint64_t seed = 0x853c49e6748fea9bULL;
    for (int i = 0; i < nr; i++) {
        double y = r[i].f[1], z = r[i].f[2];
        int left, right;
        split(t, root, y, &left, &right);
        int lmax = tmax(t, left), rmin = tmin(t, right);
        int dominated =
            (lmax >= 0 && t[lmax].y <= z) || (rmin >= 0 && t[rmin].x == y && t[rmin].y <= z);
        if (!dominated) {
            while (rmin >= 0 && t[rmin].y >= z) { /* dominated by this one in (f2, f3) */
                right = pop_min(t, right);
                rmin = tmin(t, right);
            }
            t[i] = (tnode_t){y, z, opt_hash_prio(&seed), -1, -1};
            left = merge(t, left, i);
            out[k++] = r[i].idx;
        }
        root = merge(t, left, right);
    }
    free(t);
    return k;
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
