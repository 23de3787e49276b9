#pragma once
// One rule sizes a run's threads: `workers` threads run episodes, and each
// uses `per_worker` compute threads of its own (the llvmpipe rasterizer of its
// renderers, later libtorch's intra-op pool), so that
// workers x per_worker <= cores unless the user asked for more.
#include "core/ParallelFor.h"

#include <algorithm>

namespace navbench {

struct ThreadBudget {
  int workers = 1;     ///< episode worker threads
  int per_worker = 1;  ///< compute threads each worker may use
};

/// `workers` and `per_worker` as requested (0 = choose): workers default to
/// one per core; per_worker defaults to the cores left to each worker
/// (at least 1). Values the user gave are kept even when they oversubscribe.
inline ThreadBudget planThreadBudget(int workers, int per_worker, int cores = hardwareThreads()) {
  cores = std::max(1, cores);
  ThreadBudget b;
  b.workers = workers > 0 ? workers : cores;
  b.per_worker = per_worker > 0 ? per_worker : std::max(1, cores / b.workers);
  return b;
}

}  // namespace navbench
