/* mpi_env — was this process started by an MPI launcher (mpi_pool.h)?  Read
 * from the environment before MPI_Init, so a plain run never initializes MPI
 * (a singleton MPI_Init starts a daemon) and a build without MPI can refuse a
 * multi-rank launch instead of running the same job N times. */
#include <stdlib.h>

#include "mpi_pool.h"

int opt_mpi_env_size(void)
{
    /* Open MPI's mpirun; PMI-2 (MPICH, srun --mpi=pmi2); PMIx (srun --mpi=pmix) */
    static const char *const sizes[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        const char *v = getenv(sizes[i]);
        if (v && atoi(v) > 0)
            return atoi(v);
    }
    if (getenv("PMIX_RANK") || getenv("PMI_RANK")) {
        const char *v = getenv("SLURM_NTASKS");
        return v && atoi(v) > 0 ? atoi(v) : 1;
    }
    return 0;
}

int opt_mpi_launched(void)
{
    return opt_mpi_env_size() > 0;
}
