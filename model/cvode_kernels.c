#include "cvode_kernels.h"

#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "cvode_compat.h"
#include "sim_model.h" /* S_RIG_N: the size the solve is unrolled for */

/* ---------------- vector operations (serial content) ----------------
 * Element by element as the serial vector computes them.  N_VLinearSum's
 * serial version special-cases a == b and a == -b (neither +-1) as a (x + y)
 * and a (x - y); every other special case there is exact (1 x, -1 x), so
 * a x + b y gives the same bits. */

/* The hottest kernels are inlined twice: for the rig's length S_RIG_N as a
 * constant (the compiler then emits straight-line code: the loop and
 * vectorization overhead was most of an 11-element call) and for any n. */
#define INLINE static inline __attribute__((always_inline))
/* unrolled completely when the trip count is the constant S_RIG_N or below;
 * the any-n copy of each loop stays a loop (GCC leaves it silently; clang
 * warns -Wpass-failed: the fuzz build quiets it) */
#define UNROLL _Pragma("GCC unroll 16")
#define BY_LENGTH(n, call)                                                                         \
    do {                                                                                           \
        if ((n) == S_RIG_N)                                                                        \
            call(S_RIG_N);                                                                         \
        else                                                                                       \
            call(n);                                                                               \
    } while (0)

INLINE void linearsum_n(sunindextype n, sunrealtype a, const sunrealtype *xd, sunrealtype b,
                        const sunrealtype *yd, sunrealtype *zd)
{
    bool unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
    if (!unit && a == b)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
    else if (!unit && a == -b)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
    else
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i];
}

static void k_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
#define CALL(len) linearsum_n(len, a, NV_DATA_S(x), b, NV_DATA_S(y), NV_DATA_S(z))
    BY_LENGTH(n, CALL);
#undef CALL
}

static void k_const(sunrealtype c, N_Vector z)
{
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < NV_LENGTH_S(z); i++)
        zd[i] = c;
}

static void k_prod(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        zd[i] = xd[i] * yd[i];
}

static void k_div(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        zd[i] = xd[i] / yd[i];
}

INLINE void scale_n(sunindextype n, sunrealtype c, const sunrealtype *xd, sunrealtype *zd)
{
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c * xd[i];
}

static void k_scale(sunrealtype c, N_Vector x, N_Vector z)
{
#define CALL(len) scale_n(len, c, NV_DATA_S(x), NV_DATA_S(z))
    BY_LENGTH(NV_LENGTH_S(x), CALL);
#undef CALL
}

static void k_abs(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        zd[i] = fabs(xd[i]);
}

static void k_inv(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        zd[i] = 1.0 / xd[i];
}

static void k_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        zd[i] = xd[i] + b;
}

static sunrealtype k_dotprod(N_Vector x, N_Vector y)
{
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        sum += xd[i] * yd[i];
    return sum;
}

static sunrealtype k_maxnorm(N_Vector x)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype max = 0.0;
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        if (fabs(xd[i]) > max)
            max = fabs(xd[i]);
    return max;
}

INLINE sunrealtype wsqrsum_n(sunindextype n, const sunrealtype *xd, const sunrealtype *wd)
{
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        sunrealtype p = xd[i] * wd[i];
        sum += p * p;
    }
    return sum;
}

static sunrealtype k_wsqrsum(N_Vector x, N_Vector w)
{
    sunrealtype sum;
#define CALL(len) sum = wsqrsum_n(len, NV_DATA_S(x), NV_DATA_S(w))
    BY_LENGTH(NV_LENGTH_S(x), CALL);
#undef CALL
    return sum;
}

static sunrealtype k_wrmsnorm(N_Vector x, N_Vector w)
{
    return sqrt(k_wsqrsum(x, w) / (sunrealtype)NV_LENGTH_S(x));
}

