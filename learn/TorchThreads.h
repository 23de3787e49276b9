#pragma once
// libtorch's thread pools sized by the thread budget (core/ThreadBudget.h):
// each episode worker or trainer gets `per_worker` intra-op threads, and no
// extra inter-op pool, so workers x torch threads <= cores.
namespace navbench::learn {

/// Sets torch's intra-op threads to `per_worker` (>= 1) and its inter-op
/// pool to one thread (once per process; later calls change intra-op only).
void configureTorchThreads(int per_worker);

/// torch's current intra-op thread count.
int torchThreads();

}  // namespace navbench::learn
