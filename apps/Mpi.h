#pragma once
// `--mpi`: the process's place among `mpirun -np N navbench ...` ranks.
// MPI is initialised on first use and finalised at exit; without MPI in the
// build, asking for it is an error saying how to get it.
#include "episodes/EpisodeGenerator.h"
#include "eval/EvalRun.h"

#include <functional>

namespace navbench::app {

/// This rank and its barrier (a non-blocking MPI barrier polled with short
/// sleeps, so a rank that finished early leaves the cores to the others).
eval::EvalRunOptions::Shard mpiShard();

/// This rank for episode generation: its all_gather waits at the polled
/// barrier, then exchanges the ranks' strings (MPI_Allgatherv).
episodes::GeneratorShard mpiGeneratorShard();

/// Runs `work`; under MPI (`mpi`) an error ends every rank (MPI_Abort)
/// after printing it, since the others may be waiting at a barrier for this
/// one. Without MPI the error propagates as usual.
void runOnRanks(bool mpi, const std::function<void()>& work);

}  // namespace navbench::app