static sunrealtype k_min(N_Vector x)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype min = xd[0];
    for (sunindextype i = 1; i < NV_LENGTH_S(x); i++)
        if (xd[i] < min)
            min = xd[i];
    return min;
}

static void k_compare(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < NV_LENGTH_S(x); i++)
        zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

/* z = sum c_i X_i, accumulated as N_VLinearCombination's unfused fallback
 * does (z = c_0 X_0, then z += c_i X_i), which the stock table uses. */
INLINE void linearcombination_n(sunindextype n, int nv, const sunrealtype *c, N_Vector *X,
                                sunrealtype *zd)
{
    const sunrealtype *x0 = NV_DATA_S(X[0]);
    for (sunindextype j = 0; j < n; j++)
        zd[j] = c[0] * x0[j];
    for (int i = 1; i < nv; i++) {
        const sunrealtype *xd = NV_DATA_S(X[i]);
        for (sunindextype j = 0; j < n; j++)
            zd[j] = c[i] * xd[j] + zd[j];
    }
}

static int k_linearcombination(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
#define CALL(len) linearcombination_n(len, nv, c, X, NV_DATA_S(z))
    BY_LENGTH(NV_LENGTH_S(z), CALL);
#undef CALL
    return 0;
}

/* Z_i = a_i x + Y_i. */
INLINE void scaleaddmulti_n(sunindextype n, int nv, const sunrealtype *a, const sunrealtype *xd,
                            N_Vector *Y, N_Vector *Z)
{
    for (int i = 0; i < nv; i++) {
        const sunrealtype *yd = NV_DATA_S(Y[i]);
        sunrealtype *zd = NV_DATA_S(Z[i]);
        for (sunindextype j = 0; j < n; j++)
            zd[j] = a[i] * xd[j] + yd[j];
    }
}

static int k_scaleaddmulti(int nv, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
#define CALL(len) scaleaddmulti_n(len, nv, a, NV_DATA_S(x), Y, Z)
    BY_LENGTH(NV_LENGTH_S(x), CALL);
#undef CALL
    return 0;
}

void cvk_vector_ops(N_Vector v)
{
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = k_linearsum;
    o->nvconst = k_const;
    o->nvprod = k_prod;
    o->nvdiv = k_div;
    o->nvscale = k_scale;
    o->nvabs = k_abs;
    o->nvinv = k_inv;
    o->nvaddconst = k_addconst;
    o->nvdotprod = k_dotprod;
    o->nvmaxnorm = k_maxnorm;
    o->nvwrmsnorm = k_wrmsnorm;
    o->nvwsqrsumlocal = k_wsqrsum;
    o->nvmin = k_min;
    o->nvcompare = k_compare;
    o->nvlinearcombination = k_linearcombination;
    o->nvscaleaddmulti = k_scaleaddmulti;
}

/* ---------------- dense matrix ---------------- */

static int m_zero(SUNMatrix a)
{
    memset(SM_DATA_D(a), 0, sizeof(sunrealtype) * (size_t)SM_LDATA_D(a));
    return 0;
}

static int m_copy(SUNMatrix a, SUNMatrix b)
{
    memcpy(SM_DATA_D(b), SM_DATA_D(a), sizeof(sunrealtype) * (size_t)SM_LDATA_D(a));
    return 0;
}

/* A = c A + I */
static int m_scaleaddi(sunrealtype c, SUNMatrix a)
{
    const sunindextype n = SM_COLUMNS_D(a);
    sunrealtype *d = SM_DATA_D(a);
    for (sunindextype i = 0; i < SM_LDATA_D(a); i++)
        d[i] *= c;
    for (sunindextype j = 0; j < n; j++)
        d[j * n + j] += 1.0;
    return 0;
}

static SUNMatrix m_clone(SUNMatrix a)
{
    return cvk_dense_matrix(SM_COLUMNS_D(a), a->sunctx);
}

