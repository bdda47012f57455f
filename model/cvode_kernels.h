/* cvode_kernels — compiled replacements for the small-vector and small dense
 * matrix kernels CVODE calls through SUNDIALS' operation tables.
 *
 * Why hand-written (issue 9): the installed SUNDIALS 6.4.1 is built without
 * optimization (its kernels keep every variable on the stack: see
 * `objdump -d libsundials_cvode.so`, N_VWSqrSumLocal_Serial), and on an
 * 11-state system CVODE's time is these calls, not arithmetic.  perf on a
 * 32 s rig simulation of #19: dense LU solve 15 %, LU factorization 3 %,
 * matrix copy/scale 2 %, vector operations about 25 %.  The replacements do
 * the same arithmetic in the same order as the serial vector and the dense
 * matrix/solver (no FMA contraction on the baseline target), so results stay
 * bit-identical to the stock kernels (test_simulate): what changes is the
 * compiler's work.  Measured on that run (sim_options_t.stock_kernels on and
 * off, best of 3, CPU time, shared machine): 15.4 -> 8.9 ms per simulated
 * second, the same steps.  Then the solve from factors packed by rows and the
 * solve and hottest vector kernels inlined for the rig's 11 states (still the
 * same bits): callgrind, the design run of #19 at a 32 s record, 1.545 ->
 * 1.337 G instructions (ls_solve 1290 -> 835, N_VLinearSum 90 -> 68 per call);
 * at 23c0f38 the same run took 5.235 G.  Then (issue 22 item 3) the LU
 * factorization, its packing and the solve unrolled completely for the 11
 * states (#pragma GCC unroll; the triangular loops' bounds are constants once
 * the outer loop is unrolled): ls_solve 835 -> 405, ls_setup 4 680 -> 2 600
 * instructions a call; eval of #19 at a 32 s record (design and baseline runs)
 * 2.193 -> 1.972 G against the optimized SUNDIALS of share/sundials_build.sh.
 *
 * Use: cvk_vector_ops on the state vector before CVodeInit (CVODE's clones
 * inherit the table), cvk_dense_matrix for the Jacobian, cvk_dense_solver for
 * the linear solver (a SUNLinearSolver of type DIRECT built through
 * SUNLinSolNewEmpty, i.e. SUNDIALS' own custom-solver API). */
#ifndef SHOCKOPT_CVODE_KERNELS_H
#define SHOCKOPT_CVODE_KERNELS_H

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

/* Install the compiled operations in a serial vector's table. */
void cvk_vector_ops(N_Vector v);

/* An n x n SUNDIALS dense matrix (SUNDenseMatrix layout, so CVODE's
 * difference-quotient Jacobian still works) with compiled zero, copy, scale-add
 * and clone; NULL when out of memory. */
SUNMatrix cvk_dense_matrix(sunindextype n, SUNContext ctx);

/* LU with partial pivoting of a dense matrix, and its solve; NULL when out of
 * memory. */
SUNLinearSolver cvk_dense_solver(sunindextype n, SUNContext ctx);

#endif
