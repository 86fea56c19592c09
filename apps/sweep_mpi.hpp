#pragma once
// The MPI executor of hdi sweep run (sweep_mpi.cpp, built when CMake finds an MPI).
#include <string>

#include "hdi/simulation/sweep.hpp"

namespace hdi::app {

/// True when this process was started by mpirun / srun with an MPI launcher (its environment says so).
bool launched_by_mpi();

/// Runs the sweep over MPI: rank 0 hands out the runs one at a time to whichever rank asks (itself included, in a
/// thread of its own), every rank runs its runs with run_sweep_run, and rank 0 writes the table once all are done
/// (`collect`). Returns the process's exit status (0 all rows converged, 4 a failed row).
int run_sweep_mpi(const simulation::SweepPlan& plan, const simulation::SweepRunOptions& options, bool collect,
                  bool with_wall_time);

}  // namespace hdi::app
