#include "apps/Mpi.h"

#include "core/Error.h"

#ifdef NAVBENCH_HAVE_MPI
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>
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

episodes::GeneratorShard mpiGeneratorShard() {
  const eval::EvalRunOptions::Shard e = mpiShard();
  episodes::GeneratorShard s;
  s.rank = e.rank;
  s.ranks = e.ranks;
  s.barrier = e.barrier;
  s.all_gather = [barrier = e.barrier, ranks = e.ranks](const std::string& mine) {
    barrier();  // a rank still generating keeps its cores; the others sleep here, not in MPI's busy wait
    const int size = static_cast<int>(mine.size());
    std::vector<int> sizes(static_cast<size_t>(ranks)), offsets(static_cast<size_t>(ranks));
    MPI_Allgather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, MPI_COMM_WORLD);
    long total = 0;
    for (int r = 0; r < ranks; ++r) {
      offsets[static_cast<size_t>(r)] = static_cast<int>(total);
      total += sizes[static_cast<size_t>(r)];
    }
    if (total > 0x7fffffffL) fail("--mpi: the ranks' episode results ({} bytes) exceed MPI's 2 GiB count", total);
    std::string all(static_cast<size_t>(total), '\0');
    MPI_Allgatherv(mine.data(), size, MPI_CHAR, all.data(), sizes.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (int r = 0; r < ranks; ++r)
      out.push_back(all.substr(static_cast<size_t>(offsets[static_cast<size_t>(r)]), static_cast<size_t>(sizes[static_cast<size_t>(r)])));
    return out;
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

episodes::GeneratorShard mpiGeneratorShard() {
  mpiShard();  // the error saying MPI is not built in
  return {};
}

eval::EvalRunOptions::Shard mpiShard() {
  fail("--mpi: this navbench was built without MPI: install libopenmpi-dev and openmpi-bin "
       "(scripts/install-deps.sh) and rebuild");
}

#endif

}  // namespace navbench::app
