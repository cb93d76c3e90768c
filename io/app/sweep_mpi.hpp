#pragma once
// `mpirun -np P wetbed sweep SWEEP.toml`: the sweep's runs spread over MPI ranks (see
// io/app/sweep_mpi.cpp). Built when OpenMPI is found (WETBED_MPI, on by default).
#include <cstdlib>
#include <string>

#include "io/app/sweep.hpp"

namespace wetbed::io {

// True when this process was started by an MPI launcher (mpirun, srun): its environment
// names a rank. A plain `wetbed sweep` does not initialise MPI at all.
inline bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

// Same exit codes as run_sweep; rank 0 returns the sweep's, the others 0 (or 128 + signal).
int run_sweep_mpi(const std::string& path, const SweepOptions& options);

}  // namespace wetbed::io
