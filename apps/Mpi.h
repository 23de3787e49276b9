#pragma once
// `--mpi`: the process's place among `mpirun -np N navbench ...` ranks.
// MPI is initialised on first use and finalised at exit; without MPI in the
// build, asking for it is an error saying how to get it.
#include "eval/EvalRun.h"

namespace navbench::app {

/// This rank and its barrier (a non-blocking MPI barrier polled with short
/// sleeps, so a rank that finished early leaves the cores to the others).
eval::EvalRunOptions::Shard mpiShard();

}  // namespace navbench::app