SUNMatrix cvk_dense_matrix(sunindextype n, SUNContext ctx)
{
    SUNMatrix a = SUNDenseMatrix(n, n, ctx);
    if (!a)
        return NULL;
    a->ops->zero = m_zero;
    a->ops->copy = m_copy;
    a->ops->scaleaddi = m_scaleaddi;
    a->ops->clone = m_clone;
    return a;
}

/* ---------------- LU solver ---------------- */

/* The factors are also kept packed by rows for the solve: row i holds L's
 * multipliers l_i0 .. l_i,i-1, then U's u_i,n-1 down to u_i,i+1 (the order of
 * the back substitution's subtractions), then u_ii: n values, contiguous.
 * The row interchanges are kept composed: entry i of the permuted right-hand
 * side is b[perm[i]] (a gather, no data-dependent branches). */
typedef struct {
    sunindextype n;
    sunindextype *pivot;
    sunindextype *perm;
    sunindextype last_flag;
    sunrealtype *rows; /* n x n, packed as above */
    sunrealtype *work; /* n: the solve's intermediate y of L y = P b */
} lu_content_t;

INLINE void pack_factors(lu_content_t *lu, sunrealtype *const *a, const sunindextype n)
{
    UNROLL
    for (sunindextype i = 0; i < n; i++)
        lu->perm[i] = i;
    UNROLL
    for (sunindextype k = 0; k < n; k++) {
        sunindextype p = lu->pivot[k], t = lu->perm[k];
        lu->perm[k] = lu->perm[p];
        lu->perm[p] = t;
    }
    UNROLL
    for (sunindextype i = 0; i < n; i++) {
        sunrealtype *r = lu->rows + i * n;
        UNROLL
        for (sunindextype k = 0; k < i; k++)
            *r++ = a[k][i];
        UNROLL
        for (sunindextype k = n - 1; k > i; k--)
            *r++ = a[k][i];
        *r = a[i][i];
    }
}

