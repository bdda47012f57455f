/* pareto_hypervolume: 1 and 2 objectives here, 3 by pareto.c's sweep, 4 and
 * more by WFG (L. While, L. Bradstreet & L. Barone, "A fast way of
 * calculating exact hypervolumes", IEEE Trans. Evol. Comput. 16(1), 86-95,
 * 2012).  Why WFG: it is exact for any number of objectives, its base is the
 * 3-objective sweep the module has already, and it is a general method where
 * HV4D+ (Guerreiro & Fonseca 2018), faster for exactly four objectives, is
 * a method of its own for that one case. */
#include "pareto.h"
#include "pareto_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    if (!p)
        return -1.0;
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

/* ---- WFG ---- */

typedef struct {
    int m;
    const double *ref;
    double **lim; /* per depth m - d: the limit set, up to n rows of d - 1 */
    void *hv3;    /* pareto_hv3's scratch for n points */
    double *row;  /* one row of up to m: sort_rows' (done before each recursion) */
} wfg_t;

static int weakly_dominates(const double *a, const double *b, int d)
{
    for (int k = 0; k < d; k++)
        if (a[k] > b[k])
            return 0;
    return 1;
}

/* The non-dominated rows of p[0..n) (rows of d; one of equal rows), moved
 * to the front; returns their count. */
static int nondominated(double *p, int n, int d)
{
    size_t row = sizeof(double) * (size_t)d;
    int k = 0;
    for (int a = 0; a < n; a++) {
        const double *pa = p + (size_t)a * d;
        int dominated = 0;
        for (int b = 0; b < k && !dominated; b++)
            dominated = weakly_dominates(p + (size_t)b * d, pa, d);
        if (dominated)
            continue;
        int w = 0; /* drop the kept rows pa dominates */
        for (int b = 0; b < k; b++)
            if (!weakly_dominates(pa, p + (size_t)b * d, d)) {
                if (w != b)
                    memcpy(p + (size_t)w * d, p + (size_t)b * d, row);
                w++;
            }
        memmove(p + (size_t)w * d, pa, row); /* w <= k <= a */
        k = w + 1;
    }
    return k;
}

/* Rows of d in a total order: the first column worst (largest) first, ties
 * by the other columns, smallest first.  qsort on the first column alone
 * left ties in the C library's order of equal keys, and so the bits of the
 * sum to its sort (found by review: the same 4-objective front in another
 * order gave another last bit); qsort's comparator cannot see d, so this
 * sort is its own: insertion, stable, O(n^2 d) moves beside WFG's
 * exponential recursion over the same rows. */
static int row_before(const double *a, const double *b, int d)
{
    if (a[0] != b[0])
        return a[0] > b[0];
    for (int k = 1; k < d; k++)
        if (a[k] != b[k])
            return a[k] < b[k];
    return 0;
}

static void sort_rows(double *p, int n, int d, double *row)
{
    size_t sz = sizeof(double) * (size_t)d;
    for (int i = 1; i < n; i++) {
        int j = i;
        memcpy(row, p + (size_t)i * d, sz);
        while (j > 0 && row_before(row, p + (size_t)(j - 1) * d, d))
            j--;
        if (j < i) {
            memmove(p + (size_t)(j + 1) * d, p + (size_t)j * d, sz * (size_t)(i - j));
            memcpy(p + (size_t)j * d, row, sz);
        }
    }
}

static double inclhv(const double *p, int d, const double *ref)
{
    double v = 1;
    for (int k = 0; k < d; k++)
        v *= ref[k] - p[k];
    return v;
}

/* Hypervolume of the n mutually non-dominated rows p (d >= 3 columns: the
 * objectives m - d ... m - 1), every one strictly better than the reference.
 * HV(p) = sum over i of point i's exclusive part against the points after
 * it, inclhv(p_i) - HV(limit set), the limit set being the points after i
 * each worsened to p_i where p_i is worse (the WFG paper's equations 2-4).
 * With the rows sorted worst first on the first column, every later row is
 * no worse there, so the limit set's first column is p_i's: its volume is
 * (ref_0 - p_i0) times the (d - 1)-objective volume of the rest, one
 * objective fewer at each depth down to the 3-objective sweep.  The limit
 * set is reduced to its non-dominated rows before the recursion. */
static double wfg(const wfg_t *w, double *p, int n, int d)
{
    const double *ref = w->ref + (w->m - d);
    if (d == 3)
        return pareto_hv3(p, n, ref, w->hv3);
    if (n == 1)
        return inclhv(p, d, ref);
    sort_rows(p, n, d, w->row);
    double *lim = w->lim[w->m - d], vol = 0;
    for (int i = 0; i < n; i++) {
        const double *pi = p + (size_t)i * d;
        int nl = 0;
        for (int j = i + 1; j < n; j++, nl++) {
            const double *pj = p + (size_t)j * d;
            double *q = lim + (size_t)nl * (d - 1);
            for (int k = 1; k < d; k++)
                q[k - 1] = fmax(pi[k], pj[k]);
        }
        nl = nondominated(lim, nl, d - 1);
        double excl = inclhv(pi + 1, d - 1, ref + 1) - (nl > 0 ? wfg(w, lim, nl, d - 1) : 0);
        vol += (ref[0] - pi[0]) * excl;
    }
    return vol;
}

static double hv_wfg(const double *f, int n, int m, const double *ref)
{
    size_t rows = (size_t)(n > 0 ? n : 1);
    double *p = malloc(sizeof(double) * rows * (size_t)m);
    double **lim = calloc((size_t)(m - 3), sizeof *lim);
    void *hv3 = malloc(pareto_hv3_scratch(n));
    double *row = malloc(sizeof(double) * (size_t)m);
    int ok = p && lim && hv3 && row;
    for (int l = 0; ok && l < m - 3; l++)
        ok = (lim[l] = malloc(sizeof(double) * rows * (size_t)(m - 1))) != NULL;
    double vol = -1.0;
    if (ok) {
        int k = 0;
        for (int i = 0; i < n; i++) {
            const double *fi = f + (size_t)i * m;
            int in = 1;
            for (int j = 0; j < m && in; j++)
                in = fi[j] < ref[j];
            if (in)
                memcpy(p + (size_t)k++ * m, fi, sizeof(double) * (size_t)m);
        }
        k = nondominated(p, k, m);
        wfg_t w = {m, ref, lim, hv3, row};
        vol = k > 0 ? wfg(&w, p, k, m) : 0.0;
    }
    for (int l = 0; lim && l < m - 3; l++)
        free(lim[l]);
    free(lim);
    free(hv3);
    free(row);
    free(p);
    return vol;
}

double pareto_hypervolume(const double *f, int n, int m, const double *ref)
{
    if (m == 1) {
        double best = ref[0];
        for (int i = 0; i < n; i++)
            best = fmin(best, f[i]);
        return ref[0] - best;
    }
    if (m == 2)
        return hv2(f, n, ref);
    if (m == 3) {
        void *s = malloc(pareto_hv3_scratch(n));
        double v = s ? pareto_hv3(f, n, ref, s) : -1.0;
        free(s);
        return v;
    }
    return m >= 4 ? hv_wfg(f, n, m, ref) : -1.0;
}
