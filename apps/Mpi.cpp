#include "apps/Mpi.h"

#include "core/Error.h"

#ifdef NAVBENCH_HAVE_MPI
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#endif

namespace navbench::app {

#ifdef NAVBENCH_HAVE_MPI

namespace {

void startMpi() {
  static const bool started = [] {
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
      std::atexit([] {
        int done = 0;
        MPI_Finalized(&done);
        if (!done) MPI_Finalize();
      });
    }
    return true;
  }();
  (void)started;
}

}  // namespace

eval::EvalRunOptions::Shard mpiShard() {
  startMpi();
  eval::EvalRunOptions::Shard s;
  MPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &s.ranks);
  s.barrier = [] {
    MPI_Request request;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    for (int done = 0;;) {
      MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      if (done) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  return s;
}

void runOnRanks(bool mpi, const std::function<void()>& work) {
  if (!mpi) return work();
  try {
    work();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "navbench: error: %s\n", e.what());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
}

#else

void runOnRanks(bool mpi, const std::function<void()>& work) {
  if (mpi) mpiShard();  // the error saying MPI is not built in
  work();
}

eval::EvalRunOptions::Shard mpiShard() {
  fail("--mpi: this navbench was built without MPI: install libopenmpi-dev and openmpi-bin "
       "(scripts/install-deps.sh) and rebuild");
}

#endif

}  // namespace navbench::app