static SUNLinearSolver_Type ls_type(SUNLinearSolver s)
{
    (void)s;
    return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID ls_id(SUNLinearSolver s)
{
    (void)s;
    return SUNLINEARSOLVER_CUSTOM;
}

static int ls_initialize(SUNLinearSolver s)
{
    ((lu_content_t *)s->content)->last_flag = CVC_OP_SUCCESS;
    return CVC_OP_SUCCESS;
}

/* Gaussian elimination with partial pivoting (first largest |a_ik| wins),
 * multipliers stored below the diagonal, column by column.  Inlined with n
 * a constant for the rig's system, as the solve is: the short inner loops
 * (10 rows at most) were mostly loop control. */
INLINE int lu_factor(lu_content_t *lu, sunrealtype **a, const sunindextype n)
{
    UNROLL
    for (sunindextype k = 0; k < n; k++) {
        sunrealtype *ck = a[k];
        sunindextype l = k;
        UNROLL
        for (sunindextype i = k + 1; i < n; i++)
            if (fabs(ck[i]) > fabs(ck[l]))
                l = i;
        lu->pivot[k] = l;
        if (ck[l] == 0.0)
            return (int)(lu->last_flag = k + 1); /* singular: CVODE retries */
        if (l != k)
            UNROLL
        for (sunindextype j = 0; j < n; j++) {
            sunrealtype t = a[j][l];
            a[j][l] = a[j][k];
            a[j][k] = t;
        }
        sunrealtype mult = 1.0 / ck[k];
        UNROLL
        for (sunindextype i = k + 1; i < n; i++)
            ck[i] *= mult;
        UNROLL
        for (sunindextype j = k + 1; j < n; j++) {
            sunrealtype *cj = a[j], akj = cj[k];
            if (akj != 0.0)
                UNROLL
            for (sunindextype i = k + 1; i < n; i++)
                cj[i] -= akj * ck[i];
        }
    }
    pack_factors(lu, a, n);
    return (int)(lu->last_flag = CVC_OP_SUCCESS);
}

static int ls_setup(SUNLinearSolver s, SUNMatrix m)
{
    lu_content_t *lu = s->content;
    if (lu->n == S_RIG_N)
        return lu_factor(lu, SM_COLS_D(m), S_RIG_N);
    return lu_factor(lu, SM_COLS_D(m), lu->n);
}

/* x = A^-1 b from the factors: permute, L y = P b, U x = y.  Row by row, each
 * unknown's subtractions in the same order as the column-oriented stock solve
 * (so the same bits), from the packed rows: contiguous loads and the running
 * sum in a register (the column form re-reads each unknown right after a
 * vector store to it and stalls; the column pointers cost a load each).
 * Inlined with n a constant for the rig's system, so the compiler unrolls the
 * short loops (on average 5 terms; the loop overhead was half the work). */
INLINE void lu_solve(const lu_content_t *lu, const sunrealtype *b, sunrealtype *v,
                     const sunindextype n)
{
    sunrealtype *w = lu->work; /* b is read whole before v is written: x may be b */
    UNROLL
    for (sunindextype i = 0; i < n; i++)
        w[i] = b[lu->perm[i]];
    UNROLL
    for (sunindextype i = 1; i < n; i++) {
        const sunrealtype *l = lu->rows + i * n;
        sunrealtype sum = w[i];
        UNROLL
        for (sunindextype k = 0; k < i; k++)
            sum -= l[k] * w[k];
        w[i] = sum;
    }
    UNROLL
    for (sunindextype i = n - 1; i >= 0; i--) {
        const sunrealtype *u = lu->rows + i * n + i;
        const sunindextype m_up = n - 1 - i;
        sunrealtype sum = w[i];
        UNROLL
        for (sunindextype j = 0; j < m_up; j++)
            sum -= u[j] * v[n - 1 - j];
        v[i] = sum / u[m_up];
    }
}

static int ls_solve(SUNLinearSolver s, SUNMatrix m, N_Vector x, N_Vector b, sunrealtype tol)
{
    (void)m; /* factored in ls_setup, whose packed copy is used */
    (void)tol;
    const lu_content_t *lu = s->content;
    if (lu->n == S_RIG_N)
        lu_solve(lu, NV_DATA_S(b), NV_DATA_S(x), S_RIG_N);
    else
        lu_solve(lu, NV_DATA_S(b), NV_DATA_S(x), lu->n);
    return CVC_OP_SUCCESS;
}

static sunindextype ls_lastflag(SUNLinearSolver s)
{
    return ((lu_content_t *)s->content)->last_flag;
}

static int ls_free(SUNLinearSolver s)
{
    if (!s)
        return CVC_OP_SUCCESS;
    lu_content_t *lu = s->content;
    if (lu) {
        free(lu->pivot);
        free(lu->perm);
        free(lu->rows);
        free(lu->work);
    }
    free(lu);
    s->content = NULL;
    SUNLinSolFreeEmpty(s);
    return CVC_OP_SUCCESS;
}

SUNLinearSolver cvk_dense_solver(sunindextype n, SUNContext ctx)
{
    SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
    if (!s)
        return NULL;
    s->ops->gettype = ls_type;
    s->ops->getid = ls_id;
    s->ops->initialize = ls_initialize;
    s->ops->setup = ls_setup;
    s->ops->solve = ls_solve;
    s->ops->lastflag = ls_lastflag;
    s->ops->free = ls_free;
    lu_content_t *lu = calloc(1, sizeof *lu);
    s->content = lu;
    if (!lu || !(lu->pivot = calloc((size_t)n, sizeof *lu->pivot)) ||
        !(lu->perm = calloc((size_t)n, sizeof *lu->perm)) ||
        !(lu->rows = calloc((size_t)n * (size_t)n, sizeof *lu->rows)) ||
        !(lu->work = calloc((size_t)n, sizeof *lu->work))) {
        ls_free(s);
        return NULL;
    }
    lu->n = n;
    return s;
}
